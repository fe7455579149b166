"""The world of a scene: its kinematic model, collision shapes and collision pairs, built once.

A mode's tree (after kinematic switches) shares the world's shapes, because frame indices never change
across switches; `pairs_for(model)` recomputes only the pair list, whose rigid-body exclusions do.
"""

from __future__ import annotations

from ..lang.scene import Scene, ShapeType
from .distance import PairSet
from .errors import KinError
from .fk import Kinematics, forward
from .meshes import MeshLibrary
from .model import KinModel, build_model
from .pairs import ShapePair, collision_pairs, robot_of, touching_robot_pairs
from .shapes import CollisionShape, coal_geometry, resting_height
from .switch import planar_on


class World:
    """Model + geometry of one scene (see module docstring)."""

    def __init__(self, scene: Scene, model: KinModel | None = None, meshes: MeshLibrary | None = None) -> None:
        self.scene = scene
        self.model = model if model is not None else build_model(scene)
        self.meshes = meshes if meshes is not None else MeshLibrary()
        self.shapes: list[CollisionShape] = []
        for frame in scene.frames.values():
            shape = frame.shape
            if shape is None or not shape.contact or shape.type in (ShapeType.marker, ShapeType.pointCloud):
                continue
            geometry = coal_geometry(shape, self.meshes)
            if geometry is not None:
                self.shapes.append(CollisionShape(frame.name, self.model.index[frame.name], shape, geometry))
        self._by_frame = {s.frame: s for s in self.shapes}
        self.home: Kinematics = forward(self.model)
        self.excluded: set[tuple[str, str]] = touching_robot_pairs(self.model, self.shapes, self.home)
        self.pairs: list[ShapePair] = self.pairs_for(self.model)

    def shape(self, frame: str) -> CollisionShape:
        """The collision shape on a frame."""
        if frame not in self._by_frame:
            known = ", ".join(s.frame for s in self.shapes if robot_of(self.model, s.index) is None) or "none"
            raise KinError(f"frame '{frame}' has no contact shape; contact shapes outside robots: {known}")
        return self._by_frame[frame]

    def pairs_for(self, model: KinModel) -> list[ShapePair]:
        """Collision pairs of a mode's tree (exclusions recomputed; robot pairs touching at home stay out)."""
        return collision_pairs(model, self.shapes, self.excluded)

    def pair_set(self, model: KinModel | None = None) -> PairSet:
        return PairSet(self.pairs_for(model or self.model))

    def resting_height(self, support: str, obj: str) -> float:
        """Height [m] of obj's origin over support's origin when resting on it (RAI's stableOn rule)."""
        shapes = [self.scene.frames[name].shape if name in self.scene.frames else None for name in (support, obj)]
        if shapes[0] is None or shapes[1] is None:
            raise KinError(f"resting {obj} on {support} needs a shape on both frames")
        return resting_height(shapes[0], shapes[1], self.meshes)

    def place_on(self, obj: str, support: str):
        """The planar switch that puts obj upright on support (x, y, yaw free)."""
        return planar_on(obj, support, self.resting_height(support, obj))

    def __repr__(self) -> str:
        return f"World({self.scene.path}: {self.model!r}, {len(self.shapes)} shapes, {len(self.pairs)} pairs)"
