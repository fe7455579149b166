"""Batched rotation algebra on numpy arrays: quaternions (w, x, y, z), rotation matrices, skew matrices.

Every function takes leading batch dimensions `...` and never loops in Python, so forward kinematics
can evaluate all time slices of a path at once.
"""

from __future__ import annotations

import numpy as np

from ..lang.transform import Pose


def skew(v: np.ndarray) -> np.ndarray:
    """(..., 3) -> (..., 3, 3) with skew(v) @ u = v × u."""
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """(..., 4) unit quaternions (w, x, y, z) -> (..., 3, 3) rotation matrices."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz, wx, wy, wz = x * y, x * z, y * z, w * x, w * y, w * z
    return np.stack((
        np.stack((1 - 2 * (yy + zz), 2 * (xy - wz), 2 * (xz + wy)), axis=-1),
        np.stack((2 * (xy + wz), 1 - 2 * (xx + zz), 2 * (yz - wx)), axis=-1),
        np.stack((2 * (xz - wy), 2 * (yz + wx), 1 - 2 * (xx + yy)), axis=-1),
    ), axis=-2)


def matrix_to_quat(R: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotation matrices -> (..., 4) unit quaternions with w >= 0 (Shepperd's method)."""
    m = R.reshape(-1, 3, 3)
    tr = m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2]
    cands = np.stack((tr, m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]), axis=1)
    k = np.argmax(cands, axis=1)
    q = np.empty((m.shape[0], 4))
    for case in range(4):  # four branches, each vectorized over its rows
        rows = np.nonzero(k == case)[0]
        if rows.size == 0:
            continue
        a = m[rows]
        if case == 0:
            s = 2.0 * np.sqrt(1.0 + tr[rows])
            q[rows] = np.stack((0.25 * s, (a[:, 2, 1] - a[:, 1, 2]) / s, (a[:, 0, 2] - a[:, 2, 0]) / s,
                                (a[:, 1, 0] - a[:, 0, 1]) / s), axis=1)
        elif case == 1:
            s = 2.0 * np.sqrt(1.0 + a[:, 0, 0] - a[:, 1, 1] - a[:, 2, 2])
            q[rows] = np.stack(((a[:, 2, 1] - a[:, 1, 2]) / s, 0.25 * s, (a[:, 0, 1] + a[:, 1, 0]) / s,
                                (a[:, 0, 2] + a[:, 2, 0]) / s), axis=1)
        elif case == 2:
            s = 2.0 * np.sqrt(1.0 + a[:, 1, 1] - a[:, 0, 0] - a[:, 2, 2])
            q[rows] = np.stack(((a[:, 0, 2] - a[:, 2, 0]) / s, (a[:, 0, 1] + a[:, 1, 0]) / s, 0.25 * s,
                                (a[:, 1, 2] + a[:, 2, 1]) / s), axis=1)
        else:
            s = 2.0 * np.sqrt(1.0 + a[:, 2, 2] - a[:, 0, 0] - a[:, 1, 1])
            q[rows] = np.stack(((a[:, 1, 0] - a[:, 0, 1]) / s, (a[:, 0, 2] + a[:, 2, 0]) / s,
                                (a[:, 1, 2] + a[:, 2, 1]) / s, 0.25 * s), axis=1)
    q *= np.where(q[:, :1] < 0, -1.0, 1.0)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q.reshape(R.shape[:-2] + (4,))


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
