"""The start: slice 0 of the plan is the scene's own configuration (robot joints and object poses)."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from ...kin.joints import SLIDERS
from ..context import Context
from ..report import Finding
from ..rotations import relative_angle


def check_start(ctx: Context) -> Iterator[Finding]:
    """|q[0] - q_scene| per plan joint [rad or m]; per listed object, the position [m] and rotation
    angle [rad] of its slice-0 pose from the scene's."""
    model, t0 = ctx.world.model, float(ctx.times[0])
    for name in ctx.plan.joint_names:
        block = model.block(name)
        diff = abs(float(ctx.motion.q[0, block.start] - model.q0[block.start]))
        yield Finding("start joints", diff, (block.name,), 0, t0, unit="m" if block.type in SLIDERS else "rad",
                      detail=f"plan {ctx.motion.q[0, block.start]:.4g}, scene {model.q0[block.start]:.4g}")
    for i in ctx.motion.given:
        name = model.names[i]
        dp = float(np.linalg.norm(ctx.slices.pos[0, i] - ctx.home.pos[0, i]))
        da = float(relative_angle(ctx.home.rot[0, i], ctx.slices.rot[0, i]))
        yield Finding("start position", dp, (name,), 0, t0, detail="slice 0 vs the scene")
        yield Finding("start rotation", da, (name,), 0, t0, detail="slice 0 vs the scene")
