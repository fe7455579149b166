"""Resting frames stay put: `stableOn` and `initial` modes keep a constant pose relative to their support
(the world when it has none), a `stableOn` frame sits at its resting height on the support's top, and a
listed body no mode mentions never leaves the scene's pose."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from ..context import Context
from ..geometry import attached_roots
from ..report import Finding, Unchecked
from ..rotations import relative_angle


def resting_height(ctx: Context, support: str, frame: str) -> float | None:
    """Height [m] of frame's origin above support's origin when resting upright on it; None without shapes."""
    frames = ctx.scene.frames
    if frames[support].shape is None or frames[frame].shape is None:
        return None
    return float(ctx.world.resting_height(support, frame))


def _worst(ctx: Context, kind: str, values: np.ndarray, offset: int, frames: tuple[str, ...], detail: str) -> Finding:
    k = int(np.argmax(values))
    return Finding(kind, float(values[k]), frames, offset + k, float(ctx.times[offset + k]), detail=detail)


def check_rest(ctx: Context) -> Iterator[Finding | Unchecked]:
    for seg in ctx.segments("stableOn", "initial"):
        span = slice(seg.start, seg.end + 1)
        p, R = ctx.slices.relative(seg.parent, seg.frame)
        p, R = p[span], R[span]
        frames = (seg.frame, seg.parent) if seg.parent else (seg.frame,)
        ref = f"{seg.kind} pose at slice {seg.start}" + ("" if seg.parent else " (world)")
        yield _worst(ctx, "rest position", np.linalg.norm(p - p[0], axis=1), seg.start, frames, f"vs {ref}")
        yield _worst(ctx, "rest rotation", relative_angle(R[0], R), seg.start, frames, f"vs {ref}")
        if seg.kind != "stableOn":
            continue
        if seg.parent is None:
            yield Unchecked(f"stableOn {seg.frame} without a support (slices {seg.start}..{seg.end})")
            continue
        h = resting_height(ctx, seg.parent, seg.frame)
        if h is None:
            yield Unchecked(f"resting height of {seg.frame} on {seg.parent}: a frame without a shape")
            continue
        yield _worst(ctx, "rest height", np.abs(p[:, 2] - h), seg.start, frames,
                     f"height over the support's origin vs resting height {h:.4g} m")
    yield from _static(ctx)


def _static(ctx: Context) -> Iterator[Finding]:
    """Listed bodies without any mode: their first listed frame keeps the scene's world pose. A piece the
    scene attaches to a body with a mode moves with it (the attach check holds it to that body)."""
    model = ctx.world.model
    moded = attached_roots(model, ctx.scene, {model.rigid_root(m.frame) for m in ctx.plan.modes})
    seen: set[str] = set()
    for i in ctx.motion.given:
        name = model.names[i]
        root = model.rigid_root(name)
        if root in moded or root in seen:
            continue
        seen.add(root)
        dp = np.linalg.norm(ctx.slices.pos[:, i] - ctx.home.pos[0, i], axis=1)
        da = relative_angle(ctx.home.rot[0, i], ctx.slices.rot[:, i])
        yield _worst(ctx, "rest position", dp, 0, (name,), "no mode: must keep the scene's pose")
        yield _worst(ctx, "rest rotation", da, 0, (name,), "no mode: must keep the scene's pose")
