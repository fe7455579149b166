"""Search on the shipped tool-use problems: time to the first verified solution and the number of
solutions within a time budget, medians over repeated runs; a Markdown table and a CSV file.

    .venv/bin/python benchmarks/search.py [--runs 3] [--budget 60] [--problems 01,05] [--csv out.csv]
"""

from __future__ import annotations

import argparse
import os
import time

from machine import describe
from runs import ROOT, search_run, summary, write_csv


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--budget", type=float, default=60.0, help="[s] per search")
    parser.add_argument("--depth", type=int, default=6)
    parser.add_argument("--problems", default="01,02,03,04,05,06,07,12,13,14")
    parser.add_argument("--csv", default=None)
    args = parser.parse_args()
    print(f"machine: {describe()}; budget {args.budget:g} s, max depth {args.depth}, {args.runs} runs, "
          f"{os.cpu_count()} workers\n")
    print("| problem | median s to first verified solution | median solutions in budget | runs solved | "
          "skeleton found (most often) |")
    print("|---|---|---|---|---|")
    rows = []
    for problem in args.problems.split(","):
        start = time.perf_counter()
        row = {"problem": problem, **summary([search_run(ROOT / "scenes" / "tool_use" / f"problem-{problem}.g",
                                                         ROOT / "domains" / "tool_use.g", args.budget, args.depth)
                                              for _ in range(args.runs)])}
        print(f"| {problem} | {row['median_first_s']} | {row['median_solutions']:g} | "
              f"{row['solved_runs']}/{args.runs} | `{row['skeleton']}` |", flush=True)
        rows.append({**row, "wall_s": round(time.perf_counter() - start, 1)})
    write_csv(args.csv, rows)

if __name__ == "__main__":
    main()
