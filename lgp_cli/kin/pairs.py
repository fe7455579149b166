"""Which shape pairs to test for collision: every two `contact` shapes, minus the pairs a user expects
to be left out.

Excluded: (1) two shapes on one link, i.e. one rigid body, which includes shapes joined by 0-DoF
`rigid` joints and everything static in the world (they cannot move relative to each other); (2) two
shapes of one robot on adjacent links (parent and child across a single joint), which touch at the
joint by construction; (3) optionally, two shapes of one robot that already touch in a reference
configuration (the URDF's overlapping collision cylinders at the shoulders, say), as MoveIt's
'default' exclusions do.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import combinations

from .distance import DistanceQuery
from .fk import Kinematics
from .model import KinModel
from .shapes import CollisionShape

ShapePair = tuple[CollisionShape, CollisionShape]


def robot_of(model: KinModel, frame: int) -> str | None:
    """The robot link a frame hangs below (walking up the tree), or None for non-robot frames."""
    i = frame
    while i >= 0:
        if model.names[i] in model.robot_frames:
            return model.names[i]
        i = int(model.parent[i])
    return None


def _adjacent(model: KinModel, la: int, lb: int) -> bool:
    world = model.n_links
    return (la != world and int(model.link_parent[la]) == lb) or (lb != world and int(model.link_parent[lb]) == la)


def candidate_pairs(model: KinModel, shapes: Sequence[CollisionShape]) -> list[ShapePair]:
    """Pairs of shapes after exclusions (1) and (2)."""
    in_robot = {s.index: robot_of(model, s.index) is not None for s in shapes}
    pairs = []
    for a, b in combinations(shapes, 2):
        la, lb = int(model.link_of[a.index]), int(model.link_of[b.index])
        if la == lb or (in_robot[a.index] and in_robot[b.index] and _adjacent(model, la, lb)):
            continue
        pairs.append((a, b))
    return pairs


def touching_robot_pairs(model: KinModel, shapes: Sequence[CollisionShape], reference: Kinematics,
                         margin: float = 1e-3) -> set[tuple[str, str]]:
    """Exclusion (3): candidate pairs of two robot shapes closer than `margin` [m] at slice 0 of `reference`."""
    touching = set()
    for a, b in candidate_pairs(model, shapes):
        if robot_of(model, a.index) is None or robot_of(model, b.index) is None:
            continue
        R, p = reference.rotation([a.index, b.index])[0], reference.position([a.index, b.index])[0]
        if DistanceQuery(a.geometry, b.geometry)(R[0], p[0], R[1], p[1]).distance < margin:
            touching.add((a.frame, b.frame))
    return touching


def collision_pairs(model: KinModel, shapes: Sequence[CollisionShape],
                    exclude: set[tuple[str, str]] = frozenset()) -> list[ShapePair]:
    """Candidate pairs minus the named (frame a, frame b) pairs, e.g. from `touching_robot_pairs`."""
    return [(a, b) for a, b in candidate_pairs(model, shapes) if (a.frame, b.frame) not in exclude]
