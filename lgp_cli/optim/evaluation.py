"""The kinematics of a whole path at one x: poses and Jacobians of any frame at any slice.

Slices of one mode tree are evaluated together (one batched forward kinematics per tree); prefix
slices (s < 0) hold the start configuration and have no Jacobian. Jacobians are returned with the
x-columns they belong to, so features never see the per-tree layouts.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..kin.fk import Kinematics, forward
from .layout import Layout


class PathKinematics:
    def __init__(self, layout: Layout, x: np.ndarray) -> None:
        self.layout = layout
        self.x = x
        self._batches = layout.kinematics(x)  # per tree: its slices, worlds before switches, midpoints
        self.kins: list[Kinematics] = [kin.rows(0, len(idx)) for kin, idx in zip(self._batches, layout.index)]
        self.home = layout.home  # the prefix configuration
        self._cache: dict = {}

    def _where(self, s: int) -> tuple[int, int]:
        j = int(self.layout.tree_of[s])
        return j, s - self.layout.trees[j].first

    def _per_tree(self, what: str, frame: str | int, j: int) -> np.ndarray:
        key = (what, frame, j)
        hit = self._cache.get(key)
        if hit is None:
            kin = self.kins[j]
            hit = {"pos": kin.position, "rot": kin.rotation, "jpos": kin.jacobian_pos,
                   "jang": kin.jacobian_ang}[what](frame)
            self._cache[key] = hit
        return hit

    def pos(self, frame: str | int, s: int) -> np.ndarray:
        """(3,) world position [m] of `frame` at slice s."""
        if s < 0:
            return self._per_home("pos", frame)
        j, r = self._where(s)
        return self._per_tree("pos", frame, j)[r]

    def rot(self, frame: str | int, s: int) -> np.ndarray:
        """(3, 3) world rotation of `frame` at slice s."""
        if s < 0:
            return self._per_home("rot", frame)
        j, r = self._where(s)
        return self._per_tree("rot", frame, j)[r]

    def jpos(self, frame: str | int, s: int) -> np.ndarray | None:
        """(3, n_s) position Jacobian w.r.t. the slice's columns, None for prefix slices."""
        if s < 0:
            return None
        j, r = self._where(s)
        return self._per_tree("jpos", frame, j)[r]

    def jang(self, frame: str | int, s: int) -> np.ndarray | None:
        """(3, n_s) angular-velocity Jacobian (world ω), None for prefix slices."""
        if s < 0:
            return None
        j, r = self._where(s)
        return self._per_tree("jang", frame, j)[r]

    def before_switch(self, s: int) -> tuple[Kinematics, np.ndarray]:
        """Kinematics of the world just before a switch at slice s (slice s − 1's tree with slice s's
        robot configuration) and its x-columns; for s = 0 the start configuration (no columns)."""
        if s == 0:
            return self.home, np.zeros(0, dtype=int)
        j = int(self.layout.tree_of[s - 1])
        batch = self.layout.batches[j]
        row = batch.before_row.get(s)
        if row is None:  # no switch at s: the same world as slice s − 1's tree at slice s's robot joints
            model, cols = self.layout.before_switch(s)
            return forward(model, self.x[cols]), cols
        first = len(batch.slices) + row
        return self._batches[j].rows(first, first + 1), batch.before[row]

    def midpoints(self, j: int) -> Kinematics:
        """Tree j's kinematics at the midpoints between its consecutive slices (`Layout.midpoint_columns`),
        the one after slice s at row `layout.batches[j].mid_row[s]`."""
        batch = self.layout.batches[j]
        first = len(batch.slices) + len(batch.before)
        return self._batches[j].rows(first, first + len(batch.mid_row))

    def tree_slices(self, slices: Sequence[int]) -> list[tuple[int, np.ndarray, np.ndarray]]:
        """Decision slices grouped by tree: (tree j, positions in `slices` (k,), rows in the tree (k,))."""
        s = np.asarray(slices)
        trees = self.layout.tree_of[s]
        out = []
        for j in np.unique(trees):
            where = np.nonzero(trees == j)[0]
            out.append((int(j), where, s[where] - self.layout.trees[j].first))
        return out

    def tree_array(self, what: str, frame: str | int, j: int) -> np.ndarray:
        """All slices of tree j at once: "pos" (S_j, 3), "rot" (S_j, 3, 3), "jpos"/"jang" (S_j, 3, n_j)."""
        return self._per_tree(what, frame, j)

    def columns(self, s: int) -> np.ndarray:
        return self.layout.slice_columns(s)

    def rot_and_pos(self, frame: str | int, s: int) -> tuple[np.ndarray, np.ndarray]:
        return self.rot(frame, s), self.pos(frame, s)

    def _per_home(self, what: str, frame: str | int) -> np.ndarray:
        key = ("home", what, frame)
        hit = self._cache.get(key)
        if hit is None:
            hit = (self.home.position(frame) if what == "pos" else self.home.rotation(frame))[0]
            self._cache[key] = hit
        return hit
