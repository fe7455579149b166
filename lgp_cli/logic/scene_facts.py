"""The initial logic facts a scene implies (RAI's OLD `initFolStateFromKin`).

- `(tag F)` for every tag of a frame's `logical={...}`;
- `(partOf A B)` for two tagged shapes rigidly attached to the same link (the two shapes of a hook);
- `(on A B)`: B lies on the path from A's link up to the next joint: the ball rests on the table.

A link is the nearest ancestor-or-self frame that carries a joint, or the root of the tree.
"""

from __future__ import annotations

from ..lang.scene import Frame, Scene


def _link(scene: Scene, frame: Frame) -> Frame:
    while frame.joint is None and frame.parent:
        frame = scene.frames[frame.parent]
    return frame


def _tagged_shape(frame: Frame) -> bool:
    return bool(frame.logical) and frame.shape is not None


def scene_facts(scene: Scene) -> list[tuple[str, ...]]:
    """Facts as tuples of names, in scene order: tags first, then partOf, then on."""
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
    for a in tagged:
        link = scene.frames[links[a.name]]
        below = scene.frames[link.parent] if link.parent else None
        while below is not None:  # the path up to (and including) the next frame with a joint
            if _tagged_shape(below):
                facts.append(("on", a.name, below.name))
            if below.joint is not None:
                break
            below = scene.frames[below.parent] if below.parent else None
    return facts


def scene_symbols(scene: Scene) -> list[str]:
    """Names the scene contributes to the logic: frames, then their tags."""
    names = list(scene.frames)
    for frame in scene.frames.values():
        names.extend(frame.logical)
    return names
