"""Tool creation: per scene of the creation and obstacle suites, the time to the first verified
solution and the number of solutions within a budget, with the new actions (domains/tool_creation.g)
and without them (domains/tool_use.g); medians over repeated runs, a Markdown table and a CSV file.

    .venv/bin/python benchmarks/creation.py [--runs 3] [--budget 120] [--suites creation,obstacles]
        [--scenes two-sticks,hook-left] [--domains tool_creation,tool_use] [--csv out.csv]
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
    parser.add_argument("--budget", type=float, default=120.0, help="[s] per search")
    parser.add_argument("--depth", type=int, default=6)
    parser.add_argument("--suites", default="creation,obstacles")
    parser.add_argument("--scenes", default=None, help="scene names (default: every scene of the suites)")
    parser.add_argument("--domains", default="tool_creation,tool_use")
    parser.add_argument("--csv", default=None)
    args = parser.parse_args()
    wanted = set(args.scenes.split(",")) if args.scenes else None
    scenes = [p for suite in args.suites.split(",") for p in sorted((ROOT / "scenes" / suite).glob("*.g"))
              if wanted is None or p.stem in wanted]
    print(f"machine: {describe()}; budget {args.budget:g} s, max depth {args.depth}, {args.runs} runs, "
          f"{os.cpu_count()} workers\n")
    print("| scene | domain | median s to first verified solution | median solutions | runs solved | "
          "rejected by verify | skeleton found (most often) |")
    print("|---|---|---|---|---|---|---|")
    rows = []
    for scene in scenes:
        for domain in args.domains.split(","):
            start = time.perf_counter()
            name = f"{scene.parent.name}/{scene.stem}"
            row = {"scene": name, "domain": domain,
                   **summary([search_run(scene, ROOT / "domains" / f"{domain}.g", args.budget, args.depth)
                              for _ in range(args.runs)])}
            print(f"| {name} | {domain} | {row['median_first_s']} | {row['median_solutions']:g} | "
                  f"{row['solved_runs']}/{args.runs} | {row['rejected']} | `{row['skeleton']}` |", flush=True)
            rows.append({**row, "wall_s": round(time.perf_counter() - start, 1)})
    write_csv(args.csv, rows)

if __name__ == "__main__":
    main()
