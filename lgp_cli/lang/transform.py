"""Rigid transforms as scene files write them: `<T t(x y z) d(deg ax ay az) q(w x y z) ...>`.

Tokens compose left to right, each relative to the frame produced so far (right multiplication),
exactly as RAI reads them. Quaternions are (w, x, y, z), unit norm.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


def quat_mul(a: Quat, b: Quat) -> Quat:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def quat_rotate(q: Quat, v: Vec3) -> Vec3:
    w, x, y, z = q
    vx, vy, vz = v
    # v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z)
    cx, cy, cz = y * vz - z * vy, z * vx - x * vz, x * vy - y * vx
    ddx, ddy, ddz = y * cz - z * cy, z * cx - x * cz, x * cy - y * cx
    return (vx + 2 * (w * cx + ddx), vy + 2 * (w * cy + ddy), vz + 2 * (w * cz + ddz))


def quat_from_axis_angle(angle: float, axis: Vec3) -> Quat:
    n = math.sqrt(sum(a * a for a in axis))
    if n == 0.0:
        raise ValueError("rotation axis is zero")
    s = math.sin(angle / 2) / n
    return (math.cos(angle / 2), axis[0] * s, axis[1] * s, axis[2] * s)


def quat_normalized(q: Quat) -> Quat:
    n = math.sqrt(sum(c * c for c in q))
    if n == 0.0:
        raise ValueError("quaternion is zero")
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


def quat_from_rpy(roll: float, pitch: float, yaw: float) -> Quat:
    """Extrinsic x-y-z (URDF and RAI `E(...)`): R = Rz(yaw) Ry(pitch) Rx(roll)."""
    qx = quat_from_axis_angle(roll, (1.0, 0.0, 0.0))
    qy = quat_from_axis_angle(pitch, (0.0, 1.0, 0.0))
    qz = quat_from_axis_angle(yaw, (0.0, 0.0, 1.0))
    return quat_mul(qz, quat_mul(qy, qx))


@dataclass(frozen=True)
class Pose:
    """A rigid transform: translation [m] then rotation (unit quaternion w, x, y, z)."""

    pos: Vec3 = (0.0, 0.0, 0.0)
    quat: Quat = (1.0, 0.0, 0.0, 0.0)

    def __mul__(self, other: Pose) -> Pose:
        p = quat_rotate(self.quat, other.pos)
        pos = (self.pos[0] + p[0], self.pos[1] + p[1], self.pos[2] + p[2])
        return Pose(pos, quat_normalized(quat_mul(self.quat, other.quat)))

    def inverse(self) -> Pose:
        w, x, y, z = self.quat
        qi = (w, -x, -y, -z)
        p = quat_rotate(qi, self.pos)
        return Pose((-p[0], -p[1], -p[2]), qi)

    def is_identity(self, tol: float = 1e-12) -> bool:
        return max(abs(c) for c in self.pos) < tol and abs(abs(self.quat[0]) - 1.0) < tol

    def as_tuple(self) -> tuple[float, ...]:
        return self.pos + self.quat

    def __repr__(self) -> str:
        p = " ".join(f"{c:.4g}" for c in self.pos)
        q = " ".join(f"{c:.4g}" for c in self.quat)
        return f"Pose(t({p}) q({q}))"


_TOKEN = re.compile(r"([A-Za-z]?)\s*\(([^)]*)\)|([-+0-9.eE]+)")


def parse_transform(text: str) -> Pose:
    """Parse the inside of a `<T ...>` literal; raises ValueError with a readable message."""
    body = text.strip()
    if body.startswith("T") and (len(body) == 1 or not body[1].isalnum()):
        body = body[1:]
    pose = Pose()
    bare: list[float] = []
    pos = 0
    for m in _TOKEN.finditer(body):
        if body[pos:m.start()].strip():
            raise ValueError(f"cannot read '{body[pos:m.start()].strip()}' in transform")
        pos = m.end()
        if m.group(3) is not None:
            bare.append(float(m.group(3)))
            continue
        op, args = m.group(1), m.group(2).replace(",", " ").split()
        try:
            v = [float(a) for a in args]
        except ValueError:
            raise ValueError(f"non-numeric argument in {op}({m.group(2)})") from None
        pose = pose * _token_pose(op, v)
    if body[pos:].strip():
        raise ValueError(f"cannot read '{body[pos:].strip()}' in transform")
    if bare:
        pose = pose * pose_from_numbers(bare)
    return pose


_ARITY = {"t": 3, "d": 4, "r": 4, "q": 4, "E": 3}


def _token_pose(op: str, v: list[float]) -> Pose:
    if op not in _ARITY:
        raise ValueError(f"unknown transform operation '{op}(...)'; known: t, d, r, q, E")
    if len(v) != _ARITY[op]:
        raise ValueError(f"{op}(...) takes {_ARITY[op]} numbers, got {len(v)}")
    if op == "t":
        return Pose((v[0], v[1], v[2]))
    if op == "d":
        return Pose(quat=quat_from_axis_angle(math.radians(v[0]), (v[1], v[2], v[3])))
    if op == "r":
        return Pose(quat=quat_from_axis_angle(v[0], (v[1], v[2], v[3])))
    if op == "q":
        return Pose(quat=quat_normalized((v[0], v[1], v[2], v[3])))
    return Pose(quat=quat_from_rpy(v[0], v[1], v[2]))


def pose_from_numbers(v: list[float] | tuple[float, ...]) -> Pose:
    """`[x y z]` or `[x y z qw qx qy qz]` (NEW dialect arrays, bare numbers in `<T ...>`)."""
    if len(v) == 3:
        return Pose((v[0], v[1], v[2]))
    if len(v) == 7:
        return Pose((v[0], v[1], v[2]), quat_normalized((v[3], v[4], v[5], v[6])))
    raise ValueError(f"a pose needs 3 or 7 numbers (x y z [qw qx qy qz]), got {len(v)}")


def format_transform(pose: Pose) -> str:
    """A literal that parses back to `pose` exactly (repr floats)."""
    return "<T " + " ".join(repr(c) for c in pose.as_tuple()) + ">"
