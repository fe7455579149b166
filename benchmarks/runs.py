"""One `lgp solve` search in a subprocess, its solutions checked with `lgp verify`: what the search
benchmarks repeat and take medians of."""

from __future__ import annotations

import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from machine import commit

ROOT = Path(__file__).resolve().parent.parent
LGP = [sys.executable, "-m", "lgp_cli.cli"]


@dataclass(frozen=True)
class Run:
    first: float | None  # [s] from the search's start to the first solution `lgp verify` accepts
    solutions: int  # solutions reported within the budget
    rejected: int  # of those, how many `lgp verify` rejects
    skeleton: str  # of the first verified solution ("" if none)


def search_run(scene: Path, domain: Path, budget: float, depth: int) -> Run:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        subprocess.run([*LGP, "solve", str(scene), str(domain), "--quiet", "--time-limit", str(budget),
                        "--solutions", "100", "--max-depth", str(depth), "-o", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
        summary_path = out / "summary.json"
        if not summary_path.exists():
            return Run(None, 0, 0, "")
        solutions = json.loads(summary_path.read_text())["solutions"]
        first, skeleton, rejected = None, "", 0
        for sol in solutions:
            checked = subprocess.run([*LGP, "verify", str(out / sol["folder"] / "plan.json")], capture_output=True,
                                     text=True, cwd=ROOT)
            verified = checked.returncode == 0
            rejected += not verified
            if not verified:  # what failed, for the record: the plan folder is temporary
                failed = [line.strip() for line in checked.stdout.splitlines() if "FAIL" in line or "INVALID" in line]
                print(f"rejected: {scene.name} {' '.join(sol['skeleton'])}: {'; '.join(failed)}", file=sys.stderr)
            if verified and (first is None or sol["found_after"] < first):
                first, skeleton = sol["found_after"], " ".join(sol["skeleton"])
        return Run(first, len(solutions), rejected, skeleton)


def summary(runs: list[Run]) -> dict:
    """Medians over repeated runs: s to the first verified solution ("-" if none), solutions, how many
    runs solved it, solutions `lgp verify` rejected, and the skeleton found most often."""
    firsts = [r.first for r in runs if r.first is not None]
    skeletons = Counter(r.skeleton for r in runs if r.skeleton)
    return {"median_first_s": f"{statistics.median(firsts):.1f}" if firsts else "-",
            "median_solutions": statistics.median(r.solutions for r in runs), "solved_runs": len(firsts),
            "runs": len(runs), "rejected": sum(r.rejected for r in runs),
            "skeleton": skeletons.most_common(1)[0][0] if skeletons else "-"}


def write_csv(path: str | None, rows: list[dict]) -> None:
    """Append the rows, each with the commit measured, to the CSV (`benchmarks/results/` keeps every
    run); a new file gets the header first, an existing one must have the same columns."""
    if not (path and rows):
        return
    rows = [{**row, "commit": commit()} for row in rows]
    columns = list(rows[0])
    fresh = not os.path.exists(path) or os.path.getsize(path) == 0
    if not fresh:
        with open(path, newline="") as f:
            header = next(csv.reader(f))
        if header != columns:
            raise SystemExit(f"{path}: its columns {header} are not this benchmark's {columns}")
    with open(path, "a", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        if fresh:
            writer.writeheader()
        writer.writerows(rows)
