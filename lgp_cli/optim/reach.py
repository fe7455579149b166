"""Keyframes no configuration can meet, found before any solve: a gripper that must hold, or a held
tool that must touch, an object still resting where the scene put it, beyond the arm's reach bound
(`kin.reach`) plus the tool's extent. The search's failing pose bounds are mostly such touches (a
piece too short on its own), each a second of a local solve that only stalls; the bound decides
them in microseconds and is sound: it never rules out a keyframe some configuration meets.

A held tool's point lies within the sum of its rigid parts' diameters of the gripper point (which the
grasp put inside its first part; each further part touched the one before at its attach).
"""

from __future__ import annotations

import itertools

import numpy as np

from ..kin.distance import bounding_box, bounding_sphere
from ..kin.model import KinModel
from ..kin.pairs import robot_of
from ..kin.reach import ReachBound, reach_bound
from ..kin.world import World
from .result import Violation

REACH_SLACK = 0.02  # [m] a keyframe is ruled out only when beyond the bound by more than this (the
# search accepts keyframe solutions up to a centimetre off)


def out_of_reach(world: World, problem) -> list[Violation]:
    """The keyframe contacts of a level's `problem` (build.Problem) that the reach bound rules out."""
    layout, grid = problem.layout, problem.grid
    bounds: dict[str, ReachBound | None] = {}
    shaped = {shape.frame for shape in world.shapes}
    out = []
    for e in problem.entries:
        if e.symbol not in ("inside", "touch") or len(e.frames) != 2:
            continue
        s = grid.slice_of(e.start)
        if s < 0:
            continue
        holder_or_tool, obj = e.frames
        if obj not in shaped:
            continue
        before = world.model if s == 0 else layout.trees[layout.tree_of[s - 1]].model
        if obj not in before.index or before.link_of[before.index[obj]] != before.n_links:
            continue  # the object has moved (or moves with something) by then: no fixed position to bound
        model = layout.trees[layout.tree_of[s]].model
        if e.symbol == "inside":
            holder, extent = holder_or_tool, 0.0
        else:
            held = _held_by(model, world.model, holder_or_tool)
            if held is None or not held[1]:
                continue  # a tool not in a hand (sliding, flying), or the hand itself (its fingers reach
                # beyond the gripper point): no bound
            holder, links = held
            extent = sum(_diameter(world, model, link) for link in links)
        if holder not in bounds:
            bounds[holder] = reach_bound(world.model, world.home, holder)
        bound = bounds[holder]
        if bound is None:
            continue
        centre, radius = _sphere(world, obj)
        gap = bound.gap(centre) - extent - radius
        if gap > REACH_SLACK:
            out.append(Violation(f"out of reach ({e.symbol})", e.frames, s, gap))
    return sorted(out, key=lambda v: -v.amount)


def _held_by(model: KinModel, scene_model: KinModel, tool: str) -> tuple[str, set[int]] | None:
    """The robot frame holding `tool` in this tree and the links of the parts between them, or None.
    (A frame belongs to the robot in the scene's own tree: in this one a held tool hangs below it.)"""
    i = model.index[tool]
    links = set()
    while i >= 0:
        if robot_of(scene_model, i) is not None:
            return model.names[i], links
        links.add(int(model.link_of[i]))
        i = int(model.parent[i])
    return None


def _corners(world: World, frame: str) -> np.ndarray:
    """(8, 3) world corners [m] of a frame's shape's bounding box at home."""
    box = bounding_box(world.shape(frame).geometry)
    local = box[:3] + np.array(list(itertools.product(*[(-h, h) for h in box[3:]])))
    return local @ world.home.rotation(frame)[0].T + world.home.position(frame)[0]


def _diameter(world: World, model: KinModel, link: int) -> float:
    """The largest distance [m] between two points of the contact shapes on one link of `model`
    (their relative poses on a link are the scene's)."""
    frames = [s.frame for s in world.shapes if model.link_of[model.index[s.frame]] == link]
    if not frames:
        return 0.0
    points = np.concatenate([_corners(world, f) for f in frames])
    return float(np.max(np.linalg.norm(points[:, None] - points[None], axis=-1)))


def _sphere(world: World, frame: str) -> tuple[np.ndarray, float]:
    """World centre (3,) and radius [m] of the sphere around a frame's shape at home."""
    centre, radius = bounding_sphere(world.shape(frame).geometry)
    return world.home.rotation(frame)[0] @ centre + world.home.position(frame)[0], radius
