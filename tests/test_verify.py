"""`lgp verify` checks on synthetic plans: each valid motion is accepted, and each perturbation is rejected
with the right kind, frames and slice named."""

from __future__ import annotations

import numpy as np
import pytest
from test_verify_support import SCENE, at_home, carry, hit, throw

from lgp_cli.verify import Report, load_world, verify_file
from lgp_cli.verify.motion import Points
from lgp_cli.verify.rotations import exp, log, quat_to_matrix, relative_angle, slerp


@pytest.fixture(scope="module")
def world():
    return load_world(SCENE)


@pytest.fixture
def run(world, tmp_path):
    def verify(spec, **options) -> Report:
        return verify_file(spec.write(tmp_path / "plan.json"), world=world, **options)

    return verify


def assert_valid(report: Report) -> None:
    assert report.valid, report.to_text()
    assert not report.unchecked, report.unchecked


def test_robot_at_home_with_everything_at_rest_is_valid(world, run):
    report = run(at_home(world, 8))
    assert_valid(report)
    assert report.worst("rest position").amount == 0.0


def test_a_joint_beyond_its_limit_is_named_with_its_slice(world, run):
    spec = at_home(world, 8)
    spec.joints[3, spec.joint_names.index("left_w1")] = 2.2  # limit 2.094 rad
    report = run(spec)
    assert report.failed_kinds == ["joint limits"]
    worst = report.worst("joint limits")
    assert worst.frames == ("left_w1",) and worst.slice == 3
    assert worst.amount == pytest.approx(2.2 - 2.094, abs=1e-9)


def test_a_plan_not_starting_where_the_scene_starts_fails_start(world, run):
    spec = at_home(world, 6)
    spec.objects["puckB"][:, 1] += 0.05
    report = run(spec)
    assert "start position" in report.failed_kinds
    assert report.worst("start position").frames == ("puckB",)


def test_a_throw_on_a_gravity_parabola_is_valid(world, run):
    report = run(throw(world))
    assert_valid(report)
    assert report.worst("flight").amount < 1e-12
    assert report.worst("rest height").frames == ("ball", "plate")


def test_a_throw_under_the_wrong_gravity_fails_flight(world, run):
    report = run(throw(world, g=4.9))
    assert report.failed_kinds == ["flight"]
    worst = report.worst("flight")
    assert worst.frames == ("ball",) and 5 <= worst.slice < 15
    # 0.5 h² |Δg| with h = 0.05 s
    assert worst.amount == pytest.approx(0.5 * 0.05**2 * (9.81 - 4.9), rel=1e-6)


def test_gravity_comes_from_the_plan_settings(world, run):
    spec = throw(world, g=4.9)
    spec.settings["gravity"] = 4.9
    assert_valid(run(spec))


def test_a_flat_throw_through_the_wall_is_caught_between_slices(world, run):
    report = run(throw(world, flight=0.2, n_flight=3))
    assert report.failed_kinds == ["collision"]
    worst = report.worst("collision")
    assert set(worst.frames) == {"ball", "wall"}
    assert worst.slice == 5.5  # the ball is clear of the wall at slices 5 and 6
    assert worst.amount == pytest.approx(0.03, abs=2e-3)


def test_more_substeps_find_the_deepest_point(world, run):
    report = run(throw(world, flight=0.2, n_flight=3), substeps=3)
    worst = report.worst("collision")
    assert 5 < worst.slice < 6 and worst.amount > 0.02
    assert report.substeps == 3


def test_a_ball_jumping_at_take_off_fails_flight(world, run):
    spec = throw(world)
    spec.objects["ball"][5:15, 1] += 0.03  # every flight slice 3 cm aside: a jump between slices 4 and 5
    report = run(spec)
    assert report.failed_kinds == ["flight"]
    worst = report.worst("flight")
    assert worst.slice == 5 and worst.amount == pytest.approx(0.03 * 0.5, rel=1e-6)  # h1 = h2: half the jump


def test_a_ball_pushed_into_the_table_collides(world, run):
    spec = at_home(world, 8)
    spec.objects["ball"][3:, 2] -= 0.01
    report = run(spec)
    assert {"rest position", "collision"} <= set(report.failed_kinds)
    worst = report.worst("collision")
    assert set(worst.frames) == {"ball", "table1"} and worst.slice == 3
    assert worst.amount == pytest.approx(0.01, abs=1e-6)


def test_a_placed_ball_sunk_into_its_support_fails_rest_height(world, run):
    spec = throw(world)
    spec.objects["ball"][15:, 2] -= 0.01  # on the plate from slice 15
    report = run(spec)
    assert "rest height" in report.failed_kinds
    assert report.worst("rest height").frames == ("ball", "plate")


def test_a_carried_ball_keeps_its_grasp(world, run):
    report = run(carry(world))
    assert_valid(report)
    assert report.worst("stable position").frames == ("held", "baxterL")


def test_a_drifting_grasp_fails_stable_position(world, run):
    spec = carry(world)
    spec.objects["held"][:, 0] += 0.002 * np.arange(len(spec.times))
    report = run(spec)
    assert report.failed_kinds == ["stable position"]
    worst = report.worst("stable position")
    assert worst.frames == ("held", "baxterL") and worst.slice == len(spec.times) - 1
    assert worst.amount == pytest.approx(0.002 * (len(spec.times) - 1), rel=1e-6)


def test_a_turning_grasp_fails_stable_rotation(world, run):
    spec = carry(world)
    half = 0.5 * 0.01 * np.arange(len(spec.times))  # 10 mrad per slice about x
    q = spec.objects["held"][:, 3:]
    turn = np.stack([np.cos(half), np.sin(half), 0 * half, 0 * half], axis=1)
    w1, v1, w2, v2 = q[:, :1], q[:, 1:], turn[:, :1], turn[:, 1:]
    spec.objects["held"][:, 3:] = np.concatenate([w1 * w2 - np.sum(v1 * v2, 1, keepdims=True),
                                                  w1 * v2 + w2 * v1 + np.cross(v1, v2)], axis=1)
    report = run(spec)
    assert "stable rotation" in report.failed_kinds
    assert report.worst("stable rotation").amount == pytest.approx(0.01 * (len(spec.times) - 1), rel=1e-6)


def test_a_hit_conserving_momentum_is_valid(world, run):
    report = run(hit(world))
    assert_valid(report)
    assert report.worst("impulse momentum").amount < 1e-9
    assert report.worst("touch").amount < 1e-9


def test_sliding_with_coulomb_friction_is_valid_only_with_its_coefficient(world, run):
    assert_valid(run(hit(world, friction=0.2, T=9)))
    spec = hit(world, friction=0.2, T=9)
    del spec.settings["friction"]  # the verifier now expects constant velocity
    report = run(spec)
    assert report.failed_kinds == ["slide"]
    assert report.worst("slide").amount == pytest.approx(0.5 * 0.04**2 * 0.2 * 9.81, rel=1e-6)


def test_a_hit_with_momentum_off_fails_impulse_momentum(world, run):
    spec = hit(world)
    xb = spec.objects["puckB"][:, 0]
    xb[4:] = xb[4] + 0.5 * (xb[4:] - xb[4])  # puckB leaves half as fast (a blow that adds no energy)
    report = run(spec)
    assert report.failed_kinds == ["impulse momentum"]
    worst = report.worst("impulse momentum")
    assert worst.frames == ("puckA", "puckB") and worst.slice == 4


def test_a_hit_pushing_sideways_fails_impulse_direction(world, run):
    spec = hit(world)
    dy = 0.3 * (spec.times[4:] - spec.times[4])  # puckB also leaves at 0.3 m/s along y ...
    spec.objects["puckB"][4:, 1] += dy
    spec.objects["puckA"][4:, 1] -= dy / 2  # ... and puckA recoils, so momentum still holds
    report = run(spec)
    assert report.failed_kinds == ["impulse direction"]
    assert report.worst("impulse direction").amount == pytest.approx(0.3, rel=1e-6)


def test_a_puck_leaving_faster_than_an_elastic_blow_allows_fails_impulse_energy(world, run):
    """The blow is elastic (restitution 1): puckB leaving 50 % faster, with puckA recoiling so that
    momentum still holds, takes energy from nowhere."""
    spec = hit(world)
    t, s = spec.times, 4
    xa, xb = spec.objects["puckA"][:, 0], spec.objects["puckB"][:, 0]
    v_in = (xa[s] - xa[s - 1]) / (t[s] - t[s - 1])
    extra = 0.5 * (4.0 * v_in / 3.0) * (t[s:] - t[s])  # 50 % more of B's discrete velocity out of the hit
    xb[s:] += extra
    xa[s:] -= extra / 2.0  # m_A = 2 kg, m_B = 1 kg
    report = run(spec)
    assert report.failed_kinds == ["impulse energy"]
    worst = report.worst("impulse energy")
    assert worst.frames == ("puckA", "puckB") and worst.slice == s
    assert worst.amount == pytest.approx(2.0 * v_in / 3.0, rel=1e-6)  # (2 − 4/3) v_in of B's velocity


def test_a_tool_bouncing_up_off_a_sliding_puck_fails_impulse_momentum(world, run):
    """The table takes up only the blow's vertical part on the sliding puck: the striker's own
    vertical velocity change must match the blow, here (a level contact normal) zero."""
    spec = hit(world)
    spec.objects["puckA"][5:, 2] += 0.1 * (spec.times[5:] - spec.times[4])  # puckA leaves upwards at .1 m/s
    report = run(spec)
    assert "impulse momentum" in report.failed_kinds and "impulse direction" not in report.failed_kinds
    assert report.worst("impulse momentum").amount == pytest.approx(2 * 0.1, rel=1e-6)  # m_A Δv_Az


def test_keyframe_contacts_measure_their_distance(world, run):
    spec = at_home(world, 4)
    spec.event("touch", ["puckA", "puckB"], 2).event("inside", ["baxterL", "held"], 1)
    spec.event("inside", ["baxterL", "ball"], 1).event("above", ["ball", "plate"], 3)
    report = run(spec)
    assert report.worst("touch").amount == pytest.approx(0.16, abs=1e-6)  # centres .2 apart, radii .02
    failing_inside = report.failing("inside")
    assert [f.frames for f in failing_inside] == [("baxterL", "ball")]
    assert report.worst("above").amount == pytest.approx(0.8 - 0.15, abs=1e-6)


def test_what_cannot_be_checked_is_reported(world, run):
    spec = at_home(world, 5)
    spec.mode("wall", "hover", None, 0, 4).event("wobble", ["ball"], 2)
    spec.modes = [m for m in spec.modes if m["frame"] != "puckA"] + [
        {"frame": "puckA", "kind": "initial", "parent": "table1", "start": 0, "end": 2}]
    report = run(spec)
    notes = "\n".join(report.unchecked)
    assert "hover" in notes and "wobble" in notes and "puckA has no mode on slices 3..4" in notes
    assert "not checked" in report.to_text()


def test_interpolation_points_and_rotation_helpers():
    points = Points.with_substeps(3, 1)
    assert points.label.tolist() == [0, 0.5, 1, 1.5, 2]
    rng = np.random.default_rng(0)
    v = rng.uniform(-1.0, 1.0, size=(5, 3))  # angles below π: log inverts exp
    assert np.allclose(log(exp(v)), v)
    R = exp(v)
    assert np.allclose(relative_angle(R, R), 0.0, atol=1e-7)
    q0, q1 = np.array([1.0, 0, 0, 0]), np.array([np.cos(0.5), np.sin(0.5), 0, 0])
    assert np.allclose(slerp(q0, q1, np.array(0.5)), [np.cos(0.25), np.sin(0.25), 0, 0])


def test_a_held_object_swings_with_the_hand_between_slices(world, tmp_path):
    """Between two slices of a stable mode the ball rides on the gripper's interpolated pose (at the
    relative pose it has at the slices), not on the chord between its two world positions."""
    from lgp_cli.verify.motion import Motion
    from lgp_cli.verify.plan_file import read_plan

    spec = carry(world)
    plan = read_plan(spec.write(tmp_path / "plan.json"))
    motion = Motion(world.model, world.home, plan)
    T = len(plan.times)
    mid = motion.at(Points(np.arange(T - 1), np.full(T - 1, 0.5)))
    at_slices = motion.at(Points.slices(T))
    g, b = mid.index("baxterL"), mid.index("held")
    rel = np.einsum("pji,pj->pi", at_slices.rot[:-1, g], at_slices.pos[:-1, b] - at_slices.pos[:-1, g])
    expected = mid.pos[:, g] + np.einsum("pij,pj->pi", mid.rot[:, g], rel)
    np.testing.assert_allclose(mid.pos[:, b], expected, atol=1e-12)
    chord = 0.5 * (at_slices.pos[:-1, b] + at_slices.pos[1:, b])
    assert np.abs(mid.pos[:, b] - chord).max() > 1e-5  # the arm turns: riding differs from the chord


def test_a_frame_rides_in_each_of_its_modes_also_on_a_parent_placed_later(world, tmp_path):
    """A pushed ball rests on the table, then rides on the held tool: its second mode's parent is placed
    only after the first round of riding frames, and the ball still rides on it there (it had kept
    to the chord, which cuts through what the arc passes by)."""
    from lgp_cli.verify.motion import Motion
    from lgp_cli.verify.plan_file import read_plan

    spec = carry(world)
    T, k = len(spec.times), 6
    held, puck = spec.objects["held"], spec.objects["puckA"]
    offset = np.array([0.0, 0.0, -0.1])  # puckA below `held`, turning with it from slice k on
    R = quat_to_matrix(held[:, 3:])
    puck[k:, :3] = held[k:, :3] + np.einsum("sij,j->si", R[k:], offset)
    puck[k:, 3:] = held[k:, 3:]
    spec.modes = [m for m in spec.modes if m["frame"] != "puckA"]
    spec.mode("puckA", "initial", "table1", 0, k - 1).mode("puckA", "stable", "held", k, T - 1)
    plan = read_plan(spec.write(tmp_path / "plan.json"))
    mid = Motion(world.model, world.home, plan).at(Points(np.arange(k, T - 1), np.full(T - 1 - k, 0.5)))
    h, p = mid.index("held"), mid.index("puckA")
    expected = mid.pos[:, h] + np.einsum("pij,j->pi", mid.rot[:, h], offset)
    np.testing.assert_allclose(mid.pos[:, p], expected, atol=1e-9)
    chord = 0.5 * (puck[k:-1, :3] + puck[k + 1:, :3])
    assert np.abs(mid.pos[:, p] - chord).max() > 1e-5


def test_a_span_contact_of_the_skeleton_is_intended_over_its_keyframes(world, tmp_path):
    """`onSurface table1 ball` from phase 1 to 2 (a push) covers the slices from action 1's keyframe
    to action 2's, and the collision check leaves the pair out there and between the neighbouring
    slices, as the optimizer does; elsewhere it is checked."""
    from lgp_cli.verify.checks.collisions import contact_pairs, intended
    from lgp_cli.verify.context import build_context
    from lgp_cli.verify.plan_file import Span, read_plan

    spec = at_home(world, 8).action("grasp baxterL held", 2).action("push held ball table1", 5)
    spec.entries.append({"symbol": "onSurface", "frames": ["table1", "ball"], "start": 1.0, "end": 2.0})
    spec.entries.append({"symbol": "touch", "frames": ["held", "ball"], "start": 2.0, "end": 2.0})
    plan = read_plan(spec.write(tmp_path / "plan.json"))
    assert plan.spans == (Span("onSurface", ("table1", "ball"), 2, 5),)
    ctx = build_context(plan, world, 1e-3, 1)
    pairs = contact_pairs(ctx)
    k = next(i for i, (a, b) in enumerate(pairs) if {a.frame, b.frame} == {"table1", "ball"})
    label = Points.with_substeps(8, 1).label
    assert intended(ctx, pairs, label)[:, k].tolist() == [1 < t < 6 for t in label]
