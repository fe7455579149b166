"""Joint motions J(q): what each joint type does to its frame, and how that moves with each DoF.

A frame's world pose is `X = X_parent * Q * J(q)` (the joint sits on the frame itself, URDF style).
For a stack of joints of one type, `motion(q, axis)` returns the local transform J(q) and, per DoF,
the velocity of the frame origin (`dt`) and the angular velocity (`w`), both in the *pre-joint* frame
(the frame `X_parent * Q`). Units: metres and radians. Quaternion DoFs are raw (w, x, y, z) values,
normalized inside J; their `w` columns are the exact derivative of the normalized rotation (see
`so3.quat_rate_matrix`), so the radial direction is in the Jacobian's null space.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..lang.scene import JointType
from .so3 import axis_angle_matrix, cross, quat_rate_matrix, quat_to_matrix


@dataclass(frozen=True)
class LocalMotion:
    """J(q) for J joints over S slices: t (S, J, 3), R (S, J, 3, 3), dt and w (S, J, d, 3)."""

    t: np.ndarray
    R: np.ndarray
    dt: np.ndarray
    w: np.ndarray


_EX, _EY, _EZ = np.eye(3)
DEFAULT_AXIS = {
    JointType.hingeX: _EX, JointType.hingeY: _EY, JointType.hingeZ: _EZ,
    JointType.transX: _EX, JointType.transY: _EY, JointType.transZ: _EZ,
}
HINGES = (JointType.hingeX, JointType.hingeY, JointType.hingeZ)
SLIDERS = (JointType.transX, JointType.transY, JointType.transZ)
QUAT_TYPES = (JointType.quatBall, JointType.XBall, JointType.free)

# names of the DoFs, used for variable labels such as "redBall.qw"
DOF_LABELS: dict[JointType, tuple[str, ...]] = {
    **{t: ("",) for t in HINGES + SLIDERS},
    JointType.transXY: ("x", "y"),
    JointType.trans3: ("x", "y", "z"),
    JointType.transXYPhi: ("x", "y", "phi"),
    JointType.phiTransXY: ("phi", "x", "y"),
    JointType.universal: ("a", "b"),
    JointType.quatBall: ("qw", "qx", "qy", "qz"),
    JointType.XBall: ("x", "qw", "qx", "qy", "qz"),
    JointType.free: ("x", "y", "z", "qw", "qx", "qy", "qz"),
    JointType.rigid: (),
}


def default_q(jtype: JointType) -> tuple[float, ...]:
    """The zero configuration: zeros, with identity quaternions."""
    q = [0.0] * jtype.dofs
    if jtype in QUAT_TYPES:
        q[jtype.dofs - 4] = 1.0
    return tuple(q)


def _zeros(S: int, J: int, d: int) -> tuple[np.ndarray, np.ndarray]:
    return np.zeros((S, J, d, 3)), np.zeros((S, J, d, 3))


def _identity(S: int, J: int) -> np.ndarray:
    return np.broadcast_to(np.eye(3), (S, J, 3, 3))


def _hinge(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    S, J, _ = q.shape
    R = axis_angle_matrix(axis, q[..., 0])
    w = np.broadcast_to(axis[None, :, None, :], (S, J, 1, 3))
    return LocalMotion(np.zeros((S, J, 3)), R, np.zeros((S, J, 1, 3)), w)


def _slider(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    S, J, _ = q.shape
    dt = np.broadcast_to(axis[None, :, None, :], (S, J, 1, 3))
    return LocalMotion(axis * q, _identity(S, J), dt, np.zeros((S, J, 1, 3)))


def _trans_xy(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    S, J, _ = q.shape
    t = np.zeros((S, J, 3))
    t[..., :2] = q
    dt, w = _zeros(S, J, 2)
    dt[..., 0, 0] = dt[..., 1, 1] = 1.0
    return LocalMotion(t, _identity(S, J), dt, w)


def _trans3(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    S, J, _ = q.shape
    dt = np.broadcast_to(np.eye(3), (S, J, 3, 3))
    return LocalMotion(q.copy(), _identity(S, J), dt, np.zeros((S, J, 3, 3)))


def _trans_xy_phi(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    """Translate (x, y), then rotate phi about z."""
    S, J, _ = q.shape
    t = np.zeros((S, J, 3))
    t[..., :2] = q[..., :2]
    dt, w = _zeros(S, J, 3)
    dt[..., 0, 0] = dt[..., 1, 1] = 1.0
    w[..., 2, 2] = 1.0
    return LocalMotion(t, axis_angle_matrix(np.broadcast_to(_EZ, (S, J, 3)), q[..., 2]), dt, w)


def _phi_trans_xy(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    """Rotate phi about z, then translate (x, y) in the rotated frame; q = (phi, x, y)."""
    S, J, _ = q.shape
    R = axis_angle_matrix(np.broadcast_to(_EZ, (S, J, 3)), q[..., 0])
    t = R[..., :, 0] * q[..., 1:2] + R[..., :, 1] * q[..., 2:3]
    dt, w = _zeros(S, J, 3)
    dt[..., 0, :] = cross(np.broadcast_to(_EZ, t.shape), t)
    dt[..., 1, :] = R[..., :, 0]
    dt[..., 2, :] = R[..., :, 1]
    w[..., 0, 2] = 1.0
    return LocalMotion(t, R, dt, w)


def _universal(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    """Rotate a about x, then b about the new y."""
    S, J, _ = q.shape
    Ra = axis_angle_matrix(np.broadcast_to(_EX, (S, J, 3)), q[..., 0])
    Rb = axis_angle_matrix(np.broadcast_to(_EY, (S, J, 3)), q[..., 1])
    dt, w = _zeros(S, J, 2)
    w[..., 0, 0] = 1.0
    w[..., 1, :] = Ra[..., :, 1]
    return LocalMotion(np.zeros((S, J, 3)), Ra @ Rb, dt, w)


def _quat_part(q4: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotation (S, J, 3, 3) and ω columns (S, J, 4, 3) of raw quaternions (S, J, 4)."""
    qh = q4 / np.linalg.norm(q4, axis=-1, keepdims=True)
    return quat_to_matrix(qh), np.swapaxes(quat_rate_matrix(q4), -1, -2)


def _quat_ball(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    S, J, _ = q.shape
    R, w = _quat_part(q)
    return LocalMotion(np.zeros((S, J, 3)), R, np.zeros((S, J, 4, 3)), w)


def _x_ball(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    S, J, _ = q.shape
    R, wq = _quat_part(q[..., 1:])
    t = np.zeros((S, J, 3))
    t[..., 0] = q[..., 0]
    dt, w = _zeros(S, J, 5)
    dt[..., 0, 0] = 1.0
    w[..., 1:, :] = wq
    return LocalMotion(t, R, dt, w)


def _free(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    """Translate (x, y, z), then rotate by the quaternion (qw, qx, qy, qz)."""
    S, J, _ = q.shape
    R, wq = _quat_part(q[..., 3:])
    dt, w = _zeros(S, J, 7)
    dt[..., 0, 0] = dt[..., 1, 1] = dt[..., 2, 2] = 1.0
    w[..., 3:, :] = wq
    return LocalMotion(q[..., :3].copy(), R, dt, w)


MOTIONS: dict[JointType, Callable[[np.ndarray, np.ndarray], LocalMotion]] = {
    **{t: _hinge for t in HINGES},
    **{t: _slider for t in SLIDERS},
    JointType.transXY: _trans_xy,
    JointType.trans3: _trans3,
    JointType.transXYPhi: _trans_xy_phi,
    JointType.phiTransXY: _phi_trans_xy,
    JointType.universal: _universal,
    JointType.quatBall: _quat_ball,
    JointType.XBall: _x_ball,
    JointType.free: _free,
}


def motion(jtype: JointType, q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    """J(q) of J joints of one type: q (S, J, d) joint values, axis (J, 3) unit axes (1-DoF types)."""
    return MOTIONS[jtype](q, axis)
