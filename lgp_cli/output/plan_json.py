"""plan.json: a `Plan` as a versioned JSON document (schema `plan.schema.json`, version 1), and back.

JSON has no NaN or infinity, and the file must round-trip exactly: numbers are written as Python floats
(`repr` precision), a value that is not finite becomes null where the schema allows it (the plan's
`cost`, a settings entry) or is dropped (a timing). Required level numbers (cost, max_eq, ...) cannot be
null, so a non-finite one is written as ±1.7976931348623157e308, the largest double ("unbounded"). A
trajectory holding a non-finite value is not a trajectory: it is written as null, as if none was found.

Inputs are recorded as given plus the sha256 of their contents; `includes` lists the files their
`Include=` lines pull in (recursively, each relative to the file naming it), with the path as the loader
opens it (e.g. `scenes/tool_use/../robots/baxter.g` normalized to `scenes/robots/baxter.g`).
"""

from __future__ import annotations

import dataclasses
import enum
import hashlib
import json
import math
import os
import re
import sys
from collections.abc import Mapping
from importlib import resources
from pathlib import Path

import numpy as np

from .. import __version__
from ..errors import LgpError
from ..optim.result import Plan, Trajectory

FORMAT = "lgp-plan"
VERSION = 1
UNBOUNDED = sys.float_info.max  # stands in for ±inf / NaN where the schema requires a number

_INCLUDE = re.compile(r"""^\s*Include\s*[:=]?\s*(?:'([^']*)'|"([^"]*)"|<([^>]*)>)""")


class OutputError(LgpError):
    """A plan that cannot be written or a plan file that cannot be read back (bad JSON, schema)."""


# -- inputs ------------------------------------------------------------------------------------------
def sha256_of(path: str | Path) -> str:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as exc:
        raise OutputError(f"cannot hash input file {path}: {exc.strerror or exc}") from None


def includes_of(path: str | Path) -> list[str]:
    """Files pulled in by `Include` lines of `path`, depth first in file order, each once; paths as the
    loader opens them (relative to the including file's folder). Unreadable files are skipped."""
    out: list[str] = []
    seen = {os.path.normpath(str(path))}

    def visit(file: str) -> None:
        try:
            lines = Path(file).read_text(encoding="utf-8", errors="replace").splitlines()
        except OSError:
            return
        for line in lines:
            m = _INCLUDE.match(line)
            if m is None:
                continue
            name = next(g for g in m.groups() if g is not None)
            child = os.path.normpath(name if os.path.isabs(name) else os.path.join(os.path.dirname(file), name))
            if child in seen or not os.path.isfile(child):
                continue
            seen.add(child)
            out.append(child)
            visit(child)

    visit(str(path))
    return out


def input_record(path: str) -> dict:
    """{path, sha256, includes} of one input file, `path` kept as given."""
    record: dict = {"path": str(path), "sha256": sha256_of(path)}
    record["includes"] = [{"path": p, "sha256": sha256_of(p)} for p in includes_of(path)]
    return record


# -- values ------------------------------------------------------------------------------------------
def _bounded(x: float) -> float:
    """A finite float for a number the schema requires: NaN and ±inf become ±UNBOUNDED."""
    x = float(x)
    if math.isfinite(x):
        return x
    return -UNBOUNDED if x < 0 else UNBOUNDED


def _finite_or_none(x: float) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def jsonable(value: object) -> object:
    """Plain JSON data from settings-like values: numpy scalars and arrays, tuples, enums, paths and
    dataclasses are converted; non-finite floats become None; anything else becomes its str()."""
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, enum.Enum):
        return jsonable(value.value if isinstance(value.value, str | int | float) else value.name)
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        return _finite_or_none(value)
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple | set | frozenset):
        items = sorted(value, key=str) if isinstance(value, set | frozenset) else value
        return [jsonable(v) for v in items]
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return jsonable(dataclasses.asdict(value))
    if isinstance(value, Path):
        return str(value)
    return str(value)


def _floats(array: np.ndarray) -> list:
    """Nested lists of Python floats (exact repr round-trip)."""
    return np.asarray(array, dtype=float).tolist()


def usable_trajectory(plan: Plan) -> Trajectory | None:
    """The plan's trajectory if every number in it is finite, else None."""
    traj = plan.trajectory
    if traj is None:
        return None
    arrays = [traj.times, traj.joints, *traj.objects.values()]
    return traj if all(np.isfinite(np.asarray(a, dtype=float)).all() for a in arrays) else None


def parse_action(text: str) -> tuple[str, list[str]]:
    """'(grasp baxterR stick)' -> ('grasp', ['baxterR', 'stick'])."""
    words = text.strip().strip("()").split()
    return (words[0] if words else ""), words[1:]


# -- the document ------------------------------------------------------------------------------------
def _actions(plan: Plan, traj: Trajectory | None) -> list[dict]:
    out = []
    for k, text in enumerate(plan.actions, start=1):
        name, args = parse_action(text)
        s = traj.keyframes[k - 1] if traj is not None and k - 1 < len(traj.keyframes) else None
        s = s if s is not None and 0 <= s < len(traj.times) else None
        out.append({"index": k, "action": text, "name": name, "args": args, "phase": float(k),
                    "time": float(traj.times[s]) if s is not None else None,
                    "slice": int(s) if s is not None else None})
    return out


def _levels(plan: Plan) -> list[dict]:
    out = []
    for r in plan.levels:
        out.append({
            "level": r.level, "feasible": bool(r.feasible), "status": str(r.status), "cost": _finite_or_none(r.cost),
            "max_eq": _finite_or_none(abs(r.max_eq)), "max_ineq": _finite_or_none(abs(r.max_ineq)),
            "iterations": int(r.iterations), "seconds": max(_bounded(r.seconds), 0.0),
            "tolerance": _bounded(r.tolerance), "n_vars": int(r.n_vars), "overlap": _bounded(r.overlap),
            "violations": [{"feature": v.feature, "frames": list(v.frames), "slice": int(v.slice),
                            "amount": _finite_or_none(v.amount)} for v in r.violations],
        })
    return out


def _trajectory(plan: Plan, traj: Trajectory | None) -> dict | None:
    if traj is None:
        return None
    if not plan.levels:
        raise OutputError("a trajectory needs the level that computed it, but the plan lists no levels")
    return {
        "level": plan.levels[-1].level,
        "times": _floats(traj.times),
        "joint_names": list(traj.joint_names),
        "joints": _floats(traj.joints),
        "objects": {name: _floats(poses) for name, poses in traj.objects.items()},
        "modes": [{"frame": m.frame, "kind": m.kind, "parent": m.parent, "start": int(m.start), "end": int(m.end)}
                  for m in traj.modes],
        "events": [{"symbol": e.symbol, "frames": list(e.frames), "slice": int(e.slice), "action": int(e.action)}
                   for e in traj.events],
    }


def plan_document(plan: Plan) -> dict:
    """The plan.json document of a plan (hashes its input files; raises OutputError if unreadable)."""
    traj = usable_trajectory(plan)
    timings = {str(k): float(v) for k, v in plan.timings.items()
               if isinstance(v, int | float | np.number) and not isinstance(v, bool) and math.isfinite(v)}
    return {
        "format": FORMAT,
        "version": VERSION,
        "lgp_version": __version__,
        "inputs": {"scene": input_record(plan.scene), "domain": input_record(plan.domain)},
        "skeleton": {
            "actions": _actions(plan, traj),
            "entries": [{"symbol": s, "frames": list(f), "start": _bounded(a), "end": _bounded(b)}
                        for s, f, a, b in plan.entries],
        },
        "levels": _levels(plan),
        "feasible": bool(plan.feasible),
        "cost": _finite_or_none(plan.cost),
        "trajectory": _trajectory(plan, traj),
        "settings": jsonable(dict(plan.settings)),
        "timings": timings,
        "search": jsonable(plan.search) if plan.search is not None else None,
    }


def _dumps(value: object, indent: str) -> str:
    """JSON text indented by structure, with every list of scalars on one line (a joint row, a pose)."""
    inner = indent + "  "
    if isinstance(value, dict) and value:
        items = [f"{inner}{json.dumps(k)}: {_dumps(v, inner)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + f"\n{indent}}}"
    if isinstance(value, list) and any(isinstance(v, dict | list) for v in value):
        return "[\n" + ",\n".join(inner + _dumps(v, inner) for v in value) + f"\n{indent}]"
    return json.dumps(value, allow_nan=False)


def dumps_plan(doc: dict) -> str:
    """The document as text, checked against the schema first (a writer bug must not reach the disk)."""
    validate_plan(doc, "plan.json (about to be written)")
    return _dumps(doc, "") + "\n"


# -- reading back ------------------------------------------------------------------------------------
def schema() -> dict:
    """The shipped JSON Schema (`lgp_cli/output/plan.schema.json`)."""
    return json.loads((resources.files("lgp_cli") / "output" / "plan.schema.json").read_text())


def _json_path(parts) -> str:
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "(top level)"


def validate_plan(doc: object, where: str) -> None:
    """Raise OutputError naming the first schema violation's place in the document."""
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema())
    error = jsonschema.exceptions.best_match(validator.iter_errors(doc))
    if error is not None:
        raise OutputError(f"{where}: not an lgp plan (schema version {VERSION}): "
                          f"at {_json_path(error.absolute_path)}: {error.message}")


def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not a JSON number")


def read_plan(path: str | Path) -> dict:
    """Load plan.json as a dict, checked against the schema; raises OutputError (an LgpError)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise OutputError(f"cannot read plan {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise OutputError(f"{path}: not a text file") from None
    try:
        doc = json.loads(text, parse_constant=_no_constant)
    except json.JSONDecodeError as exc:
        raise OutputError(f"{path}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}") from None
    except ValueError as exc:
        raise OutputError(f"{path}: not valid JSON: {exc}") from None
    validate_plan(doc, str(path))
    return doc
