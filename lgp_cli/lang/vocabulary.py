"""The geometric vocabulary: canonical skeleton symbols and how RSS'18 `komo(...)` names map onto them.

A domain's effects carry geometric literals as tagged facts: `geo(stable X Y)` in our domains,
`komo(effFree X Y)` in RSS'18 files. Tagged facts live one decision step, so the literal marks the
action's keyframe. A literal's value, when numeric, is an offset in phases from that keyframe
(`geo(stableOn T Y)=1` starts one phase later); RSS'18 values are ignored, as the reference does.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class GeoKind(Enum):
    MODE = "mode"  # switches the last frame's kinematics from the keyframe until its next mode
    KEYFRAME = "keyframe"  # a constraint at the keyframe only
    DURING = "during"  # a constraint for as long as the last frame's current mode lasts


@dataclass(frozen=True)
class GeoSymbol:
    name: str
    arity: int
    kind: GeoKind
    doc: str


GEO_SYMBOLS: dict[str, GeoSymbol] = {s.name: s for s in (
    GeoSymbol("stable", 2, GeoKind.MODE, "B is rigidly fixed to A: one constant relative pose (grasp, attach)"),
    GeoSymbol("stableOn", 2, GeoKind.MODE, "B rests on the top of T: constant x, y, yaw (place)"),
    GeoSymbol("dynamic", 1, GeoKind.MODE, "B flies freely: acceleration = gravity (throw, hit, break)"),
    GeoSymbol("dynamicOn", 2, GeoKind.MODE, "B slides on the top of T: planar motion, optional Coulomb friction"),
    GeoSymbol("touch", 2, GeoKind.KEYFRAME, "A and B touch: signed distance 0"),
    GeoSymbol("inside", 2, GeoKind.KEYFRAME, "the point of gripper A lies inside object B"),
    GeoSymbol("above", 2, GeoKind.KEYFRAME, "the centre of A lies over the top face of B"),
    GeoSymbol("notAbove", 2, GeoKind.KEYFRAME, "the centre of A lies outside the footprint of B"),
    GeoSymbol("impulse", 2, GeoKind.KEYFRAME, "A hits B: momentum conserved, B's velocity change along the normal"),
    GeoSymbol("overlap", 2, GeoKind.KEYFRAME, "attach quality: cost grows as the contact overlap of A and B shrinks"),
    GeoSymbol("onSurface", 2, GeoKind.DURING, "B stays upright on the top plane of T (pushing, sliding a grasp)"),
    GeoSymbol("touchWhile", 2, GeoKind.DURING, "A and B keep touching (sliding along a wall)"),
)}


@dataclass(frozen=True)
class GeoLiteral:
    """A canonical geometric literal produced by a decision: symbol, frame names, phase offset."""

    symbol: str
    frames: tuple[str, ...]
    offset: float = 0.0

    def __str__(self) -> str:
        text = f"({self.symbol} {' '.join(self.frames)})"
        return text if self.offset == 0 else f"{text}@+{self.offset:g}"


# RSS'18 komo names: for each, the canonical literals as (symbol, argument indices, offset).
_Template = tuple[tuple[str, tuple[int, ...], float], ...]
KOMO_SYMBOLS: dict[str, tuple[tuple[int, ...], _Template]] = {
    # name: (accepted arities, template)
    "flagClear": ((1,), ()),
    "lift": ((1,), ()),
    "touch": ((2,), (("touch", (0, 1), 0.0),)),
    "inside": ((2,), (("inside", (0, 1), 0.0),)),
    "above": ((2,), (("above", (0, 1), 0.0),)),
    "notAbove": ((2,), (("notAbove", (0, 1), 0.0),)),
    "impulse": ((2,), (("impulse", (0, 1), 0.0),)),
    "effFree": ((2,), (("stable", (0, 1), 0.0),)),
    "effSlide": ((2,), (("stableOn", (0, 1), 0.0),)),
    "dynFree": ((1,), (("dynamic", (0,), 0.0),)),
    "dynSlide": ((2,), (("dynamicOn", (1, 0), 0.0),)),
    "fricSlide": ((2,), (("dynamicOn", (1, 0), 1.0),)),
    "dynVert": ((2,), (("dynamic", (0,), 0.0),)),
    "grasp": ((2,), (("inside", (0, 1), 0.0), ("stable", (0, 1), 0.0))),
    "handover": ((3,), (("inside", (2, 1), 0.0), ("stable", (2, 1), 0.0))),
    "place": ((2, 3), ()),  # arity-dependent: see komo_to_geo
    "push": ((3,), (("touch", (0, 1), 0.0), ("stable", (0, 1), 0.0), ("onSurface", (2, 1), 0.0),
                    ("stableOn", (2, 1), 1.0))),
    "graspSlide": ((3,), (("inside", (0, 1), 0.0), ("stable", (0, 1), 0.0), ("onSurface", (2, 1), 0.0))),
    # tagged forms `komoXxx(args)`
    "SlideAlong": ((3,), (("touch", (0, 1), 0.0), ("stable", (0, 1), 0.0), ("touchWhile", (2, 1), 0.0))),
    "Throw": ((1,), (("dynamic", (0,), 0.0),)),
    "Hit": ((2, 3), ()),  # arity-dependent
    "Drop": ((2, 3), ()),  # arity-dependent
    "Attach": ((3,), (("touch", (1, 2), 0.0), ("stable", (1, 2), 0.0))),
}


def komo_to_geo(name: str, args: tuple[str, ...]) -> tuple[GeoLiteral, ...]:
    """Canonical literals for an RSS'18 komo symbol (raises KeyError/ValueError on unknown/arity)."""
    arities, template = KOMO_SYMBOLS[name]
    if len(args) not in arities:
        raise ValueError(f"komo symbol '{name}' takes {' or '.join(map(str, arities))} arguments, got {len(args)}")
    if name == "place":
        obj, support = args[-2], args[-1]
        return (GeoLiteral("above", (obj, support)), GeoLiteral("stableOn", (support, obj)))
    if name == "Hit":
        bat, obj = args[0], args[1]
        flight = GeoLiteral("dynamicOn", (args[2], obj)) if len(args) == 3 else GeoLiteral("dynamic", (obj,))
        return (GeoLiteral("touch", (bat, obj)), GeoLiteral("impulse", (bat, obj)), flight)
    if name == "Drop":
        return (GeoLiteral("notAbove", (args[0], args[-1])), GeoLiteral("dynamic", (args[0],)))
    return tuple(GeoLiteral(sym, tuple(args[i] for i in idx), off) for sym, idx, off in template)


def is_geometric_tag(tag: str) -> bool:
    return tag in ("geo", "komo") or (tag.startswith("komo") and len(tag) > 4)


def known_komo_names() -> str:
    return ", ".join(sorted(n for n in KOMO_SYMBOLS if n[0].islower()))


def known_geo_names() -> str:
    return ", ".join(GEO_SYMBOLS)
