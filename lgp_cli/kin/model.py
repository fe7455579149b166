"""The compiled kinematic model: a frame tree turned into index arrays for batched forward kinematics.

Built once per tree (the scene's, or one per mode after a kinematic switch, see `switch.py`):

* frames keep the scene's order and indices in every model, so a frame index means the same frame
  in every mode;
* frames are grouped into *links*: a link starts at a frame whose joint has DoFs; every other frame
  (no joint, or a 0-DoF `rigid` joint) rides on its nearest ancestor link at a constant offset. Static
  roots ride on the implicit world link (index `n_links`, identity pose);
* the variable vector `q` (length `n_vars`) concatenates one block per joint with DoFs: joints of
  robot links first, then the others, each group in frame order. Mimic joints (URDF `<mimic>`) have
  no block; they read `multiplier * q[target] + offset`.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from ..lang.scene import JointType, Scene
from ..lang.transform import Pose
from .errors import KinError
from .joints import DEFAULT_AXIS, DOF_LABELS, default_q
from .so3 import pose_arrays


@dataclass(frozen=True)
class KinJoint:
    """A joint as the kinematics sees it; `q0` is its initial (home) value, `limits` pairs per DoF."""

    type: JointType
    name: str
    q0: tuple[float, ...] = ()
    axis: tuple[float, float, float] | None = None  # 1-DoF types; None = the type's own axis
    limits: tuple[float, ...] | None = None
    mimic: str | None = None
    multiplier: float = 1.0
    offset: float = 0.0
    robot: bool = False
    ctrl_H: float = 1.0

    def __repr__(self) -> str:
        return f"KinJoint({self.name}: {self.type.name}{' mimics ' + self.mimic if self.mimic else ''})"


@dataclass(frozen=True)
class KinFrame:
    """A frame of the tree: world pose `X = X_parent * Q * J(q)`."""

    name: str
    parent: str | None
    Q: Pose = Pose()
    joint: KinJoint | None = None

    def __repr__(self) -> str:
        return f"KinFrame({self.name} <- {self.parent or 'world'}{', ' + self.joint.type.name if self.joint else ''})"


@dataclass(frozen=True)
class VarBlock:
    """The variables of one joint: q[start:start+size] drive the joint on `frame`."""

    name: str
    frame: str
    type: JointType
    start: int
    size: int

    @property
    def slice(self) -> slice:
        return slice(self.start, self.start + self.size)

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(f"{self.name}.{d}" if d else self.name for d in DOF_LABELS[self.type])


@dataclass(frozen=True)
class JointGroup:
    """Links whose joints share a type, evaluated in one vectorized call."""

    type: JointType
    links: np.ndarray  # (J,) link indices
    axes: np.ndarray  # (J, 3) unit axes (1-DoF types; zeros otherwise)
    qidx: np.ndarray  # (J, d) variable indices
    mult: np.ndarray  # (J, 1) mimic multipliers (1 for ordinary joints)
    offset: np.ndarray  # (J, 1) mimic offsets
    motions: slice  # this group's entries in the motion arrays, J*d of them in (J, d) order


def _toposort(names: Sequence[str], parent: np.ndarray) -> list[int]:
    children: dict[int, list[int]] = {}
    for i, p in enumerate(parent):
        children.setdefault(int(p), []).append(i)
    order: list[int] = []
    stack = list(reversed(children.get(-1, [])))
    while stack:
        i = stack.pop()
        order.append(i)
        stack.extend(reversed(children.get(i, [])))
    if len(order) != len(names):
        stuck = sorted(set(range(len(names))) - set(order))
        raise KinError(f"frames in a loop (each is its own ancestor): {', '.join(names[i] for i in stuck[:5])}")
    return order


class KinModel:
    """A frame tree compiled for `forward()`; see the module docstring for the layout."""

    def __init__(self, frames: Sequence[KinFrame], robot_frames: Iterable[str] = ()) -> None:
        self.frames: tuple[KinFrame, ...] = tuple(frames)
        self.robot_frames: frozenset[str] = frozenset(robot_frames)
        self.names: tuple[str, ...] = tuple(f.name for f in self.frames)
        self.index: dict[str, int] = {n: i for i, n in enumerate(self.names)}
        if len(self.index) != len(self.names):
            raise KinError("frame names must be unique")
        for f in self.frames:
            if f.parent is not None and f.parent not in self.index:
                raise KinError(f"frame '{f.name}' has unknown parent '{f.parent}'")
        F = len(self.frames)
        self.parent = np.array([self.index[f.parent] if f.parent is not None else -1 for f in self.frames], dtype=int)
        self.order = _toposort(self.names, self.parent)
        self._compile_links(F)
        self._compile_vars()
        self._compile_groups()
        self._compile_pairs()

    # -- compilation -------------------------------------------------------------------
    def _compile_links(self, F: int) -> None:
        moving = [f.joint is not None and f.joint.type.dofs > 0 for f in self.frames]
        link_frames = [i for i in self.order if moving[i]]
        NL = len(link_frames)
        world = NL
        link_id = {fi: k for k, fi in enumerate(link_frames)}
        link_of = np.empty(F, dtype=int)
        off_p, off_R = np.zeros((F, 3)), np.zeros((F, 3, 3))
        A_p, A_R = np.zeros((NL, 3)), np.zeros((NL, 3, 3))
        link_parent = np.empty(NL, dtype=int)
        for i in self.order:
            Qp, QR = pose_arrays(self.frames[i].Q)
            p = self.parent[i]
            base, bp, bR = (world, np.zeros(3), np.eye(3)) if p < 0 else (link_of[p], off_p[p], off_R[p])
            pre_p, pre_R = bp + bR @ Qp, bR @ QR
            if moving[i]:
                k = link_id[i]
                link_parent[k], A_p[k], A_R[k] = base, pre_p, pre_R
                link_of[i], off_R[i] = k, np.eye(3)
            else:
                link_of[i], off_p[i], off_R[i] = base, pre_p, pre_R
        depth = np.zeros(NL + 1, dtype=int)
        for k in range(NL):  # link_frames is topological, so parents come first
            depth[k] = depth[link_parent[k]] + 1
        self.n_links = NL
        self.link_frames = np.array(link_frames, dtype=int)
        self.link_parent, self.link_of = link_parent, link_of
        self.A_p, self.A_R, self.off_p, self.off_R = A_p, A_R, off_p, off_R
        self.link_depth = depth
        self.levels = [np.nonzero(depth[:NL] == d)[0] for d in range(1, int(depth.max(initial=0)) + 1)]

    def _compile_vars(self) -> None:
        def is_robot(i: int) -> bool:
            f = self.frames[i]
            return f.name in self.robot_frames or bool(f.joint and f.joint.robot)

        dof_frames = [i for i in range(len(self.frames)) if self.frames[i].joint is not None
                      and self.frames[i].joint.type.dofs > 0 and not self.frames[i].joint.mimic]
        ordered = [i for i in dof_frames if is_robot(i)] + [i for i in dof_frames if not is_robot(i)]
        blocks: list[VarBlock] = []
        q0: list[float] = []
        limits: list[tuple[float, float]] = []
        used: set[str] = set()
        n = 0
        for i in ordered:
            joint = self.frames[i].joint
            d = joint.type.dofs
            name = joint.name if joint.name not in used else self.frames[i].name
            used.add(name)
            blocks.append(VarBlock(name, self.frames[i].name, joint.type, n, d))
            values = joint.q0 if len(joint.q0) == d else default_q(joint.type)
            q0.extend(values)
            lim = joint.limits or ()
            if len(lim) == 2 * d:
                limits.extend((lim[2 * k], lim[2 * k + 1]) for k in range(d))
            elif len(lim) == 2:
                limits.extend([(lim[0], lim[1])] * d)
            else:
                limits.extend([(-np.inf, np.inf)] * d)
            n += d
        self.blocks: tuple[VarBlock, ...] = tuple(blocks)
        self.n_vars = n
        self.q0 = np.array(q0, dtype=float)
        self.limits = np.array(limits, dtype=float).reshape(n, 2)
        self._block_by_name = {b.name: b for b in blocks}
        self._block_by_frame = {b.frame: b for b in blocks}

    def _compile_groups(self) -> None:
        by_type: dict[JointType, list[int]] = {}
        for k, fi in enumerate(self.link_frames):
            by_type.setdefault(self.frames[fi].joint.type, []).append(k)
        groups: list[JointGroup] = []
        m = 0
        motion_link: list[int] = []
        motion_var: list[int] = []
        for jtype, links in by_type.items():
            d = jtype.dofs
            axes, qidx, mult, offset = [], [], [], []
            for k in links:
                frame = self.frames[self.link_frames[k]]
                joint = frame.joint
                axis = np.asarray(joint.axis if joint.axis is not None else DEFAULT_AXIS.get(jtype, np.zeros(3)),
                                  dtype=float)
                norm = np.linalg.norm(axis)
                axes.append(axis / norm if norm > 0 else axis)
                block = self._mimic_target(frame) if joint.mimic else self._block_by_frame[frame.name]
                qidx.append(range(block.start, block.start + d))
                mult.append(joint.multiplier if joint.mimic else 1.0)
                offset.append(joint.offset if joint.mimic else 0.0)
            J = len(links)
            groups.append(JointGroup(jtype, np.array(links), np.array(axes).reshape(J, 3),
                                     np.array(qidx, dtype=int).reshape(J, d), np.array(mult).reshape(J, 1),
                                     np.array(offset).reshape(J, 1), slice(m, m + J * d)))
            for k, idx in zip(links, qidx, strict=True):
                motion_link.extend([k] * d)
                motion_var.extend(idx)
            m += J * d
        self.groups: tuple[JointGroup, ...] = tuple(groups)
        self.motion_link = np.array(motion_link, dtype=int)
        self.motion_var = np.array(motion_var, dtype=int)

    def _mimic_target(self, frame: KinFrame) -> VarBlock:
        joint = frame.joint
        target = self._block_by_name.get(joint.mimic) or self._block_by_frame.get(joint.mimic)
        if target is None:
            raise KinError(f"joint {joint.name} mimics '{joint.mimic}', which is not a joint with DoFs here")
        if target.size != joint.type.dofs or (target.size != 1 and (joint.multiplier, joint.offset) != (1.0, 0.0)):
            raise KinError(f"joint {joint.name} mimics '{joint.mimic}' with a different number of DoFs")
        return target

    def _compile_pairs(self) -> None:
        """(link, motion) pairs where the motion's joint is the link's or an ancestor's: the Jacobian's nonzeros."""
        own: dict[int, list[int]] = {}
        for mi, k in enumerate(self.motion_link):
            own.setdefault(int(k), []).append(mi)
        ancestors: list[list[int]] = []
        for k in range(self.n_links):
            par = self.link_parent[k]
            ancestors.append((ancestors[par] if par < self.n_links else []) + own.get(k, []))
        pl = [k for k in range(self.n_links) for _ in ancestors[k]]
        pm = [mi for k in range(self.n_links) for mi in ancestors[k]]
        self.pair_link = np.array(pl, dtype=int)
        self.pair_motion = np.array(pm, dtype=int)
        self.pair_flat = self.pair_link * self.n_vars + self.motion_var[self.pair_motion]
        self.pairs_unique = len(set(self.pair_flat.tolist())) == len(self.pair_flat)

    # -- queries -----------------------------------------------------------------------
    def frame_index(self, frames: str | int | Sequence[str | int]) -> np.ndarray:
        """Frame indices (K,) for names or indices; unknown names raise KinError with suggestions."""
        items = [frames] if isinstance(frames, str | int | np.integer) else list(frames)
        out = []
        for f in items:
            if isinstance(f, str):
                if f not in self.index:
                    import difflib

                    close = difflib.get_close_matches(f, self.names, n=3)
                    hint = f"; did you mean {', '.join(close)}?" if close else ""
                    raise KinError(f"unknown frame '{f}'{hint}")
                out.append(self.index[f])
            else:
                out.append(int(f))
        return np.array(out, dtype=int)

    def block(self, name: str) -> VarBlock:
        """The variables of a joint, by joint name or by the name of the frame carrying it."""
        found = self._block_by_name.get(name) or self._block_by_frame.get(name)
        if found is None:
            known = ", ".join(b.name for b in self.blocks[:12])
            raise KinError(f"no joint with DoFs named '{name}'; known: {known}{', ...' if len(self.blocks) > 12 else ''}")
        return found

    @property
    def var_names(self) -> tuple[str, ...]:
        return tuple(label for b in self.blocks for label in b.labels)

    def link_name(self, frame: str | int) -> str:
        """The frame that starts the link `frame` rides on ('world' for static frames)."""
        k = self.link_of[self.frame_index(frame)[0]]
        return "world" if k == self.n_links else self.names[self.link_frames[k]]

    def rigid_root(self, frame: str) -> str:
        """The topmost frame rigidly attached to `frame` by joint-less links (RAI's 'link root')."""
        f = self.frames[self.index[frame]]
        while f.joint is None and f.parent is not None:
            f = self.frames[self.index[f.parent]]
        return f.name

    def with_frames(self, frames: Sequence[KinFrame]) -> KinModel:
        return KinModel(frames, self.robot_frames)

    def __repr__(self) -> str:
        return f"KinModel({len(self.frames)} frames, {self.n_links} links, {self.n_vars} variables)"


def joint_from_scene(joint, frame_name: str) -> KinJoint:
    """A scene `Joint` as a KinJoint; URDF mimic multipliers/offsets are used when the scene carries them."""
    q0 = tuple(joint.q) if len(joint.q) == joint.type.dofs else default_q(joint.type)
    return KinJoint(type=joint.type, name=joint.name or frame_name, q0=q0, axis=joint.axis, limits=joint.limits,
                    mimic=joint.mimic, multiplier=float(getattr(joint, "mimic_multiplier", 1.0)),
                    offset=float(getattr(joint, "mimic_offset", 0.0)), robot=joint.robot, ctrl_H=joint.ctrl_H)


def build_model(scene: Scene) -> KinModel:
    """The kinematic tree of a scene as loaded (every frame, in file order)."""
    frames = [KinFrame(f.name, f.parent, f.Q, joint_from_scene(f.joint, f.name) if f.joint else None)
              for f in scene.frames.values()]
    robot_links = {link for r in scene.robots for link in r.links}
    return KinModel(frames, robot_links)


def with_q0(frames: Sequence[KinFrame], model: KinModel, q: np.ndarray) -> list[KinFrame]:
    """The frames of `model` with every joint's home value set from configuration q (n_vars,)."""
    out = list(frames)
    for b in model.blocks:
        i = model.index[b.frame]
        out[i] = replace(out[i], joint=replace(out[i].joint, q0=tuple(float(v) for v in q[b.slice])))
    return out
