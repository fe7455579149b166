"""Stable modes (grasp, attach): the frame keeps a constant pose relative to its parent over the mode;
and the parts of one rigid body keep the scene's pose relative to each other throughout."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from ..context import Context
from ..report import Finding, Unchecked
from ..rotations import relative_angle


def _drift(ctx: Context, p: np.ndarray, R: np.ndarray, p0: np.ndarray, R0: np.ndarray, offset: int,
           frames: tuple[str, ...], detail: str) -> Iterator[Finding]:
    """Worst distance [m] and angle [rad] of relative poses (n, 3), (n, 3, 3) from a reference (3,), (3, 3)."""
    dp = np.linalg.norm(p - p0, axis=1)  # (n,)
    da = relative_angle(R0, R)  # (n,)
    for kind, values in (("stable position", dp), ("stable rotation", da)):
        k = int(np.argmax(values))
        yield Finding(kind, float(values[k]), frames, offset + k, float(ctx.times[offset + k]), detail=detail)


def check_stable(ctx: Context) -> Iterator[Finding | Unchecked]:
    for seg in ctx.segments("stable"):
        if seg.parent is None:
            yield Unchecked(f"stable {seg.frame} without a parent (slices {seg.start}..{seg.end})")
            continue
        p, R = ctx.slices.relative(seg.parent, seg.frame)
        span = slice(seg.start, seg.end + 1)
        yield from _drift(ctx, p[span], R[span], p[seg.start], R[seg.start], seg.start, (seg.frame, seg.parent),
                          f"relative pose vs slice {seg.start}")
    yield from _bodies(ctx)


def _bodies(ctx: Context) -> Iterator[Finding]:
    """Listed frames of one rigid body (no mode of their own) keep the scene's relative pose."""
    model = ctx.world.model
    own_modes = {m.frame for m in ctx.plan.modes}
    first: dict[str, str] = {}
    for i in ctx.motion.given:
        name = model.names[i]
        root = model.rigid_root(name)
        if root not in first:
            first[root] = name
            continue
        if name in own_modes:
            continue
        ref = first[root]
        p, R = ctx.slices.relative(ref, name)
        p0, R0 = ctx.home.relative(ref, name)
        yield from _drift(ctx, p, R, p0[0], R0[0], 0, (name, ref), f"parts of body {root} vs the scene")
