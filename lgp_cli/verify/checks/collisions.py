"""Collisions: no contact pair of the world penetrates deeper than the tolerance, at any slice or at
the points interpolated between slices (joints linear, object poses lerp/slerp; `substeps` per interval).

Pairs: the world's robot self-pairs (its own exclusions: one link, adjacent links, touching at home)
plus every pair with a non-robot shape, except shapes of one rigid body. Left out where they are
intended: a frame's group and its parent's group (see `geometry.group_of`) while a stable, stableOn or
dynamicOn mode holds at either neighbouring slice; the two frames of a touch or impulse event from the
slice before to the slice after it (exclusive), and those of the skeleton's span contacts (onSurface,
touchWhile, inside: a pushed ball and its table) over their span, the same way; and a pair while its
relative pose is the scene's start pose within the tolerance (then its distance is the scene's own,
e.g. a bucket on the table). Pairs whose bounding spheres are apart are not queried. The amount is
the penetration depth max(-d, 0) [m].
"""

from __future__ import annotations

from collections.abc import Iterator
from itertools import combinations

import numpy as np

from ...kin.distance import DistanceQuery
from ...kin.pairs import ShapePair
from ..context import Context
from ..geometry import Group, bounding_radius
from ..motion import Points, Snapshot
from ..report import Finding

INTENDED_MODES = ("stable", "stableOn", "dynamicOn")
INTENDED_EVENTS = ("touch", "impulse")
CHUNK = 64  # points per vectorized block (bounds memory: CHUNK x pairs x 3 x 3)


def contact_pairs(ctx: Context) -> list[ShapePair]:
    """The pairs to check (see module docstring)."""
    robot, model = ctx.motion.is_robot, ctx.world.model
    pairs = [(a, b) for a, b in ctx.world.pairs if robot[a.index] and robot[b.index]]
    for a, b in combinations(ctx.world.shapes, 2):
        if robot[a.index] and robot[b.index]:
            continue
        if not robot[a.index] and not robot[b.index] and model.rigid_root(a.frame) == model.rigid_root(b.frame):
            continue
        pairs.append((a, b))
    return pairs


def intended(ctx: Context, pairs: list[ShapePair], label: np.ndarray) -> np.ndarray:
    """(P, NP) True where a pair is an intended contact at the point with fractional slice `label` (P,)."""
    by_groups: dict[frozenset[Group], list[int]] = {}
    for k, (a, b) in enumerate(pairs):
        by_groups.setdefault(frozenset((ctx.group(a.frame), ctx.group(b.frame))), []).append(k)
    spans: list[tuple[str, str, int, int]] = [(m.frame, m.parent, m.start, m.end)
                                              for m in ctx.segments(*INTENDED_MODES) if m.parent is not None]
    spans += [(e.frames[0], e.frames[1], e.slice, e.slice) for e in ctx.plan.events if e.symbol in INTENDED_EVENTS]
    spans += [(c.frames[0], c.frames[1], c.first, c.last) for c in ctx.plan.spans]
    out = np.zeros((len(label), len(pairs)), dtype=bool)
    for x, y, first, last in spans:
        cols = by_groups.get(frozenset((ctx.group(x), ctx.group(y))), [])
        rows = (label > first - 1) & (label < last + 1)
        out[np.ix_(rows, cols)] = True
    return out


def _relative(snap: Snapshot, a: np.ndarray, b: np.ndarray, rows: slice) -> tuple[np.ndarray, np.ndarray]:
    """Pose of b in a's coordinates for frame index arrays a, b (NP,): (p, NP, 3), (p, NP, 3, 3)."""
    Ra, Rb = snap.rot[rows][:, a], snap.rot[rows][:, b]
    RaT = np.swapaxes(Ra, -1, -2)
    d = snap.pos[rows][:, b] - snap.pos[rows][:, a]
    return np.einsum("pkij,pkj->pki", RaT, d), RaT @ Rb


def _links(ctx: Context, pair: ShapePair) -> str:
    """Robot link names of the pair's shapes, e.g. '; left_wrist_collision0 on link left_wrist'."""
    model = ctx.world.model
    on = [f"{s.frame} on link {model.link_name(s.frame)}" for s in pair if ctx.motion.is_robot[s.index]]
    return f"; {', '.join(on)}" if on else ""


def check_collisions(ctx: Context) -> Iterator[Finding]:
    pairs = contact_pairs(ctx)
    points = Points.with_substeps(ctx.plan.slices, ctx.substeps)
    if not pairs:
        yield Finding("collision", 0.0, (), detail="no contact pairs in the scene")
        return
    snap = ctx.motion.at(points)
    a = np.array([p[0].index for p in pairs])
    b = np.array([p[1].index for p in pairs])
    reach = np.array([bounding_radius(p[0].shape, ctx.world) + bounding_radius(p[1].shape, ctx.world) for p in pairs])
    p0, R0 = _relative(ctx.home, a, b, slice(0, 1))  # (1, NP, 3), (1, NP, 3, 3) the scene's start
    skip = intended(ctx, pairs, points.label)  # (P, NP)
    tol = ctx.tolerance
    for c in range(0, len(points), CHUNK):
        rows = slice(c, min(c + CHUNK, len(points)))
        p, R = _relative(snap, a, b, rows)
        same = (np.linalg.norm(p - p0, axis=-1) <= tol) & (np.linalg.norm(R - R0, axis=(-2, -1)) <= tol * np.sqrt(2))
        apart = np.linalg.norm(p, axis=-1) > reach
        skip[rows] |= same | apart
    queries: dict[int, DistanceQuery] = {}
    worst_d = np.full(len(pairs), np.inf)
    worst_at = np.zeros(len(pairs), dtype=int)
    for i, k in np.argwhere(~skip):
        q = queries.get(k)
        if q is None:
            q = queries[k] = DistanceQuery(pairs[k][0].geometry, pairs[k][1].geometry)
        d = q(snap.rot[i, a[k]], snap.pos[i, a[k]], snap.rot[i, b[k]], snap.pos[i, b[k]]).distance
        if d < worst_d[k]:
            worst_d[k], worst_at[k] = d, i
    checked = np.flatnonzero(np.isfinite(worst_d))
    if checked.size == 0:
        yield Finding("collision", 0.0, (), detail=f"{len(pairs)} pairs at {len(points)} points: none came within "
                                                    "reach outside intended contacts")
        return
    for k in checked[np.argsort(worst_d[checked], kind="stable")]:  # closest first: among ties the report shows it
        i = worst_at[k]
        lo, w = int(points.lo[i]), float(points.w[i])
        between = f", between slices {lo} and {lo + 1}" if w > 0 else ""
        yield Finding("collision", max(-float(worst_d[k]), 0.0), (pairs[k][0].frame, pairs[k][1].frame),
                      float(points.label[i]), float(snap.times[i]),
                      detail=f"signed distance {worst_d[k]:.3g} m{between}{_links(ctx, pairs[k])}")
