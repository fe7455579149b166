"""Given skeletons through all levels, as `lgp solve --skeleton` runs them: which are path-feasible, and
how long each level takes. The optimizer is local and sensitive to rounding, so a change is judged on
the count over this set, not on a single skeleton.

    .venv/bin/python benchmarks/skeletons.py
"""

from __future__ import annotations

from pathlib import Path

from machine import describe

from lgp_cli.kin.world import World
from lgp_cli.lang.domain import load_domain
from lgp_cli.lang.scene import load_scene
from lgp_cli.logic.problem import make_problem
from lgp_cli.logic.walk import follow, parse_decisions
from lgp_cli.optim.nlp import SolverOptions
from lgp_cli.optim.process import prepare_process
from lgp_cli.optim.solve import optimize_skeleton

ROOT = Path(__file__).resolve().parent.parent
HOOK_L = ("(grasp baxterL stick) (attach stickEnd tipBase baxterL) (push stickTip redBall table1) "
          "(grasp baxterR redBall)")
CASES = [  # (scene under scenes/, domain under domains/, skeleton): the golden ones, each creation scene's, then
    # the obstacle scenes' break and attach
    ("tool_use/problem-01.g", "tool_use.g",
     "(grasp baxterR stick) (push stickTip redBall table1) (grasp baxterL redBall)"),
    ("tool_use/problem-03.g", "tool_use.g",
     "(grasp baxterR stick) (push stick redBall table1) (grasp baxterL redBall)"),
    ("tool_use/problem-04.g", "tool_use.g",
     "(grasp baxterR stick1) (hitSlide stick1 redBall table1) (grasp baxterL redBall)"),
    ("tool_use/problem-05.g", "tool_use.g",
     "(grasp baxterL blueBall) (throw baxterL blueBall) (place3 blueBall bucket)"),
    ("tool_use/problem-06.g", "tool_use.g",
     "(grasp baxterR box) (handover baxterR box baxterL) (hitSlide box blueBall table1) (grasp baxterR blueBall) "
     "(throw baxterR blueBall) (place3 blueBall bucket)"),
    ("tool_use/problem-07.g", "tool_use.g",
     "(grasp baxterR stick2) (push stickTip2 redBall table1) (grasp baxterL redBall)"),
    ("creation/two-sticks.g", "tool_creation.g",
     "(grasp baxterL shaftA) (attach endA baseB baxterL) (push shaftB redBall table1) (grasp baxterR redBall)"),
    ("creation/hook-left.g", "tool_creation.g", HOOK_L),
    ("creation/hook-side-by-side.g", "tool_creation.g", HOOK_L),
    ("creation/hook-long-tip.g", "tool_creation.g", HOOK_L),
    ("creation/hook-in-line.g", "tool_creation.g", HOOK_L),
    ("creation/hook-rotated.g", "tool_creation.g", HOOK_L),
    ("creation/hook-long-shaft.g", "tool_creation.g", HOOK_L),
    ("creation/hook-right.g", "tool_creation.g",
     "(grasp baxterR stick) (attach stickEnd tipBase baxterR) (push stickTip redBall table1) "
     "(grasp baxterL redBall)"),
    ("obstacles/awkward-folded-sticks.g", "tool_creation.g",
     "(grasp baxterL shaftA) (break endA baseB baxterL) (place3 baseB table1) (attach endA baseB baxterL) "
     "(push shaftB redBall table1) (grasp baxterR redBall)"),
    ("obstacles/awkward-tip-near-end.g", "tool_creation.g",
     "(grasp baxterL handle) (break nearCap tipBase baxterL) (place3 tipBase table1) "
     "(attach stickEnd tipBase baxterL) (push stickTip redBall table1) (grasp baxterR redBall)"),
]


def main() -> None:
    prepare_process()
    print(f"machine: {describe()}\n")
    print("| scene | skeleton | path feasible | pose s | sequence s | path s | first failing level: worst violation |")
    print("|---|---|---|---|---|---|---|")
    feasible = 0
    for scene_path, domain_name, text in CASES:
        scene = load_scene(ROOT / "scenes" / scene_path)
        problem = make_problem(scene, load_domain(ROOT / "domains" / domain_name))
        steps = follow(problem.logic, problem.start, parse_decisions(text))
        plan = optimize_skeleton(World(scene), scene_path, domain_name, [str(s.decision) for s in steps],
                                 [s.geometry for s in steps], options=SolverOptions.as_lgp_solve(),
                                 build_up=True)
        seconds = {r.level: f"{r.seconds:.2f}" for r in plan.levels}
        failing = next((r for r in plan.levels if not r.feasible), None)
        worst = failing.violations[0] if failing is not None and failing.violations else None
        why = "" if failing is None else f"{failing.level}: " + (
            f"{worst.feature} {worst.amount:.2g}" if worst else failing.status)
        feasible += plan.feasible
        print(f"| {scene_path} | `{text}` | {'yes' if plan.feasible else 'no'} | {seconds.get('pose', '')} | "
              f"{seconds.get('sequence', '')} | {seconds.get('path', '')} | {why} |", flush=True)
    print(f"\n{feasible} of {len(CASES)} path-feasible")


if __name__ == "__main__":
    main()
