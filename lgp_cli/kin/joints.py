"""Joint motions J(q): what each joint type does to its frame, and how that moves with each DoF.

A frame's world pose is `X = X_parent * Q * J(q)` (the joint sits on the frame itself, URDF style).
For a stack of J joints of one type over S slices, `motion(q, axis)` returns the local transform J(q)
and, per DoF, the velocity of the frame origin (`dt`) and the angular velocity (`w`), both in the
frame's own (post-joint) coordinates, so forward kinematics maps them to the world with the frame's
rotation. Units: metres and radians. Quaternion DoFs are raw (w, x, y, z) values normalized inside J;
their `w` columns are the exact derivative of the normalized rotation (body rate
ω = (2/|q|) vec(q̂* ⊗ dq)), so the radial direction is in the Jacobian's null space.

Hinges and sliders are evaluated by forward kinematics directly (see `model.JointGroup`); this module
serves every other type and is the reference the tests check them all against.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..lang.scene import JointType
from .so3 import axis_angle_matrix, quat_to_matrix


@dataclass(frozen=True)
class LocalMotion:
    """J(q) for J joints over S slices: t (J, S, 3), R (J, S, 3, 3), dt and w (J, S, d, 3) per DoF."""

    t: np.ndarray
    R: np.ndarray
    dt: np.ndarray
    w: np.ndarray

    def __repr__(self) -> str:
        J, S, d, _ = self.dt.shape
        return f"LocalMotion({J} joints x {S} slices, {d} DoFs)"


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


def _columns(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    J, S, d = q.shape
    return np.zeros((J, S, d, 3)), np.zeros((J, S, d, 3))


def _identity(q: np.ndarray) -> np.ndarray:
    return np.broadcast_to(np.eye(3), q.shape[:2] + (3, 3))


def _rot_z(phi: np.ndarray) -> np.ndarray:
    return axis_angle_matrix(np.broadcast_to(_EZ, phi.shape + (3,)), phi)


def _hinge(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    dt, w = _columns(q)
    w[..., 0, :] = axis[:, None, :]
    return LocalMotion(np.zeros(q.shape[:2] + (3,)), axis_angle_matrix(axis[:, None, :], q[..., 0]), dt, w)


def _slider(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    dt, w = _columns(q)
    dt[..., 0, :] = axis[:, None, :]
    return LocalMotion(axis[:, None, :] * q, _identity(q), dt, w)


def _trans_xy(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    t = np.zeros(q.shape[:2] + (3,))
    t[..., :2] = q
    dt, w = _columns(q)
    dt[..., 0, 0] = dt[..., 1, 1] = 1.0
    return LocalMotion(t, _identity(q), dt, w)


def _trans3(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    dt, w = _columns(q)
    dt[...] = np.eye(3)
    return LocalMotion(q.copy(), _identity(q), dt, w)


def _trans_xy_phi(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    """Translate (x, y), then rotate phi about z."""
    t = np.zeros(q.shape[:2] + (3,))
    t[..., :2] = q[..., :2]
    R = _rot_z(q[..., 2])
    dt, w = _columns(q)
    dt[..., 0, :], dt[..., 1, :] = R[..., 0, :], R[..., 1, :]  # R^T e_x, R^T e_y
    w[..., 2, 2] = 1.0
    return LocalMotion(t, R, dt, w)


def _phi_trans_xy(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    """Rotate phi about z, then translate (x, y) in the rotated frame; q = (phi, x, y)."""
    R = _rot_z(q[..., 0])
    t = R[..., :, 0] * q[..., 1:2] + R[..., :, 1] * q[..., 2:3]
    dt, w = _columns(q)
    dt[..., 0, 0], dt[..., 0, 1] = -q[..., 2], q[..., 1]  # e_z × (x, y, 0)
    dt[..., 1, 0] = dt[..., 2, 1] = 1.0
    w[..., 0, 2] = 1.0
    return LocalMotion(t, R, dt, w)


def _universal(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    """Rotate a about x, then b about the new y."""
    Ra = axis_angle_matrix(np.broadcast_to(_EX, q.shape[:2] + (3,)), q[..., 0])
    Rb = axis_angle_matrix(np.broadcast_to(_EY, q.shape[:2] + (3,)), q[..., 1])
    dt, w = _columns(q)
    w[..., 0, :] = Rb[..., 0, :]  # Rb^T e_x
    w[..., 1, 1] = 1.0
    return LocalMotion(np.zeros(q.shape[:2] + (3,)), Ra @ Rb, dt, w)


_H_INDEX = np.array([[1, 2, 3], [0, 3, 2], [3, 0, 1], [2, 1, 0]])  # H[j] = sign · (w, x, y, z)[index]
_H_SIGN = np.array([[-1.0, -1.0, -1.0], [1.0, -1.0, 1.0], [1.0, 1.0, -1.0], [-1.0, 1.0, 1.0]])


def _quat_part(q4: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotation (..., 3, 3) and body-rate columns (..., 4, 3) of raw quaternions (..., 4)."""
    n = np.sqrt(np.einsum("...i,...i->...", q4, q4))[..., None]
    qh = q4 / n
    # row j: ω per unit dq_j, 2/|q| times (−v; w I + [v]×) for unit (w, v): one gather, one product
    H = qh[..., _H_INDEX] * (_H_SIGN * (2.0 / n)[..., None])
    return quat_to_matrix(qh), H


def _quat_ball(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    R, H = _quat_part(q)
    return LocalMotion(np.zeros(q.shape[:2] + (3,)), R, np.zeros_like(H), H)


def _x_ball(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    R, H = _quat_part(q[..., 1:])
    t = np.zeros(q.shape[:2] + (3,))
    t[..., 0] = q[..., 0]
    dt, w = _columns(q)
    dt[..., 0, :] = R[..., 0, :]
    w[..., 1:, :] = H
    return LocalMotion(t, R, dt, w)


def _free(q: np.ndarray, axis: np.ndarray) -> LocalMotion:
    """Translate (x, y, z), then rotate by the quaternion (qw, qx, qy, qz)."""
    R, H = _quat_part(q[..., 3:])
    dt, w = _columns(q)
    dt[..., :3, :] = R  # row i = R^T e_i
    w[..., 3:, :] = H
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
    """J(q) of J joints of one type: q (J, S, d) joint values, axis (J, 3) unit axes (1-DoF types)."""
    return MOTIONS[jtype](q, axis)
