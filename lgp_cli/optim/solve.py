"""A fixed skeleton through the levels pose -> sequence -> path, each warm-started from the one before.

`optimize_skeleton` returns a Plan whatever happens: an infeasible level is a result (with the
constraints that stay violated), and later levels are not attempted.
"""

from __future__ import annotations

import heapq
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from functools import partial
from operator import attrgetter

import numpy as np

from ..kin.pairs import robot_of
from ..kin.world import World
from ..lang.scene import JointType
from ..lang.vocabulary import GeoLiteral
from .build import (
    HARD_MARGIN,
    STIFF_PENALTY_WEIGHT,
    Problem,
    Settings,
    build_layout_for,
    build_problem,
    chords_in_collision,
    collisions_missed,
    hard_collisions,
    hits_off_normal,
    penalty_overlap,
    striker_clearances,
)
from .evaluation import PathKinematics
from .features import SHARP_ROUNDING, Impulse, ImpulseEnergy
from .layout import Layout
from .modes import DYNAMIC_KINDS, ModePlan
from .nlp import Multipliers, SolverOptions, solve_nlp
from .reach import out_of_reach
from .result import LEVELS, Event, LevelResult, Plan, Trajectory, Violation
from .skeleton import SkeletonEntry, build_skeleton
from .swing import wound_up
from .timing import TimeGrid


@dataclass(frozen=True)
class _Variables:
    layout: Layout
    modes: ModePlan
    grid: TimeGrid


def _segments_of(problem: Problem | _Variables, frame: str) -> list:
    """The frame's mode segments after its initial one: a level whose first keyframe is slice 0 has no
    initial segment where a finer level has one, so counting it would pair the wrong segments."""
    return [seg for seg in problem.modes.segments if seg.frame == frame and seg.kind != "initial"]


def transfer(prev: Problem | _Variables, x_prev: np.ndarray, layout: Layout, modes: ModePlan,
             grid: TimeGrid, held_as_at_home: bool = False) -> np.ndarray:
    """A start guess on (layout, modes, grid) from the solution of `prev`: robot joints interpolated in
    time, object blocks copied from the same mode segment (free and sliding objects moved on in time,
    `_flight_guess`). With `held_as_at_home`, an object a gripper holds over several slices (a tool)
    keeps instead the pose relative to it that it has in the start configuration (the layout's
    default): away from where it was grasped, so that the joints interpolated between keyframes do not
    drag a long tool through its table."""
    new = _Variables(layout, modes, grid)
    base = new.layout.base
    grippers = set()  # robot frames (or frames below one) that hold an object in a stable mode
    if held_as_at_home:
        grippers = {seg.parent for seg in new.modes.segments if seg.kind == "stable" and seg.parent is not None
                    and robot_of(base, base.index[seg.parent]) is not None}
    robot = base.robot_frames | _robot_frames(new)
    x = new.layout.x0.copy()
    nr = new.layout.n_robot
    home = new.layout.base.q0[:nr]
    t_prev = np.concatenate(([0.0], prev.grid.times))
    q_prev = np.vstack((home, prev.layout.robot_joints(x_prev)))
    q_new = np.column_stack([np.interp(new.grid.times, t_prev, q_prev[:, j]) for j in range(nr)])
    x[: new.grid.T * nr] = q_new.ravel()
    pk_prev = None
    for s in range(new.grid.T):
        model = new.layout.trees[new.layout.tree_of[s]].model
        for block in model.blocks:
            if block.frame in robot:
                continue
            cols = new.layout.block_columns(block.frame, s)
            seg = new.modes.segment_at(block.frame, s)
            if cols is None or seg is None:
                continue
            segs = _segments_of(new, block.frame)
            if seg not in segs or (seg.kind == "stable" and seg.parent in grippers and seg.end > seg.start):
                continue
            k = segs.index(seg)
            prev_segs = _segments_of(prev, block.frame)
            if k >= len(prev_segs):
                continue
            pseg = prev_segs[k]
            pcols = prev.layout.block_columns(block.frame, pseg.start)
            if pcols is None or len(pcols) != len(cols):
                continue
            x[cols] = x_prev[pcols]
            if seg.kind in DYNAMIC_KINDS:
                pk_prev = pk_prev or PathKinematics(prev.layout, x_prev)
                x[cols] += _flight_guess(pk_prev, prev, model, block, pseg, new.grid.times[s])
    return np.clip(x, new.layout.lb, new.layout.ub)


def _flight_guess(pk: PathKinematics, prev: Problem | _Variables, model, block, pseg, t: float) -> np.ndarray:
    """The change of a free or sliding object's joint values from its segment's first slice to time t,
    moving its origin linearly in time through the earlier level's slices of the segment and on to
    where the next mode takes it over: a thrown or hit object's start guess travels instead of waiting."""
    knots = list(range(pseg.start, min(pseg.end + 1, prev.grid.T - 1) + 1))
    times = prev.grid.times[knots]
    P = np.array([pk.pos(block.frame, k) for k in knots])
    shift = np.array([np.interp(t, times, P[:, i]) for i in range(3)]) - P[0]
    delta = np.zeros(block.size)
    parent = model.frames[model.index[block.frame]].parent
    if block.type.name == "free":
        delta[:3] = shift if parent is None else pk.rot(parent, pseg.start).T @ shift
    elif block.type.name == "transXYPhi":
        delta[:2] = (pk.rot(parent, pseg.start).T @ shift)[:2]
    return delta


def _robot_frames(problem: Problem | _Variables) -> set[str]:
    nr = problem.layout.n_robot
    return {b.frame for b in problem.layout.base.blocks if b.start < nr}


def trajectory_of(world: World, problem: Problem, x: np.ndarray) -> Trajectory:
    """Slice 0 is the start configuration (time 0); slice s + 1 is decision slice s."""
    pk = PathKinematics(problem.layout, x)
    layout, grid = problem.layout, problem.grid
    nr = layout.n_robot
    names = tuple(label for b in layout.base.blocks if b.start < nr for label in b.labels)
    joints = np.vstack((layout.base.q0[:nr], layout.robot_joints(x)))
    movable = [f.name for f in world.scene.frames.values()
               if f.shape is not None and robot_of(world.model, world.model.index[f.name]) is None]
    objects = {}
    from ..kin.so3 import matrix_to_quat

    for name in movable:
        pos = np.array([pk.pos(name, s) for s in range(-1, grid.T)])
        quat = matrix_to_quat(np.array([pk.rot(name, s) for s in range(-1, grid.T)]))
        objects[name] = np.hstack((pos, quat))
    from .result import ModeSegment

    modes = tuple(ModeSegment(m.frame, m.kind, m.parent, m.start + 1, m.end + 1) for m in problem.modes.segments)
    return Trajectory(np.concatenate(([0.0], grid.times)), names, joints, objects, modes, (),
                      tuple(k + 1 for k in grid.keyframes))


def optimize_skeleton(world: World, scene_path: str, domain_path: str, actions: Sequence[str],
                      geometry: Sequence[Sequence[GeoLiteral]], levels: Sequence[str] = LEVELS,
                      settings: Settings | None = None, options: SolverOptions | None = None,
                      earlier: Plan | None = None, prefix: Plan | None = None, build_up: bool = False) -> Plan:
    """Optimize the skeleton whose decision k added the literals geometry[k-1], level by level.
    Levels that `earlier` (the same skeleton, same settings) already solved are taken from it, and a
    path level it ran out of time on is resumed (`Plan.resume`). The
    first level starts from `prefix`'s solution of that level, if given: a plan of the first
    decisions of this skeleton, so that one more decision continues where they ended.
    With `build_up`, a first level that fails from the start configuration is solved again action by
    action, each prefix continuing from the one before: all keyframes at once can end in a local
    minimum (a hit's keyframes pull the tool before it is grasped) that one more action at a time avoids.
    The sequence level continues the pose level's multipliers and penalty; when the path then fails,
    the sequence level is solved again and the path once more from there (`_retried`)."""
    options = options or SolverOptions()
    if earlier is not None and isinstance(earlier.resume, PathResume) and earlier.resume.guess in RETRIES:
        # the attempts before failed in the attempt that ran out of time: on with the retry it had reached
        before = earlier.levels[-1]
        failed = replace(earlier, levels=[*earlier.levels[:-1], replace(
            before, seconds=0.0, iterations=0, timed_out=False, status=before.status.replace(NO_TIME_FOR_RETRY, ""))],
                         timings={**earlier.timings, "path": 0.0, "total": earlier.timings.get("pose", 0.0)})
        return _retried(world, scene_path, domain_path, actions, geometry, levels, settings, options, failed,
                        earlier.resume.guess)
    plan = _built_up(world, scene_path, domain_path, actions, geometry, levels, settings, options, earlier, prefix,
                     build_up)
    return _retried(world, scene_path, domain_path, actions, geometry, levels, settings, options, plan, AFRESH)


def _retried(world: World, scene_path: str, domain_path: str, actions: Sequence[str],
             geometry: Sequence[Sequence[GeoLiteral]], levels: Sequence[str], settings: Settings | None,
             options: SolverOptions, plan: Plan, retry: int) -> Plan:
    """`plan`, or, if its path failed from both start guesses, the retries from `retry` on in the time
    the path level has left: the sequence level solved afresh from the pose solution, without its
    multipliers (AFRESH), then the same with a stiffer collision penalty (STIFF). Which sequence
    solution a path grows from is a matter of luck for a local solver (measured on
    `benchmarks/skeletons.py`, README). A path that is a wreck (`LevelResult.hopeless`) gets none."""
    settings = settings or Settings()
    for attempt in RETRIES[RETRIES.index(retry):]:
        path = plan.levels[-1] if plan.levels else None
        if path is None or path.level != "path" or path.feasible or path.timed_out or path.hopeless \
                or "pose" not in plan.multipliers:
            return plan
        left = options.max_seconds - path.seconds
        if left < MIN_SECONDS:  # undecided: the time ran out before the attempt could begin (06's six
            # actions in a search's 5 s first path bound; only the afresh sequence solution's path holds)
            plan.levels[-1] = replace(path, timed_out=True, status=path.status + NO_TIME_FOR_RETRY)
            plan.resume = PathResume(attempt, plan.solutions["pose"], plan.multipliers["pose"], frozenset(),
                                     path.seconds, max(path.max_eq, path.max_ineq))
            return plan
        plan = _retry(world, scene_path, domain_path, actions, geometry, levels, settings, options, plan, left,
                      attempt)
    return plan


def _retry(world: World, scene_path: str, domain_path: str, actions: Sequence[str],
           geometry: Sequence[Sequence[GeoLiteral]], levels: Sequence[str], settings: Settings,
           options: SolverOptions, plan: Plan, left: float, attempt: int) -> Plan:
    """The sequence level solved afresh from `plan`'s pose solution, with a stiffer collision penalty
    if `attempt` is STIFF, and the path from there in `left` seconds, after `plan`'s path failed: from
    the first start guess only (the paths that held from a retry on `benchmarks/skeletons.py` all
    held from it, and a search pays for every failed path)."""
    path = plan.levels[-1]
    pose = replace(plan, levels=plan.levels[:1], solutions={"pose": plan.solutions["pose"]}, multipliers={},
                   timings={"pose": plan.timings.get("pose", 0.0)}, resume=None)
    again = _optimize(world, scene_path, domain_path, actions, geometry, levels,
                      replace(settings, penalty=STIFF_PENALTY_WEIGHT) if attempt == STIFF else settings,
                      replace(options, max_seconds=left), pose, None, guesses=1)
    spent = sum(again.timings.get(level, 0.0) for level in ("sequence", "path"))
    how = RETRY_NAMES[attempt]
    if again.feasible:
        again.levels[-1] = replace(again.levels[-1], seconds=path.seconds + spent, iterations=path.iterations
                                   + again.levels[-1].iterations, status=again.levels[-1].status + f", from {how}")
        again.timings["path"] = path.seconds + spent
        again.timings["total"] = plan.timings.get("total", 0.0) + spent
        return again
    plan.levels[-1] = replace(path, seconds=path.seconds + spent, timed_out=again.levels[-1].timed_out,
                              status=path.status + f"; the same from {how}")
    plan.resume = None
    plan.timings["path"] = path.seconds + spent
    plan.timings["total"] = plan.timings.get("total", 0.0) + spent
    return plan


MIN_SECONDS = 0.5  # a path level's time left below which a further attempt is not begun
NO_TIME_FOR_RETRY = "; no time left to solve the sequence level again"
AFRESH, STIFF = 2, 3  # `PathResume.guess` past the two start guesses: both failed, and a retry goes on at
# once with the sequence level solved afresh or stiffer (06's retry otherwise spent 5 s failing them again)
RETRIES = (AFRESH, STIFF)
RETRY_NAMES = {AFRESH: "the sequence level solved afresh",
               STIFF: "the sequence level solved with a stiffer collision penalty"}


@dataclass(frozen=True)
class PathResume:
    """Where a path level ran out of time, for a retry with more time to continue instead of replaying
    the same iterates: the start guess it was on (0: tools as the sequence level grasped them, 1: held
    as at home; AFRESH: both failed, and x and the multipliers are the pose level's), its solution so
    far, multipliers and penalty, the collision pairs it watched, and how far that guess got: the
    seconds it ran in this attempt (a second guess may have had only what the first left) and its
    largest violation when the time ran out."""

    guess: int
    x: np.ndarray
    multipliers: Multipliers
    keep: frozenset
    seconds: float
    violation: float

    def __repr__(self) -> str:
        return f"PathResume(guess {self.guess}, {len(self.x)} variables, mu={self.multipliers.mu:g})"


def _built_up(world: World, scene_path: str, domain_path: str, actions: Sequence[str],
              geometry: Sequence[Sequence[GeoLiteral]], levels: Sequence[str], settings: Settings | None,
              options: SolverOptions | None, earlier: Plan | None, prefix: Plan | None, build_up: bool) -> Plan:
    plan = _optimize(world, scene_path, domain_path, actions, geometry, levels, settings, options, earlier, prefix)
    if not (build_up and prefix is None and len(actions) > 1 and plan.levels and not plan.levels[0].feasible):
        return plan
    spent = plan.timings.get("total", 0.0)
    chain = None
    for k in range(1, len(actions)):
        chain = _optimize(world, scene_path, domain_path, actions[:k], geometry[:k], levels[:1], settings, options,
                          None, chain)
        spent += chain.timings.get("total", 0.0)
        if not chain.feasible:
            return plan
    built = _optimize(world, scene_path, domain_path, actions, geometry, levels, settings, options, None, chain)
    if not built.levels[0].feasible:
        return plan
    built.levels[0] = replace(built.levels[0], seconds=built.levels[0].seconds + spent,
                              status=built.levels[0].status + ", built up action by action")
    built.timings["total"] = built.timings.get("total", 0.0) + spent
    return built


def _optimize(world: World, scene_path: str, domain_path: str, actions: Sequence[str],
              geometry: Sequence[Sequence[GeoLiteral]], levels: Sequence[str], settings: Settings | None,
              options: SolverOptions | None, earlier: Plan | None, prefix: Plan | None, guesses: int = 2) -> Plan:
    """The levels in turn, each from the one before (`optimize_skeleton`); the path level from its
    first `guesses` start guesses."""
    settings = settings or Settings()
    options = options or SolverOptions()
    entries: list[SkeletonEntry] = build_skeleton(geometry)
    names = [a.strip("()").split()[0] for a in actions]
    plan = Plan(scene_path, domain_path, tuple(actions),
                tuple((e.symbol, e.frames, e.start, e.end) for e in entries), settings=settings.as_dict())
    prev: tuple[Problem, np.ndarray] | None = None
    k = len(prefix.actions) if prefix is not None else 0
    if prefix is not None and 0 < k < len(actions) and tuple(actions[:k]) == prefix.actions \
            and levels[0] in prefix.solutions:
        grid, modes, layout = build_layout_for(world, build_skeleton(geometry[:k]), names[:k], levels[0], settings)
        prev = (_Variables(layout, modes, grid), prefix.solutions[levels[0]])
    start = time.perf_counter()
    for level in levels:
        t0 = time.perf_counter()
        done = earlier.levels[len(plan.levels)] if earlier is not None and len(earlier.levels) > len(plan.levels) \
            else None
        if done is not None and done.level == level and level in earlier.solutions and done.feasible:
            x = earlier.solutions[level]
            grid, modes, layout = build_layout_for(world, entries, names, level, settings)
            prev = (_Variables(layout, modes, grid), x)
            plan.levels.append(done)
            plan.solutions[level] = x
            if level in earlier.multipliers:
                plan.multipliers[level] = earlier.multipliers[level]
            plan.timings[level] = earlier.timings.get(level, 0.0)
            continue
        budget = partial(_remaining, options, t0 + options.max_seconds)  # the level's stages share its time
        # the sequence level has the pose level's constraint rows: it continues their multipliers and
        # penalty, and so starts where the pose level's constraints hold instead of trading them for costs
        warm = plan.multipliers.get("pose") if level == "sequence" else None
        if level == "path":
            problem, x, result, multipliers, guess, running = _solve_path(
                world, entries, names, settings, options, prev, budget, earlier.resume if earlier else None, guesses)
            if result.timed_out and multipliers is not None:
                plan.resume = PathResume(guess, x, multipliers, frozenset(problem.watched), running.seconds,
                                         max(running.max_eq, running.max_ineq))
        else:
            start_guess = None if prev is None else partial(transfer, *prev)
            problem, x, result, multipliers = _solve_level(world, entries, names, level, settings, options,
                                                           start_guess, budget, warm)
        plan.timings[level] = time.perf_counter() - t0
        if level == "path":  # its stages, start guesses and collision re-checks: the level's wall time
            result = replace(result, seconds=plan.timings[level])
        plan.levels.append(result)
        plan.solutions[level] = x
        if level != "path":
            plan.multipliers[level] = multipliers
        plan.trajectory = _with_events(trajectory_of(world, problem, x), entries, problem)
        prev = (problem, x)
        if not result.feasible:
            break
    plan.timings["total"] = time.perf_counter() - start
    return plan


def _solve_path(world: World, entries: list[SkeletonEntry], names: list[str], settings: Settings,
                options: SolverOptions, prev, budget, resume: PathResume | None, guesses: int = 2
                ) -> tuple[Problem, np.ndarray, LevelResult, Multipliers, int, LevelResult]:
    """The path level from the first start guess (`transfer`: tools as the coarser level `prev`
    grasped them) and, if that fails and `guesses` is 2, the second (tools held as the grasp holds
    them at home); `resume` continues an attempt that ran out of time, on its guess and rows. Returns the problem,
    solution, result and multipliers reported, the guess whose solve they come from, and that guess's
    own result (a second guess that ran out of time is reported with the first one's violations)."""
    starts = [None] if prev is None else \
        [partial(transfer, *prev), partial(transfer, *prev, held_as_at_home=True)][:guesses]
    k = 0 if resume is None else resume.guess
    resumed = {} if resume is None else {"warm": resume.multipliers, "keep": resume.keep, "x0": resume.x}
    problem, x, result, multipliers = _solve_level(world, entries, names, "path", settings, options, starts[k],
                                                   budget, **resumed)
    if k + 1 == len(starts) or result.feasible or result.timed_out or result.hopeless:
        return problem, x, result, multipliers, k, result
    problem2, x2, result2, multipliers2 = _solve_level(world, entries, names, "path", settings, options,
                                                       starts[k + 1], budget)
    iterations = result.iterations + result2.iterations
    if result2.feasible:
        return problem2, x2, replace(result2, status=result2.status + ", from the second start guess",
                                     iterations=iterations), multipliers2, k + 1, result2
    if result2.timed_out:  # the time ran out before the second guess was solved: undecided
        result = replace(result, timed_out=True, status=result.status + "; no time left for the second start guess")
        return problem2, x2, replace(result, iterations=iterations), multipliers2, k + 1, result2
    return problem, x, replace(result, iterations=iterations), multipliers, k, result


def _solve_level(world: World, entries: list[SkeletonEntry], names: list[str], level: str, settings: Settings,
                 options: SolverOptions, start_guess, budget, warm: Multipliers | None = None,
                 keep: frozenset = frozenset(), x0: np.ndarray | None = None
                 ) -> tuple[Problem, np.ndarray, LevelResult, Multipliers]:
    """One level from a start guess (and `warm`, an earlier level's multipliers of the same rows),
    collisions hard from the start at the path level (a penalty stage before them let the rising
    weight of the equality rows push a long tool deep into the table, a poor place to meet hard
    inequalities: README), then the collision re-check. `keep`: collision pairs watched besides those
    near the start guess; `x0`: where the solve starts instead of the start guess (a resumed attempt's
    solution, on the rows the start guess gives)."""
    problem = build_problem(world, entries, names, level, settings, x_init=start_guess, keep_pairs=keep)
    far = out_of_reach(world, problem) if level != "path" else []
    if far:  # decided without a solve: no configuration meets these keyframes
        x = problem.layout.x0
        return problem, x, LevelResult(level, False, "out of reach (no solve: the arms' reach bound)",
                                       problem.nlp.objective(x), far[0].amount, 0.0, 0, 0.0, budget().tolerance,
                                       problem.nlp.n, tuple(far[:5]), hopeless=True), None
    if x0 is None:
        swung = wound_up(problem, problem.layout.x0) if level == "path" else None
        x0 = problem.layout.x0 if swung is None else swung
    x, result, multipliers = _solve_sharp(problem, level, x0, budget, warm)
    retry = level != "path" and not (result.feasible or result.hopeless or result.timed_out)
    turned = _landings_turned(problem) if retry else None
    if turned is not None:
        x2, result2, multipliers2 = _solve_sharp(problem, level, turned, budget, warm)
        if result2.feasible:
            x, multipliers = x2, multipliers2
            result = replace(result2, status=result2.status + ", a landed piece turned half a turn")
        result = replace(result, seconds=result.seconds + result2.seconds,
                         iterations=result.iterations + result2.iterations)
    clear = result.feasible and bool(_violated(problem, striker_clearances(world, entries, problem.grid,
                                                                         problem.modes), x, budget().tolerance))
    if clear:  # the rows join only now: any change of the rows, even one that never binds, perturbs
        # the solve's rounding, and 06's six-action path holds from one sequence solution, not its neighbours
        seconds, iterations = result.seconds, result.iterations
        keep = keep | frozenset(problem.watched)
        problem = build_problem(world, entries, names, level, settings, x_init=x, keep_pairs=keep,
                                clear_strikers=True)
        x, result, multipliers = _solve_sharp(problem, level, x, budget, multipliers)
        result = replace(result, seconds=result.seconds + seconds, iterations=result.iterations + iterations)
    for _ in range(3):  # pairs pruned from the start guess may come close: watch them and continue
        missed = collisions_missed(world, problem, x, settings, level) if result.feasible else {}
        if not missed:
            break
        keep = keep | frozenset(missed) | frozenset(problem.watched)
        seconds, iterations = result.seconds, result.iterations
        problem = build_problem(world, entries, names, level, settings, x_init=x, keep_pairs=keep,
                                clear_strikers=clear)
        x, result, multipliers = _solve_sharp(problem, level, x, budget, multipliers, sharpened=True)
        result = replace(result, seconds=result.seconds + seconds, iterations=result.iterations + iterations)
    else:
        missed = collisions_missed(world, problem, x, settings, level) if result.feasible else {}
        # honest: a collision the NLP never saw makes the level infeasible
        result = _infeasible_by(result, [Violation("collision (unwatched)", pair, s, HARD_MARGIN)
                                         for pair, s in missed.items()])
    if hard_collisions(settings, level):  # a thrown tool through something, between slices (reported
        # whether or not the rows hold: a user reads all that is wrong with a failed path)
        chords = chords_in_collision(world, problem, x, options.tolerance)
        result = _infeasible_by(result, [Violation("collision across a switch (between slices)", pair, s, depth)
                                         for pair, (s, depth) in chords.items()])
    if result.feasible and not hard_collisions(settings, level):  # how deep a penalty left shapes inside others
        result = replace(result, overlap=penalty_overlap(problem, x))
    if result.feasible and level == "path":  # a blow the contact normal does not carry (a box struck near an edge)
        off = hits_off_normal(world, problem, x, options.tolerance)
        result = _infeasible_by(result, [Violation("hit off the contact normal", frames, s, max(amounts))
                                         for frames, s, *amounts in off])
    return problem, x, result, multipliers


def _landings_turned(problem: Problem) -> np.ndarray | None:
    """The start guess with every piece that lands (a stableOn right after its free flight) and is
    attached later turned half a turn about its vertical, from the landing on; None if there is none.
    An attach fixes the piece as it lies in the tool: a piece broken off a tool folded flush lands, in the
    start guess, pointing back along it, and no descent turns it round to extend the tool."""
    layout, modes = problem.layout, problem.modes
    base = layout.base
    x, turned = layout.x0.copy(), set()
    for frame in sorted({seg.frame for seg in modes.segments}):
        segs = [seg for seg in modes.segments if seg.frame == frame]
        landing = next((b for a, b in zip(segs, segs[1:]) if a.kind == "dynamic" and b.kind == "stableOn"), None)
        if landing is None or not any(seg.kind == "stable" and seg.start > landing.start  # attached, not grasped
                                      and robot_of(base, base.index[seg.parent]) is None for seg in segs):
            continue
        for s in range(landing.start, layout.grid.T):
            cols = layout.block_columns(frame, s)
            if cols is None or int(cols[0]) in turned:
                continue
            turned.add(int(cols[0]))
            jtype = layout.trees[layout.tree_of[s]].model.block(frame).type
            if jtype is JointType.transXYPhi:  # x, y, yaw
                x[cols[2]] = (x[cols[2]] + 2 * np.pi) % (2 * np.pi) - np.pi
            elif jtype is JointType.free:  # x, y, z, then (w, x, y, z) right-multiplied by a half turn about z
                w, qx, qy, qz = x[cols[3:]]
                x[cols[3:]] = (-qz, qy, -qx, w)
    return np.clip(x, layout.lb, layout.ub) if turned else None


def _infeasible_by(result: LevelResult, found: list[Violation]) -> LevelResult:
    """The result, infeasible, with the worst five of `found` among its violations, largest first, if a
    check after the solve found any: a solve that failed on its own still leads with its own worst row
    (a touch 4 cm short, not the chord that grazes the table by a millimetre on the way there)."""
    if not found:
        return result
    by_amount = attrgetter("amount")
    worst = heapq.nlargest(5, found, key=by_amount)
    merged = sorted(worst + list(result.violations), key=by_amount, reverse=True)
    return replace(result, feasible=False, violations=tuple(merged))


def _solve_sharp(problem: Problem, level: str, x0: np.ndarray, budget, warm, sharpened: bool = False):
    """`solve_nlp`, and at the path level, where plans are checked against contact normals, once more
    from a feasible solution with the hits' core boxes sharpened (`_hit_direction`) and the energy
    rows (`ImpulseEnergy`) that x0 violates joined: from the start they slow the solve down (04's
    hit, its stick at rest in the start guess: 99 iterations and a collision re-solve to a path four
    times as costly), while the first solution's swing mostly meets them already. An energy row x0
    meets (a tool drawn back by `wound_up`) holds from the start: left out, it lets the solve slow the
    swing down, and the warm re-solve, its penalty already stiff, cannot speed it up again (06: the
    box's blow 0.5 m/s short, the re-solve stuck 4 cm off after 8 steps). `sharpened`: x0 already
    solves the sharpened rows (a re-solve after the collision re-check), so solve them once."""
    hits = [t for t in problem.terms if isinstance(t, Impulse)] if level == "path" else []
    energy = [] if sharpened else _violated(problem, [t for t in problem.terms if isinstance(t, ImpulseEnergy)],
                                             x0, budget().tolerance)
    sharp_rounding = min(SHARP_ROUNDING, 0.1 * budget().tolerance)  # its error in u stays below the tolerance
    for term in hits if sharpened else ():
        term.rounding = sharp_rounding
    _scaled(problem, energy, 0.0)
    x, result, multipliers = solve_nlp(problem.nlp, level, x0, budget(), warm=warm)
    _scaled(problem, energy, 1.0)
    if not hits or sharpened or not result.feasible:
        return x, result, multipliers
    for term in hits:
        term.rounding = sharp_rounding
    problem.nlp.forget()
    x, sharp, multipliers = solve_nlp(problem.nlp, level, x, budget(), warm=multipliers)
    return x, replace(sharp, seconds=sharp.seconds + result.seconds, iterations=sharp.iterations + result.iterations), \
        multipliers


def _violated(problem: Problem, terms: list, x: np.ndarray, tolerance: float) -> list:
    """The inequality terms among `terms` (the problem's, or built on its layout) that x violates by
    more than `tolerance`."""
    if not terms:
        return []
    pk = PathKinematics(problem.layout, x)
    return [t for t in terms if np.max(t.evaluate(pk)[0], initial=0.0) > tolerance * t.scale]


def _scaled(problem: Problem, terms: list, scale: float) -> None:
    """Set the terms' scale (0: rows that hold trivially) and drop the NLP's cached evaluation."""
    for term in terms:
        term.scale = scale
    if terms:
        problem.nlp.forget()


def _remaining(options: SolverOptions, deadline: float) -> SolverOptions:
    return replace(options, max_seconds=max(deadline - time.perf_counter(), 0.05))


def _with_events(traj: Trajectory, entries: list[SkeletonEntry], problem: Problem) -> Trajectory:
    from ..lang.vocabulary import GeoKind

    events = tuple(Event(e.symbol, e.frames, problem.grid.slice_of(e.start) + 1, e.action) for e in entries
                   if e.kind is GeoKind.KEYFRAME and problem.grid.slice_of(e.start) >= 0)
    traj.events = events
    return traj


def level_row(result: LevelResult) -> str:
    verdict = "feasible" if result.feasible else "INFEASIBLE"
    overlap = f"  shapes overlap {100 * result.overlap:.1f} cm (a penalty here)" if result.overlap > 0 else ""
    return (f"{result.level:<9} {verdict:<10} cost {result.cost:10.4g}  eq {result.max_eq:8.2e}  "
            f"ineq {result.max_ineq:8.2e}  {result.iterations:4d} it  {result.seconds:6.2f} s{overlap}")
