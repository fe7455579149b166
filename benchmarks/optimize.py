"""Optimizer speed on the golden skeletons: median wall time, iterations and violations per level.

    .venv/bin/python benchmarks/optimize.py [--runs 3] [--collisions auto|off]
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path

from machine import describe

from lgp_cli.kin.world import World
from lgp_cli.lang.domain import load_domain
from lgp_cli.lang.scene import load_scene
from lgp_cli.logic.problem import make_problem
from lgp_cli.logic.walk import follow, parse_decisions
from lgp_cli.optim.build import Settings
from lgp_cli.optim.nlp import SolverOptions
from lgp_cli.optim.process import prepare_process
from lgp_cli.optim.solve import optimize_skeleton

ROOT = Path(__file__).resolve().parent.parent
CASES = [
    ("01 push", "scenes/tool_use/problem-01.g",
     "(grasp baxterR stick) (push stickTip redBall table1) (grasp baxterL redBall)"),
    ("04 hitSlide", "scenes/tool_use/problem-04.g",
     "(grasp baxterR stick1) (hitSlide stick1 redBall table1) (grasp baxterL redBall)"),
    ("05 throw", "scenes/tool_use/problem-05.g",
     "(grasp baxterL blueBall) (throw baxterL blueBall) (place3 blueBall bucket)"),
]
TARGETS = {"pose": 0.05, "sequence": 0.2, "path": 1.0}  # [s] median wall time per level on a 2-core machine


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--collisions", default="auto")
    args = parser.parse_args()
    prepare_process()
    domain = load_domain(ROOT / "domains/tool_use.g")
    print(f"machine: {describe()}")
    print(f"collisions: {args.collisions}, medians over {args.runs} runs\n")
    print("| skeleton | level | feasible | seconds | target | iterations | max eq | max ineq |")
    print("|---|---|---|---|---|---|---|---|")
    for label, scene_path, text in CASES:
        scene = load_scene(ROOT / scene_path)
        problem = make_problem(scene, domain)
        steps = follow(problem.logic, problem.start, parse_decisions(text))
        world = World(scene)
        runs = [optimize_skeleton(world, scene_path, "domains/tool_use.g", [str(s.decision) for s in steps],
                                  [s.geometry for s in steps], settings=Settings(collisions=args.collisions),
                                  options=SolverOptions.as_lgp_solve(), build_up=True)
                for _ in range(args.runs)]
        for i, level in enumerate(("pose", "sequence", "path")):
            results = [r.levels[i] for r in runs if len(r.levels) > i]
            if not results:
                print(f"| {label} | {level} | not reached | | | | | |")
                continue
            feasible = sum(r.feasible for r in results)
            seconds = statistics.median(r.seconds for r in results)
            met = "met" if seconds <= TARGETS[level] else "over"
            print(f"| {label} | {level} | {feasible}/{len(results)} | {seconds:.2f} | "
                  f"≤ {TARGETS[level]:g} s, {met} | "
                  f"{statistics.median(r.iterations for r in results):.0f} | "
                  f"{statistics.median(r.max_eq for r in results):.1e} | "
                  f"{statistics.median(r.max_ineq for r in results):.1e} |")


if __name__ == "__main__":
    main()
