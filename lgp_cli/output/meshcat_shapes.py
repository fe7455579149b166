"""Scene shapes as meshcat objects (three.js JSON), for static scene pages and plan replays.

Every object is built in its frame's coordinates; the page places it with the frame's world pose.
Robot meshes (COLLADA in example-robot-data) are read through trimesh, their duplicated vertices
merged and, above `max_faces` triangles, thinned by vertex clustering, so the Baxter page stays a
few megabytes. Colours: the shape's `color`, else the mesh file's material colour, else grey.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

with warnings.catch_warnings():  # meshcat's package import pulls in its zmq server, deprecated in pyzmq
    warnings.simplefilter("ignore", DeprecationWarning)
    import meshcat.geometry as mg

from ..kin.meshes import MeshLibrary, MeshPart
from ..lang.scene import Shape, ShapeType

DEFAULT_RGBA = (0.7, 0.7, 0.7, 1.0)


@dataclass(frozen=True)
class MeshBudget:
    """Simplification targets: parts above `max_faces` triangles are clustered on a grid of `cell` [m]."""

    max_faces: int = 12000
    cell: float = 0.003


DEFAULT_BUDGET = MeshBudget()


def _rgb_int(rgba: tuple[float, ...]) -> int:
    r, g, b = (int(round(255 * min(max(c, 0.0), 1.0))) for c in rgba[:3])
    return (r << 16) | (g << 8) | b


def material(rgba: tuple[float, ...]) -> mg.MeshLambertMaterial:
    alpha = rgba[3] if len(rgba) > 3 else 1.0
    return mg.MeshLambertMaterial(color=_rgb_int(rgba), opacity=float(alpha), transparent=alpha < 1.0)


def _row_keys(rows: np.ndarray) -> np.ndarray:
    """One int64 per row of a non-negative int64 array (N, 3), equal keys for equal rows."""
    span = rows.max(axis=0) + 1 if len(rows) else np.ones(3, dtype=np.int64)
    if float(span[0]) * float(span[1]) * float(span[2]) < 2.0**62:
        return (rows[:, 0] * span[1] + rows[:, 1]) * span[2] + rows[:, 2]
    return np.unique(rows, axis=0, return_inverse=True)[1].ravel()  # slow path, huge ranges


def weld(vertices: np.ndarray, faces: np.ndarray, cell: float) -> tuple[np.ndarray, np.ndarray]:
    """Merge vertices within one grid cell of `cell` [m] into their centroid; drop collapsed, repeated
    and unused elements."""
    grid = np.round(vertices / cell).astype(np.int64)
    _, inverse, counts = np.unique(_row_keys(grid - grid.min(axis=0)), return_inverse=True, return_counts=True)
    merged = np.stack([np.bincount(inverse, weights=vertices[:, c]) for c in range(3)], axis=1) / counts[:, None]
    f = inverse[faces]
    f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
    _, first = np.unique(_row_keys(np.sort(f, axis=1)), return_index=True)
    f = f[np.sort(first)]
    used, f = np.unique(f, return_inverse=True)
    return merged[used], f.reshape(-1, 3)


def simplify(part: MeshPart, scale: np.ndarray, budget: MeshBudget) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (V, 3) scaled and faces (T, 3) of a mesh part within the budget."""
    vertices, faces = part.vertices * scale, part.faces
    vertices, faces = weld(vertices, faces, 1e-6)  # duplicates (COLLADA repeats vertices per face)
    cell = budget.cell
    while len(faces) > budget.max_faces and cell < 0.05:
        vertices, faces = weld(vertices, faces, cell)
        cell *= 1.5
    return vertices, faces


def rounded_box(size: tuple[float, ...], radius: float) -> tuple[np.ndarray, np.ndarray]:
    """A sphere-swept box (full extents `size`, corner radius [m]) as a triangle mesh."""
    import trimesh

    half = np.maximum(np.asarray(size[:3], dtype=float) / 2 - radius, 0.0)
    ball = trimesh.creation.icosphere(subdivisions=2, radius=radius).vertices
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
    hull = trimesh.Trimesh(vertices=(corners[:, None, :] + ball[None]).reshape(-1, 3)).convex_hull
    return np.asarray(hull.vertices), np.asarray(hull.faces)


def triad(length: float) -> mg.LineSegments:
    """x, y, z axes in red, green, blue: how a marker frame (a gripper point) is drawn."""
    points = np.array([[0, 0, 0], [length, 0, 0], [0, 0, 0], [0, length, 0], [0, 0, 0], [0, 0, length]])
    colors = np.array([[1, 0, 0], [1, 0, 0], [0, .8, 0], [0, .8, 0], [0, 0, 1], [0, 0, 1]])
    return mg.LineSegments(mg.PointsGeometry(points.T.astype(np.float32), colors.T.astype(np.float32)),
                           mg.LineBasicMaterial(vertexColors=True, linewidth=2))


def shape_objects(shape: Shape, meshes: MeshLibrary, budget: MeshBudget = DEFAULT_BUDGET,
                  default_rgba: tuple[float, ...] = DEFAULT_RGBA,
                  cache: dict | None = None) -> list[mg.Object]:
    """The meshcat objects drawing one shape (a mesh file may give several coloured parts).

    `cache` (owned by the caller, e.g. one page) keeps simplified meshes, so mirrored arms share the work.
    """
    rgba = tuple(shape.color) + ((1.0,) if shape.color is not None and len(shape.color) == 3 else ()) \
        if shape.color is not None else None
    size, kind = shape.size, shape.type

    def solid(geometry: mg.Geometry, colour: tuple[float, ...] | None = None) -> mg.Mesh:
        return mg.Mesh(geometry, material(colour or rgba or default_rgba))

    def trimesh_solid(vertices: np.ndarray, faces: np.ndarray) -> mg.Mesh:
        return solid(mg.TriangularMeshGeometry(vertices, faces))

    if kind == ShapeType.box:
        return [solid(mg.Box(list(size[:3])))]
    if kind == ShapeType.ssBox:
        r = shape.radius
        return [solid(mg.Box(list(size[:3])))] if r <= 0 else [trimesh_solid(*rounded_box(size, r))]
    if kind == ShapeType.sphere:
        return [solid(mg.Sphere(size[-1]))]
    if kind in (ShapeType.cylinder, ShapeType.capsule):
        import trimesh

        make = trimesh.creation.cylinder if kind == ShapeType.cylinder else trimesh.creation.capsule
        body = make(radius=size[-1], height=size[-2], sections=32) if kind == ShapeType.cylinder \
            else make(radius=size[-1], height=size[-2], count=[24, 24])
        return [trimesh_solid(np.asarray(body.vertices), np.asarray(body.faces))]
    if kind in (ShapeType.mesh, ShapeType.ssCvx) and shape.mesh:
        scale = np.asarray(shape.meshscale, dtype=float)
        key = (shape.mesh, tuple(scale), budget)
        if cache is None or key not in cache:
            simplified = [(simplify(part, scale, budget), part.color) for part in meshes.parts(shape.mesh)]
            if cache is not None:
                cache[key] = simplified
        else:
            simplified = cache[key]
        out = []
        for (vertices, faces), color in simplified:
            if len(faces):
                out.append(solid(mg.TriangularMeshGeometry(vertices, faces), rgba or color))
        return out
    if kind == ShapeType.marker:
        return [triad(size[0] if size else 0.1)]
    return []
