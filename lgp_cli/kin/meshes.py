"""Mesh files (COLLADA, STL, OBJ, ...) read through trimesh, as plain vertex/face arrays.

Robot meshes are read once per `MeshLibrary` (a world or a viewer owns one), so the left and right arm
share their parts. Units are the file's (metres for the URDF meshes); `scale` is the shape's meshscale.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import KinError


@dataclass(frozen=True, eq=False)
class MeshPart:
    """One coloured part of a mesh file: vertices (V, 3) [m], faces (T, 3), rgba colour or None."""

    vertices: np.ndarray
    faces: np.ndarray
    color: tuple[float, float, float, float] | None

    def __repr__(self) -> str:
        return f"MeshPart({len(self.vertices)} vertices, {len(self.faces)} faces)"


def _part_color(geometry) -> tuple[float, float, float, float] | None:
    visual = getattr(geometry, "visual", None)
    material = getattr(visual, "material", None)
    color = getattr(material, "main_color", None)
    if color is None and getattr(visual, "kind", None) == "vertex":
        color = np.asarray(visual.vertex_colors).mean(axis=0)
    if color is None:
        return None
    rgba = np.asarray(color, dtype=float).ravel()[:4] / 255.0
    return (float(rgba[0]), float(rgba[1]), float(rgba[2]), float(rgba[3]) if rgba.size > 3 else 1.0)


def read_mesh(path: str | Path) -> list[MeshPart]:
    """The parts of a mesh file with the file's own node transforms applied; raises KinError if unreadable."""
    import trimesh

    logging.getLogger("trimesh").setLevel(logging.ERROR)
    try:
        loaded = trimesh.load(str(path))
    except Exception as exc:  # trimesh and its loaders raise many types
        raise KinError(f"cannot read mesh '{path}': {exc}") from None
    parts: list[MeshPart] = []
    if isinstance(loaded, trimesh.Scene):
        for node in loaded.graph.nodes_geometry:
            transform, name = loaded.graph[node]
            geometry = loaded.geometry[name]
            if not hasattr(geometry, "faces") or len(geometry.faces) == 0:
                continue
            v = np.asarray(geometry.vertices, dtype=float) @ transform[:3, :3].T + transform[:3, 3]
            parts.append(MeshPart(v, np.asarray(geometry.faces, dtype=np.int64), _part_color(geometry)))
    elif hasattr(loaded, "faces"):
        parts.append(MeshPart(np.asarray(loaded.vertices, dtype=float), np.asarray(loaded.faces, dtype=np.int64),
                              _part_color(loaded)))
    if not parts:
        raise KinError(f"mesh '{path}' has no triangles")
    return parts


class MeshLibrary:
    """Reads each mesh file once (per instance, not per process)."""

    def __init__(self) -> None:
        self._parts: dict[str, list[MeshPart]] = {}

    def parts(self, path: str | Path) -> list[MeshPart]:
        key = str(path)
        if key not in self._parts:
            self._parts[key] = read_mesh(key)
        return self._parts[key]

    def vertices(self, path: str | Path, scale: tuple[float, float, float] = (1.0, 1.0, 1.0)) -> np.ndarray:
        """All vertices of the file (V, 3) [m], scaled."""
        return np.concatenate([p.vertices for p in self.parts(path)]) * np.asarray(scale, dtype=float)

    def __repr__(self) -> str:
        return f"MeshLibrary({len(self._parts)} files)"
