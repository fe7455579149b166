"""World poses of every frame along a written plan, at its slices and at points between them.

Robot frames come from forward kinematics of the plan's joint values (linear in joint space between
slices); every other frame from the plan's `objects` poses (lerp of positions, slerp of orientations),
except that between two slices of one stable mode a frame rides on its parent (a held tool swings with
the hand instead of cutting the chord), and the other listed parts of its rigid body with it.
A non-robot frame the plan does not list (a shapeless body root, a marker on an object) rides on a
listed frame of its rigid body, else on its nearest listed ancestor, at the scene's relative pose;
failing both it stays where the scene puts it. This is the only place that turns plan data into poses,
so every check sees one consistent motion.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..kin.errors import KinError
from ..kin.fk import Kinematics, forward
from ..kin.model import KinModel
from ..kin.pairs import robot_of
from ..lang.scene import Scene
from .errors import VerifyError
from .geometry import attached_roots
from .plan_file import PlanData
from .rotations import quat_to_matrix, slerp

RIDING_KINDS = ("stable", "stableOn", "initial")  # modes in which a frame keeps its pose relative to its parent


@dataclass(frozen=True, eq=False)
class Points:
    """P evaluation points: between slice `lo` (P,) and lo + 1 at fraction `w` (P,) in [0, 1)."""

    lo: np.ndarray
    w: np.ndarray

    @classmethod
    def slices(cls, T: int) -> Points:
        return cls(np.arange(T), np.zeros(T))

    @classmethod
    def with_substeps(cls, T: int, substeps: int) -> Points:
        """Every slice and `substeps` evenly spaced points inside every interval between slices."""
        n = substeps + 1
        k = np.arange((T - 1) * n + 1)
        return cls(np.minimum(k // n, T - 1), np.where(k // n < T - 1, (k % n) / n, 0.0))

    @property
    def label(self) -> np.ndarray:
        """(P,) fractional slice numbers, e.g. 4.5 halfway between slices 4 and 5."""
        return self.lo + self.w

    def __len__(self) -> int:
        return len(self.lo)

    def __repr__(self) -> str:
        return f"Points({len(self)})"


@dataclass(frozen=True, eq=False)
class Snapshot:
    """Poses of all F model frames at P points: pos (P, F, 3) [m], rot (P, F, 3, 3); times (P,) [s]."""

    model: KinModel
    points: Points
    times: np.ndarray
    pos: np.ndarray
    rot: np.ndarray

    def index(self, name: str) -> int:
        return int(self.model.index[name])

    def frame(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """(P, 3) positions and (P, 3, 3) rotations of one frame."""
        i = self.index(name)
        return self.pos[:, i], self.rot[:, i]

    def relative(self, parent: str | None, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Pose of `name` in `parent`'s coordinates (world if None): (P, 3), (P, 3, 3)."""
        p, R = self.frame(name)
        if parent is None:
            return p, R
        pp, Rp = self.frame(parent)
        RpT = np.swapaxes(Rp, -1, -2)
        return np.einsum("pij,pj->pi", RpT, p - pp), RpT @ R

    def __repr__(self) -> str:
        return f"Snapshot({len(self.points)} points x {self.pos.shape[1]} frames)"


def _unknown(name: str, known, what: str) -> VerifyError:
    close = difflib.get_close_matches(name, list(known), n=3)
    hint = f"; did you mean {', '.join(close)}?" if close else ""
    return VerifyError(f"{what} '{name}' is not in the scene{hint}")


class Motion:
    """The plan's motion over the scene's frames (see module docstring)."""

    def __init__(self, model: KinModel, home: Kinematics, plan: PlanData, shaped: frozenset[str] = frozenset(),
                 scene: Scene | None = None) -> None:
        """`shaped`: frames with a shape, which the plan should list (a warning names those it does not).
        `scene`: its attachments join pieces that ride together between slices (`_rigid_mates`)."""
        self.model, self.plan, self.shaped, self.scene = model, plan, shaped, scene
        self.times = plan.times
        self.warnings: list[str] = []
        F = len(model.names)
        self.is_robot = np.array([robot_of(model, i) is not None for i in range(F)])
        self.q = self._joints(plan)  # (T, n)
        given = []
        for name in plan.objects:
            if name not in model.index:
                raise _unknown(name, model.names, "plan object")
            if self.is_robot[model.index[name]]:
                self.warnings.append(f"plan lists poses for robot frame {name}; forward kinematics is used instead")
                continue
            given.append(name)
        self.given = np.array([model.index[n] for n in given], dtype=int)  # (G,)
        self.given_poses = np.stack([plan.objects[n] for n in given]) if given else np.zeros((0, len(self.times), 7))
        self.derived = self._derive(home, set(given))  # frame -> (source, off_p (3,), off_R (3, 3))

    def _joints(self, plan: PlanData) -> np.ndarray:
        model = self.model
        q = np.repeat(model.q0[None], plan.slices, axis=0)
        for j, name in enumerate(plan.joint_names):
            try:
                block = model.block(name)
            except KinError as exc:
                raise VerifyError(f"{plan.path}: trajectory.joint_names: {exc}") from None
            if block.size != 1:
                raise VerifyError(f"{plan.path}: joint {name} is a {block.type.name} joint with {block.size} values; "
                                  "the plan gives one")
            q[:, block.start] = plan.joints[:, j]
        named = set(plan.joint_names)
        missing = [b.name for b in model.blocks if self.is_robot[model.index[b.frame]]
                   and b.name not in named and b.frame not in named]
        if missing:
            self.warnings.append(f"robot joints not in the plan, held at their scene values: {', '.join(missing)}")
        return q

    def _derive(self, home: Kinematics, given: set[str]) -> dict[int, tuple[int, np.ndarray, np.ndarray]]:
        model = self.model
        by_root: dict[str, str] = {}
        for name in given:
            by_root.setdefault(model.rigid_root(name), name)
        pos, rot = home.pos[0], home.rot[0]  # (F, 3), (F, 3, 3) scene configuration
        out = {}
        missing: list[str] = []
        for i, name in enumerate(model.names):
            if self.is_robot[i] or name in given:
                continue
            source = by_root.get(model.rigid_root(name))
            j = int(model.parent[i])
            while source is None and j >= 0:
                source = model.names[j] if model.names[j] in given else None
                j = int(model.parent[j])
            if name in self.shaped:
                missing.append(f"{name} ({'static' if source is None else 'rides on ' + source})")
            if source is None:
                continue  # static: forward kinematics at the scene's values
            s = model.index[source]
            out[i] = (s, rot[s].T @ (pos[i] - pos[s]), rot[s].T @ rot[i])
        if missing:
            self.warnings.append(f"frames with a shape but no poses in the plan: {', '.join(missing)}")
        return out

    def at(self, points: Points) -> Snapshot:
        """Poses of every frame at `points` (see module docstring for the interpolation)."""
        T = len(self.times)
        lo, w = points.lo, points.w
        hi = np.minimum(lo + 1, T - 1)
        times = (1 - w) * self.times[lo] + w * self.times[hi]
        q = (1 - w)[:, None] * self.q[lo] + w[:, None] * self.q[hi]
        kin = forward(self.model, q)
        pos, rot = kin.pos.copy(), kin.rot.copy()  # (P, F, 3), (P, F, 3, 3)
        if len(self.given):
            a, b = self.given_poses[:, lo], self.given_poses[:, hi]  # (G, P, 7)
            pos[:, self.given] = ((1 - w)[None, :, None] * a[..., :3] + w[None, :, None] * b[..., :3]).swapaxes(0, 1)
            quat = slerp(a[..., 3:], b[..., 3:], np.broadcast_to(w, a.shape[:2]))
            rot[:, self.given] = quat_to_matrix(quat).swapaxes(0, 1)
        self._place_derived(pos, rot)
        self._ride(lo, hi, w, pos, rot)
        return Snapshot(self.model, points, times, pos, rot)

    def _place_derived(self, pos: np.ndarray, rot: np.ndarray, sources: set[int] | None = None) -> None:
        for i, (s, off_p, off_R) in self.derived.items():
            if sources is None or s in sources:
                pos[:, i] = pos[:, s] + rot[:, s] @ off_p
                rot[:, i] = rot[:, s] @ off_R

    def _ride(self, lo: np.ndarray, hi: np.ndarray, w: np.ndarray, pos: np.ndarray, rot: np.ndarray) -> None:
        """Between two slices of one stable (or stableOn, initial) mode a frame rides on its parent at
        their relative pose of the earlier slice, parents first: a held tool swings with the hand."""
        between = np.nonzero(w > 0)[0]
        if not len(between):
            return
        index = self.model.index
        rides = [m for m in self.plan.modes if m.kind in RIDING_KINDS and m.parent in index and m.frame in index
                 and index[m.frame] in self._given_set]
        source = {i: s for i, (s, _, _) in self.derived.items()}
        mates = self._rigid_mates
        body = {g: f for f, gs in mates.items() for g in gs}  # a mate moves once its body's moded frame has
        pending = list(rides)  # a frame may ride in several modes (a pushed ball on the tool, then in a hand)

        def placed_after(parent: int) -> int:
            parent = source.get(parent, parent)
            return body.get(parent, parent)

        for _ in range(len(rides)):
            unplaced = {index[m.frame] for m in pending}  # frames with a mode still to place
            ready = [m for m in pending if placed_after(index[m.parent]) not in unplaced]
            if not ready:
                break
            pending = [m for m in pending if m not in ready]
            for m in ready:
                k = between[(lo[between] >= m.start) & (hi[between] <= m.end)]
                if not len(k):
                    continue
                f, p = index[m.frame], index[m.parent]
                Rp0, pp0 = self._slice_pose(p, lo[k])
                Rf0, pf0 = self._slice_pose(f, lo[k])
                RpT = np.swapaxes(Rp0, -1, -2)
                off_R, off_p = RpT @ Rf0, np.einsum("kij,kj->ki", RpT, pf0 - pp0)
                pos[k, f] = pos[k, p] + np.einsum("kij,kj->ki", rot[k, p], off_p)
                rot[k, f] = rot[k, p] @ off_R
                self._place_derived(pos, rot, {f})
                RfT = np.swapaxes(Rf0, -1, -2)
                for g in mates.get(f, ()):  # the other listed parts of its rigid body move with it
                    Rg0, pg0 = self._slice_pose(g, lo[k])
                    pos[k, g] = pos[k, f] + np.einsum("kij,kj->ki", rot[k, f],
                                                      np.einsum("kij,kj->ki", RfT, pg0 - pf0))
                    rot[k, g] = rot[k, f] @ (RfT @ Rg0)
                    self._place_derived(pos, rot, {g})

    @cached_property
    def _rigid_mates(self) -> dict[int, list[int]]:
        """For each listed frame with modes, the listed frames of its rigid body that have none (a
        hook's tip beside its shaft), and those of a piece the scene attaches to it if no frame of that
        piece has a mode (a piece broken off gets one, and then its own frames follow it): between slices
        they ride with it, not along their own chord (which cut 1–5 mm into the joint of pre-attached
        sticks swung by the hand)."""
        model = self.model
        moded = {m.frame for m in self.plan.modes}
        moded_roots = frozenset(model.rigid_root(f) for f in moded)
        listed = [model.names[i] for i in self.given]
        bodies = {root: ((attached_roots(model, self.scene, {root}, moded_roots) - moded_roots) | {root}
                         if self.scene else {root}) for root in moded_roots}
        out: dict[int, list[int]] = {}
        for f in listed:
            if f in moded:
                body = bodies[model.rigid_root(f)]
                mates = [model.index[g] for g in listed if g != f and g not in moded and model.rigid_root(g) in body]
                if mates:
                    out[model.index[f]] = mates
        return out

    def _slice_pose(self, frame: int, slices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World (R (k, 3, 3), p (k, 3)) of a frame at whole slices."""
        snap = self._slices_snapshot
        return snap.rot[slices, frame], snap.pos[slices, frame]

    @cached_property
    def _slices_snapshot(self) -> Snapshot:
        return self.at(Points.slices(len(self.times)))

    @cached_property
    def _given_set(self) -> frozenset[int]:
        return frozenset(int(i) for i in self.given)

    def __repr__(self) -> str:
        return f"Motion({len(self.times)} slices, {len(self.given)} object frames, {len(self.derived)} riding)"


def home_snapshot(model: KinModel, home: Kinematics) -> Snapshot:
    """The scene's start configuration as a one-point snapshot."""
    return Snapshot(model, Points.slices(1), np.zeros(1), home.pos.copy(), home.rot.copy())
