"""The tree search: symbolic expansion, bounds, infeasibility learning, outputs."""

from __future__ import annotations

import json
from collections import deque
from dataclasses import replace
from pathlib import Path

import numpy as np
from click.testing import CliRunner
from conftest import DOMAINS, SCENES

from lgp_cli.cli import main
from lgp_cli.kin.world import World
from lgp_cli.lang.domain import load_domain
from lgp_cli.lang.scene import load_scene
from lgp_cli.logic.problem import make_problem
from lgp_cli.optim.build import Settings
from lgp_cli.optim.result import LevelResult
from lgp_cli.search.mbts import Search, SearchOptions
from lgp_cli.search.tree import Node


def test_an_out_of_reach_goal_is_exhausted_with_a_report(tmp_path: Path):
    """Problem 01 at depth 1: both direct grasps of the ball are out of reach, so the search ends,
    exhausted, with exit 3, the reasons, and tree.json recording both attempts."""
    out = tmp_path / "s01"
    result = CliRunner().invoke(main, ["solve", str(SCENES / "tool_use" / "problem-01.g"), str(DOMAINS / "tool_use.g"),
                                       "--max-depth", "1", "--quiet", "-o", str(out)])
    assert result.exit_code == 3, result.output
    assert "deepest feasible prefixes" in result.output and "most frequent reasons" in result.output
    tree = json.loads((out / "tree.json").read_text())
    tried = [n for n in tree["nodes"] if n["decision"] and n["bounds"]]
    assert {n["decision"] for n in tried} >= {"(grasp baxterL redBall)", "(grasp baxterR redBall)"}
    assert all(n["infeasible"] and not n["bounds"]["pose"]["feasible"] for n in tried)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["solutions"] == [] and summary["stats"]["exhausted"]


def search_with_an_unreachable_grasp(gripper: str, depth: int) -> Search:
    """Problem 01 with the root expanded and `(grasp GRIPPER redBall)` found infeasible and learned."""
    scene = load_scene(SCENES / "tool_use" / "problem-01.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    search = Search(problem.logic, problem.start, World(scene), "p01", "tool_use",
                    SearchOptions(max_depth=depth, time_limit=60, settings=Settings(collisions="off")))
    search._expand_node(search.root)
    grasp_ball = next(c for c in search.root.children if c.decision == f"(grasp {gripper} redBall)")
    plan = search._bound(grasp_ball, ("pose",))
    assert not plan.feasible  # out of reach
    search._label_infeasible(grasp_ball, plan.levels[-1])
    assert grasp_ball.infeasible
    return search


def test_an_infeasible_decision_is_learned_and_pruned_elsewhere():
    search = search_with_an_unreachable_grasp("baxterR", depth=2)
    assert search.stats.learned == 1
    # below another first decision that does not move the ball, the same grasp is not offered again
    stick = next(c for c in search.root.children if c.decision == "(grasp baxterL stick)")
    search._expand_node(stick)
    assert "(grasp baxterR redBall)" not in {c.decision for c in stick.children}
    assert "(grasp baxterR stickTip)" not in {c.decision for c in stick.children}  # the hook is held


def test_a_failure_of_a_rule_that_reads_no_learned_facts_stays_in_its_subtree():
    """tool_use.g's push has no (INFEASIBLE push ...)! precondition and no block marker: its failure
    must not rule out the same push after the stick changed hands."""
    scene = load_scene(SCENES / "tool_use" / "problem-01.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    creation = make_problem(scene, load_domain(DOMAINS / "tool_creation.g")).logic
    assert creation.learns("push") and not problem.logic.learns("push")  # attach and break end it
    search = Search(problem.logic, problem.start, World(scene), "p01", "tool_use", SearchOptions(max_depth=3))
    push = "(push stickTip redBall table1)"
    failed_push = _walk(search, "(grasp baxterR stick)", push)
    other_push = _walk(search, "(grasp baxterR stick)", "(handover baxterR stick baxterL)", push)
    search._label_infeasible(failed_push, _failed("pose"))
    assert failed_push.infeasible and not other_push.infeasible
    assert search.stats.learned == 0


def test_a_landing_that_fails_is_ruled_out_below_the_same_blow_but_not_after_another_launch():
    """place3 learns: its pose failure after the stick's blow holds while the ball slides from that blow
    (whatever the stick does meanwhile), and a throw, which launches the ball anew, ends it."""
    scene = load_scene(SCENES / "tool_use" / "problem-05.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    assert problem.logic.learns("place3") and problem.logic.learns("place")
    search = Search(problem.logic, problem.start, World(scene), "p05", "tool_use", SearchOptions(max_depth=4))
    land = "(place3 blueBall bucket)"
    blow = ("(grasp baxterR stick)", "(hitSlide stick blueBall table1)")
    land_after_hit = _walk(search, *blow, land)
    land_after_handover = _walk(search, *blow, "(handover baxterR stick baxterL)")
    land_after_throw = _walk(search, "(grasp baxterL blueBall)", "(throw baxterL blueBall)", land)
    search._label_infeasible(land_after_hit, _failed("pose"))
    assert search.stats.learned == 1 and not land_after_throw.infeasible
    search._expand_node(land_after_handover)
    assert land not in {c.decision for c in land_after_handover.children}
    assert "(place baxterL stick table1)" in {c.decision for c in land_after_handover.children}


def _failed(level: str, *violations) -> LevelResult:
    return LevelResult(level, False, "constraints remain violated", 0.0, 0.1, 0.0, 10, 0.1, 1e-3,
                       violations=tuple(violations))


def _failed_path(node: Node, *violations):
    """A plan of node's skeleton whose sequence level holds and whose path level failed."""
    from lgp_cli.optim.result import Plan

    ok = LevelResult("sequence", True, "converged", 1.0, 0.0, 0.0, 10, 0.1, 1e-3)
    return Plan("p05", "tool_use", node.skeleton(), (), levels=[ok, _failed("path", *violations)])


def test_a_failed_path_counts_against_skeletons_that_do_the_same_to_the_object_its_worst_violation_names():
    """A ball struck straight at the bucket failed with the ball's flight worst: the same blow and
    landing with the stick handed to the other arm first waits behind the throw; a failure that
    names only the stick says nothing of the other skeletons' ball. (Both candidates have four
    actions: of candidates with as much against them, the shorter goes first.)"""
    from lgp_cli.optim.result import Violation

    scene = load_scene(SCENES / "tool_use" / "problem-05.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    search = Search(problem.logic, problem.start, World(scene), "p05", "tool_use", SearchOptions(max_depth=4))
    blow, land = ("(grasp baxterR stick)", "(hit stick blueBall)"), "(place3 blueBall bucket)"
    struck = _walk(search, *blow, land)
    handed_then_struck = _walk(search, blow[0], "(handover baxterR stick baxterL)", blow[1], land)
    throw = _walk(search, "(grasp baxterR blueBall)", "(handover baxterR blueBall baxterL)",
                  "(throw baxterL blueBall)", land)
    levels = ("pose", "sequence", "path")
    search._path = [(1.0, handed_then_struck), (2.0, throw)]
    search._apply(struck, levels, _failed_path(struck, Violation("no jump", ("stick",), 9, 0.1)))
    assert search._pop_path() == (handed_then_struck, levels)
    search._path = [(1.0, handed_then_struck), (2.0, throw)]
    search._apply(struck, levels, _failed_path(struck, Violation("no jump", ("blueBall",), 9, 0.1)))
    assert search._pop_path() == (throw, levels)


def _golden_search(tmp_path: Path, problem: str, accepted: set[tuple[str, ...]]) -> None:
    """Within a generous bound (not a timing test), a skeleton of the accepted set, path-feasible and
    accepted by `lgp verify`, with every node tried in tree.json."""
    out = tmp_path / problem
    result = CliRunner().invoke(main, ["solve", str(SCENES / "tool_use" / f"{problem}.g"), str(DOMAINS / "tool_use.g"),
                                       "--max-depth", "3", "--time-limit", "600", "--quiet", "-o", str(out)])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    (first,) = summary["solutions"]
    assert tuple(first["skeleton"]) in accepted, first["skeleton"]
    checked = CliRunner().invoke(main, ["verify", str(out / first["folder"] / "plan.json")])
    assert checked.exit_code == 0, checked.output
    tree = json.loads((out / "tree.json").read_text())
    assert len(tree["nodes"]) == summary["stats"]["nodes"]
    # goal skeletons' pose bounds come first: the solution's prefixes hold by implication
    solution_prefixes = {tuple(first["skeleton"][:k]) for k in range(1, len(first["skeleton"]))}
    by_id = {n["id"]: n for n in tree["nodes"]}

    def skeleton(n):
        return () if n["parent"] is None else skeleton(by_id[n["parent"]]) + (n["decision"],)

    implied = {skeleton(n) for n in tree["nodes"]
               if n["bounds"].get("pose", {}).get("status", "").startswith("implied by goal node")}
    assert solution_prefixes <= implied | {skeleton(n) for n in tree["nodes"] if n["bounds"].get("pose")}
    assert implied


def test_problem_05_search_finds_a_verified_plan_into_the_bucket(tmp_path: Path):
    accepted = {  # throw it, or hit it there with the stick (reference section 6, our action names)
        (f"(grasp {g} blueBall)", f"(throw {g} blueBall)", "(place3 blueBall bucket)") for g in ("baxterL", "baxterR")
    } | {
        (f"(grasp {g} stick)", f"({hit} stick blueBall{table})", "(place3 blueBall bucket)")
        for g in ("baxterL", "baxterR") for hit, table in (("hit", ""), ("hitSlide", " table1"))
    }
    _golden_search(tmp_path, "problem-05", accepted)


def test_problem_01_search_brings_the_ball_in_with_the_hook(tmp_path: Path):
    accepted = {  # the hook's tip or shaft moves the ball into the left gripper's reach
        ("(grasp baxterR stick)", f"({action} {tool} redBall{table})", "(grasp baxterL redBall)")
        for tool in ("stick", "stickTip") for action, table in (("push", " table1"), ("hitSlide", " table1"),
                                                                ("hit", ""))
    }
    _golden_search(tmp_path, "problem-01", accepted)


def test_learned_infeasibility_is_forgotten_below_a_decision_that_moves_the_object():
    search = search_with_an_unreachable_grasp("baxterL", depth=3)
    stick = next(c for c in search.root.children if c.decision == "(grasp baxterR stick)")
    search._expand_node(stick)
    assert "(grasp baxterL redBall)" not in {c.decision for c in stick.children}  # the ball has not moved
    push = next(c for c in stick.children if c.decision == "(push stickTip redBall table1)")
    search._expand_node(push)
    assert "(grasp baxterL redBall)" in {c.decision for c in push.children}  # pushed: worth trying again


def test_a_path_bound_out_of_time_is_undecided_and_tried_again_longer():
    """With a tiny first path budget the throw's path bound runs out of time: it is not ruled out but
    queued again with three times as long, until it is solved."""
    scene = load_scene(SCENES / "tool_use" / "problem-05.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    search = Search(problem.logic, problem.start, World(scene), str(SCENES / "tool_use" / "problem-05.g"),
                    str(DOMAINS / "tool_use.g"), SearchOptions(max_depth=3, time_limit=600, path_budget=0.2))
    result = search.run()
    assert result.solutions and result.stats.retried >= 1
    (solution,) = result.solutions
    assert solution.plan.levels[-1].feasible and not solution.node.infeasible


def _walk(search: Search, *decisions: str) -> Node:
    """The node the decisions lead to from the root, expanding the nodes on the way."""
    node = search.root
    for decision in decisions:
        search._expand_node(node)
        node = next(c for c in node.children if c.decision == decision)
    return node


def _p05_hits_and_throw() -> tuple[Search, Node, Node, Node]:
    """A search on problem 05 and three of its goal nodes: the stick's hit with either arm, the throw."""
    scene = load_scene(SCENES / "tool_use" / "problem-05.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    search = Search(problem.logic, problem.start, World(scene), "p05", "tool_use", SearchOptions(max_depth=3))
    land = "(place3 blueBall bucket)"
    return (search, _walk(search, "(grasp baxterR stick)", "(hit stick blueBall)", land),
            _walk(search, "(grasp baxterL stick)", "(hit stick blueBall)", land),
            _walk(search, "(grasp baxterL blueBall)", "(throw baxterL blueBall)", land))


def test_path_candidates_of_rules_whose_paths_failed_wait_behind_rules_not_yet_tried():
    """A failed path bound of a hit into flight sends the other hits of the same rules behind the
    throw, though they bound cheaper at the sequence level; among equals the cheaper goes first."""
    from lgp_cli.optim.result import Plan

    search, hit_right, hit_left, throw = _p05_hits_and_throw()
    search._path = [(3.0, throw), (2.0, hit_left), (1.0, hit_right)]
    levels = ("pose", "sequence", "path")
    assert search._pop_path() == (hit_right, levels)
    ok = LevelResult("sequence", True, "converged", 1.0, 0.0, 0.0, 10, 0.1, 1e-3)
    failed = LevelResult("path", False, "constraints remain violated", 9.0, 0.2, 0.0, 100, 5.0, 1e-3)
    search._apply(hit_right, levels, Plan("p05", "tool_use", hit_right.skeleton(), (), levels=[ok, failed]))
    assert hit_right.infeasible
    assert search._pop_path() == (throw, levels)
    assert search._pop_path() == (hit_left, levels)


def test_a_path_the_robot_itself_failed_counts_against_its_rules_with_that_arm_only():
    """The right arm's hit failed with its elbow into the torso worst: that counts against the hit
    done with the right arm, not with the left, which goes before the throw by its cheaper sequence
    bound. A failure that names no robot frame (the ball's flight) counts against the rules whatever
    the arm: the left arm's ball hit waits after the right arm's failed."""
    from lgp_cli.optim.result import Violation

    search, hit_right, hit_left, throw = _p05_hits_and_throw()
    ball_hit_right, ball_hit_left = (_walk(search, f"(grasp {arm} blueBall)", "(hitSlide blueBall stick table1)",
                                           f"(place {arm} blueBall bucket)") for arm in ("baxterR", "baxterL"))
    levels = ("pose", "sequence", "path")
    elbow = Violation("collision", ("torso_collision0", "right_upper_elbow_collision0"), 9, 0.015)
    search._apply(hit_right, levels, _failed_path(hit_right, elbow))
    assert search._evidence(hit_left) == 0 and search._evidence(throw) == 0
    search._path = [(3.0, throw), (2.0, hit_left)]
    assert search._pop_path() == (hit_left, levels)
    search._apply(ball_hit_right, levels, _failed_path(ball_hit_right, Violation("flight", ("blueBall",), 12, 0.3)))
    assert search._evidence(ball_hit_left) == 1 and search._evidence(throw) == 0


def test_a_failure_an_object_is_blamed_for_counts_against_the_same_rules_on_it_whatever_else_they_name():
    """A thrown stick that slides into the ball wrecked its path with its own flight worst: a stick
    thrown by the same arm to slide into the tip piece instead waits too (the same rules on the stick),
    one grasped by sliding first does not; when the failure names the robot (the gripper is not inside
    the stick) the other skeleton's rules on the stick are not blamed."""
    from lgp_cli.optim.result import Violation

    scene = load_scene(SCENES / "creation" / "hook-in-line.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_creation.g"))
    throw = ("(grasp baxterR stick)", "(throw baxterR stick)")
    levels = ("pose", "sequence", "path")
    for worst, blamed in ((("flight", ("stick",), 19, 211.0), 1), (("inside", ("baxterR", "stick"), 9, 0.05), 0)):
        search = Search(problem.logic, problem.start, World(scene), "hook-in-line", "tool_creation",
                        SearchOptions(max_depth=4))
        into_ball = _walk(search, *throw, "(hitSlideAndSit stick redBall table1)", "(grasp baxterR redBall)")
        into_tip = _walk(search, *throw, "(hitSlideAndSit stick tipBase table1)")
        slid_first = _walk(search, "(graspSlide baxterR stick table1)", "(throw baxterR stick)",
                           "(hitSlideAndSit stick tipBase table1)")
        search._apply(into_ball, levels, _failed_path(into_ball, Violation(*worst)))
        assert search._evidence(into_tip) == blamed and search._evidence(slid_first) == 0


def test_evidence_against_a_waiting_path_candidate_ages_with_the_path_bounds_applied_meanwhile():
    """The left arm's hit waits behind the throw after the right arm's hit failed (one failure of its
    rules), until PATH_AGING path bounds of other patterns were applied since it was queued: then it
    comes first again by its cheaper sequence bound, though the throw was queued anew meanwhile."""
    from lgp_cli.optim.result import Violation
    from lgp_cli.search.mbts import PATH_AGING

    search, hit_right, hit_left, throw = _p05_hits_and_throw()
    levels = ("pose", "sequence", "path")
    search._apply(hit_right, levels, _failed_path(hit_right, Violation("flight", ("blueBall",), 12, 0.3)))
    search._queue_path(1.0, hit_left)
    others = [_walk(search, f"(grasp {arm} blueBall)", "(hitSlide blueBall stick table1)",
                    f"(place {arm} blueBall bucket)") for arm in ("baxterR", "baxterL")]
    others.append(_walk(search, "(graspSlide baxterR stick table1)", "(hit stick blueBall)",
                        "(place3 blueBall bucket)"))
    assert len(others) >= PATH_AGING
    for other in others[:PATH_AGING]:
        search._queue_path(3.0, throw)
        assert search._pop_path() == (throw, levels)
        search._apply(other, levels, _failed_path(other))
    search._queue_path(3.0, throw)
    assert search._pop_path() == (hit_left, levels)


def test_a_path_that_ran_out_of_time_counts_against_itself_and_not_against_its_rules():
    """A hit's path bound that ran out of its first limit waits behind the throw and behind the other
    hit of the same rules (not yet tried), though it bounds cheapest: a time-out says nothing of the
    rules, unlike a failure (`test_path_candidates_of_rules_whose_paths_failed_wait...`). Its retry
    gets the attempt that ran out as `earlier`, to resume it."""
    from lgp_cli.optim.result import Plan
    from lgp_cli.optim.solve import PathResume

    search, hit_right, hit_left, throw = _p05_hits_and_throw()
    search._path = [(3.0, throw), (2.0, hit_left), (1.0, hit_right)]
    levels = ("pose", "sequence", "path")
    assert search._pop_path() == (hit_right, levels)
    ok = LevelResult("sequence", True, "converged", 1.0, 0.0, 0.0, 10, 0.1, 1e-3)
    late = LevelResult("path", False, "time limit", 9.0, 0.2, 0.0, 100, 5.0, 1e-3, timed_out=True)
    where = PathResume(0, np.zeros(3), None, frozenset(), seconds=5.0, violation=0.2)
    stopped = Plan("p05", "tool_use", hit_right.skeleton(), (), levels=[ok, late], resume=where)
    search._apply(hit_right, levels, stopped)
    assert not hit_right.infeasible and search.stats.retried == 1
    assert search._earlier(hit_right, levels) is stopped  # the retry resumes it
    assert [search._pop_path() for _ in range(3)] == [(hit_left, levels), (throw, levels), (hit_right, levels)]


def test_a_path_that_ran_out_of_time_nearly_feasible_or_barely_tried_is_tried_again_first():
    """A time-out with every violation within CLOSE_CALL tolerances was converging, and one whose second
    start guess ran less than BARELY_TRIED of the limit (the first failed in the rest) was barely tried:
    neither is evidence against the candidate, whose retry (three times as long, resuming) comes before
    the untried ones; one that ran out far from feasible after a fair trial waits behind them. The
    violation that counts is the running guess's (`PathResume.violation`), not the failed first one's
    the level reports. A time-out without a `resume` is one of the path from the sequence level solved
    afresh, after both start guesses failed: its violations are the failed guesses', no evidence."""
    from lgp_cli.optim.result import Plan
    from lgp_cli.optim.solve import PathResume
    from lgp_cli.search.mbts import BARELY_TRIED, CLOSE_CALL

    levels = ("pose", "sequence", "path")
    ok = LevelResult("sequence", True, "converged", 1.0, 0.0, 0.0, 10, 0.1, 1e-3)
    close, far = 0.5 * CLOSE_CALL * 1e-3, 2 * CLOSE_CALL * 1e-3
    limit = SearchOptions().path_budget
    barely, fair = 0.5 * BARELY_TRIED * limit, 1.5 * BARELY_TRIED * limit
    cases = [(close, None, True), (far, None, True), (far, PathResume(1, np.zeros(3), None, frozenset(), fair, close),
                                                       True),
             (far, PathResume(1, np.zeros(3), None, frozenset(), barely, far), True),
             (close, PathResume(1, np.zeros(3), None, frozenset(), fair, far), False)]
    for amount, resume, first in cases:
        search, hit_right, hit_left, throw = _p05_hits_and_throw()
        search._path = [(3.0, throw), (2.0, hit_left), (1.0, hit_right)]
        assert search._pop_path() == (hit_right, levels)
        late = LevelResult("path", False, "time limit", 9.0, amount, 0.0, 100, 5.0, 1e-3, timed_out=True)
        search._apply(hit_right, levels, Plan("p05", "tool_use", hit_right.skeleton(), (), levels=[ok, late],
                                              resume=resume))
        assert search._solver_for(hit_right, levels).max_seconds == 3 * search.options.path_budget
        assert (search._pop_path() == (hit_right, levels)) is first, (amount, resume)


class Pending:
    """A bound in flight that never finishes (`Search._submit` with a fake pool)."""

    def done(self) -> bool:
        return False


class Pool:
    def submit(self, *args):
        return Pending()


def test_a_path_bound_waits_while_a_sequence_bound_that_may_rank_cheaper_is_computed():
    """Two workers, one path candidate and another goal's sequence bound in flight: the free slots take
    other bounds, not the path; once the sequence bound is in, the path candidate goes."""
    from dataclasses import replace

    search, hit_right, hit_left, throw = _p05_hits_and_throw()
    search.options = replace(search.options, workers=2)

    search._path = [(1.0, hit_right)]
    inflight = deque([(throw, ("pose", "sequence"), Pending())])
    paths: list = []
    search._submit(Pool(), inflight, paths)
    assert not paths and len(inflight) == 4 and all(levels[-1] != "path" for _, levels, _ in inflight)
    assert search._path == [(1.0, hit_right)]  # still queued
    search._busy = {throw.id}
    inflight = deque([(throw, ("pose",), Pending())])
    search._submit(Pool(), inflight, paths)
    assert [(node, levels[-1]) for node, levels, _ in paths] == [(hit_right, "path")]


def test_a_retry_with_nothing_against_it_takes_turns_with_the_cheaper_fresh_candidates():
    """The right arm's hit ran out of time in retries that say nothing against it; a cheaper hit
    arrives meanwhile. The retry goes first (the last candidate popped was fresh), then the fresh
    one, then the retry again: cheaper candidates that keep arriving cannot hold a retry back for ever."""
    from lgp_cli.optim.result import Plan

    search, hit_right, hit_left, throw = _p05_hits_and_throw()
    levels = ("pose", "sequence", "path")
    ok = LevelResult("sequence", True, "converged", 1.0, 0.0, 0.0, 10, 0.1, 1e-3)
    late = LevelResult("path", False, "time limit", 9.0, 0.2, 0.0, 100, 5.0, 1e-3, timed_out=True)
    search._path = [(1.0, hit_right)]
    assert search._pop_path() == (hit_right, levels)
    search._apply(hit_right, levels, Plan("p05", "tool_use", hit_right.skeleton(), (), levels=[ok, late]))
    assert search._evidence(hit_right) == 0
    hit_left.results["sequence"] = ok
    search._queue_path(0.5, hit_left)
    assert search._pop_path() == (hit_right, levels)
    search._queue_path(1.0, hit_right)  # out of time once more
    assert search._pop_path() == (hit_left, levels)
    assert search._pop_path() == (hit_right, levels)


def test_of_path_candidates_with_nothing_against_them_the_shorter_skeleton_goes_first():
    """hook-left: the hook joined and pushing with the arm that joined it bounds dearer at the
    sequence level than the same with the hook handed to the other arm first (its velocity cost
    splits the motion over one keyframe more). The four actions go first, and a retry of the five
    does not take its turn before them; the retry of the four does."""
    from lgp_cli.optim.result import Plan

    scene = load_scene(SCENES / "creation" / "hook-left.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_creation.g"))
    search = Search(problem.logic, problem.start, World(scene), "hook-left", "tool_creation",
                    SearchOptions(max_depth=5))
    push, ball = "(push stickTip redBall table1)", "(grasp baxterR redBall)"
    joined = _walk(search, "(grasp baxterL stick)", "(attach stickEnd tipBase baxterL)", push, ball)
    handed = _walk(search, "(grasp baxterR stick)", "(attach stickEnd tipBase baxterR)",
                   "(handover baxterR stick baxterL)", push, ball)
    levels = ("pose", "sequence", "path")
    ok = LevelResult("sequence", True, "converged", 1.0, 0.0, 0.0, 10, 0.1, 1e-3)
    late = LevelResult("path", False, "time limit", 9.0, 0.2, 0.0, 100, 5.0, 1e-3, timed_out=True)
    for node in (joined, handed):
        node.results["sequence"] = ok
    search._path = [(4.2, handed), (10.4, joined)]
    assert search._pop_path() == (joined, levels)
    assert search._pop_path() == (handed, levels)
    search._apply(handed, levels, Plan("hook-left", "tool_creation", handed.skeleton(), (), levels=[ok, late]))
    assert search._evidence(handed) == 0
    search._queue_path(10.4, joined)
    assert search._pop_path() == (joined, levels)  # fresh and shorter: before the five actions' retry
    search._apply(joined, levels, Plan("hook-left", "tool_creation", joined.skeleton(), (), levels=[ok, late]))
    assert search._pop_path() == (joined, levels)  # a retry's turn: the shorter retry
    assert search._pop_path() == (handed, levels)


def test_a_failure_counts_against_an_objects_chain_only_where_one_of_its_decisions_acts():
    """hook-in-line: the joined hook's hitSlide failed with the hook's joint into the table, just
    after the attach. That says nothing of the attach, the only decision on the joint: the push after
    the same attach has nothing against it. The attach's own touch failing there counts against it."""
    from lgp_cli.optim.result import Plan, Trajectory, Violation

    scene = load_scene(SCENES / "creation" / "hook-in-line.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_creation.g"))
    joined = ("(grasp baxterL stick)", "(attach stickEnd tipBase baxterL)")
    levels = ("pose", "sequence", "path")
    T = 41  # 10 slices per action, and the start configuration
    trajectory = Trajectory(np.linspace(0.0, 4.0, T), (), np.zeros((T, 0)), {}, keyframes=(10, 20, 30, 40))
    for worst, against in ((("collision between slices", ("table1", "stickEnd"), 20, 0.037), 0),
                           (("touch", ("stickEnd", "tipBase"), 19, 0.02), 1)):
        search = Search(problem.logic, problem.start, World(scene), "hook-in-line", "tool_creation",
                        SearchOptions(max_depth=4))
        hit = _walk(search, *joined, "(hitSlide stickTip redBall table1)", "(grasp baxterR redBall)")
        push = _walk(search, *joined, "(push stickTip redBall table1)", "(grasp baxterR redBall)")
        failed = _failed_path(hit, Violation(*worst))
        search._apply(hit, levels, Plan(failed.scene, failed.domain, failed.actions, (), levels=failed.levels,
                                        trajectory=trajectory))
        assert search._evidence(push) == against, worst


def test_path_bounds_take_all_the_workers_while_a_candidate_with_nothing_against_it_waits():
    """Two workers: with two path candidates and no evidence against either, both take a path bound;
    with one, or two of which one has failed paths of its rules against it, one does, and the other
    worker explores."""
    from lgp_cli.search.mbts import _pattern

    search, hit_right, hit_left, throw = _p05_hits_and_throw()
    search.options = replace(search.options, workers=2)
    for waiting, against, slots in (((throw, hit_right), 0, 2), ((throw,), 0, 1), ((throw, hit_right), 2, 1)):
        search._busy.clear()
        search._failures.clear()
        search._failures[_pattern(hit_right)] = against
        search._path = [(float(k), node) for k, node in enumerate(waiting)]
        inflight, paths = deque(), []
        search._submit(Pool(), inflight, paths)
        assert len(paths) == slots, (len(waiting), against)
        assert paths[0][0] is throw


def test_path_candidates_with_evidence_against_them_wait_for_pose_bounds_the_more_the_more_evidence():
    """The throw's path ran out of its short first limit once, far from feasible; the hits' rules have
    failed three times.
    The throw comes first of the two, after PATIENCE pose bounds; the hit after nine times as many
    since the throw's ended, or when no pose bound is left."""
    from lgp_cli.search.mbts import PATIENCE, _pattern

    scene = load_scene(SCENES / "tool_use" / "problem-05.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    search = Search(problem.logic, problem.start, World(scene), "p05", "tool_use", SearchOptions(max_depth=3))
    for _ in range(3):
        queued, search._expand = search._expand, []
        for *_, node in queued:
            if node.depth < 3:
                search._expand_node(node)
    goals = {n.skeleton(): n for n in search._pose}
    throw = goals[("(grasp baxterL blueBall)", "(throw baxterL blueBall)", "(place3 blueBall bucket)")]
    hit = goals[("(grasp baxterL stick)", "(hit stick blueBall)", "(place3 blueBall bucket)")]
    search._path = [(3.0, throw), (1.0, hit)]
    search._attempts[throw.id] = search._far[throw.id] = 1  # out of time, far from feasible
    search._failures[_pattern(hit)] = 3
    levels = ("pose", "sequence", "path")
    assert search._next_task()[1] == ("pose",)
    search._poses_since_path = PATIENCE
    assert search._next_task() == (throw, levels)
    search._apply(throw, levels, _failed_path(throw))  # the count starts anew
    assert search._poses_since_path == 0
    search._poses_since_path = 9 * PATIENCE - 1
    assert search._next_task()[1] == ("pose",)
    search._pose.clear()
    assert search._next_task() == (hit, levels)


def test_an_ordered_search_with_two_workers_applies_the_same_bounds_in_the_same_order():
    """`ordered` (`--deterministic`): two runs with two worker processes compute the same bounds with
    the same verdicts in the same order, up to the first solution."""
    scene_path, domain_path = SCENES / "tool_use" / "problem-05.g", DOMAINS / "tool_use.g"
    scene = load_scene(scene_path)
    problem = make_problem(scene, load_domain(domain_path))
    orders = []
    for _ in range(2):
        search = Search(problem.logic, problem.start, World(scene), str(scene_path), str(domain_path),
                        SearchOptions(max_depth=3, time_limit=600, workers=2, ordered=True))
        result = search.run()
        assert result.solutions
        applied = sorted((n.known_after[lv], n.id, lv, r.feasible) for n in result.root.subtree()
                         for lv, r in n.results.items() if not r.status.startswith("implied"))
        orders.append([(node, level, ok) for _, node, level, ok in applied])
    assert orders[0] == orders[1] and len(orders[0]) > 10


def test_search_bounds_hold_to_ten_times_the_tolerance_as_lgp_solve_configures_the_solver():
    """`lgp solve` floors the keyframe levels' tolerance at the default (for a tighter --tolerance);
    the search's pose and sequence bounds are solved to it and hold up to ten times the tolerance,
    and the path level keeps the tolerance itself."""
    from lgp_cli.optim.nlp import SolverOptions

    scene = load_scene(SCENES / "tool_use" / "problem-05.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    for tolerance, floor in ((1e-3, 1e-3), (1e-5, 1e-3)):
        solver = SolverOptions.as_lgp_solve(tolerance)
        search = Search(problem.logic, problem.start, World(scene), "p05", "tool_use",
                        SearchOptions(max_depth=3, solver=solver))
        pose = search._solver_for(search.root, ("pose",))
        path = search._solver_for(search.root, ("pose", "sequence", "path"))
        assert pose.bound_tolerance == floor and pose.bound_accept == 10 * tolerance
        assert path.tolerance == tolerance


def test_a_skeleton_that_returns_to_a_logic_state_it_met_ranks_two_steps_deeper():
    """On 06, placing the box where it lay (or handing it back) returns to a logic state met before on
    the path: such goals wait for their pose bounds behind the loop-free goals one action longer, and
    symbolic expansion takes the nodes in the same order. On 01 a push, which leaves the logic state
    as it was, is no loop."""
    scene = load_scene(SCENES / "tool_use" / "problem-06.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    search = Search(problem.logic, problem.start, World(scene), "p06", "tool_use", SearchOptions(max_depth=5))
    order = []
    while search._expand:
        order.append(search.rank(search._expand[0][-1]))
        search._expand_some(busy=False)
    assert order == sorted(order)

    def expanded(*decisions: str) -> Node:
        return next(n for n in search.root.subtree() if n.skeleton() == decisions)

    placed_back = expanded("(grasp baxterR box)", "(place baxterR box table1)")
    handed_back = expanded("(grasp baxterR box)", "(handover baxterR box baxterL)", "(handover baxterL box baxterR)")
    handed_on = expanded("(grasp baxterR box)", "(handover baxterR box baxterL)")
    assert (placed_back.revisits, handed_back.revisits, handed_on.revisits) == (1, 1, 0)
    goals = search._pose
    assert [search.rank(g) for g in goals] == sorted(search.rank(g) for g in goals)
    loopy_four = [i for i, g in enumerate(goals) if g.depth == 4 and g.revisits and not g.launches]
    straight_five = [i for i, g in enumerate(goals) if g.depth == 5 and not g.revisits and not g.launches]
    assert loopy_four and straight_five and max(straight_five) < min(loopy_four)
    scene = load_scene(SCENES / "tool_use" / "problem-01.g")  # a push changes no fact: no loop
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    search = Search(problem.logic, problem.start, World(scene), "p01", "tool_use", SearchOptions())
    assert _walk(search, "(grasp baxterR stick)", "(push stickTip redBall table1)").revisits == 0


def test_a_moving_object_caught_and_thrown_again_is_no_loop():
    """On 06 the ball struck into a slide, caught and thrown on towards the bucket is in motion twice
    with the box in the same hand: the logic states match, but the ball does not lie where it lay (it
    moves, and the logic says nowhere where). So the plan ranks by its six actions, not as a loop,
    and placing the box where it lay still is one."""
    scene = load_scene(SCENES / "tool_use" / "problem-06.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    search = Search(problem.logic, problem.start, World(scene), "p06", "tool_use", SearchOptions())
    caught = ("(grasp baxterR box)", "(handover baxterR box baxterL)", "(hitSlide box blueBall table1)",
              "(grasp baxterR blueBall)", "(throw baxterR blueBall)")
    node = _walk(search, *caught)
    assert node.state.untagged() == node.parent.parent.state.untagged()  # as after the blow
    plan = _walk(search, *caught, "(place3 blueBall bucket)")
    assert (node.revisits, plan.revisits) == (0, 0) and search.rank(plan) == (6, plan.id)
    assert _walk(search, "(grasp baxterR box)", "(place baxterR box table1)").revisits == 1


def test_a_tool_thrown_or_a_piece_struck_ranks_two_steps_deeper_but_the_goals_own_object_does_not():
    """awkward-folded-sticks: throwing a stick, or striking the piece broken off it, sets an object the
    goal does not name moving, and ranks the node two steps deeper, so that the six-action plan that
    breaks, lands and attaches the piece comes before such goals of five; the landing, the attach and
    the push add nothing. 05's ball thrown into the bucket and 06's ball struck are the goal's own."""
    scene = load_scene(SCENES / "obstacles" / "awkward-folded-sticks.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_creation.g"))
    search = Search(problem.logic, problem.start, World(scene), "afs", "tool_creation", SearchOptions())
    thrown = _walk(search, "(grasp baxterR shaftA)", "(throw baxterR shaftA)", "(hitSlideAndSit shaftA redBall table1)")
    struck = _walk(search, "(grasp baxterR shaftA)", "(break endA baseB baxterR)", "(hit shaftA baseB)",
                   "(hitSlideAndSit baseB redBall table1)", "(grasp baxterL redBall)")
    plan = _walk(search, "(grasp baxterL shaftA)", "(break endA baseB baxterL)", "(place3 baseB table1)",
                 "(attach endA baseB baxterL)", "(push shaftB redBall table1)", "(grasp baxterR redBall)")
    assert (thrown.launches, struck.launches, plan.launches) == (1, 1, 0)
    assert search.rank(thrown) == (thrown.depth + 2, thrown.id) and search.rank(plan) == (6, plan.id)
    assert struck.terminal and plan.terminal and struck.depth == 5 and search.rank(plan) < search.rank(struck)
    assert _p05_hits_and_throw()[3].launches == 0  # the ball thrown into the bucket
    scene = load_scene(SCENES / "tool_use" / "problem-06.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    search = Search(problem.logic, problem.start, World(scene), "p06", "tool_use", SearchOptions())
    assert _walk(search, "(grasp baxterR box)", "(hitSlide box blueBall table1)").launches == 0


def test_a_goal_whose_decisions_on_the_goals_objects_failed_elsewhere_waits_until_one_of_them_holds():
    """06: the ball struck from rest straight at the bucket fails at the pose level after the box is
    grasped; the same two decisions on the ball after the box is grasped by its side wait
    (GOAL_CHAIN_RANK per failure) behind a goal of the same depth made later, until a goal with those
    decisions on the ball holds at the pose level."""
    from lgp_cli.optim.result import Plan
    from lgp_cli.search.mbts import GOAL_CHAIN_RANK

    scene = load_scene(SCENES / "tool_use" / "problem-06.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    search = Search(problem.logic, problem.start, World(scene), "p06", "tool_use", SearchOptions(max_depth=4))
    land = "(place3 blueBall bucket)"
    failed = _walk(search, "(grasp baxterL box)", "(hit box blueBall)", land)
    waits = _walk(search, "(graspSlide baxterL box table1)", "(hit box blueBall)", land)
    other = _walk(search, "(graspSlide baxterL box table1)", "(hitSlide box blueBall table1)",
                  "(grasp baxterR blueBall)")
    held = _walk(search, "(grasp baxterR box)", "(handover baxterR box baxterL)", "(hit box blueBall)", land)
    assert waits.goal_chain == failed.goal_chain == ("(hit box blueBall)", land) != other.goal_chain
    assert search.rank(waits) < search.rank(other)
    pose = ("pose",)

    def bound(node: Node, feasible: bool) -> None:
        result = LevelResult("pose", feasible, "", 1.0, 0.0 if feasible else 0.05, 0.0, 10, 0.1, 1e-3)
        search._apply(node, pose, Plan("p06", "tool_use", node.skeleton(), (), levels=[result]))

    bound(failed, False)
    search._pose = [waits, other]
    assert search._chain_evidence(waits) == 1 and search._next_pose() == (other, pose)
    assert search.rank(held)[0] == search.rank(waits)[0] + 1 < search.rank(waits)[0] + GOAL_CHAIN_RANK
    bound(held, True)
    search._pose = [waits, other]
    assert search._chain_evidence(waits) == 0 and search._next_pose() == (waits, pose)


def test_symbolic_expansion_pauses_while_bounds_are_computed_and_enough_goals_wait(monkeypatch):
    """While bounds are in flight and POSE_BACKLOG goals wait for pose bounds, the search process does
    not expand further (it would take a core from the workers for goals that wait behind these); with
    nothing in flight it expands, so that the search cannot stall."""
    from lgp_cli.search import mbts

    monkeypatch.setattr(mbts, "POSE_BACKLOG", 5)
    scene = load_scene(SCENES / "tool_use" / "problem-05.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    search = Search(problem.logic, problem.start, World(scene), "p05", "tool_use", SearchOptions(max_depth=3))
    while len(search._pose) < 5:
        assert search._expand_some(busy=True)
    expanded, nodes = search.stats.expanded, search.stats.nodes
    assert not search._expand_some(busy=True)
    assert (search.stats.expanded, search.stats.nodes) == (expanded, nodes)
    assert search._expand_some(busy=False) and search.stats.expanded == expanded + mbts.EXPANSIONS_PER_ROUND


def test_a_wreck_counts_twice_against_its_rules_and_a_pattern_that_keeps_running_out_of_time_waits():
    """A path that is a wreck says more against its rules than one that merely failed: the other hit of
    the wrecked rules waits behind the ball-hit of rules that failed once. One time-out of a pattern
    says little (`..._counts_against_itself_and_not_against_its_rules`), a second one counts: an
    untried hit of those rules then waits behind the throw."""
    from lgp_cli.optim.result import Plan
    from lgp_cli.search.mbts import _pattern

    search, hit_right, hit_left, throw = _p05_hits_and_throw()
    ball_hit_right, ball_hit_left = (_walk(search, f"(grasp {arm} blueBall)", "(hitSlide blueBall stick table1)",
                                           f"(place {arm} blueBall bucket)") for arm in ("baxterR", "baxterL"))
    levels = ("pose", "sequence", "path")
    ok = LevelResult("sequence", True, "converged", 1.0, 0.0, 0.0, 10, 0.1, 1e-3)
    failed = LevelResult("path", False, "constraints remain violated", 9.0, 0.2, 0.0, 100, 5.0, 1e-3)
    wreck = LevelResult("path", False, "a wreck", 90.0, 20.0, 0.0, 10, 1.0, 1e-3, hopeless=True)
    for candidate, result in ((ball_hit_right, failed), (hit_right, wreck)):
        search._apply(candidate, levels, Plan("p05", "tool_use", candidate.skeleton(), (), levels=[ok, result]))
    search._path = [(1.0, hit_left), (2.0, ball_hit_left), (3.0, throw)]
    assert [search._pop_path()[0] for _ in range(3)] == [throw, ball_hit_left, hit_left]

    search, hit_right, hit_left, throw = _p05_hits_and_throw()
    late = LevelResult("path", False, "time limit", 9.0, 0.2, 0.0, 100, 5.0, 1e-3, timed_out=True)
    search._apply(hit_right, levels, Plan("p05", "tool_use", hit_right.skeleton(), (), levels=[ok, late]))
    assert search._timeouts[_pattern(hit_right)] == 1
    search._path = [(1.0, hit_left), (3.0, throw)]
    assert search._pop_path()[0] == hit_left  # one time-out of its rules
    search._timeouts[_pattern(hit_left)] += 1  # as if hit_left's own had run out too
    search._path = [(1.0, hit_left), (3.0, throw)]
    assert search._pop_path()[0] == throw


def test_a_pose_feasible_goal_with_evidence_against_its_path_gets_no_sequence_bound_of_its_own():
    """After the right arm's hit failed on the path, the left arm's hit (same rules) goes straight to
    the path queue, behind the throw that has its sequence bound, though it bounds cheaper at the
    pose level; its path task continues from its pose plan and counts the sequence level it solves.
    The throw, with nothing against it, gets its sequence bound first."""
    from lgp_cli.optim.result import Plan

    search, hit_right, hit_left, throw = _p05_hits_and_throw()
    levels = ("pose", "sequence", "path")
    search._apply(hit_right, levels, _failed_path(hit_right))
    pose = LevelResult("pose", True, "converged", 0.5, 0.0, 0.0, 10, 0.1, 1e-3)
    for node, cost in ((hit_left, 0.5), (throw, 2.0)):
        search._apply(node, ("pose",), Plan("p05", "tool_use", node.skeleton(), (),
                                            levels=[replace(pose, cost=cost)]))
    assert [entry[-1] for entry in search._seq] == [throw] and search._path == [(0.5, hit_left)]
    assert search._next_task() == (throw, ("pose", "sequence"))
    search._apply(throw, ("pose", "sequence"), Plan("p05", "tool_use", throw.skeleton(), (),
                                                    levels=[replace(pose, cost=2.0), replace(pose, level="sequence",
                                                                                             cost=3.0)]))
    search._poses_since_path = 100  # patience spent
    assert search._pop_path() == (throw, levels)
    assert search._pop_path() == (hit_left, levels)
    assert search._earlier(hit_left, levels).levels[0].level == "pose"
    computed = search.stats.computed["sequence"]
    search._apply(hit_left, levels, _failed_path(hit_left))
    assert search.stats.computed["sequence"] == computed + 1 and search.stats.infeasible["path"] == 2


def test_a_goal_with_a_grasp_no_later_decision_uses_is_dominated_and_not_bounded():
    """On 05, grasping the stick and then throwing the ball does what the throw alone does: the goal is
    ruled out as dominated when it is made and never waits for a bound; placing the stick afterwards
    names it, and so does pushing with a piece attached to the grasped one (awkward-folded-sticks:
    shaftA held, shaftB pushes, joined through endA and baseB)."""
    search = _p05_hits_and_throw()[0]
    idle = _walk(search, "(grasp baxterL blueBall)", "(grasp baxterR stick)", "(throw baxterL blueBall)",
                 "(place3 blueBall bucket)")
    assert idle.terminal and idle.infeasible and idle not in search._pose
    assert idle.why == "dominated: no later decision names what (grasp baxterR stick) holds"
    placed = _walk(search, "(grasp baxterL blueBall)", "(grasp baxterR stick)", "(place baxterR stick table1)",
                   "(throw baxterL blueBall)", "(place3 blueBall bucket)")
    assert placed.terminal and not placed.infeasible and search._idle_hold(placed) is None
    throw = _walk(search, "(grasp baxterL blueBall)", "(throw baxterL blueBall)", "(place3 blueBall bucket)")
    assert search._idle_hold(throw) is None and throw in search._pose
    scene = load_scene(SCENES / "obstacles" / "awkward-folded-sticks.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_creation.g"))
    search = Search(problem.logic, problem.start, World(scene), "afs", "tool_creation", SearchOptions())
    push = _walk(search, "(grasp baxterL shaftA)", "(push shaftB redBall table1)", "(grasp baxterR redBall)")
    assert push.terminal and not push.infeasible


def test_of_two_independent_decisions_the_tree_holds_one_order():
    """Problem 06: the two grippers grasping the box and the ball, in either order, reach the same
    logic state; the tree keeps the order whose first decision comes first as text. Decisions on a
    shared object keep both orders and their own successors (a handover of the grasped box)."""
    scene = load_scene(SCENES / "tool_use" / "problem-06.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    search = Search(problem.logic, problem.start, World(scene), "p06", "tool_use", SearchOptions(max_depth=3))
    box_first = _walk(search, "(grasp baxterR box)")
    ball_first = _walk(search, "(grasp baxterL blueBall)")
    search._expand_node(box_first)
    search._expand_node(ball_first)
    after_box = {c.decision for c in box_first.children}
    assert "(grasp baxterL blueBall)" not in after_box and "(handover baxterR box baxterL)" in after_box
    both = next(c for c in ball_first.children if c.decision == "(grasp baxterR box)")
    assert search.stats.reordered >= 1
    # the order left out reaches what the kept one does
    left_out = problem.logic.find_decision(box_first.state, next(s.decision for s in problem.logic.successors(
        box_first.state) if str(s.decision) == "(grasp baxterL blueBall)"))
    assert problem.logic.apply(box_first.state, *left_out).state.untagged() == both.state.untagged()


def test_the_decision_after_a_throw_or_a_break_ends_the_flight():
    """05: after the throw only decisions on the flying ball follow (its landings, a catch); the other
    gripper's grasp of the stick, which would leave the ball in the air for a whole action, is left
    out. awkward-folded-sticks: a piece broken off is caught or landed by any of its shapes (baseB
    flies, shaftB is part of it), and a decision on the other piece waits for that."""
    search = _p05_hits_and_throw()[0]
    thrown = _walk(search, "(grasp baxterL blueBall)", "(throw baxterL blueBall)")
    search._expand_node(thrown)
    after = {c.decision for c in thrown.children}
    assert "(place3 blueBall bucket)" in after and "(grasp baxterR blueBall)" in after
    assert all("blueBall" in d for d in after) and search.stats.mid_flight >= 1
    held = _walk(search, "(grasp baxterL blueBall)")
    assert "(grasp baxterR stick)" in {c.decision for c in held.children}  # nothing in flight
    scene = load_scene(SCENES / "obstacles" / "awkward-folded-sticks.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_creation.g"))
    search = Search(problem.logic, problem.start, World(scene), "afs", "tool_creation", SearchOptions())
    broken = _walk(search, "(grasp baxterL shaftA)", "(break endA baseB baxterL)")
    assert search._flight_of(broken.step) == {"baseB", "shaftB"}
    search._expand_node(broken)
    after = {c.decision for c in broken.children}
    assert {"(place3 baseB table1)", "(grasp baxterR shaftB)"} <= after
    assert not any(d.startswith("(push") or d == "(grasp baxterR redBall)" for d in after)


def test_an_order_the_tree_leaves_out_mid_flight_or_on_one_tool_is_not_a_reordering():
    """awkward-folded-sticks: striking the ball with shaftA and breaking stickB off are not swapped:
    they are decisions on one tool (shaftA and endA are one piece), and the break first would leave
    stickB in the air through the strike, an order the tree leaves out."""
    scene = load_scene(SCENES / "obstacles" / "awkward-folded-sticks.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_creation.g"))
    search = Search(problem.logic, problem.start, World(scene), "afs", "tool_creation", SearchOptions())
    struck = _walk(search, "(grasp baxterR shaftA)", "(hitSlide shaftA redBall table1)")
    search._expand_node(struck)
    assert "(break endA baseB baxterR)" in {c.decision for c in struck.children}
    assert {"endA", "baseB", "shaftB"} <= search._with_parts(struck.state, {"shaftA"})


def test_an_attach_that_failed_after_its_piece_was_struck_teaches_nothing_above_the_blow():
    """tool_creation.g: a blow (or any move) of a piece ends what was learned about attaching it, as it
    ends what was learned about grasping it. An attach that failed after the stick struck the piece
    away must not rule out the same attach where the piece still lies where the scene put it (two-sticks:
    the intended plan was lost this way, 77 s into a search)."""
    scene = load_scene(SCENES / "creation" / "two-sticks.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_creation.g"))
    search = Search(problem.logic, problem.start, World(scene), "two-sticks", "tool_creation", SearchOptions())
    attach = "(attach endA baseB baxterL)"
    struck = _walk(search, "(grasp baxterL shaftA)", "(hit shaftA baseB)")
    after_blow = _walk(search, "(grasp baxterL shaftA)", "(hit shaftA baseB)", attach)
    in_place = _walk(search, "(grasp baxterL shaftA)", attach)
    search._label_infeasible(after_blow, _failed("pose"))
    assert search.stats.learned == 1 and search.learned[-1][0] is struck
    assert after_blow.infeasible and not in_place.infeasible


def test_a_lesson_does_not_rule_out_a_decision_a_pose_bound_showed_feasible():
    """On 05, baxterR's out-of-reach grasp of the ball is learned where the ball last moved (the root)
    and rules out the same grasp after baxterL took the stick, unless a pose bound found it feasible
    there: the geometry outranks the lesson."""
    scene = load_scene(SCENES / "tool_use" / "problem-05.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    grasp = "(grasp baxterR blueBall)"
    for shown_feasible in (False, True):
        search = Search(problem.logic, problem.start, World(scene), "p05", "tool_use", SearchOptions(max_depth=3))
        failed = _walk(search, grasp)
        later = _walk(search, "(grasp baxterL stick)", grasp)
        if shown_feasible:
            later.results["pose"] = LevelResult("pose", True, "converged", 0.5, 0.0, 0.0, 10, 0.1, 1e-3)
        search._label_infeasible(failed, _failed("pose"))
        assert search.stats.learned == 1
        assert later.infeasible is not shown_feasible
        assert shown_feasible or later.why.startswith("learned")

