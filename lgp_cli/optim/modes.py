"""Skeleton modes on a time grid: the kinematic switches and the mode segment of every object.

`stable A B` hangs B (with its rigid group) under A by a free joint whose value is one variable block
for the whole mode; `stableOn T B` and `dynamicOn T B` put B on T's top face (x, y, yaw); `dynamic B`
frees B in the world. Stable modes share one block across their slices, dynamic ones have a block
per slice (see `layout.py`).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..kin.switch import Switch, free_flight, free_relative
from ..kin.world import World
from ..lang.vocabulary import GeoKind
from .result import ModeSegment
from .skeleton import OPEN, SkeletonEntry
from .timing import TimeGrid

STABLE_KINDS = frozenset({"stable", "stableOn", "initial"})
DYNAMIC_KINDS = frozenset({"dynamic", "dynamicOn"})


@dataclass(frozen=True)
class ModePlan:
    switches: tuple[tuple[int, Switch], ...]  # (slice, switch), a switch holds from its slice on
    segments: tuple[ModeSegment, ...]  # every mode of every switched object, in time order

    def segment_at(self, frame: str, s: int) -> ModeSegment | None:
        for seg in self.segments:
            if seg.frame == frame and seg.start <= s <= seg.end:
                return seg
        return None


def _switch(world: World, entry: SkeletonEntry) -> Switch:
    if entry.symbol == "stable":
        return free_relative(entry.frames[1], entry.frames[0])
    if entry.symbol in ("stableOn", "dynamicOn"):
        return world.place_on(entry.frames[1], entry.frames[0])
    if entry.symbol == "dynamic":
        return free_flight(entry.frames[0])
    raise ValueError(f"'{entry.symbol}' is not a mode")  # pragma: no cover - vocabulary guarantees


def entry_slices(grid: TimeGrid, entry: SkeletonEntry) -> tuple[int, int]:
    """The first and last slice of an entry that lasts to a later switch: from its start up to the slice
    before that switch, where the object is in its next mode (to the last slice if it stays open);
    last < first for an instantaneous literal."""
    first = max(grid.slice_of(entry.start), 0)
    return first, grid.T - 1 if entry.end == OPEN else grid.slice_of(entry.end) - 1


def plan_modes(world: World, entries: list[SkeletonEntry], grid: TimeGrid) -> ModePlan:
    switches: list[tuple[int, Switch]] = []
    segments: list[ModeSegment] = []
    first_start: dict[str, int] = {}
    for entry in entries:
        if entry.kind is not GeoKind.MODE:
            continue
        start, end = entry_slices(grid, entry)
        if start > grid.T - 1 or end < start:
            continue
        frame = entry.subject
        parent = None if entry.symbol == "dynamic" else entry.frames[0]
        switches.append((start, _switch(world, entry)))
        segments.append(ModeSegment(frame, entry.symbol, parent, start, end))
        first_start.setdefault(frame, start)
    for frame, start in first_start.items():
        if start > 0:
            parent = world.scene.frames[world.model.rigid_root(frame)].parent
            segments.append(ModeSegment(frame, "initial", parent, 0, start - 1))
    segments.sort(key=lambda seg: (seg.start, seg.frame))
    return ModePlan(tuple(switches), tuple(segments))
