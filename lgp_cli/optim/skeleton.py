"""From decisions to a skeleton: canonical geometric entries with time intervals, in phases.

Decision k (1-based) has its keyframe at time k, the end of phase k. A literal with offset d starts at
k + d. A mode of frame B lasts until B's next mode starts (open-ended if none); a mode replaced at its
very start is dropped. A keyframe entry lasts an instant; a `during` entry lasts as long as the mode its
last frame is in when it starts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ..lang.vocabulary import GEO_SYMBOLS, GeoKind, GeoLiteral

OPEN = -1.0  # an entry that lasts to the end of the plan


@dataclass(frozen=True)
class SkeletonEntry:
    symbol: str
    frames: tuple[str, ...]
    start: float  # [phases]
    end: float  # [phases]; OPEN = to the end
    action: int  # 1-based index of the decision that created it

    @property
    def kind(self) -> GeoKind:
        return GEO_SYMBOLS[self.symbol].kind

    @property
    def subject(self) -> str:
        """The frame whose mode or constraint this is: the last one."""
        return self.frames[-1]

    def __str__(self) -> str:
        end = "end" if self.end == OPEN else f"{self.end:g}"
        return f"({self.symbol} {' '.join(self.frames)}) [{self.start:g}, {end}]"


def build_skeleton(geometry: Sequence[Sequence[GeoLiteral]]) -> list[SkeletonEntry]:
    """`geometry[k-1]` holds the canonical literals of decision k. Entries are sorted by start time."""
    timed = [(k + g.offset, k, i, g) for k, lits in enumerate(geometry, start=1) for i, g in enumerate(lits)]
    timed.sort(key=lambda e: (e[0], e[1], e[2]))
    modes = [e for e in timed if GEO_SYMBOLS[e[3].symbol].kind is GeoKind.MODE]
    mode_entries: list[SkeletonEntry] = []
    for j, (t, k, _, g) in enumerate(modes):
        later = [m[0] for m in modes[j + 1:] if m[3].frames[-1] == g.frames[-1]]
        end = later[0] if later else OPEN
        if end != OPEN and end <= t:
            continue  # replaced by another mode of the same frame at the same time
        mode_entries.append(SkeletonEntry(g.symbol, g.frames, t, end, k))
    out = list(mode_entries)
    for t, k, _, g in timed:
        kind = GEO_SYMBOLS[g.symbol].kind
        if kind is GeoKind.KEYFRAME:
            out.append(SkeletonEntry(g.symbol, g.frames, t, t, k))
        elif kind is GeoKind.DURING:
            active = [m for m in mode_entries if m.subject == g.frames[-1] and m.start <= t
                      and (m.end == OPEN or m.end > t)]
            end = active[-1].end if active else t
            out.append(SkeletonEntry(g.symbol, g.frames, t, end, k))
    out.sort(key=lambda e: (e.start, e.action))
    return out
