"""plan.txt: one action per line and a PDDL-style `;` trailer with the cost, or where the plan fails."""

from __future__ import annotations

from lgp_cli.optim.result import LevelResult, Plan, Violation
from lgp_cli.output.plan_text import plan_text

ACTIONS = ("(grasp baxterL blueBall)", "(throw  baxterL blueBall)", "(place3 blueBall bucket)")


def result(level: str, feasible: bool, violations: tuple[Violation, ...] = ()) -> LevelResult:
    return LevelResult(level, feasible, "Optimal Solution Found." if feasible else "Infeasible", 1.23456, 0.03, 0.0,
                       20, 0.1, 1e-3, 50, violations)


def test_a_feasible_plan_lists_its_actions_and_the_cost_of_the_last_level():
    plan = Plan("s.g", "d.g", ACTIONS, (), [result("pose", True), result("sequence", True), result("path", True)])
    assert plan_text(plan).splitlines() == ["(grasp baxterL blueBall)", "(throw baxterL blueBall)",
                                            "(place3 blueBall bucket)", "; cost = 1.235 (path level, feasible)"]


def test_an_infeasible_plan_names_the_level_and_its_worst_violation_first():
    worst = Violation("inside", ("baxterL", "blueBall"), 0, 0.03)
    other = Violation("collision", ("stick", "table1"), 7, 0.002)
    plan = Plan("s.g", "d.g", ACTIONS, (), [result("pose", True), result("sequence", False, (worst, other))])
    lines = plan_text(plan).splitlines()
    assert lines[:3] == [" ".join(a.split()) for a in ACTIONS]
    assert lines[3] == "; infeasible at the sequence level: inside(baxterL blueBall) at slice 0: 0.03"
    assert lines[4] == ";   collision(stick table1) at slice 7: 0.002"
    assert plan_text(plan).endswith("\n")


def test_without_listed_violations_the_trailer_gives_the_largest_residuals():
    plan = Plan("s.g", "d.g", ACTIONS[:1], (), [result("pose", False)])
    assert plan_text(plan).splitlines()[-1] == ("; infeasible at the pose level: max equality violation 0.03, "
                                                "max inequality violation 0")


def test_a_plan_never_optimized_says_so():
    assert plan_text(Plan("s.g", "d.g", ACTIONS[:1], ())) == "(grasp baxterL blueBall)\n; not optimized\n"
