"""What a verification found: findings per kind of check, the verdict, and its text and JSON forms.

Every check yields `Finding`s (one per checked item, e.g. per mode segment or event, carrying that
item's worst slice), and the report keeps, per kind, the largest one: "kind: largest violation (where:
frames, slice)". A plan is valid when no finding exceeds the tolerance. One tolerance serves every
unit (m, rad, m/s, kg·m/s), as the optimizer's feasibility test does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Kind:
    """A kind of check: its name as printed, its unit, and what a violation means."""

    name: str
    unit: str
    meaning: str


KINDS: dict[str, Kind] = {k.name: k for k in (
    Kind("joint limits", "rad", "robot joint value beyond the scene's limits (m for prismatic joints)"),
    Kind("start joints", "rad", "robot joint value at slice 0 differs from the scene's"),
    Kind("start position", "m", "object position at slice 0 differs from the scene's"),
    Kind("start rotation", "rad", "object orientation at slice 0 differs from the scene's"),
    Kind("stable position", "m", "held/attached frame moved relative to its parent (or a body part relative "
                                  "to its body)"),
    Kind("stable rotation", "rad", "held/attached frame turned relative to its parent (or a body part relative "
                                   "to its body)"),
    Kind("attached position", "m", "attached piece moved relative to the piece it is attached to (from the "
                                    "scene or its attach keyframe until a break)"),
    Kind("attached rotation", "rad", "attached piece turned relative to the piece it is attached to"),
    Kind("rest position", "m", "placed (stableOn) or initial frame moved relative to its support"),
    Kind("rest rotation", "rad", "placed (stableOn) or initial frame turned relative to its support"),
    Kind("rest height", "m", "placed frame not at its resting height on the support's top"),
    Kind("flight", "m", "flying slice off the gravity parabola through its neighbouring slices"),
    Kind("flight rotation", "rad", "flying slice off constant angular velocity through its neighbours"),
    Kind("slide", "m", "sliding slice off the friction law through its neighbouring slices"),
    Kind("slide height", "m", "sliding frame not at its resting height on the support's top"),
    Kind("impulse momentum", "kg·m/s", "momentum change of the two frames of a hit does not cancel"),
    Kind("impulse direction", "m/s", "hit frame's velocity change not along the contact normal"),
    Kind("impulse energy", "m/s", "hit frame leaves faster than an elastic blow from the closing speed allows"),
    Kind("touch", "m", "|signed distance| of the two frames of a touch event"),
    Kind("attach touch", "m", "|signed distance| of the two regions of an attach at its keyframe"),
    Kind("inside", "m", "gripper point outside the object's shape"),
    Kind("above", "m", "object centre not over the support's top face"),
    Kind("collision", "m", "penetration depth of a contact pair outside intended contacts"),
)}


@dataclass(frozen=True)
class Finding:
    """The worst violation of one checked item: `amount` >= 0 in `unit`, at fractional slice `slice`."""

    kind: str
    amount: float
    frames: tuple[str, ...]
    slice: float | None = None
    time: float | None = None  # [s]
    unit: str = ""  # default: the kind's unit
    detail: str = ""

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"unknown finding kind '{self.kind}'; known: {', '.join(KINDS)}")
        if not self.unit:
            object.__setattr__(self, "unit", KINDS[self.kind].unit)

    def where(self) -> str:
        frames = ", ".join(self.frames)
        if self.slice is None:
            return frames
        s = f"{self.slice:g}" if float(self.slice).is_integer() else f"{self.slice:.3g}"
        at = f"slice {s}" + (f" at {self.time:.4g} s" if self.time is not None else "")
        return f"{frames}; {at}" if frames else at

    def to_json(self) -> dict:
        return {"kind": self.kind, "amount": _num(self.amount), "unit": self.unit, "frames": list(self.frames),
                "slice": self.slice, "time": self.time, "detail": self.detail}

    def __repr__(self) -> str:
        return f"Finding({self.kind}: {self.amount:.3g} {self.unit} ({self.where()}))"


@dataclass(frozen=True)
class Unchecked:
    """An item of the plan the verifier cannot judge, and why (reported, never silently skipped)."""

    note: str


def _num(x: float) -> float | str:
    return x if math.isfinite(x) else "inf"


@dataclass
class Report:
    """All findings of one plan, with the settings of the run."""

    plan: str
    scene: str
    slices: int
    duration: float  # [s] from the first to the last slice
    tolerance: float
    substeps: int
    findings: list[Finding] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    unchecked: list[str] = field(default_factory=list)  # items the verifier cannot judge, and why

    def worst(self, kind: str) -> Finding | None:
        found = [f for f in self.findings if f.kind == kind]
        return max(found, key=lambda f: f.amount) if found else None

    def failing(self, kind: str) -> list[Finding]:
        return [f for f in self.findings if f.kind == kind and not f.amount <= self.tolerance]

    @property
    def failed_kinds(self) -> list[str]:
        return [k for k in KINDS if self.failing(k)]

    @property
    def valid(self) -> bool:
        return not self.failed_kinds

    def to_text(self) -> str:
        lines = [f"verify {self.plan}: scene {self.scene}, {self.slices} slices over {self.duration:.3g} s, "
                 f"tolerance {self.tolerance:g}, {self.substeps} collision substep(s) between slices"]
        width = max(len(k) for k in KINDS)
        for name in KINDS:
            worst = self.worst(name)
            if worst is None:
                lines.append(f"  {name + ':':<{width + 1}} {'-':>9}          not applicable")
                continue
            failing = self.failing(name)
            status = "FAIL" if failing else "ok"
            count = sum(1 for f in self.findings if f.kind == name)
            tail = f"  [{len(failing)} of {count} over tolerance]" if failing else ""
            detail = f"  {worst.detail}" if worst.detail else ""
            where = f"({worst.where()})" if worst.where() else ""
            lines.append(f"  {name + ':':<{width + 1}} {worst.amount:9.3g} {worst.unit:<7} {status:<4} "
                         f"{where}{detail}{tail}".rstrip())
        for note in self.unchecked:
            lines.append(f"  not checked: {note}")
        if self.valid:
            lines.append("valid: no violation above the tolerance")
        else:
            lines.append(f"INVALID: {', '.join(self.failed_kinds)} above the tolerance")
        return "\n".join(lines)

    def to_json(self) -> dict:
        kinds = {}
        for name, kind in KINDS.items():
            worst = self.worst(name)
            kinds[name] = {"unit": kind.unit, "meaning": kind.meaning,
                           "checked": sum(f.kind == name for f in self.findings),
                           "failed": len(self.failing(name)), "ok": not self.failing(name),
                           "worst": worst.to_json() if worst else None}
        return {"plan": self.plan, "scene": self.scene, "valid": self.valid, "tolerance": self.tolerance,
                "substeps": self.substeps, "slices": self.slices, "duration": self.duration,
                "failed": self.failed_kinds, "kinds": kinds,
                "violations": [f.to_json() for f in sorted(self.findings, key=lambda f: -f.amount)
                               if not f.amount <= self.tolerance],
                "unchecked": self.unchecked, "warnings": self.warnings}

    def __repr__(self) -> str:
        return f"Report({self.plan}: {'valid' if self.valid else 'invalid: ' + ', '.join(self.failed_kinds)})"
