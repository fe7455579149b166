"""How far a robot frame can reach: a lower bound on its distance to a point over every configuration.

The frame hangs below a chain of hinges whose top one turns about an axis fixed in the world. The
next hinge's origin (on its own axis, fixed on the top hinge's link) can only circle that axis; from
there the frame is at most the sum of distances between points that no joint between them changes:
two points fixed on links i < j keep their distance when every hinge between them turns about an
axis through one of the two (a roll along an arm segment). The triangle inequality makes the
distance from the circle minus that sum a bound (joint limits ignored, so it is sound, not tight).
A chain with a joint other than a hinge (a slider, a mobile base) has no bound.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .fk import Kinematics
from .joints import DEFAULT_AXIS, HINGES
from .model import KinModel


@dataclass(frozen=True)
class ReachBound:
    origin: np.ndarray  # (3,) a point of the top hinge's axis [m]
    axis: np.ndarray  # (3,) its unit direction
    radius: float  # [m] of the circle the next point describes about the axis
    height: float  # [m] of that circle along the axis from `origin`
    length: float  # [m] the frame's greatest distance from the circling point

    def gap(self, point: np.ndarray) -> float:
        """A lower bound [m] on the distance from the frame to `point` (negative: within reach)."""
        d = np.asarray(point, dtype=float) - self.origin
        along = float(d @ self.axis)
        across = float(np.linalg.norm(d - along * self.axis))
        return float(np.hypot(across - self.radius, along - self.height) - self.length)

    def __repr__(self) -> str:
        return f"ReachBound(radius {self.radius:.3f} m, length {self.length:.3f} m)"


def _on_axis(point: np.ndarray, origin: np.ndarray, axis: np.ndarray) -> bool:
    d = point - origin
    return bool(np.linalg.norm(d - (d @ axis) * axis) < 1e-9)


def reach_bound(model: KinModel, home: Kinematics, frame: str) -> ReachBound | None:
    """The bound of `frame` from the model at its home configuration `home` (slice 0), or None."""
    chain = []  # hinge frames from `frame` up to the root
    i = model.index[frame]
    while i >= 0:
        joint = model.frames[i].joint
        if joint is not None and joint.type.dofs > 0:
            if joint.type not in HINGES or joint.mimic is not None:
                return None
            chain.append(i)
        i = int(model.parent[i])
    if not chain:
        return None
    chain.reverse()
    origins = home.position(chain)[0]  # a hinge frame's origin lies on its axis, fixed on both of its links
    axes = np.array([home.rotation(j)[0] @ np.asarray(model.frames[j].joint.axis or DEFAULT_AXIS[
        model.frames[j].joint.type], dtype=float) for j in chain])
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    # points after the top hinge: hinge k's origin, fixed on links k - 1 and k; the frame, on link m - 1
    points = [origins[k] for k in range(1, len(chain))] + [home.position(frame)[0]]
    first_link = list(range(0, len(chain) - 1)) + [len(chain) - 1]
    last_link = list(range(1, len(chain))) + [len(chain) - 1]
    length, a = 0.0, 0
    while a < len(points) - 1:
        b = a + 1
        for c in range(len(points) - 1, a, -1):  # the farthest point whose distance from a no hinge between changes
            between = range(last_link[a] + 1, first_link[c] + 1)
            if all(_on_axis(points[a], origins[k], axes[k]) or _on_axis(points[c], origins[k], axes[k])
                   for k in between):
                b = c
                break
        length += float(np.linalg.norm(points[b] - points[a]))
        a = b
    d = points[0] - origins[0]
    along = float(d @ axes[0])
    radius = float(np.linalg.norm(d - along * axes[0]))
    return ReachBound(origins[0].copy(), axes[0].copy(), radius, along, length)
