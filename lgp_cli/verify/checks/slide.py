"""Sliding (`dynamicOn`): the frame moves in the plane of its support's top at resting height, its
planar velocity obeying Coulomb friction (coefficient `settings.friction`, normal force m·g).

In the support's coordinates, with mean velocities v⁻ over [t_{s-1}, t_s] and v⁺ over [t_s, t_{s+1}]
and h̄ = (h1 + h2)/2, friction predicts v⁺ = v⁻ - μ g h̄ v⁻/|v⁻| while |v⁻| > μ g h̄, else rest (v⁺ = 0);
μ = 0 means constant velocity. The violation is the distance [m] of p_s from that prediction through
its neighbours, h1 h2 |v⁺ - v⁺_predicted| / (h1 + h2), the same measure as for flight, on the same
slices (`Context.physics_span`). Exact for constant deceleration; a frame that stops inside an
interval may show up to μ g h²/16 [m]. The support's own motion is not compensated (a support at
rest is exact).
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from ..context import Context
from ..report import Finding, Unchecked
from .rest import resting_height


def friction_residual(t: np.ndarray, xy: np.ndarray, mu_g: float) -> tuple[np.ndarray, np.ndarray]:
    """(n-2,) [m] distance of interior slices from the friction law, and v⁻ (n-2, 2) [m/s]."""
    h1, h2 = t[1:-1] - t[:-2], t[2:] - t[1:-1]
    v_in = (xy[1:-1] - xy[:-2]) / h1[:, None]
    v_out = (xy[2:] - xy[1:-1]) / h2[:, None]
    speed = np.linalg.norm(v_in, axis=1)
    dec = mu_g * 0.5 * (h1 + h2)
    keep = np.where(speed > dec, 1.0 - dec / np.maximum(speed, 1e-300), 0.0)
    predicted = v_in * keep[:, None]
    return h1 * h2 / (h1 + h2) * np.linalg.norm(v_out - predicted, axis=1), v_in


def check_slide(ctx: Context) -> Iterator[Finding | Unchecked]:
    mu_g = ctx.physics.friction * ctx.physics.gravity
    for seg in ctx.segments("dynamicOn"):
        if seg.parent is None:
            yield Unchecked(f"dynamicOn {seg.frame} without a support (slices {seg.start}..{seg.end})")
            continue
        span = slice(seg.start, seg.end + 1)
        p, _ = ctx.slices.relative(seg.parent, seg.frame)
        p = p[span]
        frames = (seg.frame, seg.parent)
        h = resting_height(ctx, seg.parent, seg.frame)
        if h is None:
            yield Unchecked(f"sliding height of {seg.frame} on {seg.parent}: a frame without a shape")
        else:
            off = np.abs(p[:, 2] - h)
            k = int(np.argmax(off))
            yield Finding("slide height", float(off[k]), frames, seg.start + k, float(ctx.times[seg.start + k]),
                          detail=f"height over the support's origin vs resting height {h:.4g} m")
        span = ctx.physics_span(seg)
        if span is None:
            yield Unchecked(f"dynamicOn {seg.frame} on slices {seg.start}..{seg.end}: too short for finite "
                            "differences")
            continue
        first, last = span
        r, _ = ctx.slices.relative(seg.parent, seg.frame)
        miss, v_in = friction_residual(ctx.times[first:last + 1], r[first:last + 1, :2], mu_g)
        k = int(np.argmax(miss))
        s = first + 1 + k
        yield Finding("slide", float(miss[k]), frames, s, float(ctx.times[s]),
                      detail=f"friction {ctx.physics.friction:g}, speed before {np.linalg.norm(v_in[k]):.3g} m/s")
