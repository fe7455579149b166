"""Shapes as the verifier needs them: which rigid group a frame belongs to, its distance geometry, a
bounding sphere for cheap culling, and one signed distance between two frames at one pose.

Groups decide which contacts are intended: a robot frame belongs to its kinematic link (a gripper's
hand, fingers and marker frames ride on one wrist link), any other frame to its rigid body (the frames
joined without a joint, e.g. a stick and its tip).
"""

from __future__ import annotations

import numpy as np

from ..kin.distance import DistanceQuery, Proximity
from ..kin.errors import KinError
from ..kin.model import KinModel
from ..kin.shapes import coal_geometry
from ..kin.world import World
from ..lang.scene import Scene, Shape, ShapeType

Group = tuple[str, str]  # ("link", link frame) or ("body", body root frame)


def group_of(model: KinModel, is_robot: np.ndarray, frame: str) -> Group:
    """The rigid group that moves with `frame` (see module docstring)."""
    if is_robot[model.index[frame]]:
        return ("link", model.link_name(frame))
    return ("body", model.rigid_root(frame))


def attached_roots(model: KinModel, scene: Scene, roots: set[str], stop: frozenset[str] = frozenset()) -> set[str]:
    """`roots` (rigid-body roots) and every root joined to one of them, directly or through others, by an
    attachment the scene declares: the pieces of one tool move together. Roots in `stop` other than
    `roots` are reached but not gone through (a piece with a motion of its own leads what hangs on it)."""
    out = set(roots)
    pairs = [(model.rigid_root(a.first), model.rigid_root(a.second)) for a in scene.attachments]
    edges = pairs + [(b, a) for a, b in pairs]  # an attachment joins both ways
    grown = True
    while grown:
        grown = False
        for a, b in edges:
            if a in out and b not in out and (a in roots or a not in stop):
                out.add(b)
                grown = True
    return out


def point_geometry() -> object:
    """A frame origin as distance geometry (a sphere of radius 0)."""
    return coal_geometry(Shape(ShapeType.sphere, (0.0,)))


def distance_geometry(world: World, frame: str) -> tuple[object, str]:
    """Geometry for signed distances of `frame`: its contact shape, else its (non-contact) shape, else its
    origin as a point; with a word saying which ('shape', 'visual shape', 'point')."""
    try:
        return world.shape(frame).geometry, "shape"
    except KinError:  # no contact shape on this frame
        pass
    shape = world.scene.frames[frame].shape
    if shape is not None and shape.type not in (ShapeType.marker, ShapeType.pointCloud):
        geometry = coal_geometry(shape, world.meshes)
        if geometry is not None:
            return geometry, "visual shape"
    return point_geometry(), "point"


def bounding_radius(shape: Shape, world: World) -> float:
    """Radius [m] of a sphere about the frame origin that contains the shape (an upper bound)."""
    size, kind = shape.size, shape.type
    if kind in (ShapeType.box, ShapeType.ssBox):
        return 0.5 * float(np.linalg.norm(size[:3]))
    if kind == ShapeType.sphere:
        return float(size[-1])
    if kind == ShapeType.capsule:
        return 0.5 * size[-2] + size[-1]
    if kind == ShapeType.cylinder:
        return float(np.hypot(0.5 * size[-2], size[-1]))
    if kind in (ShapeType.mesh, ShapeType.ssCvx) and shape.mesh:
        v = world.meshes.vertices(shape.mesh, shape.meshscale)
        return float(np.linalg.norm(v, axis=1).max()) + (shape.radius if kind == ShapeType.ssCvx else 0.0)
    return float("inf")  # unknown extent: never culled


def frame_distance(geom_a: object, geom_b: object, pose_a: tuple[np.ndarray, np.ndarray],
                   pose_b: tuple[np.ndarray, np.ndarray]) -> Proximity:
    """Signed distance [m] (negative = penetration), witness points and a-to-b normal at the given
    (position (3,), rotation (3, 3)) world poses."""
    return DistanceQuery(geom_a, geom_b)(pose_a[1], pose_a[0], pose_b[1], pose_b[0])
