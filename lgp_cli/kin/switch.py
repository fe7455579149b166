"""Kinematic switches: re-parent a frame with a new joint, giving the tree of the next mode.

A switch (RAI's effJoint/actJoint, reference §3.1) takes the rigid group of `frame` (the frame and
everything attached to it without a joint), re-roots it so `frame` is its root, cuts it from its old
parent and hangs it under `parent` (None = the world) through the fixed transform `pre` and a fresh
joint of the given type on `frame`. Frame indices never change, so arrays indexed by frame stay valid
across modes; only the variable layout does (see `KinModel.blocks`).

The new joint starts where the frame is (`Init.copy`: its value reproduces the current relative pose,
projected onto the joint's DoFs, e.g. x, y and yaw for transXYPhi) or at zero (`Init.zero`).

Skeleton modes map onto switches as follows (DESIGN §4): `stable A B` -> `free_relative(B, A)` (a free
joint whose value the optimizer holds constant over the mode); `stableOn T B` and `dynamicOn T B` ->
`planar_on(B, T, height)`; `dynamic B` -> `free_flight(B)`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from enum import Enum

import numpy as np

from ..lang.scene import JointType
from ..lang.transform import Pose
from .errors import KinError
from .fk import forward
from .joints import DEFAULT_AXIS, HINGES, SLIDERS, default_q
from .model import KinFrame, KinJoint, KinModel, with_q0
from .so3 import arrays_pose, matrix_to_quat, pose_arrays


class Init(Enum):
    copy = "copy"  # keep the current relative pose (RAI SWInit_copy)
    zero = "zero"  # start from the joint's zero configuration


@dataclass(frozen=True)
class Switch:
    """Re-parent `frame` (with its rigid group) under `parent` with a new joint (see module docstring)."""

    frame: str
    parent: str | None
    joint: JointType
    pre: Pose = Pose()
    init: Init = Init.copy
    whole_group: bool = True  # False: cut at `frame` itself (break a piece off a rigid group)
    name: str | None = None  # joint name; default the frame's name

    def __repr__(self) -> str:
        return f"Switch({self.frame} -> {self.parent or 'world'}, {self.joint.name})"


def free_relative(frame: str, parent: str) -> Switch:
    """A 6-DoF relative pose to `parent` (grasp, attach): free joint, starting at the current pose."""
    return Switch(frame, parent, JointType.free)


def planar_on(frame: str, support: str, height: float) -> Switch:
    """Resting on `support`: x, y, yaw in the support's frame, `height` [m] above its origin."""
    return Switch(frame, support, JointType.transXYPhi, Pose((0.0, 0.0, float(height))))


def free_flight(frame: str) -> Switch:
    """A free body: 7-DoF free joint relative to the world."""
    return Switch(frame, None, JointType.free)


def joint_value(jtype: JointType, axis: tuple[float, float, float] | None, pos: np.ndarray,
                rot: np.ndarray) -> tuple[float, ...]:
    """The joint value whose J(q) is closest to the relative pose (pos (3,), rot (3, 3)): a projection."""
    quat = matrix_to_quat(rot)
    yaw = math.atan2(rot[1, 0], rot[0, 0])
    a = np.asarray(axis if axis is not None else DEFAULT_AXIS.get(jtype, np.zeros(3)), dtype=float)
    if jtype in HINGES:
        a = a / np.linalg.norm(a)
        return (2.0 * math.atan2(float(quat[1:] @ a), float(quat[0])),)
    if jtype in SLIDERS:
        return (float(pos @ (a / np.linalg.norm(a))),)
    values = {
        JointType.free: (*pos, *quat),
        JointType.trans3: tuple(pos),
        JointType.transXY: tuple(pos[:2]),
        JointType.transXYPhi: (pos[0], pos[1], yaw),
        JointType.phiTransXY: (yaw, math.cos(yaw) * pos[0] + math.sin(yaw) * pos[1],
                               -math.sin(yaw) * pos[0] + math.cos(yaw) * pos[1]),
        JointType.quatBall: tuple(quat),
        JointType.XBall: (pos[0], *quat),
        JointType.universal: (math.atan2(rot[2, 1], rot[1, 1]), math.atan2(rot[0, 2], rot[0, 0])),
        JointType.rigid: (),
    }
    if jtype not in values:
        raise KinError(f"cannot switch to a {jtype.name} joint; use one of: "
                       f"{', '.join(t.name for t in (*HINGES, *SLIDERS, *values))}")
    return tuple(float(v) for v in values[jtype])


def _moves_with(frames: list[KinFrame], frame: str, other: str) -> bool:
    """`other` is `frame` or below it (after re-rooting, before re-linking `frame`)."""
    parent = {f.name: f.parent for f in frames}
    parent[frame] = None
    seen: set[str] = set()
    name: str | None = other
    while name is not None and name not in seen:
        if name == frame:
            return True
        seen.add(name)
        name = parent[name]
    return False


def apply_switch(model: KinModel, switch: Switch, q: np.ndarray | None = None) -> KinModel:
    """The model after `switch`, its q0 = configuration q (default model.q0) carried over plus the new joint."""
    q = model.q0 if q is None else np.asarray(q, dtype=float)
    for name in (switch.frame, switch.parent):
        if name is not None and name not in model.index:
            model.frame_index(name)  # raises with suggestions
    kin = forward(model, q)
    frames = with_q0(model.frames, model, q)
    by_name = {f.name: i for i, f in enumerate(frames)}

    # re-root the rigid group so that switch.frame is its root, then cut it
    path = [switch.frame]
    if switch.whole_group:
        while frames[by_name[path[-1]]].joint is None and frames[by_name[path[-1]]].parent is not None:
            path.append(frames[by_name[path[-1]]].parent)
    old = {name: frames[by_name[name]] for name in path}
    for child, parent in zip(path[:-1], path[1:], strict=True):  # parent becomes the child's child
        frames[by_name[parent]] = replace(old[parent], parent=child, Q=old[child].Q.inverse(), joint=None)

    if switch.parent is not None and _moves_with(frames, switch.frame, switch.parent):
        raise KinError(f"cannot hang '{switch.frame}' under '{switch.parent}': '{switch.parent}' moves with it")

    # the new joint's value reproduces the frame's current pose relative to parent * pre
    p_to, R_to = kin.position(switch.frame)[0], kin.rotation(switch.frame)[0]
    if switch.parent is None:
        p_par, R_par = np.zeros(3), np.eye(3)
    else:
        p_par, R_par = kin.position(switch.parent)[0], kin.rotation(switch.parent)[0]
    pre_p, pre_R = pose_arrays(switch.pre)
    p_base, R_base = p_par + R_par @ pre_p, R_par @ pre_R
    rel_p, rel_R = R_base.T @ (p_to - p_base), R_base.T @ R_to
    Q = switch.pre
    if switch.joint == JointType.rigid:
        Q = switch.pre * arrays_pose(rel_p, rel_R) if switch.init == Init.copy else switch.pre
        joint = None
    else:
        value = joint_value(switch.joint, None, rel_p, rel_R) if switch.init == Init.copy else default_q(switch.joint)
        joint = KinJoint(switch.joint, switch.name or switch.frame, q0=value)
    frames[by_name[switch.frame]] = KinFrame(switch.frame, switch.parent, Q, joint)
    return model.with_frames(frames)


@dataclass(frozen=True)
class ModeTree:
    """The tree of slices first..last (inclusive) of a path, with its initial configuration in `model.q0`."""

    model: KinModel
    first: int
    last: int

    def __repr__(self) -> str:
        return f"ModeTree(slices {self.first}..{self.last}: {self.model!r})"


def mode_trees(base: KinModel, switches: Sequence[tuple[int, Switch]], n_slices: int) -> list[ModeTree]:
    """The tree of every stretch of slices between switches; a switch at slice s holds from s on.

    Switches at one slice apply in the given order; each starts from the previous tree's q0, so the
    initial configuration of every mode is the scene's configuration carried through the switches.
    """
    trees: list[ModeTree] = []
    model, first = base, 0
    applied: tuple[Switch, ...] = ()
    for s, group in _by_slice(switches):
        if s >= n_slices:
            break
        if s > first:
            trees.append(ModeTree(model, first, s - 1))
        for switch in group:
            applied += (switch,)
            model = _derived(base, applied, model)
        first = max(s, first)
    trees.append(ModeTree(model, first, n_slices - 1))
    return trees


DERIVED_TREES = 512  # trees remembered per base model (`KinModel.derived`), about 55 kB each for Baxter


def _derived(base: KinModel, applied: tuple[Switch, ...], model: KinModel) -> KinModel:
    """`base` after the switches `applied`, the last of them applied to `model` (base after the others)
    unless remembered: a switch recompiles the whole tree (25 ms for Baxter), and models are never
    changed once built."""
    memo = base.derived
    out = memo.get(applied)
    if out is None:
        out = memo[applied] = apply_switch(model, applied[-1])
        if len(memo) > DERIVED_TREES:
            memo.popitem(last=False)
    else:
        memo.move_to_end(applied)
    return out


def tree_at(trees: Sequence[ModeTree], s: int) -> ModeTree:
    """The mode tree that holds at slice s."""
    for tree in trees:
        if tree.first <= s <= tree.last:
            return tree
    raise KinError(f"slice {s} is outside 0..{trees[-1].last}")


def _by_slice(switches: Sequence[tuple[int, Switch]]) -> list[tuple[int, list[Switch]]]:
    out: dict[int, list[Switch]] = {}
    for s, sw in sorted(switches, key=lambda item: item[0]):
        out.setdefault(max(int(s), 0), []).append(sw)
    return sorted(out.items())
