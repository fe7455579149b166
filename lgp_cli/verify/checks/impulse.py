"""Hits (`impulse A B` at slice s): momentum of the two frames is conserved, B is pushed along the
contact normal, and the blow adds no energy.

Velocities per frame: v⁻ = (p_s - p_{s-1})/h1, v⁺ = (p_{s+1} - p_s)/h2. Momentum violation
|m_A Δv_A + m_B Δv_B| [kg·m/s] with the scene's masses (`mass=`, default 1 kg). Direction violation
[m/s]: the part of Δv_B off the signed-distance normal n from A to B at slice s, |Δv_B × n|, or all of
|Δv_B| when it points against n.

When B slides on a table from slice s on, the table takes up the vertical part of the blow J n on B:
then m_B Δv_B,xy = J n_xy and m_A Δv_A = −J n. The momentum violation is the horizontal sum
m_A Δv_A,xy + m_B Δv_B,xy with, as third component, m_A Δv_A,z + J n_z for J = m_B n_xy · Δv_B / |n_xy|²;
the direction violation is Δv_B's horizontal part off n_xy.

Energy: with the closing speed w = (v_q − v_B⁻) · n before the blow, v_q the velocity of A's point at
B's centre at slice s (where that point, turning with A, was at slice s − 1), a restitution of at most
1 bounds the blow by J <= 2 w / (1/m_A + f/m_B), f = 1 (f = |n_xy|² for a slide). The violation [m/s]
is (J − that bound)/m_B: a ball cannot leap off a tool that stands still or draws back.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from ..context import Context
from ..geometry import distance_geometry, frame_distance
from ..report import Finding, Unchecked


def check_impulse(ctx: Context) -> Iterator[Finding | Unchecked]:
    t, T = ctx.times, ctx.plan.slices
    for ev in ctx.events("impulse"):
        a, b = ev.frames
        s = ev.slice
        if not 1 <= s <= T - 2:
            yield Unchecked(f"impulse {a} {b} at slice {s}: needs a slice before and after it")
            continue
        dv = {}
        for f in (a, b):
            p = ctx.slices.frame(f)[0]
            dv[f] = (p[s + 1] - p[s]) / (t[s + 1] - t[s]) - (p[s] - p[s - 1]) / (t[s] - t[s - 1])  # (3,) [m/s]
        ma, mb = ctx.mass(a), ctx.mass(b)
        (ga, _), (gb, _) = distance_geometry(ctx.world, a), distance_geometry(ctx.world, b)
        hit = frame_distance(ga, gb, (ctx.slices.pos[s, ctx.slices.index(a)], ctx.slices.rot[s, ctx.slices.index(a)]),
                             (ctx.slices.pos[s, ctx.slices.index(b)], ctx.slices.rot[s, ctx.slices.index(b)]))
        n = np.asarray(hit.normal, dtype=float)
        n = n / max(float(np.linalg.norm(n)), 1e-300)
        sliding = any(seg.frame == b and seg.start <= s + 1 <= seg.end for seg in ctx.segments("dynamicOn"))
        if sliding:
            flat = float(n[:2] @ n[:2])
            blow = mb * float(n[:2] @ dv[b][:2]) / max(flat, 1e-300)  # J
            residual = np.array([*(ma * dv[a][:2] + mb * dv[b][:2]), ma * dv[a][2] + blow * n[2]])
            seen = "horizontal m_A Δv_A + m_B Δv_B, m_A Δv_Az + J n_z"
            n_flat = n[:2] / max(np.sqrt(flat), 1e-300)
            along = float(dv[b][:2] @ n_flat)
            across = abs(float(dv[b][0] * n_flat[1] - dv[b][1] * n_flat[0]))
            normal = "the normal's horizontal part"
            reach = flat  # B's share of the blow's effect along n
        else:
            residual = ma * dv[a] + mb * dv[b]
            seen = "m_A Δv_A + m_B Δv_B"
            along = float(dv[b] @ n)
            across = float(np.linalg.norm(np.cross(dv[b], n)))
            normal = "the normal"
            blow, reach = mb * along, 1.0
        yield Finding("impulse momentum", float(np.linalg.norm(residual)), (a, b), s, float(t[s]),
                      detail=f"{seen} with m = {ma:g}, {mb:g} kg: {np.array2string(residual, precision=3)} kg·m/s")
        off = across if along >= 0 else float(np.linalg.norm(dv[b]))
        yield Finding("impulse direction", off, (a, b), s, float(t[s]),
                      detail=f"|Δv_B| {np.linalg.norm(dv[b]):.3g} m/s, {along:.3g} m/s along {normal} "
                             f"(distance {hit.distance:.3g} m)")
        ia, ib = ctx.slices.index(a), ctx.slices.index(b)
        Ra0, Ra1, pos = ctx.slices.rot[s - 1, ia], ctx.slices.rot[s, ia], ctx.slices.pos
        point_before = pos[s - 1, ia] + Ra0 @ Ra1.T @ (pos[s, ib] - pos[s, ia])  # A's point at B's centre
        closing = float((pos[s - 1, ib] - point_before) @ n) / (t[s] - t[s - 1])
        most = 2.0 * closing / (1.0 / ma + reach / mb)  # restitution 1: the blow gives back what it took
        yield Finding("impulse energy", max(blow - most, 0.0) / mb, (a, b), s, float(t[s]),
                      detail=f"blow {blow:.3g} N·s, at most {max(most, 0.0):.3g} N·s from closing at "
                             f"{closing:.3g} m/s")
