"""Keyframes no configuration can meet, found before any solve: a gripper that must hold, or a held
tool that must touch, an object still resting where the scene put it, or a held object that must be
put over a support, beyond the arm's reach bound (`kin.reach`) plus the tool's or object's extent.
The search's failing pose bounds are mostly such touches (a piece too short on its own) and, on 06,
placements on a bucket beyond reach, each a second of a local solve that only stalls; the bound
decides them in microseconds and is sound: it never rules out a keyframe some configuration meets.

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
from .modes import DYNAMIC_KINDS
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
        if e.symbol not in ("inside", "touch", "above") or len(e.frames) != 2:
            continue
        s = grid.slice_of(e.start)
        if s < 0:
            continue
        mover, fixed = e.frames  # the gripper, held tool or held object; what it must reach
        if fixed not in shaped:
            continue
        before = world.model if s == 0 else layout.trees[layout.tree_of[s - 1]].model
        if fixed not in before.index or before.link_of[before.index[fixed]] != before.n_links:
            continue  # the object has moved (or moves with something) by then: no fixed position to bound
        model = layout.trees[layout.tree_of[s]].model
        if e.symbol == "inside":
            holder, extent = mover, 0.0
        else:
            held = _held_by(model, world.model, mover)
            if held is None and e.symbol == "above" and _set_down(problem, mover, s):
                model = before  # put down at s where the hand holds it (the no-jump rows)
                held = _held_by(model, world.model, mover)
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
        if e.symbol == "above":  # the held object's centre over the support's top face, at any height
            gap = _circle_to_column(world, bound, fixed) - bound.length - extent
        else:
            centre, radius = _sphere(world, fixed)
            gap = bound.gap(centre) - extent - radius
        if gap > REACH_SLACK:
            out.append(Violation(f"out of reach ({e.symbol})", e.frames, s, gap))
    return sorted(out, key=lambda v: -v.amount)


def _set_down(problem, frame: str, s: int) -> bool:
    """Whether `frame` enters a stable mode at slice s (its pose there is the one it had just before)."""
    seg = problem.modes.segment_at(frame, s)
    return seg is not None and seg.start == s and seg.kind not in DYNAMIC_KINDS


def _circle_to_column(world: World, bound: ReachBound, support: str, samples: int = 720) -> float:
    """A lower bound [m] on the distance from the bound's circle to the column over `support`'s top face
    (its box's x-y extent in its own frame, unbounded along its z): the least over points of the
    circle, less the most a point between two of them can be closer (the distance is 1-Lipschitz and
    no point of the circle is farther than π r / samples from one of them)."""
    e1 = np.cross(bound.axis, [1.0, 0.0, 0.0] if abs(bound.axis[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(bound.axis, e1)
    angle = np.linspace(0.0, 2 * np.pi, samples, endpoint=False)[:, None]
    circle = bound.origin + bound.height * bound.axis + bound.radius * (np.cos(angle) * e1 + np.sin(angle) * e2)
    rotation, position = world.home.rotation(support)[0], world.home.position(support)[0]
    box = bounding_box(world.shape(support).geometry)  # (centre, half sizes) in the support's frame
    local = (circle - position) @ rotation - box[:3]
    outside = np.maximum(np.abs(local[:, :2]) - box[3:5], 0.0)
    return float(np.min(np.linalg.norm(outside, axis=1))) - np.pi * bound.radius / samples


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
