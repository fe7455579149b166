"""The decision variables of a path: which entries of x drive the configuration of every slice.

x = [robot joints of slice 0, ..., robot joints of slice T-1, object blocks...]. Each slice's tree
(its mode tree, `kin.switch.mode_trees`) has a configuration q_s = x[index[s]]. A joint block of an
object in a stable mode is one block of x shared by all the mode's slices (a grasp is one relative
pose); in a dynamic mode every slice has its own block. Frame indices are the same in every tree.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..kin.fk import Kinematics, forward
from ..kin.model import KinModel
from ..kin.switch import ModeTree, mode_trees
from .modes import DYNAMIC_KINDS, ModePlan
from .timing import TimeGrid

QUAT_BOUND = 1.5  # free-joint quaternion components stay in [-1.5, 1.5]; their norm is kept near 1


@dataclass(frozen=True)
class _Batch:
    """The configurations of one tree's forward call, in this order: its slices, the worlds just before
    the switches that leave it, the midpoints between consecutive slices; and the x-indices of each."""

    slices: np.ndarray  # (S_j, n_j) = Layout.index[j]
    before_row: dict  # switch slice s -> which of the worlds before switches is the one before s
    before: np.ndarray  # (B, n_j) x-indices of those worlds
    mid_row: dict  # s -> which midpoint lies between slices s and s + 1 (s = −1: the start and slice 0)
    mid_start: np.ndarray  # (M, n_j) x-indices of the first configuration (unused where from_start)
    mid_end: np.ndarray  # (M, n_j) x-indices of the second
    from_start: np.ndarray  # (M,) the first configuration is the tree's q0 (s = −1)


@dataclass
class Layout:
    grid: TimeGrid
    base: KinModel
    trees: list[ModeTree]
    tree_of: np.ndarray  # (T,) tree index of each slice
    index: list[np.ndarray]  # per tree: (S_j, n_j) x-indices of its slices' configurations
    n_robot: int
    n: int  # len(x)
    x0: np.ndarray
    lb: np.ndarray
    ub: np.ndarray
    labels: list[str]  # one per entry of x, for reports
    quat_blocks: list[np.ndarray]  # x-indices (4,) of every free-joint quaternion

    @cached_property
    def home(self) -> Kinematics:
        """The start configuration's kinematics (the prefix slices): the same at every evaluation."""
        return forward(self.base)

    def robot_slice(self, s: int) -> slice:
        return slice(s * self.n_robot, (s + 1) * self.n_robot)

    def slice_columns(self, s: int) -> np.ndarray:
        """x-indices of slice s's configuration (n_s,)."""
        j = self.tree_of[s]
        return self.index[j][s - self.trees[j].first]

    def before_switch(self, s: int) -> tuple[KinModel, np.ndarray]:
        """The tree of slice s − 1 with slice s's robot joints: the world just before a switch at s.
        Returns the model and its configuration's x-indices (n,)."""
        j = self.tree_of[s - 1]
        cols = self.index[j][s - 1 - self.trees[j].first].copy()
        cols[: self.n_robot] = np.arange(s * self.n_robot, (s + 1) * self.n_robot)
        return self.trees[j].model, cols

    def midpoint_columns(self, s: int) -> tuple[int, np.ndarray | None, np.ndarray]:
        """The configuration halfway between slices s and s + 1 (s = −1: the start and slice 0) is the
        mean of two configurations of slice s's tree j: returns j, the first one's x-indices (None for
        the start configuration, the tree's q0) and the second's (slice s + 1, or across a switch the
        world just before it, in which a frame that keeps its joint across the switch, the same type on
        the same parent, takes its slice s + 1 values: a ball sliding on while the stick that struck it
        is put down is halfway there, where `lgp verify` interpolates it, not still at slice s)."""
        j = int(self.tree_of[max(s, 0)])
        if self.tree_of[s + 1] == j:
            return j, (None if s < 0 else self.slice_columns(s)), self.slice_columns(s + 1)
        end = self.before_switch(s + 1)[1].copy()
        model, after = self.trees[j].model, self.trees[self.tree_of[s + 1]].model
        kept = {b.frame: b for b in after.blocks}
        for block in model.blocks:
            other = kept.get(block.frame)
            frame = model.index[block.frame]
            if other is not None and other.type == block.type and after.parent[frame] == model.parent[frame]:
                end[block.slice] = self.block_columns(block.frame, s + 1)
        return j, (None if s < 0 else self.slice_columns(s)), end

    def block_columns(self, frame: str, s: int) -> np.ndarray | None:
        """x-indices of the joint block on `frame` at slice s, or None if it has none there."""
        j = self.tree_of[s]
        model = self.trees[j].model
        block = next((b for b in model.blocks if b.frame == frame), None)
        return None if block is None else self.index[j][s - self.trees[j].first, block.slice]

    @cached_property
    def batches(self) -> list[_Batch]:
        """Per tree, every configuration of its model that an evaluation needs, for one forward call."""
        T = self.grid.T
        before = {s: self.before_switch(s)[1] for s in range(1, T) if self.tree_of[s - 1] != self.tree_of[s]}
        out = []
        for j, idx in enumerate(self.index):
            ends = {s: before[s] for s in before if self.tree_of[s - 1] == j}
            mids = [s for s in range(-1, T - 1) if self.tree_of[max(s, 0)] == j]
            starts, stops = [], []
            for s in mids:
                _, start, end = self.midpoint_columns(s)
                starts.append(end if start is None else start)
                stops.append(end)
            out.append(_Batch(idx, {s: b for b, s in enumerate(ends)},
                              np.array(list(ends.values()), dtype=int).reshape(len(ends), idx.shape[1]),
                              {s: m for m, s in enumerate(mids)},
                              np.array(starts, dtype=int).reshape(len(mids), idx.shape[1]),
                              np.array(stops, dtype=int).reshape(len(mids), idx.shape[1]),
                              np.array([s < 0 for s in mids], dtype=bool)))
        return out

    def kinematics(self, x: np.ndarray) -> list[Kinematics]:
        """Forward kinematics of every tree in one call each, at its slices (rows 0 .. S_j − 1), then the
        world just before the switch that ends it (`before_switch`) and the midpoints between
        consecutive slices (`midpoint_columns`): `_Batch` says which row is which."""
        out = []
        for tree, batch in zip(self.trees, self.batches):
            q0 = tree.model.q0
            mids = 0.5 * (np.where(batch.from_start[:, None], q0[None], x[batch.mid_start]) + x[batch.mid_end])
            out.append(forward(tree.model, np.concatenate((x[batch.slices], x[batch.before], mids))))
        return out

    def robot_joints(self, x: np.ndarray) -> np.ndarray:
        """(T, n_robot) robot joint values per slice."""
        return x[: self.grid.T * self.n_robot].reshape(self.grid.T, self.n_robot)

    def __repr__(self) -> str:
        return f"Layout({self.grid.T} slices, {len(self.trees)} trees, {self.n} variables)"


def build_layout(base: KinModel, modes: ModePlan, grid: TimeGrid) -> Layout:
    T = grid.T
    trees = mode_trees(base, modes.switches, T)
    robot_blocks = [b for b in base.blocks if b.frame in base.robot_frames or _is_robot(base, b.frame)]
    n_robot = sum(b.size for b in robot_blocks)
    x0 = [np.tile(base.q0[:n_robot], T)]
    lb = [np.tile(base.limits[:n_robot, 0], T)]
    ub = [np.tile(base.limits[:n_robot, 1], T)]
    labels = [f"{label}@{s}" for s in range(T) for b in robot_blocks for label in b.labels]
    quats: list[np.ndarray] = []
    shared: dict[tuple, int] = {}
    n = T * n_robot
    tree_of = np.empty(T, dtype=int)
    index: list[np.ndarray] = []
    for j, tree in enumerate(trees):
        model = tree.model
        tree_of[tree.first: tree.last + 1] = j
        if model.blocks[:len(robot_blocks)] != tuple(robot_blocks) and n_robot:
            raise ValueError("a mode switch changed the robot's joints")  # pragma: no cover
        S = tree.last - tree.first + 1
        idx = np.empty((S, model.n_vars), dtype=int)
        for r, s in enumerate(range(tree.first, tree.last + 1)):
            idx[r, :n_robot] = np.arange(s * n_robot, (s + 1) * n_robot)
        for block in model.blocks[len(robot_blocks):]:
            seg = modes.segment_at(block.frame, tree.first)
            per_slice = seg is not None and seg.kind in DYNAMIC_KINDS
            keys = [(block.frame, seg.start if seg else -1, s if per_slice else None)
                    for s in range(tree.first, tree.last + 1)]
            for r, key in enumerate(keys):
                if key not in shared:
                    shared[key] = n
                    x0.append(model.q0[block.slice])
                    lo, hi = model.limits[block.slice, 0].copy(), model.limits[block.slice, 1].copy()
                    if block.type.name == "free":
                        lo[3:], hi[3:] = -QUAT_BOUND, QUAT_BOUND
                        quats.append(np.arange(n + 3, n + 7))
                    lb.append(lo)
                    ub.append(hi)
                    at = f"@{key[2]}" if key[2] is not None else f"@{tree.first}+"
                    labels.extend(f"{label}{at}" for label in block.labels)
                    n += block.size
                idx[r, block.slice] = np.arange(shared[key], shared[key] + block.size)
        index.append(idx)
    return Layout(grid, base, trees, tree_of, index, n_robot, n, np.concatenate(x0), np.concatenate(lb),
                  np.concatenate(ub), labels, quats)


def _is_robot(model: KinModel, frame: str) -> bool:
    joint = model.frames[model.index[frame]].joint
    return bool(joint is not None and joint.robot)
