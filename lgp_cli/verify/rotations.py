"""Rotation measures the checks need, batched over leading dimensions: angles, log/exp, slerp.

Quaternions are (w, x, y, z). Conversions to and from matrices come from the kinematics layer; the
measures here are the verifier's own, so that it judges rotations independently of any optimizer term.
"""

from __future__ import annotations

import numpy as np

from ..kin.so3 import axis_angle_matrix, matrix_to_quat, quat_to_matrix

__all__ = ["angle", "exp", "log", "matrix_to_quat", "quat_to_matrix", "relative_angle", "slerp"]


def angle(R: np.ndarray) -> np.ndarray:
    """Rotation angle [rad] in [0, π] of matrices (..., 3, 3); robust near 0 (no arccos)."""
    q = matrix_to_quat(R)
    return 2.0 * np.arctan2(np.linalg.norm(q[..., 1:], axis=-1), np.abs(q[..., 0]))


def relative_angle(R_a: np.ndarray, R_b: np.ndarray) -> np.ndarray:
    """Angle [rad] of the rotation taking R_a to R_b, (..., 3, 3) each."""
    return angle(np.swapaxes(R_a, -1, -2) @ R_b)


def log(R: np.ndarray) -> np.ndarray:
    """Rotation vectors (..., 3) [rad] of matrices (..., 3, 3), angle in [0, π]."""
    q = matrix_to_quat(R)  # w >= 0
    s = np.linalg.norm(q[..., 1:], axis=-1, keepdims=True)
    theta = 2.0 * np.arctan2(s, q[..., :1])
    scale = np.where(s > 1e-12, theta / np.maximum(s, 1e-300), 2.0)  # small angles: theta/s -> 2/w = 2
    return q[..., 1:] * scale


def exp(v: np.ndarray) -> np.ndarray:
    """Matrices (..., 3, 3) of rotation vectors (..., 3) [rad]."""
    theta = np.linalg.norm(v, axis=-1)
    axis = np.where(theta[..., None] > 0, v / np.maximum(theta, 1e-300)[..., None], np.array([1.0, 0.0, 0.0]))
    return axis_angle_matrix(axis, theta)


def slerp(q0: np.ndarray, q1: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Unit quaternions (..., 4) a fraction w (...) of the way from q0 to q1 along the shorter arc."""
    q1 = np.where((np.sum(q0 * q1, axis=-1) < 0)[..., None], -q1, q1)
    dot = np.clip(np.sum(q0 * q1, axis=-1), -1.0, 1.0)
    omega = np.arccos(dot)
    sin = np.sin(omega)
    small = sin < 1e-9
    safe = np.where(small, 1.0, sin)
    a = np.where(small, 1.0 - w, np.sin((1.0 - w) * omega) / safe)
    b = np.where(small, w, np.sin(w * omega) / safe)
    out = a[..., None] * q0 + b[..., None] * q1
    return out / np.linalg.norm(out, axis=-1, keepdims=True)
