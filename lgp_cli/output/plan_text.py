"""plan.txt: the action sequence one per line with a `; cost = ...` trailer (the PDDL planners' convention).

    (grasp baxterL blueBall)
    (throw baxterL blueBall)
    (place3 blueBall bucket)
    ; cost = 1.234 (path level, feasible)

An infeasible plan ends `; infeasible at the <level> level: <worst violation>`, followed by one `;` line
per further violation the optimizer reported; a plan never optimized ends `; not optimized`.
"""

from __future__ import annotations

from ..optim.result import LevelResult, Plan


def _infeasible(result: LevelResult) -> list[str]:
    head = f"; infeasible at the {result.level} level: "
    if not result.violations:
        return [head + f"max equality violation {result.max_eq:.3g}, max inequality violation {result.max_ineq:.3g}"]
    first, *rest = result.violations
    return [head + str(first)] + [f";   {v}" for v in rest]


def trailer(plan: Plan) -> list[str]:
    """The comment lines after the actions: cost and level, or where and why the plan is infeasible."""
    if not plan.levels:
        return ["; not optimized"]
    last = plan.levels[-1]
    if not last.feasible:
        return _infeasible(last)
    return [f"; cost = {last.cost:.4g} ({last.level} level, feasible)"]


def plan_text(plan: Plan) -> str:
    """The whole file: one action per line, then the trailer."""
    return "\n".join([*(" ".join(a.split()) for a in plan.actions), *trailer(plan)]) + "\n"
