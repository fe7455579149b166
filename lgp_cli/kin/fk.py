"""Batched forward kinematics with analytic Jacobians over S time slices at once.

Conventions (world coordinates, metres, radians):

* `pos` (S, F, 3) and `rot` (S, F, 3, 3): pose of every frame in every slice;
* position Jacobians `d pos / d q`: (S, K, 3, n);
* orientation Jacobians are *angular-velocity* Jacobians (the rate of a world rotation vector):
  `ω = J_ang q̇`, ω in world coordinates, (S, K, 3, n); `quaternion_jacobian` gives the quaternion view
  (q̇ = ½ (0, ω) ⊗ q) when a feature needs it;
* quaternion DoFs (quatBall, XBall, free) are raw values normalized inside the joint, so their columns
  are the derivative of the *normalized* rotation and |q| itself is in the null space: keep it near 1
  with a norm term in the optimizer.

How: one vectorized evaluation per joint type, then a Python loop over tree depth levels (about ten for
Baxter; never over slices or frames). Every DoF m yields a world twist (lin_m, ω_m): a point x carried
by a descendant of that joint moves with lin_m + ω_m × x, so those twists *are* the Jacobian; dense
(S, K, 3, n) Jacobians of frames or points are assembled from them on demand, and `link_jacobian`
lists every structurally nonzero column of every link. Frame poses are computed on first use.
Internally arrays are link-major ((K, S, 3, 4)): gathering links then copies contiguous blocks, and
frame poses become one batched matrix product per frame with S·3 rows.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property

import numpy as np

from .joints import motion
from .model import KinModel
from .so3 import matrix_to_quat

FrameRef = str | int | Sequence[str | int]


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b over the last axis (length 3), broadcasting."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


class Kinematics:
    """Poses and Jacobians of one model at S configurations; created by `forward()`."""

    def __init__(self, model: KinModel, q: np.ndarray, links: np.ndarray, omega: np.ndarray,
                 lin: np.ndarray) -> None:
        self.model = model
        self.q = q  # (S, n)
        self.links = links  # (NL+1, S, 4, 4): pose of every link, last = world (identity)
        self.omega = omega  # (M, S, 3): world angular velocity per unit rate of each DoF motion
        self.lin = lin  # (M, S, 3): linear part of each DoF twist, taken at the world origin
        self._pose_cache: dict[bytes, np.ndarray] = {}  # `frame_poses`

    @property
    def slices(self) -> int:
        return self.q.shape[0]

    def rows(self, start: int, stop: int) -> Kinematics:
        """Slices start .. stop − 1 alone (views, no copies): one forward call can serve several uses."""
        return Kinematics(self.model, self.q[start:stop], self.links[:, start:stop], self.omega[:, start:stop],
                          self.lin[:, start:stop])

    # -- poses -------------------------------------------------------------------------
    def frame_poses(self, idx: np.ndarray) -> np.ndarray:
        """(K, S, 3, 4): [R | p] of the frames with indices idx (`KinModel.frame_index`), link-major;
        computed once per frame set and shared, read-only, by the calls that follow (a frame's
        position, rotation and Jacobian)."""
        idx = np.asarray(idx, dtype=np.int64)  # one dtype: the cache's keys are the bytes
        key = idx.tobytes()
        hit = self._pose_cache.get(key)
        if hit is None:
            K, S = len(idx), self.slices
            G = self.links[self.model.link_of[idx], :, :3, :].reshape(K, S * 3, 4)
            hit = self._pose_cache[key] = (G @ self.model.offsets[idx]).reshape(K, S, 3, 4)
            hit.flags.writeable = False
        return hit

    @cached_property
    def _all_poses(self) -> np.ndarray:
        return self.frame_poses(np.arange(len(self.model.frames)))

    @property
    def pos(self) -> np.ndarray:
        """(S, F, 3) world positions of every frame [m]."""
        return self._all_poses[..., 3].swapaxes(0, 1)

    @property
    def rot(self) -> np.ndarray:
        """(S, F, 3, 3) world rotations of every frame."""
        return self._all_poses[..., :3].swapaxes(0, 1)

    @cached_property
    def link_jacobian(self) -> np.ndarray:
        """(P, S, 6): every structurally nonzero column of every link-origin Jacobian, (d origin, ω) per
        pair (model.pair_link, model.pair_var)."""
        pm = self.model.pair_motion
        om = self.omega[pm]
        out = np.empty(om.shape[:2] + (6,))
        out[..., 3:] = om
        out[..., :3] = self.lin[pm] + _cross(om, self.links[self.model.pair_link, :, :3, 3])
        return out

    def _index(self, frames: FrameRef) -> tuple[np.ndarray, bool]:
        return self.model.frame_index(frames), isinstance(frames, str | int | np.integer)

    def position(self, frames: FrameRef) -> np.ndarray:
        """(S, 3) for one frame, (S, K, 3) for several [m]."""
        idx, single = self._index(frames)
        out = self.frame_poses(idx)[..., 3]
        return out[0] if single else out.swapaxes(0, 1)

    def rotation(self, frames: FrameRef) -> np.ndarray:
        """(S, 3, 3) for one frame, (S, K, 3, 3) for several."""
        idx, single = self._index(frames)
        out = self.frame_poses(idx)[..., :3]
        return out[0] if single else out.swapaxes(0, 1)

    def quaternion(self, frames: FrameRef) -> np.ndarray:
        """World orientations as unit quaternions (w, x, y, z), w >= 0: (S, 4) or (S, K, 4)."""
        return matrix_to_quat(self.rotation(frames))

    # -- Jacobians ---------------------------------------------------------------------
    def _scatter(self, K: int, k: np.ndarray, var: np.ndarray, cols: np.ndarray, single: bool) -> np.ndarray:
        """Dense (S, K, 3, n) from columns cols (C, S, 3) at (k, var)."""
        out = np.zeros((self.slices, K, 3, self.model.n_vars))
        if self.model.pairs_unique:
            out[:, k, :, var] = cols  # advanced indices first: (C, S, 3)
        else:  # a mimic joint and its target on one chain: contributions add up
            np.add.at(out, (slice(None), k, slice(None), var), cols)
        return out[:, 0] if single else out

    def point_jacobian(self, frames: FrameRef, points: np.ndarray) -> np.ndarray:
        """d x / d q of world points x fixed on the frames' links.

        points: (S, 3) for one frame or (S, K, 3); returns (S, 3, n) or (S, K, 3, n).
        """
        idx, single = self._index(frames)
        x = np.asarray(points, dtype=float)
        x = x[:, None] if single else x
        k, m, var = self.model.jacobian_columns(idx)
        cols = self.lin[m] + _cross(self.omega[m], x.swapaxes(0, 1)[k])  # (C, S, 3)
        return self._scatter(len(idx), k, var, cols, single)

    def point_jacobian_along(self, idx: np.ndarray, s: np.ndarray, points: np.ndarray, directions: np.ndarray
                             ) -> np.ndarray:
        """(k, n): row i is d (u_i · x_i) / d q at slice s_i, for world points x_i (k, 3) fixed on the
        links of frames idx (k,) and constant directions u_i (k, 3). For many single rows (collision
        distances) without the dense (S, K, 3, n) Jacobians: n·(lin_m + ω_m × x) = n·lin_m + (x × n)·ω_m."""
        k, m, var = self.model.jacobian_columns(idx, remember=False)
        at = np.asarray(s)[k]
        values = np.einsum("ci,ci->c", directions[k], self.lin[m, at]) \
            + np.einsum("ci,ci->c", _cross(points, directions)[k], self.omega[m, at])
        out = np.zeros((len(idx), self.model.n_vars))
        if self.model.pairs_unique:
            out[k, var] = values
        else:  # a mimic joint and its target on one chain: contributions add up
            np.add.at(out, (k, var), values)
        return out

    def jacobian_pos(self, frames: FrameRef) -> np.ndarray:
        """Position Jacobians of frame origins: (S, K, 3, n), or (S, 3, n) for one frame."""
        idx, single = self._index(frames)
        k, m, var = self.model.jacobian_columns(idx)
        cols = self.lin[m] + _cross(self.omega[m], self.frame_poses(idx)[k, :, :, 3])
        return self._scatter(len(idx), k, var, cols, single)

    def jacobian_ang(self, frames: FrameRef) -> np.ndarray:
        """Angular-velocity Jacobians (world ω): (S, K, 3, n), or (S, 3, n) for one frame."""
        idx, single = self._index(frames)
        k, m, var = self.model.jacobian_columns(idx)
        return self._scatter(len(idx), k, var, self.omega[m], single)

    def quaternion_jacobian(self, frames: FrameRef) -> np.ndarray:
        """d quaternion / d q for `quaternion(frames)` (q̇ = ½ (0, ω) ⊗ q): (S, K, 4, n) or (S, 4, n)."""
        quat = self.quaternion(frames)[..., None]  # (..., 4, 1)
        Jw = self.jacobian_ang(frames)  # (..., 3, n)
        w, v = quat[..., 0:1, :], quat[..., 1:, :]
        dw = -0.5 * np.sum(v * Jw, axis=-2, keepdims=True)
        wx, wy, wz = Jw[..., 0, :], Jw[..., 1, :], Jw[..., 2, :]
        vx, vy, vz = v[..., 0, :], v[..., 1, :], v[..., 2, :]
        wxv = np.stack((wy * vz - wz * vy, wz * vx - wx * vz, wx * vy - wy * vx), axis=-2)
        return np.concatenate((dw, 0.5 * (w * Jw + wxv)), axis=-2)

    def relative_position(self, a: str | int, b: str | int) -> tuple[np.ndarray, np.ndarray]:
        """Position of b in a's coordinates, R_a^T (p_b - p_a): value (S, 3) and Jacobian (S, 3, n)."""
        d = self.position(b) - self.position(a)  # (S, 3)
        Jw = self.jacobian_ang(a)  # (S, 3, n)
        # d/dt R_a^T d = R_a^T (v_b - v_a + d × ω_a)
        d_x_w = np.stack((d[:, 1, None] * Jw[:, 2] - d[:, 2, None] * Jw[:, 1],
                          d[:, 2, None] * Jw[:, 0] - d[:, 0, None] * Jw[:, 2],
                          d[:, 0, None] * Jw[:, 1] - d[:, 1, None] * Jw[:, 0]), axis=1)
        RaT = np.swapaxes(self.rotation(a), -1, -2)
        return np.einsum("sij,sj->si", RaT, d), RaT @ (self.jacobian_pos(b) - self.jacobian_pos(a) + d_x_w)

    def relative_rotation(self, a: str | int, b: str | int) -> tuple[np.ndarray, np.ndarray]:
        """R_a^T R_b (S, 3, 3) and the Jacobian of b's angular velocity relative to a, in a's coordinates (S, 3, n)."""
        RaT = np.swapaxes(self.rotation(a), -1, -2)
        return RaT @ self.rotation(b), RaT @ (self.jacobian_ang(b) - self.jacobian_ang(a))

    def __repr__(self) -> str:
        return f"Kinematics({self.slices} slices of {self.model!r})"


def forward(model: KinModel, q: np.ndarray | None = None) -> Kinematics:
    """Poses and Jacobians for configurations q (S, n) or (n,); default the model's home q0."""
    q = model.q0 if q is None else q
    q = np.atleast_2d(np.asarray(q, dtype=float))
    if q.shape[1] != model.n_vars:
        raise ValueError(f"q has {q.shape[1]} columns; the model has {model.n_vars} variables")
    S, NL = q.shape[0], model.n_links
    qT = q.T  # (n, S)

    TM = np.empty((NL, S, 4, 4))  # pose of each link in its parent link: A · J(q)
    TM[..., 3, :3], TM[..., 3, 3] = 0.0, 1.0
    w_loc, dt_loc = model.const_w[:, None, :], model.const_dt[:, None, :]  # (M, 1, 3) in link coordinates
    if not model.all_constant:
        w_loc, dt_loc = np.repeat(w_loc, S, axis=1), np.repeat(dt_loc, S, axis=1)
    for g in model.groups:
        values = qT[g.qidx] * g.mult[..., None] + g.offset[..., None]  # (J, d, S)
        if g.kind == "hinge":
            angle = values[:, 0, :, None, None]  # (J, S, 1, 1)
            R = np.sin(angle) * g.AK[:, None]
            R += (1.0 - np.cos(angle)) * g.AK2[:, None]
            R += g.A[:, None, :3, :3]
            TM[g.links, :, :3, :3] = R
            TM[g.links, :, :3, 3] = g.A[:, None, :3, 3]
        elif g.kind == "slider":
            TM[g.links, :, :3, :3] = g.A[:, None, :3, :3]
            TM[g.links, :, :3, 3] = g.A[:, None, :3, 3] + g.Aa[:, None, :] * values[:, 0, :, None]
        else:
            lm = motion(g.type, values.swapaxes(1, 2), g.axes)  # (J, S, ...)
            TJ = np.zeros(lm.R.shape[:2] + (4, 4))
            TJ[..., :3, :3], TJ[..., :3, 3], TJ[..., 3, 3] = lm.R, lm.t, 1.0
            TM[g.links] = g.A[:, None] @ TJ
            J, d = g.qidx.shape
            w_loc[g.motions] = (lm.w * g.mult[:, :, None, None]).swapaxes(1, 2).reshape(J * d, S, 3)
            dt_loc[g.motions] = (lm.dt * g.mult[:, :, None, None]).swapaxes(1, 2).reshape(J * d, S, 3)

    T = np.empty((NL + 1, S, 4, 4))
    T[NL] = np.eye(4)
    for lv, par in zip(model.levels, model.level_parents, strict=True):
        T[lv] = TM[lv] if par is None else T[par] @ TM[lv]

    Tm = T[model.motion_link]  # (M, S, 4, 4)
    omega = Tm[..., :3, 0] * w_loc[..., 0, None] + Tm[..., :3, 1] * w_loc[..., 1, None] \
        + Tm[..., :3, 2] * w_loc[..., 2, None]  # R w, column by column (faster than tiny matmuls)
    lin = Tm[..., :3, 0] * dt_loc[..., 0, None] + Tm[..., :3, 1] * dt_loc[..., 1, None] \
        + Tm[..., :3, 2] * dt_loc[..., 2, None] - _cross(omega, Tm[..., :3, 3])
    return Kinematics(model, q, T, omega, lin)
