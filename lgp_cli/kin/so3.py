"""Batched rotation algebra on numpy arrays: quaternions (w, x, y, z), rotation matrices, skew matrices.

Every function takes leading batch dimensions `...` and never loops in Python, so forward kinematics
can evaluate all time slices of a path at once.
"""

from __future__ import annotations

import math

import numpy as np

from ..lang.transform import Pose


def skew(v: np.ndarray) -> np.ndarray:
    """(..., 3) -> (..., 3, 3) with skew(v) @ u = v × u."""
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def _quat_products_to_matrix() -> np.ndarray:
    """(16, 9): R.flat = I.flat + (q qᵀ).flat @ M, the usual formula (R00 = 1 − 2(y² + z²), ...) as one product."""
    M = np.zeros((4, 4, 3, 3))
    w, x, y, z = range(4)
    for (i, j), terms in {(0, 0): ((y, y, -2), (z, z, -2)), (1, 1): ((x, x, -2), (z, z, -2)),
                          (2, 2): ((x, x, -2), (y, y, -2)), (0, 1): ((x, y, 2), (w, z, -2)),
                          (0, 2): ((x, z, 2), (w, y, 2)), (1, 0): ((x, y, 2), (w, z, 2)),
                          (1, 2): ((y, z, 2), (w, x, -2)), (2, 0): ((x, z, 2), (w, y, -2)),
                          (2, 1): ((y, z, 2), (w, x, 2))}.items():
        for a, b, c in terms:
            M[a, b, i, j] += c
    return M.reshape(16, 9)


_QQ_TO_R = _quat_products_to_matrix()
_I_FLAT = np.eye(3).ravel()


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """(..., 4) unit quaternions (w, x, y, z) -> (..., 3, 3) rotation matrices."""
    qq = (q[..., :, None] * q[..., None, :]).reshape(q.shape[:-1] + (16,))
    return (qq @ _QQ_TO_R + _I_FLAT).reshape(q.shape[:-1] + (3, 3))


def matrix_to_quat(R: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotation matrices -> (..., 4) unit quaternions with w >= 0 (Shepperd's method)."""
    m = R.reshape(-1, 3, 3)
    if m.shape[0] == 1:  # one matrix (a feature's relative rotation): plain floats are ten times faster
        return _one_quat(m[0].tolist()).reshape(R.shape[:-2] + (4,))
    d0, d1, d2 = m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]
    tr = d0 + d1 + d2
    k = np.argmax(np.column_stack((tr, d0, d1, d2)), axis=1)
    # the largest of 4w², 4x², 4y², 4z² (from the diagonal) is divided by: no cancellation in any row
    big = 2.0 * np.sqrt(np.maximum(1.0 + np.choose(k, (tr, d0 - d1 - d2, d1 - d0 - d2, d2 - d0 - d1)), 1e-300))
    a21, a12, a02, a20, a10, a01 = m[:, 2, 1], m[:, 1, 2], m[:, 0, 2], m[:, 2, 0], m[:, 1, 0], m[:, 0, 1]
    terms = np.stack((  # [case k, component c, row]: the component times big (the largest one is big² / 4)
        (0.25 * big * big, a21 - a12, a02 - a20, a10 - a01),
        (a21 - a12, 0.25 * big * big, a01 + a10, a02 + a20),
        (a02 - a20, a01 + a10, 0.25 * big * big, a12 + a21),
        (a10 - a01, a02 + a20, a12 + a21, 0.25 * big * big)))
    q = terms[k, :, np.arange(len(k))] / big[:, None]
    q *= np.where(q[:, :1] < 0, -1.0, 1.0)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q.reshape(R.shape[:-2] + (4,))


def _one_quat(a: list) -> np.ndarray:
    """`matrix_to_quat` of one matrix given as nested lists."""
    (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = a
    tr = a00 + a11 + a22
    if tr >= a00 and tr >= a11 and tr >= a22:
        s = 2.0 * math.sqrt(max(1.0 + tr, 1e-300))
        q = (0.25 * s, (a21 - a12) / s, (a02 - a20) / s, (a10 - a01) / s)
    elif a00 >= a11 and a00 >= a22:
        s = 2.0 * math.sqrt(max(1.0 + a00 - a11 - a22, 1e-300))
        q = ((a21 - a12) / s, 0.25 * s, (a01 + a10) / s, (a02 + a20) / s)
    elif a11 >= a22:
        s = 2.0 * math.sqrt(max(1.0 + a11 - a00 - a22, 1e-300))
        q = ((a02 - a20) / s, (a01 + a10) / s, 0.25 * s, (a12 + a21) / s)
    else:
        s = 2.0 * math.sqrt(max(1.0 + a22 - a00 - a11, 1e-300))
        q = ((a10 - a01) / s, (a02 + a20) / s, (a12 + a21) / s, 0.25 * s)
    sign = -1.0 if q[0] < 0 else 1.0
    norm = sign / math.sqrt(sum(c * c for c in q))
    return np.array([c * norm for c in q])


def axis_angle_matrix(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rodrigues: unit axes (..., 3) and angles (...) [rad] -> (..., 3, 3)."""
    K = skew(axis)
    s, c = np.sin(angle)[..., None, None], np.cos(angle)[..., None, None]
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)


def pose_arrays(pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    """A Pose as (translation (3,), rotation (3, 3))."""
    return np.asarray(pose.pos, dtype=float), quat_to_matrix(np.asarray(pose.quat, dtype=float))


def arrays_pose(pos: np.ndarray, rot: np.ndarray) -> Pose:
    """(3,) and (3, 3) back to a Pose."""
    q = matrix_to_quat(rot)
    return Pose((float(pos[0]), float(pos[1]), float(pos[2])), (float(q[0]), float(q[1]), float(q[2]), float(q[3])))
