"""Scene shapes as coal collision geometry, placed at their frame's pose.

Sizes follow RAI (reference §1.6): box/ssBox `[sx sy sz (r)]` full extents, the ssBox's rounding
radius r included (coal: a box of extents size - 2r swept by a sphere of radius r); sphere `[r]`;
capsule and cylinder `[length radius]` along z (the capsule's length between its sphere centres).
Meshes become the convex hull of their vertices (coal's signed distance with penetration depth needs
convex shapes); markers and point clouds have no collision geometry.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..lang.scene import Shape, ShapeType
from .errors import KinError
from .meshes import MeshLibrary

_TINY = 1e-9  # [m] coal boxes must not be degenerate


@dataclass(frozen=True, eq=False)
class CollisionShape:
    """A frame's shape for distance queries: `geometry` is a coal.CollisionGeometry in the frame's coordinates."""

    frame: str
    index: int  # frame index in the kinematic model
    shape: Shape
    geometry: object

    def __repr__(self) -> str:
        return f"CollisionShape({self.frame}: {self.shape.type.name} {list(self.shape.size)})"


def _convex(vertices: np.ndarray):
    import coal

    points = coal.StdVec_Vec3s()
    points.extend(list(np.asarray(vertices, dtype=float)))
    return coal.Convex.convexHull(points, False, None)


def coal_geometry(shape: Shape, meshes: MeshLibrary | None = None):
    """The coal geometry of a shape, or None for shapes without volume (marker, point cloud)."""
    import coal

    size, kind = shape.size, shape.type
    if kind in (ShapeType.box, ShapeType.ssBox):
        r = shape.radius if kind == ShapeType.ssBox else 0.0
        inner = [max(s - 2.0 * r, 0.0) for s in size[:3]]
        if max(inner) <= _TINY and r > 0:
            return coal.Sphere(r)
        geometry = coal.Box(*[max(s, _TINY) for s in inner])
        if r > 0:
            geometry.setSweptSphereRadius(r)
        return geometry
    if kind == ShapeType.sphere:
        return coal.Sphere(size[-1])
    if kind == ShapeType.capsule:
        return coal.Capsule(size[-1], size[-2])
    if kind == ShapeType.cylinder:
        return coal.Cylinder(size[-1], size[-2])
    if kind in (ShapeType.mesh, ShapeType.ssCvx):
        if shape.mesh is None:
            raise KinError(f"a {kind.name} shape needs a mesh file")
        library = meshes if meshes is not None else MeshLibrary()
        geometry = _convex(library.vertices(shape.mesh, shape.meshscale))
        if kind == ShapeType.ssCvx and size:
            geometry.setSweptSphereRadius(size[-1])
        return geometry
    return None


def core_box(shape: Shape, geometry) -> tuple[np.ndarray, np.ndarray]:
    """Centre and half extents (3,) [m] in the shape's frame of its core: the box that the rounding
    radius sweeps (a box's own extents, a sphere's centre, a capsule's segment) and, for other shapes,
    their bounding box. Directions from the core to a point are smooth where a surface normal is not."""
    if shape.type in (ShapeType.box, ShapeType.ssBox):
        r = shape.radius if shape.type == ShapeType.ssBox else 0.0
        return np.zeros(3), np.maximum(np.asarray(shape.size[:3], dtype=float) / 2 - r, 0.0)
    if shape.type == ShapeType.sphere or geometry is None:
        return np.zeros(3), np.zeros(3)
    geometry.computeLocalAABB()
    box = geometry.aabb_local
    lo, hi = np.asarray(box.min_, dtype=float), np.asarray(box.max_, dtype=float)
    swept = shape.radius if shape.type in (ShapeType.capsule, ShapeType.ssCvx) else 0.0
    return (lo + hi) / 2, np.maximum((hi - lo) / 2 - swept, 0.0)


def half_height(shape: Shape, meshes: MeshLibrary | None = None) -> float:
    """Half the shape's extent along its own z axis [m] (RAI's resting-height rule uses it)."""
    size, kind = shape.size, shape.type
    if kind in (ShapeType.box, ShapeType.ssBox):
        return 0.5 * size[2]
    if kind == ShapeType.sphere:
        return size[-1]
    if kind == ShapeType.capsule:
        return 0.5 * size[-2] + size[-1]
    if kind == ShapeType.cylinder:
        return 0.5 * size[-2]
    if kind in (ShapeType.mesh, ShapeType.ssCvx) and shape.mesh:
        z = (meshes or MeshLibrary()).vertices(shape.mesh, shape.meshscale)[:, 2]
        return 0.5 * float(z.max() - z.min()) + (shape.radius if kind == ShapeType.ssCvx else 0.0)
    return 0.0


def resting_height(support: Shape, obj: Shape, meshes: MeshLibrary | None = None) -> float:
    """Height [m] of an object's origin above its support's origin when it rests upright on top."""
    return half_height(support, meshes) + half_height(obj, meshes)
