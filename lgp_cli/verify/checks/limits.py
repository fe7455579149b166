"""Joint limits: every robot joint value of the plan within the scene's [lower, upper] limits."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from ...kin.joints import SLIDERS
from ..context import Context
from ..report import Finding


def check_joint_limits(ctx: Context) -> Iterator[Finding]:
    """Per plan joint, the largest excess [rad, m for prismatic joints] beyond its limits over all slices."""
    model, q = ctx.world.model, ctx.motion.q  # q (T, n)
    for name in ctx.plan.joint_names:
        block = model.block(name)
        i = block.start
        lo, hi = model.limits[i]
        over = np.maximum(np.maximum(lo - q[:, i], q[:, i] - hi), 0.0)  # (T,)
        s = int(np.argmax(over))
        limits = f"[{lo:.4g}, {hi:.4g}]" if np.isfinite([lo, hi]).all() else "no limits"
        yield Finding("joint limits", float(over[s]), (block.name,), s, float(ctx.times[s]),
                      unit="m" if block.type in SLIDERS else "rad", detail=f"value {q[s, i]:.4g}, limits {limits}")
