"""What a search writes: one folder per solution, summary.json, tree.json, and a failure report."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

from .mbts import SearchResult
from .tree import Node


def _node_record(node: Node) -> dict:
    return {
        "id": node.id,
        "parent": node.parent.id if node.parent is not None else None,
        "decision": node.decision or None,
        "depth": node.depth,
        "terminal": node.terminal,
        "expanded": node.expanded,
        "infeasible": node.infeasible,
        "why": node.why or None,
        "bounds": {lv: {"feasible": r.feasible, "cost": r.cost if r.cost == r.cost and abs(r.cost) != float("inf")
                        else None, "max_eq": r.max_eq, "max_ineq": r.max_ineq, "seconds": r.seconds,
                        "status": r.status, "known_after": node.known_after.get(lv)}
                   for lv, r in node.results.items()},
    }


def tree_document(result: SearchResult) -> dict:
    return {"format": "lgp-tree", "version": 1, "nodes": [_node_record(n) for n in sorted(result.root.subtree(),
                                                                                         key=lambda n: n.id)]}


def summary_document(result: SearchResult, folders: list[str]) -> dict:
    stats = result.stats
    return {
        "format": "lgp-summary", "version": 1,
        "solutions": [{"folder": folder, "skeleton": list(sol.plan.actions), "cost": sol.plan.cost,
                       "found_after": sol.found_after} for folder, sol in zip(folders, result.solutions)],
        "stats": {"expanded": stats.expanded, "nodes": stats.nodes, "computed": dict(stats.computed),
                  "feasible": dict(stats.feasible), "infeasible": dict(stats.infeasible),
                  "learned": stats.learned, "retried": stats.retried, "reordered": stats.reordered,
                  "mid_flight": stats.mid_flight, "seconds": stats.seconds, "exhausted": result.exhausted},
    }


def write_json(path: Path, doc: dict) -> None:
    tmp = path.with_suffix(path.suffix + ".part")
    tmp.write_text(json.dumps(doc, indent=1) + "\n")
    tmp.replace(path)


def failure_report(result: SearchResult, top: int = 5) -> list[str]:
    """The deepest prefixes that stayed feasible and the most frequent reasons of infeasibility."""
    nodes = result.root.subtree()
    alive = [n for n in nodes if n.results and all(r.feasible for r in n.results.values())]
    alive.sort(key=lambda n: (-n.depth, n.id))
    reasons = Counter(n.why.split(" at slice")[0] for n in nodes if n.why and not n.why.startswith("learned"))
    lines = [f"searched {result.stats.nodes} nodes ({result.stats.expanded} expanded) in "
             f"{result.stats.seconds:.1f} s; bounds computed: {dict(result.stats.computed)}"]
    lines.append("deepest feasible prefixes:")
    lines.extend(f"  {' '.join(n.skeleton())}   [{', '.join(n.results)}]" for n in alive[:top])
    if not alive:
        lines.append("  (none)")
    lines.append("most frequent reasons of infeasibility:")
    lines.extend(f"  {count} x {why}" for why, count in reasons.most_common(top))
    if not reasons:
        lines.append("  (none)")
    return lines
