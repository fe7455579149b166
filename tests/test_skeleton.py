"""Skeletons from decisions: modes last until the next switch of the same frame."""

from __future__ import annotations

from pathlib import Path

from conftest import DOMAINS

from lgp_cli.lang.domain import load_domain
from lgp_cli.lang.scene import load_scene
from lgp_cli.logic.problem import make_problem
from lgp_cli.logic.walk import StepError, follow, parse_decisions
from lgp_cli.optim.skeleton import build_skeleton

PUSH_PLAN = "(grasp baxterR stick) (push stickTip redBall table1) (grasp baxterL redBall)"


def entries(toy_scene: Path, plan: str) -> list[str]:
    problem = make_problem(load_scene(toy_scene), load_domain(DOMAINS / "tool_use.g"))
    steps = follow(problem.logic, problem.start, parse_decisions(plan))
    assert not isinstance(steps, StepError), steps
    return [str(e) for e in build_skeleton([s.geometry for s in steps])]


def test_push_skeleton_intervals(toy_scene: Path):
    assert entries(toy_scene, PUSH_PLAN) == [
        "(stable baxterR stick) [1, end]",
        "(inside baxterR stick) [1, 1]",
        "(stable stickTip redBall) [2, 3]",
        "(touch stickTip redBall) [2, 2]",
        "(onSurface table1 redBall) [2, 3]",
        "(stable baxterL redBall) [3, end]",  # replaces the push's (stableOn table1 redBall) at 3
        "(inside baxterL redBall) [3, 3]",
    ]


def test_throw_then_land(toy_scene: Path):
    assert entries(toy_scene, "(grasp baxterL redBall) (throw baxterL redBall) (place3 redBall table1)") == [
        "(stable baxterL redBall) [1, 2]",
        "(inside baxterL redBall) [1, 1]",
        "(dynamic redBall) [2, 3]",
        "(stableOn table1 redBall) [3, end]",
        "(above redBall table1) [3, 3]",
    ]


def test_an_action_that_does_not_apply_is_reported_with_position_and_reason(toy_scene: Path):
    problem = make_problem(load_scene(toy_scene), load_domain(DOMAINS / "tool_use.g"))
    logic, start = problem.logic, problem.start
    err = follow(logic, start, parse_decisions("(grasp baxterR stick) (grasp baxterR redBall)"))
    assert isinstance(err, StepError) and err.index == 2 and "(busy baxterR) holds" in str(err)
    err = follow(logic, start, parse_decisions("(push stickTip redBall table1)"))
    assert isinstance(err, StepError) and "(held stickTip) does not hold" in err.reason
    err = follow(logic, start, parse_decisions("(grab baxterR stick)"))
    assert "no decision rule 'grab'" in err.reason
    err = follow(logic, start, parse_decisions("(grasp baxterR)"))
    assert "takes 2 arguments" in err.reason
