"""The tool-creation scenes (scenes/creation, scenes/obstacles, scenes/tool_use_pieces) and the scene
format they use: attachable regions, mating labels, pieces that start attached.

Each scene loads, round-trips, starts with the facts its pieces imply, lists its intended plan, keeps
its ball out of reach (of the grippers and of the pieces the header says cannot reach it, by a reach
bound of Baxter's arms) and starts without penetrations."""

from __future__ import annotations

import functools
import itertools
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from conftest import DOMAINS, SCENES

from lgp_cli.cli import main
from lgp_cli.errors import LangError
from lgp_cli.kin.distance import DistanceQuery
from lgp_cli.kin.fk import forward
from lgp_cli.kin.pairs import robot_of
from lgp_cli.kin.reach import ReachBound, reach_bound
from lgp_cli.kin.world import World
from lgp_cli.lang.domain import load_domain
from lgp_cli.lang.graph import format_graph, graphs_equal
from lgp_cli.lang.parse import parse_graph, read_graph
from lgp_cli.lang.scene import load_scene
from lgp_cli.lang.urdf import expand_robot
from lgp_cli.logic.problem import make_problem
from lgp_cli.logic.scene_facts import scene_facts

SUITES = ("creation", "obstacles", "tool_use_pieces")
NEW_SCENES = sorted(p for suite in SUITES for p in (SCENES / suite).glob("*.g"))
USE, CREATE = "tool_use.g", "tool_creation.g"

HOOK_L = ("(grasp baxterL stick) (attach stickEnd tipBase baxterL) (push stickTip redBall table1) "
          "(grasp baxterR redBall)")
# scene -> (domains, intended plan)
INTENDED: dict[str, list[tuple[tuple[str, ...], str]]] = {
    "creation/hook-left.g": [((CREATE,), HOOK_L)],
    "creation/hook-right.g": [((CREATE,), "(grasp baxterR stick) (attach stickEnd tipBase baxterR) "
                                          "(push stickTip redBall table1) (grasp baxterL redBall)")],
    "creation/hook-side-by-side.g": [((CREATE,), HOOK_L)],
    "creation/hook-in-line.g": [((CREATE,), HOOK_L)],
    "creation/hook-rotated.g": [((CREATE,), HOOK_L)],
    "creation/hook-long-tip.g": [((CREATE,), HOOK_L)],
    "creation/hook-long-shaft.g": [((CREATE,), HOOK_L)],
    "creation/two-sticks.g": [((CREATE,), "(grasp baxterL shaftA) (attach endA baseB baxterL) "
                                          "(push shaftB redBall table1) (grasp baxterR redBall)")],
    "obstacles/behind-wall.g": [((CREATE,), HOOK_L)],
    "obstacles/narrow-slot.g": [((CREATE,), HOOK_L)],
    "obstacles/under-block.g": [((CREATE,), HOOK_L)],
    "obstacles/tall-block.g": [((CREATE,), "(grasp baxterL stick) (attach stickEnd tipBase baxterL) "
                                           "(hit stickTip redBall) (place3 redBall table1) (grasp baxterR redBall)")],
    "obstacles/awkward-tip-near-end.g": [((CREATE,), "(grasp baxterL handle) (break nearCap tipBase baxterL) "
                                                     "(place3 tipBase table1) (attach stickEnd tipBase baxterL) "
                                                     "(push stickTip redBall table1) (grasp baxterR redBall)")],
    "obstacles/awkward-folded-sticks.g": [((CREATE,), "(grasp baxterL shaftA) (break endA baseB baxterL) "
                                                      "(place3 baseB table1) (attach endA baseB baxterL) "
                                                      "(push shaftB redBall table1) (grasp baxterR redBall)")],
    "tool_use_pieces/problem-01.g": [((USE, CREATE), "(grasp baxterR stick) (push stickTip redBall table1) "
                                                     "(grasp baxterL redBall)")],
    "tool_use_pieces/problem-03.g": [((USE, CREATE), "(grasp baxterR shaftA) (push shaftB redBall table1) "
                                                     "(grasp baxterL redBall)")],
    "tool_use_pieces/problem-04.g": [((USE, CREATE), "(grasp baxterR shaftA) (push shaftB redBall table1) "
                                                     "(grasp baxterL redBall)"),
                                     ((USE, CREATE), "(grasp baxterR shaftA) (slideAlong shaftB redBall wall1 table1) "
                                                     "(grasp baxterL redBall)")],
}
PLANS = [(scene, domain, plan) for scene, cases in INTENDED.items() for domains, plan in cases for domain in domains]

HOOK = {"(attachable stickEnd)", "(attachable tipBase)", "(mates stickEnd tipBase)", "(mates tipBase stickEnd)",
        "(partOf stick stickEnd)", "(partOf tipBase stickTip)", "(pusher stickTip)", "(on stickTip table1)"}
PRE_ATTACHED_HOOK = {"(attached stickEnd tipBase)", "(attached tipBase stickEnd)", "(partOf stickEnd tipBase)",
                     "(partOf tipBase stickEnd)"}
IN_LINE = {"(attached endA baseB)", "(attached baseB endA)", "(partOf endA baseB)", "(partOf baseB endA)",
           "(mates endA baseB)", "(mates baseB endA)", "(on shaftB table1)", "(on baseB table1)"}
# scene -> (facts the start state holds, facts it must not hold); every hook scene starts with HOOK
FACTS: dict[str, tuple[set[str], set[str]]] = {
    "creation/two-sticks.g": ({"(mates endA baseB)", "(mates baseB endA)", "(attachable endB)", "(on endB table1)"},
                              {"(mates endA endB)", "(mates endB endA)", "(mates baseB endB)",
                               "(attached endA baseB)"}),
    "obstacles/awkward-tip-near-end.g": ({"(attached nearCap tipBase)", "(attached tipBase nearCap)",
                                          "(partOf nearCap tipBase)", "(mates nearCap tipBase)",
                                          "(mates stickEnd tipBase)", "(partOf handle stickEnd)",
                                          "(on stickTip table1)"},
                                         {"(mates nearCap stickEnd)", "(object shaft)", "(attached stickEnd tipBase)"}),
    "obstacles/awkward-folded-sticks.g": (IN_LINE, {"(on shaftB shaftA)", "(on baseB endA)"}),
    "tool_use_pieces/problem-01.g": (HOOK | PRE_ATTACHED_HOOK, {"(on tipBase stickEnd)"}),
    "tool_use_pieces/problem-03.g": (IN_LINE | {"(pusher shaftA)", "(pusher shaftB)"}, set()),
    "tool_use_pieces/problem-04.g": (IN_LINE | {"(pusher shaftA)", "(pusher shaftB)"}, set()),
}


def rel(path: Path) -> str:
    return str(path.relative_to(SCENES))


@functools.cache
def world_of(path: Path) -> World:
    return World(load_scene(path))


@functools.cache
def problem_of(path: Path, domain: str):
    return make_problem(world_of(path).scene, load_domain(DOMAINS / domain))


def start_facts(path: Path, domain: str = CREATE) -> set[str]:
    problem = problem_of(path, domain)
    return set(problem.logic.facts_text(problem.start))


def run(*args: object):
    return CliRunner().invoke(main, [str(a) for a in args])


# -- the suites ---------------------------------------------------------------------------------------
def test_the_suites_have_their_scenes():
    names = {rel(p) for p in NEW_SCENES}
    assert names == set(INTENDED), "every new scene has an intended plan here, and every plan a scene"
    assert sum(s.startswith("creation/") for s in names) >= 7 and sum(s.startswith("obstacles/") for s in names) >= 5


@pytest.mark.parametrize("path", NEW_SCENES, ids=rel)
def test_every_scene_loads_without_warnings_and_passes_check(path: Path):
    assert load_scene(path).warnings == []
    result = run("check", path, DOMAINS / CREATE)
    assert result.exit_code == 0, result.output
    assert "redBall" in result.output


@pytest.mark.parametrize("path", NEW_SCENES, ids=rel)
def test_every_scene_round_trips(path: Path):
    graph = read_graph(path, expanders={"robot": expand_robot})
    assert graphs_equal(graph, parse_graph(format_graph(graph), path=str(path)))


@pytest.mark.parametrize("path", NEW_SCENES, ids=rel)
def test_every_scene_has_a_header_saying_what_it_tests_and_a_good_plan(path: Path):
    header = path.read_text().split("\nbody", 1)[0]
    assert "Goal: (held redBall)" in header and "A good plan:" in header


@pytest.mark.parametrize("path", NEW_SCENES, ids=rel)
def test_start_facts(path: Path):
    facts = start_facts(path)
    hook = {"stick", "tipBase"} <= set(world_of(path).scene.frames)  # the .8 m hook's two pieces
    present, absent = FACTS.get(rel(path), (HOOK if hook else set(), set()))
    assert (HOOK if hook else set()) <= facts
    assert present <= facts, present - facts
    assert not absent & facts, absent & facts
    if "attached=" not in path.read_text():
        assert not any(f.startswith("(attached") for f in facts)


@pytest.mark.parametrize(("scene", "domain", "plan"), PLANS, ids=[f"{s}-{d}-{i}" for i, (s, d, _) in enumerate(PLANS)])
def test_the_intended_plan_is_a_skeleton(scene: str, domain: str, plan: str):
    """Each decision applies in turn and only the last reaches the goal: the plan is in `lgp skeletons`."""
    problem = problem_of(SCENES / scene, domain)
    logic, state = problem.logic, problem.start
    steps = [f"({step.strip('() ')})" for step in plan.split(") (")]
    for k, step in enumerate(steps, start=1):
        options = logic.successors(state)
        found = [s for s in options if str(s.decision) == step]
        assert found, f"step {k} {step} does not apply; applicable: {[str(s.decision) for s in options]}"
        assert found[0].quit == (k == len(steps)), f"step {k} {step}: goal reached {found[0].quit}"
        state = found[0].state


def test_lgp_skeletons_lists_the_two_sticks_plan():
    scene = SCENES / "creation" / "two-sticks.g"
    result = run("skeletons", scene, DOMAINS / CREATE, "--depth", "4")
    assert result.exit_code == 0, result.output
    assert INTENDED["creation/two-sticks.g"][0][1] in result.output.splitlines()


def test_attach_and_break_emit_their_geometry():
    problem = problem_of(SCENES / "obstacles" / "awkward-tip-near-end.g", CREATE)
    logic, state = problem.logic, problem.start
    geometry = {}
    for step in INTENDED["obstacles/awkward-tip-near-end.g"][0][1].split(") (")[:4]:
        succ = next(s for s in logic.successors(state) if str(s.decision) == f"({step.strip('() ')})")
        geometry[succ.decision.rule] = [str(g) for g in succ.geometry]
        state = succ.state
    assert geometry["break"] == ["(dynamic tipBase)"]
    assert geometry["attach"] == ["(touch stickEnd tipBase)", "(overlap stickEnd tipBase)", "(stable stickEnd tipBase)"]
    facts = set(logic.facts_text(state))
    assert {"(attached stickEnd tipBase)", "(holds baxterL stickTip)"} <= facts
    assert "(attached nearCap tipBase)" not in facts


def test_break_leaves_the_grasped_piece_in_hand():
    """Holding the shaft, only the tip can come off; holding the tip, only the shaft can."""
    problem = problem_of(SCENES / "tool_use_pieces" / "problem-01.g", CREATE)
    logic = problem.logic

    def breaks_after(grasp: str) -> set[str]:
        state = next(s for s in logic.successors(problem.start) if str(s.decision) == grasp).state
        return {str(s.decision) for s in logic.successors(state) if s.decision.rule == "break"}

    assert breaks_after("(grasp baxterR stick)") == {"(break stickEnd tipBase baxterR)"}
    assert breaks_after("(grasp baxterR stickTip)") == {"(break tipBase stickEnd baxterR)"}


def test_tool_use_scenes_keep_their_facts():
    for path in sorted((SCENES / "tool_use").glob("*.g")):
        scene = load_scene(path)
        tags = {t for f in scene.frames.values() for t in f.logical}
        assert {f[0] for f in scene_facts(scene)} <= tags | {"partOf", "on"}, path
    facts = start_facts(SCENES / "tool_use" / "problem-01.g", USE)
    assert facts == {"(gripper baxterR)", "(gripper baxterL)", "(table table1)", "(object redBall)",
                     "(object stick)", "(object stickTip)", "(pusher stickTip)", "(on redBall table1)",
                     "(on stick table1)", "(on stickTip table1)", "(partOf stick stickTip)", "(partOf stickTip stick)"}


# -- geometry: reach and the start configuration --------------------------------------------------
BALL_RADIUS = 0.02


def arm_bounds(world: World) -> dict[str, ReachBound]:
    """Per gripper, the planner's own reach bound (`kin.reach`)."""
    return {g: reach_bound(world.model, world.home, g) for g in ("baxterL", "baxterR")}


def corners(world: World, frame: str) -> np.ndarray:
    half = 0.5 * np.asarray(world.scene.frames[frame].shape.size[:3])
    c = np.array(list(itertools.product(*[(-x, x) for x in half])))
    return c @ world.home.rotation(frame)[0].T + world.home.position(frame)[0]


def spread(world: World, a: list[str], b: list[str]) -> float:
    """The largest distance [m] between a point of shapes `a` and a point of shapes `b`."""
    pa = np.concatenate([corners(world, f) for f in a])
    pb = np.concatenate([corners(world, f) for f in b])
    return float(np.max(np.linalg.norm(pa[:, None] - pb[None], axis=-1)))


def test_the_reach_bound_holds_for_random_arm_configurations():
    world = world_of(SCENES / "creation" / "two-sticks.g")
    bounds, model = arm_bounds(world), world.model
    lo, hi = model.limits[:, 0], model.limits[:, 1]
    q = np.random.default_rng(0).uniform(lo, hi, size=(2000, model.n_vars))
    kin = forward(model, q)
    for gripper, bound in bounds.items():
        gaps = [bound.gap(p) for p in kin.position(gripper)]  # lower bounds on a distance of 0
        assert max(gaps) <= 1e-9 and max(gaps) > -0.1  # a bound, and a tight one
        # Baxter's shoulder: s1 circles s0's vertical axis 6.9 cm out; the rolls e0, w0, w2 keep the
        # segments s1-e1, e1-w1 and w1-gripper at fixed lengths
        p = {n: world.home.position(f"{'left' if gripper == 'baxterL' else 'right'}_{n}")[0]
             for n in ("upper_shoulder", "lower_shoulder", "lower_elbow", "lower_forearm")}
        ends = [p["lower_shoulder"], p["lower_elbow"], p["lower_forearm"], world.home.position(gripper)[0]]
        segments = sum(np.linalg.norm(b - a) for a, b in zip(ends, ends[1:]))
        assert bound.radius == pytest.approx(np.linalg.norm(p["lower_shoulder"][:2] - p["upper_shoulder"][:2]))
        assert bound.length == pytest.approx(segments)


PIECES = {"stick": ["stick", "stickEnd"], "tip": ["tipBase", "stickTip"], "A": ["shaftA", "endA"],
          "B": ["baseB", "shaftB", "endB"]}
FOLDED = ["shaftA", "endA", "baseB", "shaftB"]
# scene -> [(what cannot touch the ball: grasped shapes, shapes that would touch it)]
OUT_OF_REACH: dict[str, list[tuple[list[str], list[str]]]] = {
    "creation/two-sticks.g": [(PIECES["A"], PIECES["A"]), (PIECES["B"], PIECES["B"])],
    "obstacles/awkward-folded-sticks.g": [(FOLDED, FOLDED)],
    "obstacles/awkward-tip-near-end.g": [(["handle"], ["stickTip"])],
}


@pytest.mark.parametrize("path", NEW_SCENES, ids=rel)
def test_the_ball_is_out_of_reach_of_the_grippers_and_of_short_pieces(path: Path):
    world = world_of(path)
    ball = world.home.position("redBall")[0]
    gaps = [b.gap(ball) for b in arm_bounds(world).values()]
    assert min(gaps) > 0.15, gaps  # the gripper point would need to come within ~3.5 cm
    cases = OUT_OF_REACH.get(rel(path), [])
    if "tipBase" in world.scene.frames and "attached=" not in path.read_text():
        cases = [*cases, (PIECES["tip"], PIECES["tip"])]  # the tip alone does not reach
    for grasped, touching in cases:
        assert spread(world, grasped, touching) + BALL_RADIUS + 0.03 < min(gaps), (grasped, touching, gaps)
    if rel(path) == "creation/two-sticks.g":  # joined end to end, they are long enough (with room to spare)
        assert 0.8 > min(gaps) + 0.25


@pytest.mark.parametrize("path", NEW_SCENES, ids=rel)
def test_every_scene_starts_without_penetration_and_attached_regions_touch(path: Path):
    world = world_of(path)
    model, home = world.model, world.home

    def distance(a, b) -> float:
        query = DistanceQuery(a.geometry, b.geometry)
        pa, pb = (home.position(s.frame)[0] for s in (a, b))
        return float(query(home.rotation(a.frame)[0], pa, home.rotation(b.frame)[0], pb).distance)

    for a, b in itertools.combinations(world.shapes, 2):
        robot_a, robot_b = robot_of(model, a.index), robot_of(model, b.index)
        if (robot_a and robot_b) or model.rigid_root(a.frame) == model.rigid_root(b.frame):
            continue
        if {a.frame, b.frame} == {"table1", "pedestal_collision0"}:  # the shared setup's pedestal
            continue
        assert distance(a, b) > -1e-6, (a.frame, b.frame)
    for att in world.scene.attachments:
        assert abs(distance(world.shape(att.first), world.shape(att.second))) < 1e-6, att


# -- the scene format ---------------------------------------------------------------------------------
BASE = """
body table1 { type=ssBox size=[2 3 .04 .02] contact, logical={ table } }
body a { }
shape aShaft (a) { type=ssBox size=[.3 .025 .04 .01] contact, logical={ object } }
shape aEnd (a) { rel=<T t(.17 0 0)> type=ssBox size=[.04 .025 .04 .01] contact, mate=M, logical={ attachable } }
joint (table1 a) { from=<T t(0 0 .04)> type=rigid }
body b { }
shape bBase (b) { rel=<T t(-.17 0 0)> type=ssBox size=[.04 .025 .04 .01] contact, mate=M, logical={ attachable } }
shape bShaft (b) { type=ssBox size=[.3 .025 .04 .01] contact, logical={ object, pusher } }
shape bEnd (b) { rel=<T t(.17 0 0)> type=ssBox size=[.04 .025 .04 .01] contact, logical={ attachable } }
body c { type=ssBox size=[.04 .025 .04 .01] contact, logical={ object, attachable } }
joint (table1 c) { from=<T t(1 0 .04)> type=rigid }
"""


def scene_text(tmp_path: Path, joint: str) -> Path:
    path = tmp_path / "pieces.g"
    path.write_text(BASE + joint + "\n")
    return path


def test_mating_labels_decide_which_regions_may_join(tmp_path: Path):
    scene = load_scene(scene_text(tmp_path, "joint (table1 b) { from=<T t(.5 0 .04)> type=rigid }"))
    assert scene.frames["aEnd"].mate == "M" and scene.frames["bEnd"].mate is None
    mates = {f for f in scene_facts(scene) if f[0] == "mates"}
    assert mates == {("mates", "aEnd", "bBase"), ("mates", "bBase", "aEnd"),  # same label
                     ("mates", "bEnd", "c"), ("mates", "c", "bEnd")}  # both unlabelled; never within one piece


def test_pieces_declared_attached_start_attached_and_rest_where_their_parent_rests(tmp_path: Path):
    path = scene_text(tmp_path, "joint (a b) { from=<T t(.38 0 0)> type=JT_rigid attached=[aEnd bBase] }")
    scene = load_scene(path)
    assert [(x.first, x.second, x.joint) for x in scene.attachments] == [("aEnd", "bBase", "b")]
    facts = set(scene_facts(scene))
    assert {("attached", "aEnd", "bBase"), ("attached", "bBase", "aEnd"), ("partOf", "aEnd", "bBase"),
            ("partOf", "bBase", "aEnd"), ("on", "bShaft", "table1"), ("on", "aShaft", "table1")} <= facts
    assert not {f for f in facts if f[0] == "on" and f[2] != "table1"}
    again = parse_graph(format_graph(read_graph(path)), path=str(path))
    assert graphs_equal(read_graph(path), again)


@pytest.mark.parametrize(("joint", "message"), [
    ("joint (a b) { from=<T t(.38 0 0)> type=hingeZ attached=[aEnd bBase] }", "needs a rigid joint"),
    ("joint (a b) { from=<T t(.38 0 0)> type=rigid attached=[aShaft bBase] }", "must be a shape tagged attachable"),
    ("joint (a b) { from=<T t(.38 0 0)> type=rigid attached=[bBase aEnd] }", "not on the joint's child piece"),
    ("joint (a b) { from=<T t(.38 0 0)> type=rigid attached=[c bBase] }", "not on the joint's parent piece"),
    ("joint (a b) { from=<T t(.38 0 0)> type=rigid attached=[aEnd bBse] }", "did you mean 'bBase'"),
    ("joint (a b) { from=<T t(.38 0 0)> type=rigid attached=aEnd }", "names the two touching regions"),
])
def test_bad_attachments_are_reported_with_their_place(tmp_path: Path, joint: str, message: str):
    with pytest.raises(LangError, match=message) as err:
        load_scene(scene_text(tmp_path, joint))
    assert err.value.pos is not None and err.value.pos.line == BASE.count("\n") + 1


def test_a_mate_label_on_a_region_that_cannot_attach_is_a_warning(tmp_path: Path):
    path = tmp_path / "s.g"
    path.write_text("body a { type=ssBox size=[.1 .1 .1 .01] mate=M, logical={ object } }\n")
    assert any("not tagged attachable" in w for w in load_scene(path).warnings)
