"""The initial logic facts a scene implies (RAI's OLD `initFolStateFromKin`), plus tool pieces.

- `(tag F)` for every tag of a frame's `logical={...}`;
- `(partOf A B)` for two tagged shapes rigidly attached to the same link (the two shapes of a hook);
- `(attached X Y)`, `(partOf X Y)`, both ways, for regions a scene joint declares attached
  (`attached=[X Y]`): the two pieces start as one tool, and a `break` can separate them;
- `(mates X Y)`, both ways, for two `attachable` shapes of different pieces with the same `mate=` label
  (or both without one): the pairs an `attach` may join;
- `(on A B)`: B lies on the path from A's link up to the next joint: the ball rests on the table. A piece
  attached in the scene rests where the piece it hangs from rests.

A link is the nearest ancestor-or-self frame that carries a joint, or the root of the tree.
"""

from __future__ import annotations

from ..lang.scene import Frame, Scene

ATTACHABLE = "attachable"


def _link(scene: Scene, frame: Frame) -> Frame:
    while frame.joint is None and frame.parent:
        frame = scene.frames[frame.parent]
    return frame


def _tagged_shape(frame: Frame) -> bool:
    return bool(frame.logical) and frame.shape is not None


def attachment_facts(scene: Scene) -> list[tuple[str, ...]]:
    """(attached X Y) and (partOf X Y), both ways, for every attachment the scene declares."""
    facts: list[tuple[str, ...]] = []
    for a in scene.attachments:
        for pred in ("attached", "partOf"):
            facts += [(pred, a.first, a.second), (pred, a.second, a.first)]
    return facts


def mates_facts(scene: Scene) -> list[tuple[str, ...]]:
    """(mates X Y) for attachable shapes X, Y on different links with equal mating labels."""
    regions = [f for f in scene.frames.values() if ATTACHABLE in f.logical and f.shape is not None]
    links = {f.name: _link(scene, f).name for f in regions}
    return [("mates", x.name, y.name) for x in regions for y in regions
            if x is not y and links[x.name] != links[y.name] and x.mate == y.mate]


def _support_link(scene: Scene, frame: Frame, carriers: set[str]) -> Frame:
    """The link whose support `frame` rests on: a piece attached in the scene rests with its parent piece."""
    link = _link(scene, frame)
    while link.name in carriers and link.parent:
        link = _link(scene, scene.frames[link.parent])
    return link


def scene_facts(scene: Scene) -> list[tuple[str, ...]]:
    """Facts as tuples of names, in scene order: tags, partOf, attachments, mates, then on."""
    facts: list[tuple[str, ...]] = []
    for frame in scene.frames.values():
        for tag in frame.logical:
            facts.append((tag, frame.name))
    links = {name: _link(scene, f).name for name, f in scene.frames.items()}
    tagged = [f for f in scene.frames.values() if _tagged_shape(f)]
    for a in tagged:
        for b in tagged:
            if a is not b and links[a.name] == links[b.name]:
                facts.append(("partOf", a.name, b.name))
    facts += attachment_facts(scene)
    facts += mates_facts(scene)
    carriers = {a.joint for a in scene.attachments}
    for a in tagged:
        link = _support_link(scene, a, carriers)
        below = scene.frames[link.parent] if link.parent else None
        while below is not None:  # the path up to (and including) the next frame with a joint
            if _tagged_shape(below):
                facts.append(("on", a.name, below.name))
            if below.joint is not None:
                break
            below = scene.frames[below.parent] if below.parent else None
    return facts


def scene_symbols(scene: Scene) -> list[str]:
    """Names the scene contributes to the logic: frames, their tags, then the predicates of tool pieces."""
    names = list(scene.frames)
    for frame in scene.frames.values():
        names.extend(frame.logical)
    names.extend(dict.fromkeys(f[0] for f in (*attachment_facts(scene), *mates_facts(scene))))
    return names
