"""The optimizer: assembled Jacobians against finite differences, levels solved, physics of a throw."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import scipy.sparse as sp
from conftest import DOMAINS, SCENES

from lgp_cli.kin.world import World
from lgp_cli.lang.domain import load_domain
from lgp_cli.lang.scene import load_scene
from lgp_cli.logic.problem import make_problem
from lgp_cli.logic.walk import follow, parse_decisions
from lgp_cli.optim.build import Settings, build_problem
from lgp_cli.optim.nlp import SolverOptions
from lgp_cli.optim.result import LevelResult, Plan
from lgp_cli.optim.skeleton import build_skeleton
from lgp_cli.optim.solve import optimize_skeleton

THROW = "(grasp baxterL blueBall) (throw baxterL blueBall) (place3 blueBall bucket)"


def world_and_steps(problem_file: str, skeleton: str, suite: str = "tool_use",
                    domain: str = "tool_use.g") -> tuple[World, list]:
    """A shipped problem's World and the logic steps of a skeleton in it."""
    scene = load_scene(SCENES / suite / problem_file)
    problem = make_problem(scene, load_domain(DOMAINS / domain))
    return World(scene), follow(problem.logic, problem.start, parse_decisions(skeleton))


@pytest.fixture(scope="module")
def throw_setup():
    return world_and_steps("problem-05.g", THROW)


def _dense(nlp, kind: str, x: np.ndarray):
    group = nlp.groups[kind]
    values, data = nlp.evaluate(x)[kind]
    return values, sp.csr_matrix((data, (group.rows, group.cols)), shape=(group.m, nlp.n)).toarray()


def assert_jacobian_matches_finite_differences(evaluate, x: np.ndarray, what: object = "", tol: float = 1e-6
                                               ) -> None:
    """evaluate(x) -> (values (m,), Jacobian (m, n)); central differences with h = 1e-6, error at most
    tol relative to the largest entry (at least 1)."""
    values, J = evaluate(x)
    h = 1e-6
    fd = np.empty_like(J)
    for i in range(len(x)):
        e = np.zeros(len(x))
        e[i] = h
        fd[:, i] = (evaluate(x + e)[0] - evaluate(x - e)[0]) / (2 * h)
    assert np.abs(J - fd).max() <= tol * max(1.0, np.abs(fd).max()), what


@pytest.mark.parametrize("level,steps", [("sequence", 10), ("path", 3)])
def test_assembled_jacobians_match_finite_differences(throw_setup, level: str, steps: int):
    world, plan_steps = throw_setup
    entries = build_skeleton([s.geometry for s in plan_steps])
    problem = build_problem(world, entries, [s.decision.rule for s in plan_steps], level,
                            Settings(steps=steps, collisions="off"))
    nlp = problem.nlp
    x = problem.layout.x0 + 0.05 * np.random.default_rng(3).standard_normal(nlp.n)
    for kind in ("sos", "eq", "ineq"):
        if nlp.groups[kind].m:
            assert_jacobian_matches_finite_differences(lambda y, k=kind: _dense(nlp, k, y), x, kind)


def test_gauss_newton_hessian_is_twice_the_cost_jacobian_product(throw_setup):
    world, plan_steps = throw_setup
    entries = build_skeleton([s.geometry for s in plan_steps])
    problem = build_problem(world, entries, [s.decision.rule for s in plan_steps], "sequence",
                            Settings(collisions="off"))
    nlp = problem.nlp
    x = problem.layout.x0
    H = sp.coo_matrix((nlp.hessian(x, np.zeros(nlp.m_eq + nlp.m_ineq), 1.0), (nlp.h_rows, nlp.h_cols)),
                      shape=(nlp.n, nlp.n)).toarray()
    Jc = nlp.cost_jacobian(x).toarray()
    expected = np.tril(2 * Jc.T @ Jc) + nlp.damping * np.eye(nlp.n)
    assert np.allclose(H, expected)


def test_pose_and_sequence_levels_of_the_throw_are_feasible(throw_setup):
    world, steps = throw_setup
    plan = optimize_skeleton(world, "p05", "tool_use", [str(s.decision) for s in steps], [s.geometry for s in steps],
                             levels=("pose", "sequence"), settings=Settings(collisions="off"))
    assert [r.level for r in plan.levels] == ["pose", "sequence"]
    assert all(r.feasible and r.max_eq <= 1e-3 and r.max_ineq <= 1e-3 for r in plan.levels), plan.levels
    traj = plan.trajectory
    ball = traj.objects["blueBall"]
    gripper_keyframe = traj.keyframes[0]
    assert np.allclose(ball[gripper_keyframe, :3], ball[0, :3], atol=1e-3)  # grasped where it lay


def test_a_thrown_ball_flies_on_a_parabola_with_real_gravity(throw_setup):
    world, steps = throw_setup
    plan = optimize_skeleton(world, "p05", "tool_use", [str(s.decision) for s in steps], [s.geometry for s in steps],
                             settings=Settings(steps=5, collisions="off"), options=SolverOptions(max_iterations=300))
    path = plan.levels[-1]
    assert path.level == "path" and path.feasible, plan.levels
    traj = plan.trajectory
    flight = next(m for m in traj.modes if m.frame == "blueBall" and m.kind == "dynamic")
    t, p = traj.times, traj.objects["blueBall"][:, :3]
    for k in range(flight.start + 1, flight.end + 1):
        h1, h2 = t[k] - t[k - 1], t[k + 1] - t[k]
        acc = ((p[k + 1] - p[k]) / h2 - (p[k] - p[k - 1]) / h1) / (0.5 * (h1 + h2))
        assert np.allclose(acc, [0, 0, -9.81], atol=1e-4), (k, acc)
    bucket = world.scene.world_pose("bucket").pos
    assert abs(p[-1, 0] - bucket[0]) < 0.15 and abs(p[-1, 1] - bucket[1]) < 0.15


PUSH = "(grasp baxterR stick) (push stickTip redBall table1) (grasp baxterL redBall)"
HIT_SLIDE = "(grasp baxterR stick1) (hitSlide stick1 redBall table1) (grasp baxterL redBall)"


@pytest.fixture(scope="module")
def push_path():
    world, steps = world_and_steps("problem-01.g", PUSH)
    entries = build_skeleton([s.geometry for s in steps])
    return build_problem(world, entries, [s.decision.rule for s in steps], "path",
                         Settings(steps=2, collisions="hard"))  # the problem keeps its World alive


def test_a_finer_level_starts_where_the_coarser_one_holds_the_grasped_tool():
    """The sequence level grasps at its slice 0 and so has no initial segment for the stick; the path
    level has one. The start guess still pairs the grasp segments: at the grasp's time the stick is
    where the sequence level put it (a mispairing left it at the default grasp, far from the hand)."""
    from lgp_cli.optim.evaluation import PathKinematics
    from lgp_cli.optim.solve import transfer

    world, steps = world_and_steps("problem-01.g", PUSH)
    entries, names = build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps]
    sequence = build_problem(world, entries, names, "sequence", Settings(collisions="off"))
    layout = sequence.layout
    cols = layout.block_columns("stick", 0)
    x = layout.x0.copy()
    x[cols] += 0.05 * np.random.default_rng(5).standard_normal(len(cols))  # some other grasp of the stick
    path = build_problem(world, entries, names, "path", Settings(collisions="off"),
                         x_init=lambda lay, modes, grid: transfer(sequence, x, lay, modes, grid))
    s = path.grid.keyframes[0]
    assert path.modes.segment_at("stick", 0).kind == "initial"
    assert sequence.modes.segment_at("stick", 0).kind != "initial"
    before, after = PathKinematics(layout, x), PathKinematics(path.layout, path.layout.x0)
    assert np.allclose(after.pos("stick", s), before.pos("stick", 0), atol=1e-9)
    assert np.allclose(after.rot("stick", s), before.rot("stick", 0), atol=1e-9)


def test_the_home_start_guess_holds_tools_as_at_home_and_the_last_grasp_as_before():
    """The path level's start guess with tools held as at home keeps a tool held over several slices
    at its grasp from the start configuration (the layout's default), and transfers everything else
    as the other guess does."""
    from lgp_cli.optim.solve import transfer

    world, steps = world_and_steps("problem-01.g", PUSH)
    entries, names = build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps]
    sequence = build_problem(world, entries, names, "sequence", Settings(collisions="off"))
    x = sequence.layout.x0 + 0.02 * np.random.default_rng(6).standard_normal(sequence.layout.n)
    guesses = {}
    for at_home in (False, True):
        path = build_problem(world, entries, names, "path", Settings(collisions="off"),
                             x_init=lambda lay, modes, grid, h=at_home: transfer(sequence, x, lay, modes, grid, h))
        guesses[at_home] = path
    default = build_problem(world, entries, names, "path", Settings(collisions="off")).layout.x0
    first, second = guesses[False].layout, guesses[True].layout
    stick = first.block_columns("stick", first.grid.keyframes[0])  # held from the grasp to the end
    ball = first.block_columns("redBall", first.grid.T - 1)  # grasped at the last slice only
    assert np.allclose(second.x0[stick], default[stick]) and not np.allclose(first.x0[stick], default[stick])
    assert np.allclose(second.x0[ball], first.x0[ball])
    n = first.n_robot * first.grid.T
    assert np.allclose(second.x0[:n], first.x0[:n])  # the same robot joints


def test_a_path_whose_second_start_guess_ran_out_of_time_is_undecided(monkeypatch):
    """The first start guess fails; when the level's time is gone before the second is solved, the
    path is undecided (the search tries it again with more time), not infeasible."""
    from dataclasses import replace

    import lgp_cli.optim.solve as solve

    world, steps = world_and_steps("problem-05.g", THROW)
    real, calls = solve._solve_level, []

    def first_fails_second_times_out(*args, **kwargs):
        problem, x, result, multipliers = real(*args, **kwargs)
        calls.append(result.level)
        if result.level != "path":
            return problem, x, result, multipliers
        return problem, x, replace(result, feasible=False, timed_out=len(calls) > 3), multipliers

    monkeypatch.setattr(solve, "_solve_level", first_fails_second_times_out)
    plan = optimize_skeleton(world, "p05", "d", [str(s.decision) for s in steps], [s.geometry for s in steps])
    assert calls == ["pose", "sequence", "path", "path"]
    path = plan.levels[-1]
    assert path.level == "path" and not path.feasible and path.timed_out
    assert "no time left for the second start guess" in path.status


@pytest.mark.parametrize("problem_file, skeleton", [
    ("problem-05.g", THROW),
    ("problem-01.g", "(grasp baxterR stick) (hitSlide stickTip redBall table1) (grasp baxterL redBall)"),
])
def test_a_path_starts_from_the_tool_as_grasped_before_and_then_from_tools_held_as_at_home(
        monkeypatch, problem_file: str, skeleton: str):
    """A path starts with each tool where the coarser level grasped it, and if that fails, with tools
    held as the grasp holds them at home; if both fail, the sequence level is solved again without
    the pose level's multipliers, and the path once more from there (the first guess only), then
    the same with a stiffer collision penalty."""
    from dataclasses import replace

    import lgp_cli.optim.solve as solve

    world, steps = world_and_steps(problem_file, skeleton)
    real, guesses, sequences = solve._solve_level, [], []

    def path_fails(world, entries, names, level, settings, options, start_guess, budget, warm=None):
        if level != "path":
            sequences.extend([warm is not None] if level == "sequence" else [])
            return real(world, entries, names, level, settings, options, start_guess, budget, warm)
        guesses.append(start_guess.keywords.get("held_as_at_home", False))
        problem, x, result, multipliers = real(world, entries, names, "sequence", settings, options, None, budget)
        return problem, x, replace(result, level="path", feasible=False), multipliers

    monkeypatch.setattr(solve, "_solve_level", path_fails)
    plan = optimize_skeleton(world, "p", "d", [str(s.decision) for s in steps], [s.geometry for s in steps],
                             build_up=True)
    assert plan.levels[1].feasible and guesses == [False, True, False, False] and sequences == [True, False, False]
    assert plan.levels[-1].status.endswith("; the same from the sequence level solved afresh"
                                           "; the same from the sequence level solved with a stiffer collision penalty")


def test_a_slide_stays_on_its_table_at_the_keyframes():
    """Without velocities a struck ball could rise to the gripper at the next keyframe; it slides on
    the table up to the slice where it is grasped, as the path level's sliding rows have it."""
    from lgp_cli.optim.features import OnSurface

    world, steps = world_and_steps("problem-04.g", HIT_SLIDE)
    entries, names = build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps]
    for level in ("pose", "sequence"):
        problem = build_problem(world, entries, names, level, Settings(collisions="off"))
        (term,) = [t for t in problem.terms if isinstance(t, OnSurface) and t.frames == ("table1", "redBall")]
        assert set(term.slices) == {problem.grid.keyframes[2]}  # the grasp; the hit's slice has a NoJump


def _term_dense(term, layout, x):
    from lgp_cli.optim.evaluation import PathKinematics

    values, blocks = term.evaluate(PathKinematics(layout, x))
    J = np.zeros((term.rows, layout.n))
    for row0, cols, block in blocks:
        if np.ndim(row0):
            np.add.at(J, (np.repeat(row0, cols.shape[1]), cols.ravel()), block.ravel())
        else:
            J[row0: row0 + block.shape[0]][:, cols] += block
    return values, J


@pytest.mark.parametrize("kind", ["touch", "onSurface", "no jump"])
def test_push_terms_match_finite_differences(push_path, kind: str):
    layout = push_path.layout
    x = layout.x0 + 0.03 * np.random.default_rng(5).standard_normal(layout.n)
    terms = [t for t in push_path.terms if t.name == kind]
    assert terms
    tol = 1e-4 if kind == "touch" else 1e-6  # coal's witness points converge to 1e-8
    for term in terms:
        assert_jacobian_matches_finite_differences(lambda y, t=term: _term_dense(t, layout, y), x, term, tol)


class _Counted:
    """A DistanceQuery that counts its calls."""

    def __init__(self, query) -> None:
        self.query, self.calls = query, 0

    def relative(self, R, p):
        self.calls += 1
        return self.query.relative(R, p)


def _coal_calls(term, evaluate):
    """How many coal queries `evaluate()` makes through `term`, and what it returned."""
    queries = term.queries
    term.queries = [_Counted(q) for q in queries]
    try:
        out = evaluate()
        return sum(q.calls for q in term.queries), out
    finally:
        term.queries = queries


def test_collision_rows_are_coals_distance_clamped_at_the_broad_phase_with_its_exact_jacobian(push_path):
    """margin − min(d, broad): within the broad phase coal's signed distance, with a Jacobian that matches
    finite differences; beyond it `broad`, without a gradient, whether the row skipped coal or not."""
    from lgp_cli.optim.evaluation import PathKinematics
    from lgp_cli.optim.features import Collisions

    layout = push_path.layout
    (term,) = [t for t in push_path.terms if isinstance(t, Collisions)]
    broad = term.broad
    x = layout.x0 + 0.002 * np.random.default_rng(7).standard_normal(layout.n)
    clamped, J = _term_dense(term, layout, x)  # the problem's queries stop at 1e-6 m: an elbow's cylinder
    # against its forearm's mesh, 2 mm apart, is off by 1.6e-4 of the largest entry
    assert_jacobian_matches_finite_differences(lambda y: _term_dense(term, layout, y), x, term, 1e-3)
    term.broad = np.inf  # every row through coal
    term._plans.clear()
    try:
        exact = term.values(PathKinematics(layout, x))
        assert np.allclose(clamped, np.maximum(exact, term.margin - broad), atol=1e-9)
        beyond = exact < term.margin - broad
        assert beyond.any() and (~beyond).any() and not J[beyond].any() and J[~beyond].any(axis=1).all()
    finally:
        term.broad = broad
        term._plans.clear()


def test_rows_a_lower_bound_puts_beyond_the_broad_phase_skip_coal_and_change_nothing(push_path):
    """Above a wide table bounding spheres overlap, so the boxes' gap decides which rows skip coal; after
    a small step, what coal found at the last point less how far each pose moved skips most of the
    rows beyond the broad phase that were asked. Either way the values are those of every row through
    coal, clamped at `broad`: no more than coal's distance (conservative), beyond the margin
    (inactive), whichever rows skipped."""
    from lgp_cli.optim.evaluation import PathKinematics
    from lgp_cli.optim.features import Collisions

    layout = push_path.layout
    (term,) = [t for t in push_path.terms if isinstance(t, Collisions)]
    boxes = term.boxes
    x = layout.x0 + 0.05 * np.random.default_rng(7).standard_normal(layout.n)  # the stick lifted off the table
    step = x + 1e-4 * np.random.default_rng(8).standard_normal(layout.n)
    try:
        term._plans.clear()
        with_boxes, values = _coal_calls(term, lambda: term.values(PathKinematics(layout, x)))
        again, after_step = _coal_calls(term, lambda: term.values(PathKinematics(layout, step)))
        term.boxes = boxes[:0]
        term._plans.clear()
        spheres_only, same = _coal_calls(term, lambda: term.values(PathKinematics(layout, x)))
        term._plans.clear()
        _, fresh = _coal_calls(term, lambda: term.values(PathKinematics(layout, step)))
        close = int(np.sum(values > term.margin - term.broad))  # rows within the broad phase: coal each time
        assert with_boxes < spheres_only and close <= again < close + (with_boxes - close) / 4
        assert np.array_equal(values, same) and np.array_equal(after_step, fresh)
        assert np.all(values >= term.margin - term.broad)
    finally:
        term.boxes = boxes
        term._plans.clear()


@pytest.mark.parametrize("broad", [0.05, np.inf])
def test_midpoint_collisions_match_finite_differences_across_switches(push_path, broad: float):
    from lgp_cli.optim.features import MidpointCollisions

    layout = push_path.layout
    (term,) = [t for t in push_path.terms if isinstance(t, MidpointCollisions)]
    firsts = {s for iv in term.intervals for s in iv}
    switches = {s for s in range(layout.grid.T - 1) if layout.tree_of[s] != layout.tree_of[s + 1]}
    assert -1 in firsts and firsts & switches  # the start interval and one across a switch are covered
    x = layout.x0 + 0.002 * np.random.default_rng(11).standard_normal(layout.n)
    before, term.broad = term.broad, broad
    try:  # coal's witness points converge to 1e-6 here
        assert_jacobian_matches_finite_differences(lambda y: _term_dense(term, layout, y), x, term, 1e-4)
    finally:
        term.broad = before
        term._plans.clear()


def test_midpoint_rows_are_the_pair_distance_at_the_averaged_configuration(push_path):
    from lgp_cli.kin.fk import forward
    from lgp_cli.optim.evaluation import PathKinematics
    from lgp_cli.optim.features import MidpointCollisions

    layout = push_path.layout
    (term,) = [t for t in push_path.terms if isinstance(t, MidpointCollisions)]
    x = layout.x0 + 0.01 * np.random.default_rng(2).standard_normal(layout.n)
    values = term.values(PathKinematics(layout, x))
    row = 0
    for (a, b), iv, query in zip(term.pairs, term.intervals, term.queries):
        for s in iv:
            if s < 0 or layout.tree_of[s] != layout.tree_of[s + 1]:
                row += 1
                continue
            j = layout.tree_of[s]
            kin = forward(layout.trees[j].model, 0.5 * (x[layout.slice_columns(s)] + x[layout.slice_columns(s + 1)]))
            d = query(kin.rotation(a)[0], kin.position(a)[0], kin.rotation(b)[0], kin.position(b)[0]).distance
            assert values[row] >= term.margin - d - 1e-9  # d clamped at `broad`: conservative
            if d <= term.broad:
                assert abs(values[row] - (term.margin - d)) <= 1e-6
            row += 1
    assert row == term.rows


def test_halfway_across_a_switch_a_frame_that_keeps_its_joint_is_halfway_and_the_switched_one_rides_on():
    """04: the struck ball slides (its own x, y, yaw at every slice) while the stick is put down (the
    switch at slice s + 1). The midpoint's second configuration has the ball at slice s + 1, as `lgp
    verify` interpolates it, the robot at s + 1, and the stick still on the hand of slice s's tree."""
    from lgp_cli.optim.build import build_layout_for

    world, steps = world_and_steps("problem-04.g", "(grasp baxterR stick1) (push stick1 redBall table1) "
                                   "(hitSlide stick1 redBall table1) (place baxterR stick1 table1) "
                                   "(grasp baxterL redBall)")
    entries = build_skeleton([s.geometry for s in steps])
    _, _, layout = build_layout_for(world, entries, [s.decision.rule for s in steps], "path", Settings(steps=4))
    s = layout.grid.keyframes[3] - 1  # the stick is placed at the fourth keyframe
    assert layout.tree_of[s] != layout.tree_of[s + 1]
    j, start, end = layout.midpoint_columns(s)
    model = layout.trees[j].model
    ball, stick = model.block("redBall"), model.block("stick1")
    assert np.array_equal(end[ball.slice], layout.block_columns("redBall", s + 1))
    assert not np.array_equal(end[ball.slice], start[ball.slice])  # it slides: slices s and s + 1 differ
    assert np.array_equal(end[stick.slice], layout.before_switch(s + 1)[1][stick.slice])
    assert np.array_equal(end[:layout.n_robot], layout.slice_columns(s + 1)[:layout.n_robot])


def test_a_chord_across_the_release_through_the_other_hand_is_found_with_its_depth():
    """03's stick thrown away: its first slice in flight put where the chord from the hand runs through
    the left gripper. `chords_in_collision` finds the stick and that gripper, at the slice before the
    release, the finger more than a centimetre deep; from the start guess's own flight it does not."""
    from lgp_cli.optim.build import chords_in_collision
    from lgp_cli.optim.evaluation import PathKinematics

    world, steps = world_and_steps("problem-03.g", "(grasp baxterR stick) (push stick redBall table1) "
                                   "(throw baxterR stick) (grasp baxterL redBall)")
    entries = build_skeleton([s.geometry for s in steps])
    problem = build_problem(world, entries, [s.decision.rule for s in steps], "path", Settings(steps=4))
    layout, x = problem.layout, problem.layout.x0.copy()
    flight = next(seg for seg in problem.modes.segments if seg.frame == "stick" and seg.kind == "dynamic")
    s = flight.start - 1
    pk = PathKinematics(layout, x)
    target = pk.pos("l_gripper_l_finger_collision0", s)
    x[layout.block_columns("stick", s + 1)[:3]] = 2 * target - pk.pos("stick", s)  # the chord's midpoint there
    found = chords_in_collision(world, problem, x, 1e-3)
    hits = {pair: v for pair, v in found.items() if "stick" in pair and any(f.startswith("l_gripper") for f in pair)}
    assert hits and {at for at, _ in hits.values()} == {s} and max(d for _, d in hits.values()) > 0.01
    x[layout.block_columns("stick", s + 1)[:3]] = layout.x0[layout.block_columns("stick", s + 1)[:3]]
    assert not {pair for pair in chords_in_collision(world, problem, x, 1e-3) if pair in hits}  # the start guess's own


HIT = "(grasp baxterR stick) (hit stick blueBall) (place3 blueBall bucket)"


@pytest.mark.parametrize("problem_file,skeleton,planar", [("problem-04.g", HIT_SLIDE, True),
                                                          ("problem-05.g", HIT, False)])
@pytest.mark.parametrize("rounding", [None, 1e-3])
def test_impulse_rows_match_finite_differences(problem_file: str, skeleton: str, planar: bool, rounding):
    """A hit that sets its object sliding has the planar rows (horizontal momentum, direction, the
    tool's vertical change), one into flight the 3-D ones; both at the default and a sharper rounding."""
    from lgp_cli.optim.features import Impulse, ImpulseEnergy, ImpulseSign

    world, steps = world_and_steps(problem_file, skeleton)
    entries = build_skeleton([s.geometry for s in steps])
    problem = build_problem(world, entries, [s.decision.rule for s in steps], "path",
                            Settings(steps=3, collisions="off"))
    layout = problem.layout
    (term,) = [t for t in problem.terms if isinstance(t, Impulse)]
    (sign,) = [t for t in problem.terms if isinstance(t, ImpulseSign)]
    (energy,) = [t for t in problem.terms if isinstance(t, ImpulseEnergy)]
    assert term.planar == planar and term.rows == (4 if planar else 6) and energy.impulse is term
    if rounding is not None:
        term.rounding = rounding
    x = layout.x0 + 0.03 * np.random.default_rng(4).standard_normal(layout.n)
    for checked in (term, sign, energy):
        assert_jacobian_matches_finite_differences(lambda y, t=checked: _term_dense(t, layout, y), x, checked)


def test_the_hit_direction_is_the_contact_normal_and_stays_put_along_a_face():
    """u runs from the tool's core box to the ball's centre: over a face it is the face's normal
    whatever the ball's place along the face (with a point fixed on the tool it would turn), and with
    a sharp rounding it is coal's contact normal, near an edge too."""
    from lgp_cli.kin.distance import DistanceQuery
    from lgp_cli.optim.evaluation import PathKinematics
    from lgp_cli.optim.features import SHARP_ROUNDING, Impulse, _hit_direction

    world, steps = world_and_steps("problem-04.g", HIT_SLIDE)
    problem = build_problem(world, build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps],
                            "path", Settings(steps=3, collisions="off"))
    (term,) = [t for t in problem.terms if isinstance(t, Impulse)]
    pk = PathKinematics(problem.layout, problem.layout.x0)
    s, (a, b) = term.s, term.frames
    Ra, pa = pk.rot(a, s), pk.pos(a, s)
    half = term.core[1]
    assert np.allclose(half, [0.39, 0.0025, 0.01])  # the .8 x .025 x .04 stick less its 1 cm rounding

    def direction(local: np.ndarray, rounding: float) -> np.ndarray:
        """u with the ball's centre moved to `local` in the stick's coordinates (the stick stays)."""
        class Moved:
            def __getattr__(self, name):
                return getattr(pk, name)

            def pos(self, frame, k):
                return pa + Ra @ local if frame == b else pk.pos(frame, k)

        return _hit_direction(Moved(), term.frames, s, term.core, rounding)[0]

    for x_along in (-0.3, 0.0, 0.25):  # over the side face: its normal, wherever along the stick
        assert np.allclose(direction(np.array([x_along, 0.0325, 0.0]), term.rounding), Ra[:, 1], atol=1e-6)
    ball, stick = world.shape(b), world.shape(a)
    query = DistanceQuery(stick.geometry, ball.geometry)
    for local in (np.array([0.4, 0.03, 0.0]), np.array([0.395, 0.02, 0.02])):  # round the end cap's edges
        centre = pa + Ra @ local
        R_ball = pk.rot(b, s)
        normal = query(Ra, pa, R_ball, centre).normal
        assert np.allclose(direction(local, SHARP_ROUNDING), normal, atol=1e-4)


def test_a_bound_tolerance_loosens_the_keyframe_levels_only(throw_setup):
    """The search's pose and sequence bounds hold up to `bound_tolerance`; the path level keeps the
    tolerance. One inner step (a zero time limit) leaves a violation v between the two."""
    from lgp_cli.optim.nlp import solve_nlp

    world, steps = throw_setup
    problem = build_problem(world, build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps],
                            "pose", Settings())
    _, once, _ = solve_nlp(problem.nlp, "pose", problem.layout.x0, SolverOptions(max_seconds=0.0))
    v = max(once.max_eq, once.max_ineq)
    assert v > 0
    options = SolverOptions(tolerance=v / 2, bound_tolerance=2 * v, max_seconds=0.0)
    results = {level: solve_nlp(problem.nlp, level, problem.layout.x0, options)[1] for level in ("pose", "path")}
    assert results["pose"].feasible and results["pose"].tolerance == 2 * v
    assert not results["path"].feasible and results["path"].tolerance == v / 2
    # `bound_accept` widens the verdict only: the keyframe solve still aims at its tolerance
    strict = SolverOptions(tolerance=v / 2, bound_tolerance=v / 2, max_seconds=0.0)
    _, aimed, _ = solve_nlp(problem.nlp, "pose", problem.layout.x0, strict)
    _, accepted, _ = solve_nlp(problem.nlp, "pose", problem.layout.x0, replace(strict, bound_accept=2 * v))
    assert not aimed.feasible and accepted.feasible and accepted.tolerance == 2 * v
    assert accepted.iterations == aimed.iterations and accepted.cost == aimed.cost


@pytest.mark.parametrize("problem_file, skeleton, flight", [("problem-04.g", HIT_SLIDE, False),
                                                           ("problem-05.g", HIT, True)])
@pytest.mark.parametrize("level", ["pose", "sequence"])
def test_hit_direction_rows_match_finite_differences(level: str, problem_file: str, skeleton: str, flight: bool):
    from lgp_cli.optim.features import HitDirection

    world, steps = world_and_steps(problem_file, skeleton)
    entries = build_skeleton([s.geometry for s in steps])
    problem = build_problem(world, entries, [s.decision.rule for s in steps], level, Settings(collisions="off"),
                            clear_strikers=True)
    layout = problem.layout
    terms = [t for t in problem.terms if isinstance(t, HitDirection)]
    assert sorted(t.kind for t in terms) == ["eq", "ineq"]
    assert all((t.flight_time > 0) == flight for t in terms)
    assert sorted(t.rows for t in terms) == ([1, 3] if flight else [1, 1])
    clear = [t for t in problem.terms if t.name == "striker clear of the support"]
    assert [t.frames[1] for t in clear] == ["table1"]  # the struck ball rests on table1
    x = layout.x0 + 0.03 * np.random.default_rng(4).standard_normal(layout.n)
    for term in terms + clear:
        assert_jacobian_matches_finite_differences(lambda y, t=term: _term_dense(t, layout, y), x, term)


STRUCK_STICK = ("(grasp baxterR shaftA) (hitSlide shaftA shaftB table1) (hitSlideAndSit shaftB redBall table1) "
                "(grasp baxterL redBall)")  # two-sticks: the struck stick slides into the ball
THROWN_STICK = ("(grasp baxterL shaftA) (throw baxterL shaftA) (hitSlideAndSit shaftA redBall table1) "
                "(grasp baxterL redBall)")  # awkward-folded-sticks: the thrown tool strikes the ball


@pytest.mark.parametrize("scene, skeleton, flight", [(("creation", "two-sticks.g"), STRUCK_STICK, False),
                                                     (("obstacles", "awkward-folded-sticks.g"), THROWN_STICK, True)])
@pytest.mark.parametrize("level", ["pose", "sequence"])
def test_striker_approach_rows_match_finite_differences(level: str, scene: tuple, skeleton: str, flight: bool):
    """A striker sliding from an earlier blow, or flying from a throw, has one approach row per blow."""
    from lgp_cli.optim.features import StrikerApproach

    suite, name = scene
    world, steps = world_and_steps(name, skeleton, suite, "tool_creation.g")
    problem = build_problem(world, build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps],
                            level, Settings(collisions="off"))
    layout = problem.layout
    (term,) = [t for t in problem.terms if isinstance(t, StrikerApproach)]
    assert (term.flight_time > 0) == flight and term.s0 < term.s and term.rows == 1
    x = layout.x0 + 0.03 * np.random.default_rng(4).standard_normal(layout.n)
    assert_jacobian_matches_finite_differences(lambda y: _term_dense(term, layout, y), x, term)


def test_a_stick_slid_into_the_ball_cannot_knock_it_back_towards_the_robot():
    """two-sticks: one stick struck into the other, which slides on into the ball. The second stick
    moves away from the robot to reach the ball, so its blow sends the ball farther away, never into
    the other gripper's reach. Its approach row makes the pose level say so; without it the pose
    level holds (and a path bound used to spend 5 s finding out)."""
    from lgp_cli.optim.features import StrikerApproach
    from lgp_cli.optim.nlp import NLP, solve_nlp

    world, steps = world_and_steps("two-sticks.g", STRUCK_STICK, "creation", "tool_creation.g")
    problem = build_problem(world, build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps],
                            "pose", Settings())
    _, with_row, _ = solve_nlp(problem.nlp, "pose", problem.layout.x0, SolverOptions())
    assert not with_row.feasible
    nlp = NLP(problem.layout, [t for t in problem.terms if not isinstance(t, StrikerApproach)])
    _, without, _ = solve_nlp(nlp, "pose", problem.layout.x0, SolverOptions())
    assert without.feasible


KNOCK = ("(grasp baxterR box) (handover baxterR box baxterL) (hitSlide box blueBall table1) "
         "(grasp baxterR blueBall)")


def test_a_tool_that_comes_to_its_blow_from_the_far_side_is_drawn_back_to_swing_into_it():
    """06: the box reaches past the ball to knock it back towards baxterR, so the interpolated start
    guess moves the box away from the blow's direction (the energy row above J/m_B: closing speed
    below zero). Drawn back over the slices before the blow, the box closes in fast enough (the row
    holds); 04's stick, which arrives along its blow, is left as it is."""
    from functools import partial

    from lgp_cli.optim import solve
    from lgp_cli.optim.build import build_layout_for
    from lgp_cli.optim.evaluation import PathKinematics
    from lgp_cli.optim.features import ImpulseEnergy
    from lgp_cli.optim.swing import wound_up

    def energy_row(problem, x):
        (term,) = [t for t in problem.terms if isinstance(t, ImpulseEnergy)]
        pk = PathKinematics(problem.layout, x)
        _, dvb, u, _ = term.impulse.hit(pk)
        return term.evaluate(pk)[0][0], term.blow(u, dvb)[0]

    def path_guess(problem_file: str, skeleton: str):
        """The path problem on the start guess from the solved keyframe levels, as `lgp solve` builds it
        (the sequence level continues the pose level's solution and multipliers)."""
        world, steps = world_and_steps(problem_file, skeleton)
        entries, names = build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps]
        plan = solve.optimize_skeleton(world, problem_file, "tool_use.g", [str(s.decision) for s in steps],
                                       [s.geometry for s in steps], levels=("pose", "sequence"),
                                       options=SolverOptions.as_lgp_solve(), build_up=True)
        assert [r.feasible for r in plan.levels] == [True, True]
        grid, modes, layout = build_layout_for(world, entries, names, "sequence", Settings())
        sequence = solve._Variables(layout, modes, grid)
        return build_problem(world, entries, names, "path", Settings(),
                             x_init=partial(solve.transfer, sequence, plan.solutions["sequence"]))

    problem = path_guess("problem-06.g", KNOCK)
    row, blow = energy_row(problem, problem.layout.x0)
    assert blow > 0.1 and row > blow  # a real blow, and the box moves away from it
    swung = wound_up(problem, problem.layout.x0)
    assert swung is not None and energy_row(problem, swung)[0] < 0.0
    assert np.all(swung >= problem.layout.lb) and np.all(swung <= problem.layout.ub)
    problem = path_guess("problem-04.g", HIT_SLIDE)
    row, blow = energy_row(problem, problem.layout.x0)
    assert 0.0 < row <= blow and wound_up(problem, problem.layout.x0) is None


def test_a_stick_laid_on_the_wall_may_touch_the_wall_but_not_the_table_the_wall_stands_on():
    """04: the stick thrown onto wall1, a board fixed upright on the table. While it lies there, the
    stick and the wall are an intended contact; the stick and the table are not (the path solved
    without that pair cut 27 cm into the table, and `lgp verify` rejected it), nor is the ball that
    rests on the table an excuse for the table's contact with the stick."""
    from lgp_cli.optim.build import _intended

    world, steps = world_and_steps("problem-04.g", "(grasp baxterR stick1) (push stick1 redBall table1) "
                                   "(throw baxterR stick1) (place3 stick1 wall1) (grasp baxterL redBall)")
    problem = build_problem(world, build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps],
                            "path", Settings(steps=2))
    on_wall = next(seg for seg in problem.modes.segments if seg.frame == "stick1" and seg.kind == "stableOn")
    pairs, spans = _intended(world, problem.layout, problem.modes, problem.entries, problem.grid)
    for s in range(on_wall.start, on_wall.end + 1):
        assert frozenset(("stick1", "wall1")) in spans[s]
        assert frozenset(("stick1", "table1")) not in pairs[s]
    before = next(seg for seg in problem.modes.segments if seg.frame == "redBall" and seg.kind == "initial")
    assert frozenset(("redBall", "table1")) in spans[before.start]  # a resting object and its own support


def test_a_path_whose_start_guesses_fail_with_no_time_left_to_solve_the_sequence_afresh_is_undecided(monkeypatch):
    """Both start guesses used up the path level's time and failed: the last attempt, the path from
    the sequence level solved afresh, was never begun, so the path is reported as out of time
    (undecided: a search tries it again with longer), not infeasible. The retry, given that plan,
    goes straight on with the sequence level solved afresh from the pose solution, in all its time,
    instead of failing the two start guesses again."""
    from lgp_cli.optim import solve

    world, steps = world_and_steps("problem-05.g", THROW)
    actions, geometry = [str(s.decision) for s in steps], [s.geometry for s in steps]
    options = SolverOptions(max_seconds=2.0)
    pose, sequence = (LevelResult(level, True, "converged", 1.0, 0.0, 0.0, 20, 0.1, 1e-3)
                      for level in ("pose", "sequence"))
    failed = LevelResult("path", False, "augmented Lagrangian: constraints remain violated", 1.0, 0.03, 0.0,
                         200, options.max_seconds, 1e-3)

    def built_up(*args, **kwargs):
        plan = Plan("p05", "tool_use", tuple(actions), (), levels=[pose, sequence, failed])
        plan.solutions["pose"], plan.multipliers["pose"] = np.ones(3), None
        return plan

    monkeypatch.setattr(solve, "_built_up", built_up)
    plan = optimize_skeleton(world, "problem-05.g", "tool_use.g", actions, geometry, options=options)
    path = plan.levels[-1]
    assert not path.feasible and path.timed_out and plan.resume.guess == solve.AFRESH
    assert path.status.endswith("no time left to solve the sequence level again")

    began = []

    def optimized(world, scene, domain, actions, geometry, levels, settings, options, earlier, prefix, guesses):
        began.append(([r.level for r in earlier.levels], earlier.multipliers, options.max_seconds))
        held = replace(failed, feasible=True, status="augmented Lagrangian: converged")
        return Plan("p05", "tool_use", tuple(actions), (), levels=[pose, sequence, held])

    monkeypatch.setattr(solve, "_built_up", lambda *args, **kwargs: pytest.fail("the start guesses again"))
    monkeypatch.setattr(solve, "_optimize", optimized)
    again = optimize_skeleton(world, "problem-05.g", "tool_use.g", actions, geometry,
                              options=SolverOptions(max_seconds=6.0), earlier=plan)
    assert began == [(["pose"], {}, 6.0)]
    assert again.feasible and again.levels[-1].status.endswith(", from the sequence level solved afresh")


def test_a_path_that_fails_from_the_sequence_solved_afresh_is_tried_once_more_with_a_stiffer_collision_penalty(
        monkeypatch):
    """hook-long-shaft's attach: the path fails from both sequence solutions with the penalty of 1e2
    (its long shaft into the table), and holds from the one with the stiffer penalty. Both retries
    start from the pose solution without its multipliers, and grow their path from the first start
    guess only; a retry that has no time left to begin is undecided and resumed there."""
    from lgp_cli.optim import solve
    from lgp_cli.optim.build import PENALTY_WEIGHT, STIFF_PENALTY_WEIGHT

    world, steps = world_and_steps("problem-05.g", THROW)
    actions, geometry = [str(s.decision) for s in steps], [s.geometry for s in steps]
    pose, sequence = (LevelResult(level, True, "converged", 1.0, 0.0, 0.0, 20, 0.1, 1e-3)
                      for level in ("pose", "sequence"))
    failed = LevelResult("path", False, "augmented Lagrangian: constraints remain violated", 1.0, 0.03, 0.0,
                         200, 1.0, 1e-3)

    def built_up(*args, **kwargs):
        plan = Plan("p05", "tool_use", tuple(actions), (), levels=[pose, sequence, failed])
        plan.solutions["pose"], plan.multipliers["pose"] = np.ones(3), None
        return plan

    began = []

    def optimized(world, scene, domain, actions, geometry, levels, settings, options, earlier, prefix, guesses):
        began.append((settings.penalty, earlier.multipliers, guesses))
        path = replace(failed, feasible=settings.penalty == STIFF_PENALTY_WEIGHT, seconds=1.0)
        return Plan("p05", "tool_use", tuple(actions), (), levels=[pose, sequence, path],
                    timings={"path": 1.0})

    monkeypatch.setattr(solve, "_built_up", built_up)
    monkeypatch.setattr(solve, "_optimize", optimized)
    plan = optimize_skeleton(world, "problem-05.g", "tool_use.g", actions, geometry,
                             options=SolverOptions(max_seconds=10.0))
    assert began == [(PENALTY_WEIGHT, {}, 1), (STIFF_PENALTY_WEIGHT, {}, 1)]
    assert plan.feasible
    assert plan.levels[-1].status.endswith(", from the sequence level solved with a stiffer collision penalty")

    began.clear()  # the afresh retry took the time left: the stiff one is undecided, and a retry goes on there
    plan = optimize_skeleton(world, "problem-05.g", "tool_use.g", actions, geometry,
                             options=SolverOptions(max_seconds=2.2))
    assert began == [(PENALTY_WEIGHT, {}, 1)]
    assert plan.levels[-1].timed_out and plan.resume.guess == solve.STIFF
    again = optimize_skeleton(world, "problem-05.g", "tool_use.g", actions, geometry,
                              options=SolverOptions(max_seconds=6.0), earlier=plan)
    assert began[1:] == [(STIFF_PENALTY_WEIGHT, {}, 1)] and again.feasible


def test_a_pair_watched_at_some_slices_is_missed_at_the_others():
    """A pair is watched at the slices where the start guess brought it close; coming close at
    another slice counts as missed (and is watched in a re-solve), not as covered."""
    from lgp_cli.optim.build import HARD_MARGIN, _intended, _pairs_for_slices, collisions_missed

    world, steps = world_and_steps("problem-01.g", PUSH)
    entries = build_skeleton([s.geometry for s in steps])
    settings = Settings(steps=2, collisions="hard")
    problem = build_problem(world, entries, [s.decision.rule for s in steps], "path", settings)
    x = problem.layout.x0
    intended, _ = _intended(world, problem.layout, problem.modes, problem.entries, problem.grid)
    near = _pairs_for_slices(world, problem.layout, intended, x, HARD_MARGIN * 0.5)
    pair, slices = next((p, s) for p, s in near.items() if len(s) >= 2)
    assert set(slices) <= problem.watched[pair]
    problem.watched[pair] = frozenset(slices[:1])
    assert collisions_missed(world, problem, x, settings, "path")[pair] == slices[1]


def test_a_contact_is_not_intended_the_slice_before_it_begins():
    """What arrives must not cut in first (as `lgp verify` has it): the hook's tip and the ball are
    watched the slice before the push touches, and the stick and its table the slice before the
    grasp; at the grasp's own slice the stick still lies on the table (lift-off)."""
    from lgp_cli.optim.build import _intended, build_layout_for

    world, steps = world_and_steps("problem-01.g", PUSH)
    entries = build_skeleton([s.geometry for s in steps])
    grid, modes, layout = build_layout_for(world, entries, [s.decision.rule for s in steps], "path", Settings())
    intended, _ = _intended(world, layout, modes, entries, grid)
    grasp, push = grid.keyframes[0], grid.keyframes[1]
    tip_ball = frozenset(("stickTip", "redBall"))
    assert tip_ball in intended[push] and tip_ball not in intended[push - 1]
    fingers = {f for pair in intended[grasp] for f in pair if frozenset((f, "stick")) in intended[grasp]}
    assert fingers and not any(frozenset((f, "stick")) in intended[grasp - 1] for f in fingers - {"table1"})
    assert frozenset(("table1", "stick")) in intended[grasp]  # lift-off: it has not moved yet


def test_a_pushed_object_lifted_by_a_grasp_leaves_its_table_at_the_grasp_as_from_rest():
    """05: the ball slides on its table through the push (onSurface up to the grasp) and may still
    touch it at the grasp's own slice, the lift-off, but not one slice into the grasp, as with an
    object grasped from rest (pushed twice, then grasped and thrown, the ball cut 4 mm into the table
    there, and `lgp verify` rejected the plan)."""
    from lgp_cli.optim.build import _intended, build_layout_for

    world, steps = world_and_steps("problem-05.g", "(grasp baxterR stick) (push stick blueBall table1) "
                                   "(grasp baxterL blueBall) (throw baxterL blueBall) (place3 blueBall bucket)")
    entries = build_skeleton([s.geometry for s in steps])
    grid, modes, layout = build_layout_for(world, entries, [s.decision.rule for s in steps], "path", Settings())
    intended, _ = _intended(world, layout, modes, entries, grid)
    push, take = grid.keyframes[1], grid.keyframes[2]
    table_ball = frozenset(("table1", "blueBall"))
    assert all(table_ball in intended[s] for s in range(push, take + 1))
    assert table_ball not in intended[take + 1]
    stick, table_stick = grid.keyframes[0], frozenset(("table1", "stick"))
    assert table_stick in intended[stick] and table_stick not in intended[stick + 1]


def test_intended_contacts_cover_the_support_but_not_its_other_objects():
    """Pushing the ball along table1 lets ball and table touch, never ball and the paper lying on the
    same table (a sibling on the world's link), and a pushed or held ball is watched against it."""
    from lgp_cli.optim.build import _intended, _pairs_for_slices, build_layout_for

    world, steps = world_and_steps("problem-03.g", "(grasp baxterR stick) (push stick redBall table1) "
                                                   "(grasp baxterL redBall)")
    entries = build_skeleton([s.geometry for s in steps])
    grid, modes, layout = build_layout_for(world, entries, [s.decision.rule for s in steps], "path", Settings())
    intended, _ = _intended(world, layout, modes, entries, grid)
    pushing = range(grid.keyframes[0] + 1, grid.keyframes[1])
    assert all(frozenset(("table1", "redBall")) in intended[s] for s in pushing)
    assert not any(frozenset(("paper", "redBall")) in intended[s] for s in range(grid.T))
    watched = _pairs_for_slices(world, layout, intended, layout.x0, None)
    assert any({"paper", "redBall"} == set(pair) for pair in watched)


def test_a_pose_bound_continues_from_its_prefix(throw_setup):
    """One more decision starts where the prefix's keyframes ended: with the prefix's solution the
    throw's pose level needs no more steps than from the home configuration, and still holds."""
    world, steps = throw_setup
    actions, geometry = [str(s.decision) for s in steps], [s.geometry for s in steps]
    prefix = optimize_skeleton(world, "p05", "tool_use", actions[:2], geometry[:2], levels=("pose",))
    assert prefix.feasible
    cold = optimize_skeleton(world, "p05", "tool_use", actions, geometry, levels=("pose",))
    warm = optimize_skeleton(world, "p05", "tool_use", actions, geometry, levels=("pose",), prefix=prefix)
    assert warm.feasible and warm.levels[0].iterations <= cold.levels[0].iterations
    q_prefix = prefix.trajectory.joints[1:3]  # the prefix's two keyframes, warm-started and re-solved
    assert np.allclose(warm.trajectory.joints[1:3], q_prefix, atol=1e-3)  # from home they differ by ~3e-2


def test_a_re_solve_continues_from_the_multipliers_by_row_name(throw_setup):
    """Rows keep their names when collision rows are added, so multipliers carry over to the same rows."""
    from lgp_cli.optim.nlp import Multipliers

    world, steps = throw_setup
    entries = build_skeleton([s.geometry for s in steps])
    names = [s.decision.rule for s in steps]
    small = build_problem(world, entries, names, "path", Settings(collisions="off")).nlp
    big = build_problem(world, entries, names, "path", Settings()).nlp
    keys = small.row_keys("eq")
    assert len(set(keys)) == len(keys) and big.row_keys("eq") == keys
    state = Multipliers({k: float(i + 1) for i, k in enumerate(keys)}, {}, 1e3)
    lam_h, lam_g = state.arrays(big)
    np.testing.assert_array_equal(lam_h, np.arange(1, len(keys) + 1))
    assert lam_g.shape == (big.m_ineq,) and not lam_g.any()


def test_the_sequence_level_continues_the_pose_levels_multipliers_also_from_an_earlier_plan():
    """The sequence level has the pose level's constraint rows and starts from their multipliers and
    penalty, whether the pose level was solved in the same call or comes from the search's cache."""
    from dataclasses import replace as copy_with

    world, steps = world_and_steps("problem-01.g", PUSH)
    actions, geometry = [str(s.decision) for s in steps], [s.geometry for s in steps]
    both = optimize_skeleton(world, "p01", "tool_use", actions, geometry, levels=("pose", "sequence"))
    pose = optimize_skeleton(world, "p01", "tool_use", actions, geometry, levels=("pose",))
    assert pose.feasible and set(both.multipliers) == {"pose", "sequence"}
    assert pose.multipliers["pose"].mu > 100.0  # past the initial penalty
    again = optimize_skeleton(world, "p01", "tool_use", actions, geometry, levels=("pose", "sequence"), earlier=pose)
    np.testing.assert_array_equal(again.solutions["sequence"], both.solutions["sequence"])
    cold = optimize_skeleton(world, "p01", "tool_use", actions, geometry, levels=("pose", "sequence"),
                             earlier=copy_with(pose, multipliers={}))
    assert both.feasible and cold.feasible
    assert both.levels[1].iterations < cold.levels[1].iterations  # it need not win back what it traded away


ATTACH = "(grasp baxterL shaftA) (attach endA baseB baxterL)"


def _attach_problem(settings: Settings, level: str = "pose"):
    scene = load_scene(SCENES / "creation" / "two-sticks.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_creation.g"))
    steps = follow(problem.logic, problem.start, parse_decisions(ATTACH))
    world = World(scene)
    entries = build_skeleton([s.geometry for s in steps])
    return world, build_problem(world, entries, [s.decision.rule for s in steps], level, settings)


def test_attach_quality_is_an_exact_cost_on_the_offset_across_the_contact_face():
    world, problem = _attach_problem(Settings(collisions="off"))
    term = next(t for t in problem.terms if t.name == "overlap")
    assert term.frames == ("endA", "baseB") and term.kind == "sos"
    nlp = problem.nlp
    x = problem.layout.x0 + 0.05 * np.random.default_rng(5).standard_normal(nlp.n)
    assert_jacobian_matches_finite_differences(lambda y: _dense(nlp, "sos", y), x, "overlap")


def test_attach_joins_the_regions_face_to_face_and_the_domain_sets_the_weight():
    """At the pose level the two caps touch and end centred on each other (the overlap cost near zero);
    the weight is the domain's Weights { overlap=… }."""
    from lgp_cli.optim.evaluation import PathKinematics
    from lgp_cli.optim.nlp import solve_nlp

    domain = load_domain(DOMAINS / "tool_creation.g")
    assert domain.weights["overlap"] > 0
    offsets = []
    for weight in (domain.weights["overlap"], 1e-6):
        world, problem = _attach_problem(Settings(overlap=weight))
        x, result, _ = solve_nlp(problem.nlp, "pose", problem.layout.x0, SolverOptions())
        assert result.feasible, result.violations
        term = next(t for t in problem.terms if t.name == "overlap")
        offsets.append(np.linalg.norm(term.values(PathKinematics(problem.layout, x)) / term.scale))
    assert offsets[0] < 5e-3 < 1e-2 < offsets[1]  # [m] centred with the cost, a corner-ish join without


def test_a_push_exempts_the_tools_tip_and_not_its_shaft():
    """The hook's tip may touch the ball at the push; its shaft never may (it is watched)."""
    from lgp_cli.optim.build import _intended, build_layout_for

    world, steps = world_and_steps("problem-01.g", "(grasp baxterR stick) (push stickTip redBall table1) "
                                                   "(grasp baxterL redBall)")
    entries = build_skeleton([s.geometry for s in steps])
    grid, modes, layout = build_layout_for(world, entries, [s.decision.rule for s in steps], "path", Settings())
    intended, _ = _intended(world, layout, modes, entries, grid)
    pushing = range(grid.keyframes[1], grid.keyframes[2])
    assert all(frozenset(("stickTip", "redBall")) in intended[s] for s in pushing)
    assert not any(frozenset(("stick", "redBall")) in intended[s] for s in range(grid.T))


def test_a_ball_hit_into_flight_leaves_along_its_launch_velocity_at_the_keyframes():
    """Caught 1.5 s after the hit, the ball must be launched upwards (v0 = Δp/T − g T/2): the pose
    level's hit direction is that launch velocity's, not the displacement's, so a blow from the side
    cannot pass for one the path level could realize."""
    from lgp_cli.optim.evaluation import PathKinematics
    from lgp_cli.optim.features import HitDirection, _hit_direction
    from lgp_cli.optim.nlp import solve_nlp

    hit = "(grasp baxterR stick) (hit stickTip redBall) (grasp baxterL redBall)"
    world, steps = world_and_steps("problem-01.g", hit)
    problem = build_problem(world, build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps],
                            "pose", Settings(collisions="off"))
    x, result, _ = solve_nlp(problem.nlp, "pose", problem.layout.x0, SolverOptions())
    assert result.feasible
    term = next(t for t in problem.terms if isinstance(t, HitDirection))
    pk = PathKinematics(problem.layout, x)
    T = problem.grid.times[term.e] - problem.grid.times[term.s]
    assert T == pytest.approx(1.5)
    launch = (pk.pos("redBall", term.e) - pk.pos("redBall", term.s)) / T + np.array([0.0, 0.0, 9.81 * T / 2])
    u, _ = _hit_direction(pk, term.frames, term.s, term.core, term.rounding)
    assert u @ launch / np.linalg.norm(launch) > 1 - 1e-4
    assert u[2] > 0.7  # struck from below


def test_the_optimizer_measures_a_hit_off_its_contact_normal_as_lgp_verify_does(tmp_path):
    """A path is only feasible when the struck body leaves along the shapes' contact normal, which
    is `Impulse`'s direction for a round body but not for a box struck near an edge: on an arbitrary
    configuration the optimizer's check and `lgp verify` give the same amount off the normal."""
    from lgp_cli.optim.build import hits_off_normal
    from lgp_cli.optim.result import LevelResult, Plan
    from lgp_cli.optim.solve import _with_events, trajectory_of
    from lgp_cli.output.write import write_plan
    from lgp_cli.verify.run import verify_file

    world, steps = world_and_steps("problem-04.g", HIT_SLIDE)
    entries = build_skeleton([s.geometry for s in steps])
    problem = build_problem(world, entries, [s.decision.rule for s in steps], "path",
                            Settings(steps=3, collisions="off"))
    x = problem.layout.x0 + 0.01 * np.random.default_rng(8).standard_normal(problem.layout.n)
    ((frames, s, off, vertical),) = hits_off_normal(world, problem, x, 0.0)
    assert frames == ("stick1", "redBall") and off > 1e-3 and vertical > 1e-3
    assert hits_off_normal(world, problem, x, 2 * max(off, vertical)) == []
    path = LevelResult("path", False, "an arbitrary configuration", 0.0, 0.0, 0.0, 0, 0.0, 1e-3)
    plan = Plan(str(SCENES / "tool_use" / "problem-04.g"), str(DOMAINS / "tool_use.g"),
                tuple(str(st.decision) for st in steps), tuple((e.symbol, e.frames, e.start, e.end) for e in entries),
                levels=[path], trajectory=_with_events(trajectory_of(world, problem, x), entries, problem))
    write_plan(plan, tmp_path, world.scene)
    direction = verify_file(tmp_path / "plan.json", world=world).worst("impulse direction")
    assert direction.slice == s + 1  # plan slices count the start configuration
    assert off == pytest.approx(direction.amount, rel=1e-6)


def test_a_solve_whose_violation_stays_hopeless_at_a_large_penalty_ends():
    """Once the penalty weight reaches `hopeless_mu`, a violation still above `hopeless` ends the solve
    after that round (a wreck no further round mends); with the bar out of reach the same solve
    goes on to converge."""
    from lgp_cli.optim.aula import AulaOptions, solve_aula

    world, steps = world_and_steps("problem-05.g", THROW)
    problem = build_problem(world, build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps],
                            "sequence", Settings(collisions="off"))
    x0 = problem.layout.x0
    ends = solve_aula(problem.nlp, x0, AulaOptions(hopeless_mu=AulaOptions.mu, hopeless=0.0, inner=3))
    goes_on = solve_aula(problem.nlp, x0, AulaOptions(hopeless_mu=AulaOptions.mu, hopeless=np.inf, inner=3))
    assert ends.iterations <= 3 < goes_on.iterations
    assert max(goes_on.max_eq, goes_on.max_ineq) <= AulaOptions.tolerance
    assert ends.hopeless and not goes_on.hopeless and not ends.timed_out


def test_a_solve_whose_violation_stops_shrinking_ends_after_stall_rounds_such_rounds():
    """Rounds whose violation stays above `stall_ratio` of the best so far, once the penalty is
    `stall_mu`, end the solve after `stall_rounds` of them, before λ and μ move again (the path level
    allows four, the keyframe levels three): with every round counted (ratio 0, one step a round)
    the final penalty shows how many rounds ran, the first one (no best yet) and the stalled ones."""
    from lgp_cli.optim.aula import AulaOptions, solve_aula
    from lgp_cli.optim.nlp import KEYFRAME_AULA, PATH_AULA

    world, steps = world_and_steps("problem-05.g", THROW)
    problem = build_problem(world, build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps],
                            "sequence", Settings(collisions="off"))
    for rounds in (KEYFRAME_AULA["stall_rounds"], PATH_AULA["stall_rounds"]):
        result = solve_aula(problem.nlp, problem.layout.x0, AulaOptions(stall_mu=AulaOptions.mu, stall_ratio=0.0,
                                                                        stall_rounds=rounds, inner=1))
        assert max(result.max_eq, result.max_ineq) > AulaOptions.tolerance and not result.timed_out
        assert result.iterations == rounds + 1
        assert result.multipliers.mu == pytest.approx(AulaOptions.mu * AulaOptions.mu_growth ** rounds)


def test_a_check_after_the_solve_makes_a_level_infeasible_and_its_violations_stay_largest_first():
    """A collision the NLP could not see turns a feasible level infeasible and leads its report; a
    level that failed on its own keeps its own worst row first (the touch 4 cm short, then the
    millimetre across a switch)."""
    from lgp_cli.optim.result import LevelResult, Violation
    from lgp_cli.optim.solve import _infeasible_by

    chord = Violation("collision across a switch (between slices)", ("table1", "tipBase"), 18, 0.0013)
    touch = Violation("touch", ("stickEnd", "tipBase"), 19, 0.0428)
    small = Violation("touch", ("stickEnd", "tipBase"), 19, 4e-5)
    solved = LevelResult("path", True, "converged", 1.0, 4e-5, 0.0, 30, 1.0, 1e-3, violations=(small,))
    failed = replace(solved, feasible=False, status="constraints remain violated", violations=(touch,))
    assert _infeasible_by(solved, []) is solved
    caught = _infeasible_by(solved, [chord])
    assert not caught.feasible and caught.violations == (chord, small)
    assert _infeasible_by(failed, [chord]).violations == (touch, chord)


def test_a_wrecked_path_ends_after_its_first_round_without_another_start_guess(monkeypatch):
    """A thrown stick that falls onto the ball to knock it back passes the keyframe levels, and its path
    is violated by several m/s² of flight after every round and from every start guess: it ends after
    the first round, reported as a wreck, with one path problem built (no second start guess, no fresh
    sequence level)."""
    from lgp_cli.optim import solve
    from lgp_cli.optim.aula import AulaOptions

    scene = load_scene(SCENES / "obstacles" / "awkward-folded-sticks.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_creation.g"))
    steps = follow(problem.logic, problem.start, parse_decisions(THROWN_STICK))
    built = []
    original = solve.build_problem
    monkeypatch.setattr(solve, "build_problem", lambda *a, **k: built.append(a[3]) or original(*a, **k))
    plan = optimize_skeleton(World(scene), "awkward-folded-sticks.g", "tool_creation.g",
                             [str(s.decision) for s in steps],
                             [s.geometry for s in steps], options=SolverOptions.as_lgp_solve(), build_up=True)
    pose, sequence, path = plan.levels
    assert pose.feasible and sequence.feasible and not path.feasible
    assert path.hopeless and "wreck" in path.status and not path.timed_out
    assert max(path.max_eq, path.max_ineq) >= 1.0 and path.iterations <= AulaOptions.inner  # one round
    assert built.count("path") == 1


def test_dense_and_sparse_steps_of_the_augmented_lagrangian_take_the_same_path(throw_setup, monkeypatch):
    """Keyframe problems solve their Gauss–Newton systems densely (scipy.sparse costs more than the
    arithmetic there): the same iterates and verdict as the sparse solve, step for step."""
    from lgp_cli.optim import aula

    world, steps = throw_setup
    problem = build_problem(world, build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps],
                            "pose", Settings())
    assert problem.nlp.n <= aula.DENSE_LIMIT
    dense = aula.solve_aula(problem.nlp, problem.layout.x0)
    monkeypatch.setattr(aula, "DENSE_LIMIT", 0)
    sparse = aula.solve_aula(problem.nlp, problem.layout.x0)
    assert dense.iterations == sparse.iterations and dense.max_eq <= 1e-3
    assert np.allclose(dense.x, sparse.x, atol=1e-8)


def test_a_path_that_ran_out_of_time_resumes_where_it_stopped(throw_setup):
    """A path level cut short by its time limit records where it stopped (`Plan.resume`); given that
    plan as `earlier`, a retry with more time continues from there, on the same start guess, and needs
    fewer steps than a path solved afresh."""
    from lgp_cli.optim.solve import PathResume

    world, steps = throw_setup
    args = (world, "p05", "d", [str(s.decision) for s in steps], [s.geometry for s in steps])
    keyframes = optimize_skeleton(*args, levels=("pose", "sequence"), options=SolverOptions.as_lgp_solve())
    fresh = optimize_skeleton(*args, options=SolverOptions.as_lgp_solve(), earlier=keyframes)
    # a third of the time the whole path takes on this machine: cut short whatever the machine's speed
    limit = fresh.levels[-1].seconds / 3
    short = optimize_skeleton(*args, options=SolverOptions.as_lgp_solve(max_seconds=limit), earlier=keyframes)
    assert short.levels[-1].timed_out and isinstance(short.resume, PathResume) and short.resume.guess == 0
    assert np.array_equal(short.resume.x, short.solutions["path"])
    resumed = optimize_skeleton(*args, options=SolverOptions.as_lgp_solve(), earlier=short)
    assert resumed.feasible and fresh.feasible and resumed.resume is None
    assert resumed.levels[-1].iterations < fresh.levels[-1].iterations


FOLDED_BREAK = ("(grasp baxterL shaftA) (break endA baseB baxterL) (place3 baseB table1) (attach endA baseB baxterL) "
                "(push shaftB redBall table1) (grasp baxterR redBall)")


def _folded_break(path=SCENES / "obstacles" / "awkward-folded-sticks.g"):
    scene = load_scene(path)
    problem = make_problem(scene, load_domain(DOMAINS / "tool_creation.g"))
    return World(scene), follow(problem.logic, problem.start, parse_decisions(FOLDED_BREAK))


def test_a_landed_piece_that_is_attached_later_is_turned_half_a_turn_from_its_landing_on():
    from lgp_cli.kin.so3 import quat_to_matrix
    from lgp_cli.optim.solve import _landings_turned

    world, steps = _folded_break()
    problem = build_problem(world, build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps],
                            "pose", Settings(collisions="off"))
    layout = problem.layout
    turned = _landings_turned(problem)
    changed = np.nonzero(~np.isclose(turned, layout.x0))[0]
    landing, attached = layout.block_columns("baseB", 2), layout.block_columns("baseB", 3)  # place3, attach
    assert set(changed) <= set(landing) | set(attached[3:])  # only baseB's yaw and attached rotation
    assert np.isclose(abs(turned[landing[2]] - layout.x0[landing[2]]), np.pi)
    assert np.allclose(turned[attached[:3]], layout.x0[attached[:3]])
    half = np.diag([-1.0, -1.0, 1.0])
    assert np.allclose(quat_to_matrix(turned[attached[3:]]), quat_to_matrix(layout.x0[attached[3:]]) @ half)
    assert layout.block_columns("baseB", 1) is not None and set(layout.block_columns("baseB", 1)).isdisjoint(changed)

    world, steps = world_and_steps("problem-05.g", THROW)  # a landing nothing attaches: no second guess
    problem = build_problem(world, build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps],
                            "pose", Settings(collisions="off"))
    assert _landings_turned(problem) is None


def test_flush_folded_sticks_break_plan_holds_at_the_keyframe_levels_with_the_piece_turned_round():
    """Folded flush, from the start guess the broken-off stick lands pointing back along the one
    held, and the attach would fold the tool again (the push then falls 2.5 cm short); turned
    round, it extends it."""
    from conftest import FIXTURES

    world, steps = _folded_break(FIXTURES / "folded-flush-sticks.g")
    plan = optimize_skeleton(world, "awkward-folded-sticks.g", "tool_creation.g", [str(s.decision) for s in steps],
                             [s.geometry for s in steps], levels=("pose", "sequence"),
                             options=SolverOptions.as_lgp_solve())
    pose, sequence = plan.levels
    assert pose.feasible and sequence.feasible, (pose, sequence)
    assert "turned half a turn" in pose.status
    poses = plan.trajectory.objects  # at the push: the sticks in line, about .8 m from end to end
    push = plan.trajectory.keyframes[4]
    span = np.linalg.norm(poses["shaftB"][push, :3] - poses["shaftA"][push, :3])
    assert 0.38 < span < 0.5  # shaft centres .44 m apart in line (.025 m side by side when folded)


def test_a_piece_broken_off_that_cuts_into_the_one_it_leaves_is_a_chord_collision():
    """The scene's own contact (the pieces attached) is no excuse across the break's switch, as in
    `lgp verify`: the piece moved halfway into the cap it leaves, between the last attached slice
    and the first free one, is reported; the same motion away from it is not."""
    from lgp_cli.kin.so3 import matrix_to_quat
    from lgp_cli.optim.build import chords_in_collision
    from lgp_cli.optim.evaluation import PathKinematics

    world, steps = _folded_break()
    problem = build_problem(world, build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps],
                            "path", Settings(steps=3, collisions="hard"))
    layout = problem.layout
    free = next(seg for seg in problem.modes.segments if seg.frame == "baseB" and seg.kind == "dynamic")
    s = free.start - 1  # the last attached slice
    x = layout.x0.copy()
    x[layout.robot_slice(free.start)] = x[layout.robot_slice(s)]  # the hand stands still across the break
    pk = PathKinematics(layout, x)
    towards = pk.pos("endA", s) - pk.pos("baseB", s)  # .06 m between the caps' centres, side by side
    cols = layout.block_columns("baseB", free.start)

    def moved(fraction: float) -> dict:
        y = x.copy()
        y[cols[:3]] = pk.pos("baseB", s) + fraction * towards
        y[cols[3:]] = matrix_to_quat(pk.rot("baseB", s))
        assert np.allclose(PathKinematics(layout, y).pos("baseB", free.start), y[cols[:3]])
        return chords_in_collision(world, problem, y, 1e-3)

    into = moved(0.8)  # halfway: .4 of the way in, 2.4 cm deep
    assert into[("endA", "baseB")][0] == s and into[("endA", "baseB")][1] > 0.005
    assert ("endA", "baseB") not in moved(-0.8)


def test_a_piece_broken_off_falls_from_rest_at_the_keyframe_levels_and_its_landing_lasts_drop():
    """A break lets the piece go without a blow: the keyframe levels place its landing a free fall
    below (rows matching finite differences), and the landing's phase lasts `drop`, not place3's
    0.8 s of flight after a throw; a throw's landing is no drop."""
    from lgp_cli.optim.build import drops
    from lgp_cli.optim.features import DropFromRest
    from lgp_cli.optim.timing import DEFAULT_DURATIONS

    world, steps = _folded_break()
    entries = build_skeleton([s.geometry for s in steps])
    (flight, landing), = drops(world, entries)
    assert (flight.symbol, flight.subject, landing.symbol, landing.action) == ("dynamic", "baseB", "stableOn", 3)
    problem = build_problem(world, entries, [s.decision.rule for s in steps], "pose", Settings(collisions="off"))
    grid, layout = problem.grid, problem.layout
    assert grid.times[2] - grid.times[1] == pytest.approx(DEFAULT_DURATIONS["drop"])
    term, = [t for t in problem.terms if isinstance(t, DropFromRest)]
    assert (term.s, term.e, term.flight_time) == (1, 2, pytest.approx(DEFAULT_DURATIONS["drop"]))
    x = layout.x0 + 0.03 * np.random.default_rng(5).standard_normal(layout.n)
    assert_jacobian_matches_finite_differences(lambda y: _term_dense(term, layout, y), x, term)

    world, steps = world_and_steps("problem-05.g", THROW)
    assert drops(world, build_skeleton([s.geometry for s in steps])) == []


def test_only_the_level_whose_collisions_are_a_penalty_reports_an_overlap():
    """`LevelResult.overlap` is the deepest overlap the sequence level's collision penalty left (06's box
    inside the table: `test_a_sequence_level_that_leaves_a_box_inside_the_table_says_how_deep`). On 05's
    throw it stays under 3 cm there; the pose level has no collision rows and the path level hard ones:
    both report none."""
    world, steps = world_and_steps("problem-05.g", THROW)
    plan = optimize_skeleton(world, "problem-05.g", "tool_use.g", [str(s.decision) for s in steps],
                             [s.geometry for s in steps], options=SolverOptions.as_lgp_solve())
    assert plan.feasible
    pose, sequence, path = (r.overlap for r in plan.levels)
    assert sequence < 0.03 and pose == 0.0 and path == 0.0


def test_a_ball_struck_into_a_slide_cannot_be_put_on_the_bucket_above_the_table_and_no_solve_is_run():
    """06: the ball slides on the table after the blow until place3 puts it on the bucket, 4 cm higher.
    At that keyframe the ball rests on the bucket, so the slide's height row on the table is 4 cm off
    whatever the variables are: the level is decided from that row alone, without a solve, and no other
    start guess can mend it."""
    world, steps = world_and_steps("problem-06.g", "(grasp baxterL box) (hitSlide box blueBall table1) "
                                                   "(place3 blueBall bucket)")
    plan = optimize_skeleton(world, "problem-06.g", "tool_use.g", [str(s.decision) for s in steps],
                             [s.geometry for s in steps], levels=("pose",), options=SolverOptions.as_lgp_solve())
    pose = plan.levels[0]
    assert not pose.feasible and pose.hopeless and pose.iterations == 0 and "no variable moves" in pose.status
    worst = pose.violations[0]
    assert (worst.feature, worst.frames) == ("onSurface", ("table1", "blueBall"))
    assert worst.amount == pytest.approx(0.04, abs=1e-6) and pose.max_eq == pytest.approx(worst.amount)


def test_a_blow_from_below_that_needs_the_striker_inside_the_table_fails_at_the_pose_level():
    """06: a ball struck straight into the 0.8 s flight onto the bucket leaves steeper than the table
    lets a box strike it: without the striker's clearance the keyframes had the box 7 cm deep in the
    table, and only the path level found it out. The pose level now fails on that row; where the
    solution already meets it (04's stick above the table at its blow) the rows never join the solve,
    so a skeleton's solve is the same as without them."""
    from lgp_cli.optim.build import striker_clearances
    from lgp_cli.optim.evaluation import PathKinematics

    world, steps = world_and_steps("problem-06.g", "(grasp baxterL box) (hit box blueBall) (place3 blueBall bucket)")
    plan = optimize_skeleton(world, "problem-06.g", "tool_use.g", [str(s.decision) for s in steps],
                             [s.geometry for s in steps], levels=("pose",), options=SolverOptions.as_lgp_solve())
    pose = plan.levels[0]
    assert not pose.feasible
    assert ("striker clear of the support", ("box", "table1")) in {(v.feature, v.frames) for v in pose.violations}

    world, steps = world_and_steps("problem-04.g", HIT_SLIDE)
    entries, names = build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps]
    plan = optimize_skeleton(world, "problem-04.g", "tool_use.g", [str(s.decision) for s in steps],
                             [s.geometry for s in steps], levels=("pose",), options=SolverOptions.as_lgp_solve(),
                             build_up=True)
    assert plan.feasible
    problem = build_problem(world, entries, names, "pose", Settings(), clear_strikers=True)
    (clear,) = [t for t in problem.terms if t.name == "striker clear of the support"]
    assert clear.frames == ("stick1", "table1") and clear.kind == "ineq"
    assert not any(t.name == clear.name for t in build_problem(world, entries, names, "pose", Settings()).terms)
    value, _ = clear.evaluate(PathKinematics(problem.layout, plan.solutions["pose"]))
    assert value[0] <= 0.0  # met without the row
    assert striker_clearances(world, entries, problem.grid, problem.modes)[0].frames == clear.frames


def test_only_constraint_rows_that_no_variable_moves_are_fixed_violations(throw_setup):
    """`NLP.fixed_violations` names a violated row only when its Jacobian row is zero at x and at a
    nearby probe and its value stays put there: the throw's rows, violated at the start guess, all move;
    a row made constant (its term's Jacobian zeroed, its value offset) is named, and with it alone as
    evidence; below the limit it is not."""
    world, steps = throw_setup
    problem = build_problem(world, build_skeleton([s.geometry for s in steps]), [s.decision.rule for s in steps],
                            "pose", Settings(collisions="off"))
    nlp, x0 = problem.nlp, problem.layout.x0
    assert max(nlp.violations(x0)[:2]) > 0.1 and nlp.fixed_violations(x0, 1e-3) is None
    term = nlp.groups["eq"].terms[0]
    evaluate = term.evaluate

    def constant(pk):
        values, blocks = evaluate(pk)
        return np.full_like(values, 0.3), [(r, c, np.zeros_like(J)) for r, c, J in blocks]

    term.evaluate = constant
    nlp.forget()
    max_eq, max_ineq, worst = nlp.fixed_violations(x0, 1e-3)
    assert max_eq == pytest.approx(0.3 * term.scale) and max_ineq == 0.0
    assert {v.feature for v in worst} == {term.name} and all(v.amount == pytest.approx(0.3) for v in worst)
    assert nlp.fixed_violations(x0, 0.5 * term.scale) is None
