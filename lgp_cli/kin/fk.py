"""Batched forward kinematics with analytic Jacobians over S time slices at once.

Conventions (all world coordinates, metres, radians):

* positions `pos` (S, F, 3) and rotations `rot` (S, F, 3, 3) of every frame;
* position Jacobians `d pos / d q` (S, K, 3, n);
* orientation Jacobians are *angular-velocity* (rotation-vector rate) Jacobians: `ω = J_ang q̇` with
  ω in world coordinates, (S, K, 3, n). For a quaternion view use `quaternion_jacobian` (q̇ = ½ ω ⊗ q);
* quaternion DoFs (quatBall, XBall, free joints) are raw values normalized inside the motion, so their
  columns are the derivative of the *normalized* rotation; keep |q| near 1 with a norm term.

The Python loop runs over tree depth levels (about ten for Baxter), never over slices or frames.
Jacobians are stored per link (every frame rides on a link at a constant offset); a frame's or a
point's Jacobian is derived on demand from its link's, which keeps the full computation small.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .joints import motion
from .model import KinModel
from .so3 import cross, matrix_to_quat

FrameRef = str | int | Sequence[str | int]


class Kinematics:
    """Poses of every frame and link Jacobians for S slices of one model (see module docstring)."""

    def __init__(self, model: KinModel, q: np.ndarray, pos: np.ndarray, rot: np.ndarray, link_pos: np.ndarray,
                 link_rot: np.ndarray, link_jac: np.ndarray) -> None:
        self.model = model
        self.q = q  # (S, n)
        self.pos = pos  # (S, F, 3)
        self.rot = rot  # (S, F, 3, 3)
        self.link_pos = link_pos  # (S, NL+1, 3), last = world
        self.link_rot = link_rot  # (S, NL+1, 3, 3)
        self.link_jac = link_jac  # (S, NL+1, n, 6): per variable, (linear velocity of link origin, ω)

    @property
    def slices(self) -> int:
        return self.q.shape[0]

    def _index(self, frames: FrameRef) -> tuple[np.ndarray, bool]:
        single = isinstance(frames, str | int | np.integer)
        return self.model.frame_index(frames), single

    @staticmethod
    def _shape(J: np.ndarray, single: bool) -> np.ndarray:
        J = np.swapaxes(J, -1, -2)  # (S, K, n, 3) -> (S, K, 3, n)
        return J[:, 0] if single else J

    def position(self, frames: FrameRef) -> np.ndarray:
        """(S, 3) for one frame, (S, K, 3) for several."""
        idx, single = self._index(frames)
        return self.pos[:, idx[0]] if single else self.pos[:, idx]

    def rotation(self, frames: FrameRef) -> np.ndarray:
        """(S, 3, 3) for one frame, (S, K, 3, 3) for several."""
        idx, single = self._index(frames)
        return self.rot[:, idx[0]] if single else self.rot[:, idx]

    def quaternion(self, frames: FrameRef) -> np.ndarray:
        """World orientation as unit quaternions (w, x, y, z), w >= 0: (S, 4) or (S, K, 4)."""
        return matrix_to_quat(self.rotation(frames))

    def point_jacobian(self, frames: FrameRef, points: np.ndarray) -> np.ndarray:
        """d p / d q of world points p (S, K, 3) fixed on the frames' links: (S, K, 3, n); (S, 3, n) for one."""
        idx, single = self._index(frames)
        pts = np.asarray(points, dtype=float)
        pts = pts[:, None] if single else pts
        L = self.model.link_of[idx]
        JL = self.link_jac[:, L]  # (S, K, n, 6)
        r = pts - self.link_pos[:, L]  # (S, K, 3)
        return self._shape(JL[..., :3] + cross(JL[..., 3:], r[:, :, None, :]), single)

    def jacobian_pos(self, frames: FrameRef) -> np.ndarray:
        """Position Jacobians of frame origins: (S, K, 3, n), or (S, 3, n) for one frame."""
        idx, single = self._index(frames)
        return self.point_jacobian(frames, self.pos[:, idx[0]] if single else self.pos[:, idx])

    def jacobian_ang(self, frames: FrameRef) -> np.ndarray:
        """Angular-velocity Jacobians (world ω): (S, K, 3, n), or (S, 3, n) for one frame."""
        idx, single = self._index(frames)
        return self._shape(self.link_jac[:, self.model.link_of[idx], :, 3:], single)

    def quaternion_jacobian(self, frames: FrameRef) -> np.ndarray:
        """d quaternion / d q for `quaternion(frames)`: q̇ = ½ (0, ω) ⊗ q; (S, K, 4, n) or (S, 4, n)."""
        quat = self.quaternion(frames)
        Jw = self.jacobian_ang(frames)  # (..., 3, n)
        w, v = quat[..., 0:1, None], quat[..., 1:, None]  # (..., 1, 1), (..., 3, 1)
        dw = -0.5 * np.sum(v * Jw, axis=-2, keepdims=True)
        dv = 0.5 * (w * Jw + cross(np.swapaxes(Jw, -1, -2), np.swapaxes(v, -1, -2)).swapaxes(-1, -2))
        return np.concatenate((dw, dv), axis=-2)

    def relative_position(self, a: str | int, b: str | int) -> tuple[np.ndarray, np.ndarray]:
        """Position of b in a's coordinates, R_a^T (p_b - p_a): value (S, 3) and Jacobian (S, 3, n)."""
        pa, pb, Ra = self.position(a), self.position(b), self.rotation(a)
        d = pb - pa
        Jd = self.jacobian_pos(b) - self.jacobian_pos(a)
        Jd = Jd + cross(np.swapaxes(self.jacobian_ang(a), -1, -2), d[:, None, :]).swapaxes(-1, -2) * -1.0
        RaT = np.swapaxes(Ra, -1, -2)
        return np.einsum("sij,sj->si", RaT, d), RaT @ Jd

    def relative_rotation(self, a: str | int, b: str | int) -> tuple[np.ndarray, np.ndarray]:
        """R_a^T R_b (S, 3, 3) and the Jacobian of the relative angular velocity in a's coordinates (S, 3, n)."""
        RaT = np.swapaxes(self.rotation(a), -1, -2)
        return RaT @ self.rotation(b), RaT @ (self.jacobian_ang(b) - self.jacobian_ang(a))

    def __repr__(self) -> str:
        return f"Kinematics({self.slices} slices of {self.model!r})"


def forward(model: KinModel, q: np.ndarray | None = None) -> Kinematics:
    """Poses and Jacobians of every frame for configurations q (S, n) or (n,); default the model's q0."""
    q = model.q0 if q is None else q
    q = np.atleast_2d(np.asarray(q, dtype=float))
    if q.shape[1] != model.n_vars:
        raise ValueError(f"q has {q.shape[1]} columns; the model has {model.n_vars} variables")
    S, n, NL = q.shape[0], model.n_vars, model.n_links
    M = len(model.motion_link)

    tJ, RJ = np.zeros((S, NL, 3)), np.empty((S, NL, 3, 3))
    w_loc, dt_loc = np.empty((S, M, 3)), np.empty((S, M, 3))
    for g in model.groups:
        values = q[:, g.qidx] * g.mult + g.offset  # (S, J, d)
        lm = motion(g.type, values, g.axes)
        tJ[:, g.links], RJ[:, g.links] = lm.t, lm.R
        scale = g.mult[None, :, :, None]
        w_loc[:, g.motions] = (lm.w * scale).reshape(S, -1, 3)
        dt_loc[:, g.motions] = (lm.dt * scale).reshape(S, -1, 3)

    R = np.empty((S, NL + 1, 3, 3))
    p = np.empty((S, NL + 1, 3))
    R[:, NL], p[:, NL] = np.eye(3), 0.0
    R_pre = np.empty((S, NL, 3, 3))
    for lv in model.levels:
        par = model.link_parent[lv]
        if par[0] == NL and (par == NL).all():  # children of the world
            Rpl = np.broadcast_to(model.A_R[lv], (S, len(lv), 3, 3))
            ppl = np.broadcast_to(model.A_p[lv], (S, len(lv), 3))
        else:
            Rp = R[:, par]
            Rpl = Rp @ model.A_R[lv]
            ppl = p[:, par] + (Rp @ model.A_p[lv][..., None])[..., 0]
        R_pre[:, lv] = Rpl
        R[:, lv] = Rpl @ RJ[:, lv]
        p[:, lv] = ppl + (Rpl @ tJ[:, lv][..., None])[..., 0]

    # world twists of every joint DoF: a point x on a descendant moves with v = lin + ω × x
    ml = model.motion_link
    Rm = R_pre[:, ml]
    omega = (Rm @ w_loc[..., None])[..., 0]  # (S, M, 3)
    lin = (Rm @ dt_loc[..., None])[..., 0] - cross(omega, p[:, ml])
    pm, pl = model.pair_motion, model.pair_link
    om = omega[:, pm]
    cols = np.concatenate((lin[:, pm] + cross(om, p[:, pl]), om), axis=-1)  # (S, P, 6)
    jac = np.zeros((S, (NL + 1) * n, 6))
    if model.pairs_unique:
        jac[:, model.pair_flat] = cols
    else:  # a mimic joint and its target on one chain: contributions add up
        np.add.at(jac, (slice(None), model.pair_flat), cols)
    jac = jac.reshape(S, NL + 1, n, 6)

    lo = model.link_of
    Rl = R[:, lo]
    pos = p[:, lo] + (Rl @ model.off_p[..., None])[..., 0]
    rot = Rl @ model.off_R
    return Kinematics(model, q, pos, rot, p, R, jac)
