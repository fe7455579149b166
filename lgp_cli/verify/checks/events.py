"""Keyframe contacts at their slice: `touch A B` (signed distance 0), `inside G B` (G's origin inside
B's shape) and `above B T` (B's origin over T's top face, in T's x-y extent). All in metres."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from ...lang.scene import ShapeType
from ..context import Context
from ..geometry import distance_geometry, frame_distance, point_geometry
from ..report import Finding, Unchecked

_BOXES = (ShapeType.box, ShapeType.ssBox)


def _pose(ctx: Context, frame: str, s: int) -> tuple[np.ndarray, np.ndarray]:
    i = ctx.slices.index(frame)
    return ctx.slices.pos[s, i], ctx.slices.rot[s, i]


def check_touch(ctx: Context) -> Iterator[Finding]:
    for ev in ctx.events("touch"):
        a, b = ev.frames
        (ga, ka), (gb, kb) = distance_geometry(ctx.world, a), distance_geometry(ctx.world, b)
        hit = frame_distance(ga, gb, _pose(ctx, a, ev.slice), _pose(ctx, b, ev.slice))
        used = "" if ka == kb == "shape" else f" ({a}: {ka}, {b}: {kb})"
        yield Finding("touch", abs(float(hit.distance)), (a, b), ev.slice, float(ctx.times[ev.slice]),
                      detail=f"signed distance {hit.distance:.3g} m{used}")


def check_inside(ctx: Context) -> Iterator[Finding | Unchecked]:
    for ev in ctx.events("inside"):
        g, b = ev.frames
        shape = ctx.scene.frames[b].shape
        if shape is None or shape.type in (ShapeType.marker, ShapeType.pointCloud):
            yield Unchecked(f"inside {g} {b} at slice {ev.slice}: {b} has no shape")
            continue
        pb, Rb = _pose(ctx, b, ev.slice)
        pg, _ = _pose(ctx, g, ev.slice)
        x = Rb.T @ (pg - pb)  # gripper point in B's coordinates
        if shape.type in _BOXES:
            out = float(np.max(np.abs(x) - 0.5 * np.asarray(shape.size[:3])))
        elif shape.type == ShapeType.sphere:
            out = float(np.linalg.norm(x) - shape.size[-1])
        else:
            geometry, _ = distance_geometry(ctx.world, b)
            out = float(frame_distance(point_geometry(), geometry, (pg, np.eye(3)), (pb, Rb)).distance)
        yield Finding("inside", max(out, 0.0), (g, b), ev.slice, float(ctx.times[ev.slice]),
                      detail=f"point {np.array2string(x, precision=3)} m in {b}'s coordinates")


def check_above(ctx: Context) -> Iterator[Finding | Unchecked]:
    for ev in ctx.events("above"):
        b, support = ev.frames
        shape = ctx.scene.frames[support].shape
        pt, Rt = _pose(ctx, support, ev.slice)
        x = Rt.T @ (_pose(ctx, b, ev.slice)[0] - pt)
        if shape is not None and shape.type in _BOXES:
            out = float(np.max(np.abs(x[:2]) - 0.5 * np.asarray(shape.size[:2])))
        elif shape is not None and shape.type in (ShapeType.sphere, ShapeType.cylinder):
            out = float(np.linalg.norm(x[:2]) - shape.size[-1])
        else:
            yield Unchecked(f"above {b} {support} at slice {ev.slice}: {support} has no box, cylinder or sphere")
            continue
        yield Finding("above", max(out, 0.0), (b, support), ev.slice, float(ctx.times[ev.slice]),
                      detail=f"centre at x, y = {x[0]:.3g}, {x[1]:.3g} m in {support}'s coordinates")
