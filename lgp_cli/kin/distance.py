"""Signed distances between shapes (coal), with witness points, normal and Jacobian.

Sign convention: d > 0 separated, d < 0 penetrating (d = -depth). Witness points p_a on shape a and
p_b on shape b, unit normal n from a to b, so that d = n · (p_b - p_a) in both cases. The Jacobian is
taken through the witness points as RAI does, d d/dq = n^T (J_b(p_b) - J_a(p_a)), with J_x(p) the
Jacobian of point p fixed on x's link: exact wherever the nearest points are unique (smooth shapes,
generic poses), a valid subgradient at face-face contacts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .fk import Kinematics
from .shapes import CollisionShape


@dataclass(frozen=True, eq=False)
class Proximity:
    """One signed-distance result: distance [m], witness points (3,) [m] and the a-to-b unit normal (3,)."""

    distance: float
    point_a: np.ndarray
    point_b: np.ndarray
    normal: np.ndarray

    def __repr__(self) -> str:
        return f"Proximity(d={self.distance:.4g} m)"


class DistanceQuery:
    """A reusable signed-distance query for one pair of coal geometries (keeps coal's solver warm).

    Tolerances are tight (1e-10 m) so distance Jacobians can be checked against finite differences.
    """

    def __init__(self, geometry_a, geometry_b, tolerance: float = 1e-10) -> None:
        import coal

        self._geometries = (geometry_a, geometry_b)  # coal's functor holds them by pointer only
        self._compute = coal.ComputeDistance(geometry_a, geometry_b)
        self._request = coal.DistanceRequest()
        self._request.enable_signed_distance = True
        self._request.gjk_tolerance = tolerance
        self._request.epa_tolerance = tolerance
        self._result = coal.DistanceResult()
        self._identity = coal.Transform3s()
        self._pose, self._pose_b = coal.Transform3s(), coal.Transform3s()  # reused: setting a transform
        # costs a quarter of constructing one

    def __call__(self, R_a: np.ndarray, p_a: np.ndarray, R_b: np.ndarray, p_b: np.ndarray) -> Proximity:
        """Distance between the shapes at world poses (R (3, 3), p (3,)) of their frames."""
        result, pose_a, pose_b = self._result, self._pose, self._pose_b
        result.clear()
        pose_a.setTransform(R_a, p_a)
        pose_b.setTransform(R_b, p_b)
        self._compute(pose_a, pose_b, self._request, result)
        return Proximity(result.min_distance, result.getNearestPoint1(), result.getNearestPoint2(),
                         result.normal.copy())

    def relative(self, R: np.ndarray, p: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        """(distance, a's witness point, a-to-b normal), the two vectors in a's coordinates, for b at
        pose (R, p) relative to a. b's witness point is point_a + distance · normal. For inner loops:
        one transform and no result object per call (the caller turns poses relative in one batch).
        Both vectors are copies: coal's `normal` is a view of the reused result."""
        result, pose = self._result, self._pose
        result.clear()
        pose.setTransform(R, p)
        self._compute(self._identity, pose, self._request, result)
        return result.min_distance, result.getNearestPoint1(), result.normal.copy()

    def __repr__(self) -> str:
        return f"DistanceQuery(tolerance={self._request.gjk_tolerance:g})"


def bounding_box(geometry) -> np.ndarray:
    """(6,): centre and half extents [m] of a coal geometry's bounding box in its frame's coordinates
    (axis-aligned there; a swept-sphere radius included)."""
    geometry.computeLocalAABB()
    box = geometry.aabb_local
    lo, hi = np.asarray(box.min_, dtype=float), np.asarray(box.max_, dtype=float)
    return np.concatenate(((lo + hi) / 2, (hi - lo) / 2))


def bounding_sphere(geometry) -> tuple[np.ndarray, float]:
    """Centre (3,) in the shape's frame [m] and radius [m] of a sphere around a coal geometry's local
    bounding box (swept-sphere radius included)."""
    geometry.computeLocalAABB()
    return np.asarray(geometry.aabb_center, dtype=float).copy(), float(geometry.aabb_radius)


def box_gaps(R_a: np.ndarray, p_a: np.ndarray, box_a: np.ndarray, R_b: np.ndarray, p_b: np.ndarray,
             box_b: np.ndarray) -> np.ndarray:
    """(k,) lower bounds of the distances of k shape pairs from their frames' poses (R (k, 3, 3),
    p (k, 3)) and bounding boxes (k, 6) (`bounding_box`): the largest gap between the two boxes'
    projections on the six box axes and the line of centres. A projection never lengthens a
    distance, so each gap bounds it from below; the face axes make it tight for a hand above a table,
    where bounding spheres are not (the table's radius is its half diagonal)."""
    c = p_b + np.einsum("kij,kj->ki", R_b, box_b[:, :3]) - p_a - np.einsum("kij,kj->ki", R_a, box_a[:, :3])
    h_a, h_b = box_a[:, 3:], box_b[:, 3:]
    C = np.abs(np.einsum("kji,kjl->kil", R_a, R_b))  # |R_aᵀ R_b|: b's axes in a's coordinates
    t_a, t_b = np.abs(np.einsum("kji,kj->ki", R_a, c)), np.abs(np.einsum("kji,kj->ki", R_b, c))
    on_a = t_a - h_a - np.einsum("kil,kl->ki", C, h_b)
    on_b = t_b - h_b - np.einsum("kil,ki->kl", C, h_a)
    length = np.sqrt(np.einsum("ki,ki->k", c, c))
    on_line = length - (np.einsum("ki,ki->k", t_a, h_a) + np.einsum("ki,ki->k", t_b, h_b)) / np.maximum(length, 1e-12)
    return np.maximum(np.maximum(on_a.max(axis=1), on_b.max(axis=1)), on_line)


def signed_distance(a: CollisionShape, b: CollisionShape, kin: Kinematics, s: int = 0) -> Proximity:
    """One query of shapes a and b at slice s (builds a fresh query; use DistanceQuery in loops)."""
    R, p = kin.rotation([a.index, b.index])[s], kin.position([a.index, b.index])[s]
    return DistanceQuery(a.geometry, b.geometry)(R[0], p[0], R[1], p[1])


@dataclass(frozen=True, eq=False)
class PairDistances:
    """Signed distances of P pairs over S slices: distance (S, P), points and normals (S, P, 3)."""

    distance: np.ndarray
    point_a: np.ndarray
    point_b: np.ndarray
    normal: np.ndarray

    def __repr__(self) -> str:
        return f"PairDistances({self.distance.shape[0]} slices x {self.distance.shape[1]} pairs)"


class PairSet:
    """Distance queries for a fixed list of shape pairs, evaluated on every slice of a Kinematics."""

    def __init__(self, pairs: Sequence[tuple[CollisionShape, CollisionShape]]) -> None:
        self.pairs = list(pairs)
        self.frames_a = np.array([a.index for a, _ in self.pairs], dtype=int)
        self.frames_b = np.array([b.index for _, b in self.pairs], dtype=int)
        self._queries = [DistanceQuery(a.geometry, b.geometry) for a, b in self.pairs]

    def distances(self, kin: Kinematics) -> PairDistances:
        """Coal queries for every slice and pair (a Python loop: one coal call each)."""
        S, P = kin.slices, len(self.pairs)
        idx = np.concatenate((self.frames_a, self.frames_b))
        R, p = kin.rotation(idx), kin.position(idx)  # (S, 2P, 3, 3), (S, 2P, 3)
        d = np.empty((S, P))
        pa, pb, n = np.empty((S, P, 3)), np.empty((S, P, 3)), np.empty((S, P, 3))
        for s in range(S):
            for i, query in enumerate(self._queries):
                hit = query(R[s, i], p[s, i], R[s, P + i], p[s, P + i])
                d[s, i], pa[s, i], pb[s, i], n[s, i] = hit.distance, hit.point_a, hit.point_b, hit.normal
        return PairDistances(d, pa, pb, n)

    def jacobian(self, kin: Kinematics, result: PairDistances) -> np.ndarray:
        """(S, P, n): d distance / d q through the witness points (see module docstring)."""
        Ja = kin.point_jacobian(self.frames_a, result.point_a)  # (S, P, 3, n)
        Jb = kin.point_jacobian(self.frames_b, result.point_b)
        return np.einsum("spi,spin->spn", result.normal, Jb - Ja)

    def __repr__(self) -> str:
        return f"PairSet({len(self.pairs)} pairs)"


def distance_jacobian(kin: Kinematics, a: CollisionShape, b: CollisionShape, hit: Proximity, s: int = 0) -> np.ndarray:
    """(n,): the Jacobian of one Proximity at slice s."""
    Ja = kin.point_jacobian(a.index, np.broadcast_to(hit.point_a, (kin.slices, 3)))[s]
    Jb = kin.point_jacobian(b.index, np.broadcast_to(hit.point_b, (kin.slices, 3)))[s]
    return hit.normal @ (Jb - Ja)
