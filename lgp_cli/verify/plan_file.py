"""Read a plan.json back for verification: schema check, scene path resolution, arrays with shapes.

Only the trajectory matters here (times, joints, object poses, modes, events), the skeleton's actions
with their keyframe slices (what the plan claims to do, e.g. attach and break), its contacts over
spans (a pushed ball on its table: intended, not a collision) and `settings` for the
physics constants; the optimizer's own results (levels, violations) are deliberately ignored, so a
plan is judged by what it does, not by what it claims. The JSON Schema is the shipped
`lgp_cli/output/plan.schema.json`; every problem becomes a `VerifyError` naming the place in the file.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import VerifyError

DEFAULT_GRAVITY = 9.81  # [m/s²] when settings has no "gravity"
DEFAULT_FRICTION = 0.0  # Coulomb coefficient when settings has no "friction": sliding keeps its velocity


@dataclass(frozen=True)
class Segment:
    """Frame `frame` in mode `kind` relative to `parent` (None = world) on slices start..end inclusive."""

    frame: str
    kind: str
    parent: str | None
    start: int
    end: int

    def __repr__(self) -> str:
        return f"Segment({self.kind} {self.frame} on {self.parent or 'world'}, slices {self.start}..{self.end})"


@dataclass(frozen=True)
class KeyEvent:
    """A keyframe constraint at one slice, e.g. `touch stickTip redBall` at slice 12 of action 2."""

    symbol: str
    frames: tuple[str, ...]
    slice: int
    action: int

    def __repr__(self) -> str:
        return f"KeyEvent({self.symbol} {' '.join(self.frames)} at slice {self.slice})"


@dataclass(frozen=True)
class Span:
    """A contact the skeleton intends over slices first..last, e.g. `onSurface table1 redBall` while
    the ball is pushed over the table (`skeleton.entries`, phases mapped to the actions' keyframes)."""

    symbol: str
    frames: tuple[str, str]
    first: int
    last: int

    def __repr__(self) -> str:
        return f"Span({self.symbol} {' '.join(self.frames)}, slices {self.first}..{self.last})"


SPAN_SYMBOLS = ("onSurface", "touchWhile", "inside")  # the skeleton's contacts that last over a span


@dataclass(frozen=True)
class Step:
    """One action of the skeleton, e.g. `attach stickEnd tipBase baxterL` (index 2) at keyframe slice 9;
    slice None when the plan places it on no slice."""

    index: int
    name: str
    args: tuple[str, ...]
    slice: int | None

    def __repr__(self) -> str:
        return f"Step({self.index}: {self.name} {' '.join(self.args)} at slice {self.slice})"


@dataclass(frozen=True)
class Physics:
    """Constants the plan was optimized with: gravity [m/s²] (acting along -z), Coulomb friction [-]."""

    gravity: float = DEFAULT_GRAVITY
    friction: float = DEFAULT_FRICTION


@dataclass(frozen=True, eq=False)
class PlanData:
    """The verifiable part of a plan file; T slices, J robot joints."""

    path: Path
    scene_path: Path  # resolved, existing
    times: np.ndarray  # (T,) [s], strictly increasing
    joint_names: tuple[str, ...]
    joints: np.ndarray  # (T, J) [rad or m]
    objects: dict[str, np.ndarray]  # frame -> (T, 7) world poses x y z qw qx qy qz, quaternions normalized
    modes: tuple[Segment, ...]
    events: tuple[KeyEvent, ...]
    physics: Physics
    warnings: tuple[str, ...]
    actions: tuple[Step, ...] = ()  # the skeleton's actions in plan order
    spans: tuple[Span, ...] = ()  # the skeleton's contacts over spans of slices

    @property
    def slices(self) -> int:
        return len(self.times)

    def __repr__(self) -> str:
        return (f"PlanData({self.path}: {self.slices} slices, {len(self.joint_names)} joints, "
                f"{len(self.objects)} objects, {len(self.modes)} modes, {len(self.events)} events)")


class NoTrajectory(VerifyError):
    """The plan records no trajectory (the optimizer found none): nothing is valid, nothing to check."""


def _validate(doc: object, path: Path) -> None:
    """The plan format's own schema check (lgp_cli/output), as a verify error."""
    from ..output.plan_json import OutputError, validate_plan

    try:
        validate_plan(doc, str(path))
    except OutputError as exc:
        raise VerifyError(str(exc)) from None


def sha256_of(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def resolve_input(given: str, beside: Path) -> Path | None:
    """A path as given (from the current directory), else relative to the folder of the file `beside`."""
    candidates = [Path(given)]
    if not Path(given).is_absolute():
        candidates.append(beside.parent / given)
    return next((c for c in candidates if c.is_file()), None)


def _hash_warnings(scene: dict, scene_path: Path, plan_path: Path) -> list[str]:
    out = []
    if sha256_of(scene_path) != scene["sha256"]:
        out.append(f"scene {scene_path} changed since the plan was written (sha256 differs); "
                   "results may not match the plan")
    for inc in scene.get("includes", []):
        found = resolve_input(inc["path"], plan_path) or resolve_input(inc["path"], scene_path)
        if found is None:
            out.append(f"included file {inc['path']} of the scene not found; its hash is unchecked")
        elif sha256_of(found) != inc["sha256"]:
            out.append(f"included file {found} changed since the plan was written (sha256 differs)")
    return out


def _array(value: list, shape: tuple[int, ...], where: str, path: Path) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (ValueError, TypeError):
        raise VerifyError(f"{path}: {where} is not a rectangular array of numbers") from None
    if arr.size == 0 and math.prod(shape) == 0:
        arr = arr.reshape(shape)
    if arr.shape != shape:
        raise VerifyError(f"{path}: {where} has shape {arr.shape}, expected {shape}")
    if not np.isfinite(arr).all():
        raise VerifyError(f"{path}: {where} holds NaN or infinite values")
    return arr


def _physics(settings: dict, path: Path) -> Physics:
    values = {}
    for key, default in (("gravity", DEFAULT_GRAVITY), ("friction", DEFAULT_FRICTION)):
        v = settings.get(key, default)
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or v < 0:
            raise VerifyError(f"{path}: settings.{key} must be a number >= 0, got {v!r}")
        values[key] = float(v)
    return Physics(**values)


_EVENT_ARITY = {"touch": 2, "inside": 2, "above": 2, "impulse": 2}


def _modes(items: list[dict], T: int, path: Path) -> tuple[Segment, ...]:
    out = []
    for i, m in enumerate(items):
        if not (0 <= m["start"] <= m["end"] < T):
            raise VerifyError(f"{path}: trajectory.modes[{i}] ({m['kind']} {m['frame']}) spans slices "
                              f"{m['start']}..{m['end']}, outside 0..{T - 1} or reversed")
        out.append(Segment(m["frame"], m["kind"], m["parent"], m["start"], m["end"]))
    return tuple(out)


def _events(items: list[dict], T: int, path: Path) -> tuple[KeyEvent, ...]:
    out = []
    for i, e in enumerate(items):
        if e["slice"] >= T:
            raise VerifyError(f"{path}: trajectory.events[{i}] ({e['symbol']}) at slice {e['slice']}, "
                              f"outside 0..{T - 1}")
        arity = _EVENT_ARITY.get(e["symbol"])
        if arity is not None and len(e["frames"]) != arity:
            raise VerifyError(f"{path}: trajectory.events[{i}]: {e['symbol']} takes {arity} frames, "
                              f"got {len(e['frames'])}")
        out.append(KeyEvent(e["symbol"], tuple(e["frames"]), e["slice"], e["action"]))
    return tuple(out)


def _steps(items: list[dict], T: int, path: Path) -> tuple[Step, ...]:
    out = []
    for i, a in enumerate(items):
        if a["slice"] is not None and not 0 <= a["slice"] < T:
            raise VerifyError(f"{path}: skeleton.actions[{i}] ({a['action']}) at slice {a['slice']}, "
                              f"outside 0..{T - 1}")
        out.append(Step(a["index"], a["name"], tuple(a["args"]), a["slice"]))
    return tuple(sorted(out, key=lambda step: step.index))


def _spans(entries: list[dict], steps: tuple[Step, ...], T: int) -> tuple[Span, ...]:
    """The span contacts of `skeleton.entries`: phase k is action k's keyframe slice (phase 0 the
    first slice, an open end the last; between keyframes linearly), as the optimizer places them."""
    keys = {0: 0.0} | {step.index: float(step.slice) for step in steps if step.slice is not None}

    def at(phase: float) -> int | None:
        if phase < 0:
            return T - 1
        lo, hi = math.floor(phase), math.ceil(phase)
        if lo not in keys or hi not in keys:
            return None
        return int(round(keys[lo] + (phase - lo) * (keys[hi] - keys[lo])))

    out = []
    for e in entries:
        if e["symbol"] in SPAN_SYMBOLS and len(e["frames"]) == 2:
            first, last = at(e["start"]), at(e["end"])
            if first is not None and last is not None:
                out.append(Span(e["symbol"], (e["frames"][0], e["frames"][1]), first, max(first, last)))
    return tuple(out)


def read_plan(path: str | Path) -> PlanData:
    """Load and check a plan file; raises VerifyError (NoTrajectory if the plan has none)."""
    path = Path(path)
    try:
        doc = json.loads(path.read_text())
    except OSError as exc:
        raise VerifyError(f"cannot read plan {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise VerifyError(f"{path}: not a text file") from None
    except json.JSONDecodeError as exc:
        raise VerifyError(f"{path}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}") from None
    _validate(doc, path)
    scene = doc["inputs"]["scene"]
    scene_path = resolve_input(scene["path"], path)
    if scene_path is None:
        raise VerifyError(f"{path}: scene file '{scene['path']}' not found (looked in the current directory "
                          f"and in {path.parent})")
    traj = doc["trajectory"]
    if traj is None:
        raise NoTrajectory(f"{path}: the plan has no trajectory (the optimizer found none); it is not a valid plan")
    T, names = len(traj["times"]), tuple(traj["joint_names"])
    times = _array(traj["times"], (T,), "trajectory.times", path)
    if T > 1 and not (np.diff(times) > 0).all():
        s = int(np.argmin(np.diff(times) > 0))
        raise VerifyError(f"{path}: trajectory.times must increase strictly; slice {s + 1} is not after {s}")
    if len(set(names)) != len(names):
        raise VerifyError(f"{path}: trajectory.joint_names lists a joint twice")
    joints = _array(traj["joints"], (T, len(names)), "trajectory.joints", path)
    objects = {}
    for name, poses in traj["objects"].items():
        arr = _array(poses, (T, 7), f"trajectory.objects.{name}", path)
        norm = np.linalg.norm(arr[:, 3:], axis=1)
        if (norm < 1e-9).any():
            raise VerifyError(f"{path}: trajectory.objects.{name}: zero quaternion at slice {int(np.argmin(norm))}")
        arr[:, 3:] /= norm[:, None]
        objects[name] = arr
    warnings = _hash_warnings(scene, scene_path, path)
    steps = _steps(doc["skeleton"]["actions"], T, path)
    return PlanData(path, scene_path, times, names, joints, objects, _modes(traj["modes"], T, path),
                    _events(traj["events"], T, path), _physics(doc["settings"], path), tuple(warnings),
                    steps, _spans(doc["skeleton"]["entries"], steps, T))
