"""Free flight (`dynamic`): positions follow gravity and orientations a constant angular velocity.

Finite differences over non-uniform times at every slice s of the mode but its last, plus the slice
that starts it (its predecessor takes part: a release may not jump; see `Context.physics_span`). With
h1 = t_s - t_{s-1}, h2 = t_{s+1} - t_s, the acceleration estimate is
a_s = 2 ((p_{s+1} - p_s)/h2 - (p_s - p_{s-1})/h1) / (h1 + h2), and the violation is the distance [m]
of p_s from the parabola with acceleration g through p_{s-1} and p_{s+1}: exactly h1 h2 |a_s - g| / 2.
The rotation violation [rad] is the angle between R_s and the constant-rate geodesic from R_{s-1} to
R_{s+1} at t_s. The last slice is not checked: the next one is the landing (a switch that stops the
frame); neither is the first after an impulse on the frame (`impulse.py` checks that velocity change).
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from ..context import Context
from ..report import Finding, Unchecked
from ..rotations import exp, log, relative_angle


def second_differences(t: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Acceleration estimates a (n-2, 3) [m/s²] at interior slices, and the steps h1, h2 (n-2,) [s]."""
    h1, h2 = t[1:-1] - t[:-2], t[2:] - t[1:-1]
    a = 2.0 * ((p[2:] - p[1:-1]) / h2[:, None] - (p[1:-1] - p[:-2]) / h1[:, None]) / (h1 + h2)[:, None]
    return a, h1, h2


def rotation_residual(t: np.ndarray, R: np.ndarray) -> np.ndarray:
    """(n-2,) [rad]: R_s against the constant angular velocity path from R_{s-1} to R_{s+1}."""
    h1, h2 = t[1:-1] - t[:-2], t[2:] - t[1:-1]
    phi = log(R[2:] @ np.swapaxes(R[:-2], -1, -2))  # (n-2, 3) world rotation vector over h1 + h2
    predicted = exp(phi * (h1 / (h1 + h2))[:, None]) @ R[:-2]
    return relative_angle(predicted, R[1:-1])


def check_flight(ctx: Context) -> Iterator[Finding | Unchecked]:
    g = np.array([0.0, 0.0, -ctx.physics.gravity])
    for seg in ctx.segments("dynamic"):
        span = ctx.physics_span(seg)
        if span is None:
            yield Unchecked(f"dynamic {seg.frame} on slices {seg.start}..{seg.end}: too short for finite differences")
            continue
        first, last = span
        rows = slice(first, last + 1)
        t = ctx.times[rows]
        p, R = ctx.slices.frame(seg.frame)
        a, h1, h2 = second_differences(t, p[rows])
        miss = 0.5 * h1 * h2 * np.linalg.norm(a - g, axis=1)  # (n-2,) [m]
        k = int(np.argmax(miss))
        s = first + 1 + k
        yield Finding("flight", float(miss[k]), (seg.frame,), s, float(ctx.times[s]),
                      detail=f"acceleration {np.array2string(a[k], precision=3)} m/s² vs gravity "
                             f"{ctx.physics.gravity:g} m/s² down")
        spin = rotation_residual(t, R[rows])
        k = int(np.argmax(spin))
        s = first + 1 + k
        yield Finding("flight rotation", float(spin[k]), (seg.frame,), s, float(ctx.times[s]),
                      detail="vs constant angular velocity")
