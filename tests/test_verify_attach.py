"""`lgp verify` on attached pieces (hand-made plans on tests/fixtures/verify/pieces.g): pieces attached in
the scene or by an attach action keep their relative pose until a break, and touched at the attach."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from test_verify_support import G, PlanSpec, object_frames, pose7, robot_joints

from lgp_cli.kin.fk import forward
from lgp_cli.verify import Report, load_world, verify_file
from lgp_cli.verify.rotations import quat_to_matrix

SCENE = Path(__file__).resolve().parent / "fixtures" / "verify" / "pieces.g"
HOOK = ("hookStick", "hookEnd", "hookBase", "hookPusher")  # every shaped frame of the pre-attached hook
STICK_A, STICK_B = ("aShaft", "aEnd"), ("bBase", "bShaft")
T, DT = 11, 0.1


@pytest.fixture(scope="module")
def world():
    return load_world(SCENE)


@pytest.fixture
def run(world, tmp_path):
    def verify(spec: PlanSpec) -> Report:
        return verify_file(spec.write(tmp_path / "plan.json", SCENE), world=world)

    return verify


def still(world) -> PlanSpec:
    """T slices with the robot at home and every piece where the scene puts it (no modes)."""
    names = robot_joints(world)
    q0 = np.array([world.model.q0[world.model.block(n).start] for n in names])
    home = world.home
    objects = {n: np.tile(pose7(home.position(n)[0], home.rotation(n)[0]), (T, 1)) for n in object_frames(world)}
    return PlanSpec(np.arange(T) * DT, names, np.tile(q0, (T, 1)), objects)


OUT_AND_UP = {"s0": 0.3, "s1": -0.3, "e1": -0.3}  # [rad] joint changes of a swing (s0 mirrored on the right)


def move_arm(world, spec: PlanSpec, side: str, w: np.ndarray, carried: tuple[str, ...],
             swing: dict[str, float] = OUT_AND_UP) -> None:
    """Swing one arm by the weights w (T,) in [0, 1] and carry `carried` at their pose relative to the
    gripper at slice 0 (home)."""
    names = spec.joint_names
    for joint, amount in swing.items():
        mirror = -1.0 if side == "right" and joint == "s0" else 1.0
        spec.joints[:, names.index(f"{side}_{joint}")] += mirror * amount * w
    model = world.model
    q = np.tile(model.q0, (T, 1))
    for j, n in enumerate(names):
        q[:, model.block(n).start] = spec.joints[:, j]
    kin, home = forward(model, q), world.home
    gripper = "baxterL" if side == "left" else "baxterR"
    Rg0, pg0 = home.rotation(gripper)[0], home.position(gripper)[0]
    Rg, pg = kin.rotation(gripper), kin.position(gripper)
    for frame in carried:
        rel_p = Rg0.T @ (home.position(frame)[0] - pg0)
        rel_R = Rg0.T @ home.rotation(frame)[0]
        spec.objects[frame] = pose7(pg + np.einsum("sij,j->si", Rg, rel_p), Rg @ rel_R)


def ramp(first: int, last: int) -> np.ndarray:
    """Weights 0 up to slice `first`, rising linearly to 1 at `last`, then 1."""
    return np.clip((np.arange(T) - first) / (last - first), 0.0, 1.0)


def carried_hook(world) -> PlanSpec:
    """baxterR carries the pre-attached hook; only the shaft has a mode (the tip rides on it)."""
    spec = still(world)
    move_arm(world, spec, "right", ramp(0, T - 1), HOOK)
    return spec.mode("hookStick", "stable", "baxterR", 0, T - 1)


def attach_sticks(world, early: bool = False, s_attach: int = 2) -> PlanSpec:
    """baxterL holds stickA; attach aEnd bBase at slice 2, then carries both out and up until slice 6.
    early: the arm first turns stickA aside (about the shoulder), away from stickB, before the attach."""
    spec = still(world)
    if early:
        move_arm(world, spec, "left", ramp(0, s_attach), STICK_A, swing={"s0": 0.15})
    else:
        move_arm(world, spec, "left", ramp(s_attach, 6), STICK_A)
    a = spec.objects["aEnd"]
    Ra, pa = quat_to_matrix(a[:, 3:]), a[:, :3]
    for frame in STICK_B:  # from the attach on, B keeps its pose relative to aEnd at the attach slice
        b = spec.objects[frame]
        Rb, pb = quat_to_matrix(b[s_attach, 3:]), b[s_attach, :3]
        rel_p, rel_R = Ra[s_attach].T @ (pb - pa[s_attach]), Ra[s_attach].T @ Rb
        moved = pose7(pa + np.einsum("sij,j->si", Ra, rel_p), Ra @ rel_R)
        b[s_attach:] = moved[s_attach:]
    spec.mode("aShaft", "stable", "baxterL", 0, T - 1)
    spec.mode("bBase", "initial", None, 0, s_attach - 1).mode("bBase", "stable", "aEnd", s_attach, T - 1)
    return spec.action("grasp baxterL aShaft", 1).action("attach aEnd bBase baxterL", s_attach)


def drop_mode(spec: PlanSpec, frame: str, kind: str) -> None:
    spec.modes = [m for m in spec.modes if not (m["frame"] == frame and m["kind"] == kind)]


def test_a_hook_attached_in_the_scene_is_carried_whole(run, world):
    report = run(carried_hook(world))
    assert report.valid, report.to_text()
    worst = report.worst("attached position")
    assert worst.frames == ("hookBase", "hookEnd") and worst.amount < 1e-9
    assert "the scene" in worst.detail


def test_a_pre_attached_tip_swung_fast_rides_with_the_shaft_between_slices(run, world, tmp_path):
    """The hook swung through a radian and more within two slices: between them its tip rides with the
    shaft as one body (along its own chord it cut into the joint, as the pre-attached sticks of
    tool_use_pieces/problem-03 did by 1 mm); the chord is what the shaft's swing would cut."""
    spec = still(world)
    move_arm(world, spec, "right", ramp(4, 6), HOOK, swing={"s0": 1.2, "e1": -0.6})
    spec.mode("hookStick", "stable", "baxterR", 0, T - 1)
    report = verify_file(spec.write(tmp_path / "plan.json", SCENE), world=world, substeps=4)
    assert report.valid, report.to_text()
    assert report.worst("collision").amount == 0.0


def test_a_pre_attached_tip_with_a_mode_of_its_own_leads_its_own_frames(world, tmp_path):
    """Once the hook's tip has a mode (broken off: it flies), its pusher rides with the tip's base
    between slices, not with the shaft the scene attached it to."""
    from lgp_cli.verify.context import build_context
    from lgp_cli.verify.plan_file import read_plan

    spec = carried_hook(world).mode("hookBase", "dynamic", None, 6, T - 1)
    motion = build_context(read_plan(spec.write(tmp_path / "plan.json", SCENE)), world, 1e-3, 1).motion
    index = world.model.index
    mates = {world.model.names[f]: {world.model.names[g] for g in gs} for f, gs in motion._rigid_mates.items()}
    assert mates["hookBase"] == {"hookPusher"} and "hookPusher" not in mates.get("hookStick", set()), mates
    assert index["hookEnd"] in motion._rigid_mates[index["hookStick"]]


def test_attached_pieces_are_joined_through_pieces_without_a_motion_of_their_own_only():
    """A chain of four attached pieces a-b-c-d, c with a motion of its own: from a, b and c are joined,
    d hangs on c and goes with it, not with a; from c itself the whole chain."""
    from types import SimpleNamespace

    from lgp_cli.verify.geometry import attached_roots

    model = SimpleNamespace(rigid_root=lambda f: f)
    scene = SimpleNamespace(attachments=[SimpleNamespace(first=a, second=b) for a, b in ("ab", "cb", "cd")])
    assert attached_roots(model, scene, {"a"}, frozenset("ac")) == {"a", "b", "c"}
    assert attached_roots(model, scene, {"c"}, frozenset("ac")) == {"a", "b", "c", "d"}
    assert attached_roots(model, scene, {"a"}) == {"a", "b", "c", "d"}


def test_a_pre_attached_tip_slipping_off_fails_attached_position(run, world):
    spec = carried_hook(world)
    for frame in ("hookBase", "hookPusher"):
        spec.objects[frame][:, 1] += 0.002 * np.arange(T)  # away from the shaft, 2 mm per slice
    report = run(spec)
    assert report.failed_kinds == ["attached position"]
    worst = report.worst("attached position")
    assert worst.frames == ("hookBase", "hookEnd") and worst.slice == T - 1
    assert worst.amount == pytest.approx(0.002 * (T - 1), rel=1e-6)


def test_a_pre_attached_tip_turning_fails_attached_rotation(run, world):
    spec = carried_hook(world)
    half = 0.5 * 0.01 * np.arange(T)  # 10 mrad per slice about world z, in place
    turn = np.stack([np.cos(half), 0 * half, 0 * half, np.sin(half)], axis=1)
    for frame in ("hookBase", "hookPusher"):
        q = spec.objects[frame][:, 3:]
        w1, v1, w2, v2 = turn[:, :1], turn[:, 1:], q[:, :1], q[:, 1:]
        spec.objects[frame][:, 3:] = np.concatenate([w1 * w2 - np.sum(v1 * v2, 1, keepdims=True),
                                                     w1 * v2 + w2 * v1 + np.cross(v1, v2)], axis=1)
    report = run(spec)
    assert "attached rotation" in report.failed_kinds
    assert report.worst("attached rotation").amount == pytest.approx(0.01 * (T - 1), rel=1e-6)


def test_an_attach_that_touches_and_keeps_its_pose_is_valid(run, world):
    report = run(attach_sticks(world))
    assert report.valid, report.to_text()
    touch = report.worst("attach touch")
    assert touch.frames == ("aEnd", "bBase") and touch.slice == 2 and touch.amount < 1e-9
    assert report.worst("attached position").frames == ("bBase", "aEnd")


def test_an_attach_from_a_distance_fails_attach_touch(run, world):
    report = run(attach_sticks(world, early=True))  # stickA turned aside before the attach slice
    assert report.failed_kinds == ["attach touch"]
    worst = report.worst("attach touch")
    assert worst.frames == ("aEnd", "bBase") and worst.slice == 2 and worst.amount > 0.01


def test_an_attached_piece_drifting_fails_even_where_no_mode_says_so(run, world):
    spec = attach_sticks(world)
    for frame in STICK_B:
        spec.objects[frame][5:, 2] += 0.003 * np.arange(1, T - 4)  # up, 3 mm per slice from slice 5
    drop_mode(spec, "bBase", "stable")
    spec.mode("bBase", "stable", "aEnd", 2, 4)  # the modes stop claiming the attachment at slice 4
    report = run(spec)
    assert "attached position" in report.failed_kinds and "stable position" not in report.failed_kinds
    worst = report.worst("attached position")
    assert worst.frames == ("bBase", "aEnd") and worst.slice == T - 1
    assert worst.amount == pytest.approx(0.003 * (T - 5), rel=1e-6)


def test_a_broken_off_piece_may_fall_away(run, world):
    s_break = 8
    spec = attach_sticks(world)  # the arm is still from slice 6: the piece is released at rest
    tau = spec.times[s_break:] - spec.times[s_break]
    for frame in STICK_B:
        spec.objects[frame][s_break:, 2] -= 0.5 * G * tau**2
    drop_mode(spec, "bBase", "stable")
    spec.mode("bBase", "stable", "aEnd", 2, s_break).mode("bBase", "dynamic", None, s_break + 1, T - 1)
    spec.action("break aEnd bBase baxterL", s_break)
    report = run(spec)
    assert report.valid, report.to_text()
    assert report.worst("attached position").amount < 1e-9

    spec.actions = spec.actions[:2]  # without the break, the fall is a piece coming off
    report = run(spec)
    assert report.failed_kinds == ["attached position"]
    assert report.worst("attached position").slice == T - 1


def test_a_break_of_pieces_never_attached_is_reported_unchecked(run, world):
    spec = still(world).action("break aEnd bBase baxterL", 3)
    report = run(spec)
    assert any("not attached" in note for note in report.unchecked), report.unchecked
