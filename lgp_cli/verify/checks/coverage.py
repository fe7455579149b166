"""What the verifier cannot judge, said out loud: unknown mode kinds and event symbols, slices of a
moded frame that no mode covers, and modes of one frame that overlap by more than a switch slice."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from ..context import MODE_KINDS, Context
from ..report import Unchecked

EVENT_SYMBOLS = ("touch", "inside", "above", "impulse")


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Inclusive (first, last) index ranges where mask is True."""
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return []
    breaks = np.flatnonzero(np.diff(idx) > 1)
    starts, ends = np.r_[idx[0], idx[breaks + 1]], np.r_[idx[breaks], idx[-1]]
    return list(zip(starts.tolist(), ends.tolist()))


def check_coverage(ctx: Context) -> Iterator[Unchecked]:
    for m in ctx.plan.modes:
        if m.kind not in MODE_KINDS:
            yield Unchecked(f"mode '{m.kind}' of {m.frame} (slices {m.start}..{m.end}); known: {', '.join(MODE_KINDS)}")
    for e in ctx.plan.events:
        if e.symbol not in EVENT_SYMBOLS:
            yield Unchecked(f"event '{e.symbol} {' '.join(e.frames)}' at slice {e.slice}; known: "
                            f"{', '.join(EVENT_SYMBOLS)}")
    T = ctx.plan.slices
    for frame in dict.fromkeys(m.frame for m in ctx.plan.modes):
        count = np.zeros(T, dtype=int)
        for m in ctx.plan.modes:
            if m.frame == frame:
                count[m.start:m.end + 1] += 1
        for a, b in _runs(count == 0):
            yield Unchecked(f"{frame} has no mode on slices {a}..{b}")
        for a, b in _runs(count > 1):
            if b > a:
                yield Unchecked(f"{frame} has overlapping modes on slices {a}..{b}")
