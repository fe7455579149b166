"""Symbolic planner speed on RSS'18 problem 01: breadth-first expansion to depth 4 and the time to
list every depth-3 skeleton. Medians over repeated runs on one core.

    .venv/bin/python benchmarks/symbolic.py [--runs 5] [--scene ...] [--domain ...]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import deque
from pathlib import Path

from machine import describe

from lgp_cli.lang.domain import load_domain
from lgp_cli.lang.scene import load_scene
from lgp_cli.logic.engine import Logic
from lgp_cli.logic.problem import make_problem
from lgp_cli.logic.skeletons import enumerate_skeletons

ROOT = Path(__file__).resolve().parent.parent


def bfs_expand(logic: Logic, start, depth: int) -> tuple[int, int]:
    """Expand every non-terminal tree node above `depth`; returns (expanded, generated)."""
    expanded = generated = 0
    frontier = deque([(start, 0)])
    while frontier:
        state, d = frontier.popleft()
        expanded += 1
        for succ in logic.successors(state):
            generated += 1
            if not succ.quit and d + 1 < depth:
                frontier.append((succ.state, d + 1))
    return expanded, generated


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--scene", default=str(ROOT / "scenes/tool_use/problem-01.g"))
    parser.add_argument("--domain", default=str(ROOT / "domains/tool_use.g"))
    args = parser.parse_args()
    scene, domain = load_scene(args.scene), load_domain(args.domain)
    print(f"machine: {describe()}")
    print(f"problem: {args.scene} with {args.domain}")
    rows = []
    for label, cache in (("with successor cache", True), ("without cache", False)):
        rates, counts = [], None
        for _ in range(args.runs):
            fresh = make_problem(scene, domain, cache_successors=cache)
            t0 = time.perf_counter()
            counts = bfs_expand(fresh.logic, fresh.start, 4)
            rates.append(counts[0] / (time.perf_counter() - t0))
        rows.append((label, counts, statistics.median(rates)))
    for label, (expanded, generated), rate in rows:
        print(f"BFS to depth 4, {label:<21}: {expanded:>7} nodes expanded, {generated:>8} generated, "
              f"median {rate:,.0f} expansions/s over {args.runs} runs")
    times, count = [], 0
    for _ in range(args.runs):
        fresh = make_problem(scene, domain)
        t0 = time.perf_counter()
        count = sum(1 for _ in enumerate_skeletons(fresh.logic, fresh.start, 3))
        times.append(time.perf_counter() - t0)
    print(f"all depth-3 skeletons: {count} in median {statistics.median(times) * 1e3:.1f} ms "
          f"(cold cache, {args.runs} runs)")


if __name__ == "__main__":
    main()
