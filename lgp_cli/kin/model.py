"""The compiled kinematic model: a frame tree turned into index arrays for batched forward kinematics.

Built once per tree (the scene's, or one per mode after a kinematic switch, see `switch.py`):

* frames keep the scene's order and indices in every model, so a frame index means the same frame
  in every mode;
* frames are grouped into *links*: a link starts at a frame whose joint has DoFs; every other frame
  (no joint, or a 0-DoF `rigid` joint) rides on its nearest ancestor link at a constant offset. Static
  roots ride on the implicit world link (index `n_links`, identity pose). Links are sorted by joint
  type, so each type is evaluated in one vectorized call on a contiguous range;
* the variable vector `q` (length `n_vars`) concatenates one block per joint with DoFs: joints of
  robot links first, then the others, each group in frame order. Mimic joints (URDF `<mimic>`) have
  no block; they read `multiplier * q[target] + offset`.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from ..lang.scene import JointType, Scene
from ..lang.transform import Pose
from .errors import KinError
from .joints import DEFAULT_AXIS, DOF_LABELS, HINGES, SLIDERS, default_q
from .so3 import pose_arrays, skew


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


@dataclass(frozen=True, eq=False)
class JointGroup:
    """Links whose joints share a type, evaluated in one vectorized call.

    `kind` picks the evaluation: 'hinge' and 'slider' use the precomputed products below (the pose in
    the parent link is A·J(q) = [A_R + sin q·A_R K + (1 - cos q)·A_R K² | A_p] for a hinge about K's axis,
    [A_R | A_p + q·A_R a] for a slider); 'general' calls `joints.motion`.
    """

    type: JointType
    kind: str
    links: slice  # the group's links, a contiguous range
    axes: np.ndarray  # (J, 3) unit axes (1-DoF types; zeros otherwise)
    qidx: np.ndarray  # (J, d) variable indices
    mult: np.ndarray  # (J, 1) mimic multipliers (1 for ordinary joints)
    offset: np.ndarray  # (J, 1) mimic offsets
    motions: slice  # this group's entries in the motion arrays, J*d of them in (J, d) order
    A: np.ndarray  # (J, 4, 4) pre-joint pose of each link in its parent link
    AK: np.ndarray  # (J, 3, 3) A_R @ skew(axis)   (hinges)
    AK2: np.ndarray  # (J, 3, 3) A_R @ skew(axis)^2 (hinges)
    Aa: np.ndarray  # (J, 3) A_R @ axis             (sliders)

    def __repr__(self) -> str:
        return f"JointGroup({self.type.name} x {self.links.stop - self.links.start}, {self.kind})"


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
        self._jacobian_columns: dict[bytes, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        # trees derived from this one by a sequence of switches (`kin.switch.mode_trees`), most recent
        # last: a search builds the same few hundred skeleton prefixes' trees over and over
        self.derived: OrderedDict[tuple, KinModel] = OrderedDict()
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
        topo_links = [i for i in self.order if moving[i]]
        # links sorted by joint type so that every JointGroup is a contiguous range of links
        rank: dict[JointType, int] = {}
        for i in topo_links:
            rank.setdefault(self.frames[i].joint.type, len(rank))
        link_frames = sorted(topo_links, key=lambda i: rank[self.frames[i].joint.type])
        NL = len(link_frames)
        world = NL
        link_id = {fi: k for k, fi in enumerate(link_frames)}
        link_of = np.empty(F, dtype=int)
        off_p, off_R = np.zeros((F, 3)), np.zeros((F, 3, 3))
        A_p, A_R = np.zeros((NL, 3)), np.zeros((NL, 3, 3))
        link_parent = np.empty(NL, dtype=int)
        depth = np.zeros(NL + 1, dtype=int)
        for i in self.order:
            Qp, QR = pose_arrays(self.frames[i].Q)
            p = self.parent[i]
            base, bp, bR = (world, np.zeros(3), np.eye(3)) if p < 0 else (link_of[p], off_p[p], off_R[p])
            pre_p, pre_R = bp + bR @ Qp, bR @ QR
            if moving[i]:
                k = link_id[i]
                link_parent[k], A_p[k], A_R[k] = base, pre_p, pre_R
                link_of[i], off_R[i] = k, np.eye(3)
                depth[k] = depth[base] + 1
            else:
                link_of[i], off_p[i], off_R[i] = base, pre_p, pre_R
        self.n_links = NL
        self.link_frames = np.array(link_frames, dtype=int)
        self.topo_links = [link_id[i] for i in topo_links]  # link indices, parents first
        self.link_parent, self.link_of = link_parent, link_of
        self.A = np.zeros((NL, 4, 4))  # pre-joint pose of each link in its parent link, homogeneous
        self.A[:, :3, :3], self.A[:, :3, 3], self.A[:, 3, 3] = A_R, A_p, 1.0
        self.offsets = np.zeros((F, 4, 4))  # pose of each frame in its link, homogeneous
        self.offsets[:, :3, :3], self.offsets[:, :3, 3], self.offsets[:, 3, 3] = off_R, off_p, 1.0
        self.link_depth = depth
        self.levels = [np.nonzero(depth[:NL] == d)[0] for d in range(1, int(depth.max(initial=0)) + 1)]
        # per depth level, its links' parent links, or None where every parent is the world
        self.level_parents = [None if (link_parent[lv] == NL).all() else link_parent[lv] for lv in self.levels]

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
        self.q0.flags.writeable = self.limits.flags.writeable = False  # shared by every user of the model
        self._block_by_name = {b.name: b for b in blocks}
        self._block_by_frame = {b.frame: b for b in blocks}

    def _compile_groups(self) -> None:
        groups: list[JointGroup] = []
        motion_link: list[int] = []
        motion_var: list[int] = []
        k0 = 0
        while k0 < self.n_links:
            jtype = self.frames[self.link_frames[k0]].joint.type
            k1 = k0
            while k1 < self.n_links and self.frames[self.link_frames[k1]].joint.type == jtype:
                k1 += 1
            d, m = jtype.dofs, len(motion_link)
            axes, qidx, mult, offset = [], [], [], []
            for k in range(k0, k1):
                frame = self.frames[self.link_frames[k]]
                joint = frame.joint
                axis = np.asarray(joint.axis if joint.axis is not None else DEFAULT_AXIS.get(jtype, np.zeros(3)),
                                  dtype=float)
                norm = np.linalg.norm(axis)
                axes.append(axis / norm if norm > 0 else axis)
                block = self._mimic_target(frame) if joint.mimic else self._block_by_frame[frame.name]
                qidx.append(list(range(block.start, block.start + d)))
                mult.append(joint.multiplier if joint.mimic else 1.0)
                offset.append(joint.offset if joint.mimic else 0.0)
                motion_link.extend([k] * d)
                motion_var.extend(qidx[-1])
            J = k1 - k0
            ax = np.array(axes).reshape(J, 3)
            A = self.A[k0:k1]
            K = skew(ax)
            kind = "hinge" if jtype in HINGES else "slider" if jtype in SLIDERS else "general"
            groups.append(JointGroup(jtype, kind, slice(k0, k1), ax, np.array(qidx, dtype=int).reshape(J, d),
                                     np.array(mult).reshape(J, 1), np.array(offset).reshape(J, 1),
                                     slice(m, m + J * d), A, A[:, :3, :3] @ K, A[:, :3, :3] @ K @ K,
                                     np.einsum("jab,jb->ja", A[:, :3, :3], ax)))
            k0 = k1
        M = len(motion_link)
        self.groups: tuple[JointGroup, ...] = tuple(groups)
        self.motion_link = np.array(motion_link, dtype=int)
        self.motion_var = np.array(motion_var, dtype=int)
        # motion columns of hinges and sliders in link coordinates are constant: w = a or dt = a, times the
        # mimic multiplier; 'general' groups overwrite their entries at every evaluation
        self.const_w, self.const_dt = np.zeros((M, 3)), np.zeros((M, 3))
        for g in groups:
            if g.kind == "hinge":
                self.const_w[g.motions] = g.axes * g.mult
            elif g.kind == "slider":
                self.const_dt[g.motions] = g.axes * g.mult
        self.all_constant = all(g.kind != "general" for g in groups)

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
        ancestors: list[list[int]] = [[] for _ in range(self.n_links)]
        for k in self.topo_links:
            par = self.link_parent[k]
            ancestors[k] = (ancestors[par] if par < self.n_links else []) + own.get(k, [])
        pl = [k for k in range(self.n_links) for _ in ancestors[k]]
        pm = [mi for k in range(self.n_links) for mi in ancestors[k]]
        self.pair_link = np.array(pl, dtype=int)  # (P,) link of each nonzero Jacobian column
        self.pair_motion = np.array(pm, dtype=int)  # (P,) the DoF motion it comes from
        self.pair_var = self.motion_var[self.pair_motion]  # (P,) the variable (column) it lands in
        counts = np.array([len(a) for a in ancestors] + [0], dtype=int)  # world link: no DoFs
        self.pair_count = counts
        self.pair_start = np.concatenate(([0], np.cumsum(counts)[:-1]))
        flat = self.pair_link * max(self.n_vars, 1) + self.pair_var
        self.pairs_unique = len(set(flat.tolist())) == len(flat)

    # -- queries -----------------------------------------------------------------------
    def jacobian_columns(self, idx: np.ndarray, remember: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """For frames idx (K,): per structurally nonzero Jacobian column, (which frame k, which motion m,
        which variable). It depends on the tree alone: remembered per idx unless `remember` is False
        (collision rows ask for ever new sets of frames)."""
        idx = np.asarray(idx, dtype=np.int64)  # one dtype: the cache's keys are the bytes
        key = idx.tobytes()
        hit = self._jacobian_columns.get(key)
        if hit is None:
            L = self.link_of[idx]
            counts = self.pair_count[L]
            k = np.repeat(np.arange(len(idx)), counts)
            starts = np.repeat(self.pair_start[L] - np.cumsum(counts) + counts, counts)
            pair = starts + np.arange(counts.sum())
            hit = k, self.pair_motion[pair], self.pair_var[pair]
            for array in hit:
                array.flags.writeable = False
            if remember:
                self._jacobian_columns[key] = hit
        return hit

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
            known = ", ".join(b.name for b in self.blocks[:12]) + (", ..." if len(self.blocks) > 12 else "")
            raise KinError(f"no joint with DoFs named '{name}'; known: {known or 'none'}")
        return found

    def configuration(self, values: Mapping[str, float | Sequence[float]], q: np.ndarray | None = None) -> np.ndarray:
        """A copy of q (default q0) with joints set by name: a number for 1-DoF joints, a sequence otherwise."""
        out = (self.q0 if q is None else np.asarray(q, dtype=float)).copy()
        for name, value in values.items():
            block = self.block(name)
            numbers = np.atleast_1d(np.asarray(value, dtype=float))
            if numbers.size != block.size:
                raise KinError(f"joint {block.name} ({block.type.name}) takes {block.size} numbers "
                               f"({', '.join(block.labels)}); got {numbers.size}")
            out[block.slice] = numbers
        return out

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
