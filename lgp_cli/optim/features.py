"""Objective terms: each returns its rows' values and analytic Jacobian blocks at one x.

A term is a cost (sum of squares), an equality (= 0) or an inequality (<= 0). `evaluate` returns the
values (R,) and blocks (first row, x-columns (c,), Jacobian (r, c)); a term returns the same blocks,
with the same shapes, at every x, so the NLP's sparsity structure is computed once. Units: rows of
positions are metres, of angles radians, of velocities m/s; weights are applied as `scale`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..kin.distance import box_gaps
from .evaluation import PathKinematics

# (first row, x-columns (c,), Jacobian (r, c)), or for rows with columns of their own
# (rows (k,), x-columns (k, c), Jacobian (k, c))
Block = tuple[int | np.ndarray, np.ndarray, np.ndarray]

GRAVITY = np.array([0.0, 0.0, -9.81])  # [m/s²]


def _skew(v: np.ndarray) -> np.ndarray:
    """[v]×, so that [v]× w = v × w."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a × b for (k, 3) arrays (np.cross is slow on small arrays)."""
    return np.stack((a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]), axis=1)


def rotation_error(Ra: np.ndarray, Rb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """r = sin(θ/2)·axis of the rotation from a to b (in a's frame; zero only when they agree) and
    D (3, 3) with dr = D (ω_b − ω_a) for world angular velocities ω. From the relative quaternion
    q = (w, v) with w >= 0: dv = ½ (w I − [v]×) Raᵀ (ω_b − ω_a)."""
    from ..kin.so3 import matrix_to_quat

    w, *v = matrix_to_quat(Ra.T @ Rb).reshape(4)
    v = np.asarray(v)
    return v, 0.5 * (w * np.eye(3) - _skew(v)) @ Ra.T


def rotation_errors(Ra: np.ndarray, Rb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`rotation_error` for (k, 3, 3) batches: r (k, 3), D (k, 3, 3)."""
    from ..kin.so3 import matrix_to_quat

    q = matrix_to_quat(np.swapaxes(Ra, -1, -2) @ Rb)  # (k, 4), w >= 0
    w, v = q[:, 0], q[:, 1:]
    M = w[:, None, None] * np.eye(3)
    M[:, 0, 1] += v[:, 2]
    M[:, 0, 2] -= v[:, 1]
    M[:, 1, 0] -= v[:, 2]
    M[:, 1, 2] += v[:, 0]
    M[:, 2, 0] += v[:, 1]
    M[:, 2, 1] -= v[:, 0]  # w I − [v]×
    return v, 0.5 * M @ np.swapaxes(Ra, -1, -2)


@dataclass
class Term:
    name: str
    kind: str  # "sos" | "eq" | "ineq"
    frames: tuple[str, ...]
    slices: tuple[int, ...]  # the slice each row belongs to, for reports (len = rows)
    scale: float = 1.0

    @property
    def rows(self) -> int:
        return len(self.slices)

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        raise NotImplementedError

    def values(self, pk: PathKinematics) -> np.ndarray:
        """The rows' values alone (R,)."""
        return self.evaluate(pk)[0]

    def row_groups(self) -> list[tuple[tuple[str, ...], int, int]]:
        """(frames, first row, end row) of the rows a report names together (default: all rows)."""
        return [(self.frames, 0, self.rows)]

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.kind} {self.name} {' '.join(self.frames)}: {self.rows} rows)"


# --------------------------------------------------------------------------- robot joint costs

@dataclass(repr=False)
class ControlCost(Term):
    """Joint velocities (order 1) or accelerations (order 2) of the robot, time-integrated:
    rows sqrt(dt)·H·d^k q/dt^k, so the cost approximates ∫ |q^(k)|² dt."""

    n_robot: int = 0
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    order: int = 1
    q_start: np.ndarray = field(default_factory=lambda: np.zeros(0))
    _stencil: tuple | None = None

    def _weights(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Per slice s, the row weight (T,) and finite-difference coefficients (T, order + 1) of q at
        s − order .. s; the Jacobian's columns and values (T·n, order + 1), a column of slice 0 with
        coefficient 0 where s − order + k is the start configuration."""
        if self._stencil is None:
            n, T, order = self.n_robot, len(self.times), self.order
            t = np.concatenate((np.zeros(order), self.times))
            dt = np.diff(t)  # (order + T - 1,); prefix gaps are 0 -> treat as the first dt
            dt[dt <= 0] = dt[dt > 0][0] if np.any(dt > 0) else 1.0
            if order == 1:
                h = dt[:T]
                coef = np.column_stack((-1.0 / h, 1.0 / h))
            else:
                h1, h2 = dt[:T], dt[1:T + 1]
                h = 0.5 * (h1 + h2)
                coef = np.column_stack((1.0 / (h1 * h), -(1.0 / h2 + 1.0 / h1) / h, 1.0 / (h2 * h)))
            w = self.scale * np.sqrt(h)
            weighted = w[:, None] * coef  # (T, order + 1)
            slices = np.arange(T)[:, None] - order + np.arange(order + 1)[None]  # (T, order + 1)
            joint = np.arange(n)
            at = slices[:, None, :]  # (T, 1, order + 1)
            cols = np.where(at >= 0, at * n + joint[None, :, None], joint[None, :, None])
            values = np.where(at >= 0, weighted[:, None, :], 0.0).repeat(n, axis=1)
            self._stencil = (w, coef, cols.reshape(T * n, order + 1), values.reshape(T * n, order + 1))
        return self._stencil

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        w, coef, cols, jac = self._weights()
        q = pk.layout.robot_joints(pk.x)
        Q = np.concatenate((np.repeat(self.q_start[None], self.order, axis=0), q))  # (order + T, n)
        T = len(q)
        value = coef[:, self.order, None] * Q[self.order:]  # newest slice first, then back in time
        for k in range(self.order - 1, -1, -1):
            value = value + coef[:, k, None] * Q[k: k + T]
        return (w[:, None] * value).ravel(), [(np.arange(len(cols)), cols, jac)]


@dataclass(repr=False)
class Homing(Term):
    """Robot joints near their home posture: rows scale·(q_s − q_home)."""

    n_robot: int = 0
    home: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        q = pk.layout.robot_joints(pk.x)
        rows = np.arange(q.size)
        return (self.scale * (q - self.home)).ravel(), [(rows, rows[:, None], np.full((q.size, 1), self.scale))]


@dataclass(repr=False)
class QuatNorm(Term):
    """Free-joint quaternions of unit length: rows scale·(|q|² − 1)."""

    blocks_x: list[np.ndarray] = field(default_factory=list)

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        values = np.array([np.dot(pk.x[b], pk.x[b]) - 1.0 for b in self.blocks_x]) * self.scale
        blocks = [(i, b, (2.0 * self.scale * pk.x[b])[None]) for i, b in enumerate(self.blocks_x)]
        return values, blocks


# --------------------------------------------------------------------------- geometry at a slice

def _position_in(pk: PathKinematics, point: str, frame: str, s: int) -> tuple[np.ndarray, np.ndarray]:
    """The origin of `point` in `frame`'s coordinates at slice s, Rᵀ(p − p_frame) (3,), and its Jacobian (3, n)."""
    R, p_frame = pk.rot(frame, s), pk.pos(frame, s)
    d = pk.pos(point, s) - p_frame
    return R.T @ d, R.T @ (pk.jpos(point, s) - pk.jpos(frame, s) + _skew(d) @ pk.jang(frame, s))


@dataclass(repr=False)
class Inside(Term):
    """The origin of gripper G lies inside object B's box: ±p_i − (half_i − margin) <= 0, p = G in B."""

    half: np.ndarray = field(default_factory=lambda: np.zeros(3))
    s: int = 0

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        g, b = self.frames
        p, J = _position_in(pk, g, b, self.s)
        value = self.scale * np.concatenate((p - self.half, -p - self.half))
        return value, [(0, pk.columns(self.s), self.scale * np.vstack((J, -J)))]


@dataclass(repr=False)
class Above(Term):
    """The centre of B lies over T's top face: ±x, ±y of B in T's frame within T's half sizes."""

    half: np.ndarray = field(default_factory=lambda: np.zeros(2))
    s: int = 0

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        b, t = self.frames
        p, J = _position_in(pk, b, t, self.s)
        p, J = p[:2], J[:2]
        value = self.scale * np.concatenate((p - self.half, -p - self.half))
        return value, [(0, pk.columns(self.s), self.scale * np.vstack((J, -J)))]


@dataclass(repr=False)
class Distance(Term):
    """Signed distance of shapes A and B at each slice: d − target (eq: touch) or margin − d (ineq)."""

    query: object = None  # kin.distance.DistanceQuery
    target: float = 0.0
    as_margin: bool = False  # True: rows margin − d <= 0 with target as margin

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        """One coal query per slice; the Jacobians n·(J_b(p_b) − J_a(p_a)) batched per mode tree, using
        nᵀ[d]×J_ω = (n × d)ᵀ J_ω for witness points at offset d from their frames; one block per tree."""
        a, b = self.frames
        k = len(self.slices)
        dist, pa, pb, normal = np.empty(k), np.empty((k, 3)), np.empty((k, 3)), np.empty((k, 3))
        factor = self.scale * (-1.0 if self.as_margin else 1.0)
        blocks: list[Block] = []
        for j, where, r in pk.tree_slices(self.slices):
            Ra, Rb = pk.tree_array("rot", a, j)[r], pk.tree_array("rot", b, j)[r]
            Pa, Pb = pk.tree_array("pos", a, j)[r], pk.tree_array("pos", b, j)[r]
            for i, w in enumerate(where):
                hit = self.query(Ra[i], Pa[i], Rb[i], Pb[i])
                dist[w], pa[w], pb[w], normal[w] = hit.distance, hit.point_a, hit.point_b, hit.normal
            n = normal[where]
            J = (np.einsum("ki,kin->kn", n, pk.tree_array("jpos", b, j)[r] - pk.tree_array("jpos", a, j)[r])
                 - np.einsum("ki,kin->kn", _cross_rows(n, pb[where] - Pb), pk.tree_array("jang", b, j)[r])
                 + np.einsum("ki,kin->kn", _cross_rows(n, pa[where] - Pa), pk.tree_array("jang", a, j)[r]))
            blocks.append((where, pk.layout.index[j][r], factor * J))
        return factor * (dist - self.target), blocks


@dataclass(repr=False)
class Clearance(Distance):
    """Shapes A and B apart at keyframes, which check no collisions: a striker clear of the table its
    target rests or slides on (rows −d <= 0, `as_margin`). A blow from below the target's centre, which
    a steep flight needs, otherwise passes the keyframe levels with the striker inside the table, and
    only the path level finds it out (06: a box 7 cm deep in the table to knock the ball onto the
    bucket, 5 s per path bound). The solve leaves it out and adds it where its solution violates it
    (`optim.solve`): from the start, even where it never binds, it moved 06's plan off the basin whose
    path holds in 4 s."""


@dataclass(repr=False)
class OnSurface(Term):
    """B stays upright at resting height on T's top plane: z of B in T = h; B's z axis ⟂ T's plane."""

    height: float = 0.0

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        t, b = self.frames
        values, blocks = [], []
        for i, s in enumerate(self.slices[::3]):
            Rt, pt = pk.rot(t, s), pk.pos(t, s)
            d = pk.pos(b, s) - pt
            Jw_t = pk.jang(t, s)
            Jz = (Rt.T @ (pk.jpos(b, s) - pk.jpos(t, s) + _skew(d) @ Jw_t))[2]
            zb = pk.rot(b, s)[:, 2]
            # (Rt^T zb)_xy; d zb = ω_b × zb, d Rt^T v = Rt^T (dv − ω_t × v)
            dzb = -_skew(zb) @ pk.jang(b, s) + _skew(zb) @ Jw_t
            Jup = (Rt.T @ dzb)[:2]
            values.extend([(Rt.T @ d)[2] - self.height, *(Rt.T @ zb)[:2]])
            blocks.append((3 * i, pk.columns(s), self.scale * np.vstack((Jz[None], Jup))))
        return self.scale * np.array(values), blocks


@dataclass(repr=False)
class NoJump(Term):
    """An object does not move at the instant of a switch at slice s: its world pose in the new mode
    equals its pose in the old mode at the same robot configuration (3 position rows [m], 3 rotation
    rows sin(θ/2)·axis). With one slice per phase this is what lets a pushed object be handed over
    where the push left it."""

    s: int = 0

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        (f,) = self.frames
        s = self.s
        old, old_cols = pk.before_switch(s)
        p_old, R_old = old.position(f)[0], old.rotation(f)[0]
        dp = pk.pos(f, s) - p_old
        dr, D = rotation_error(R_old, pk.rot(f, s))
        blocks = [(0, pk.columns(s), self.scale * np.vstack((pk.jpos(f, s), D @ pk.jang(f, s))))]
        if len(old_cols):
            Jp, Jw = old.jacobian_pos(f)[0], old.jacobian_ang(f)[0]
            blocks.append((0, old_cols, -self.scale * np.vstack((Jp, D @ Jw))))
        return self.scale * np.concatenate((dp, dr)), blocks


@dataclass(repr=False)
class Flight(Term):
    """Ballistic flight of B at slices `slices[::6]`: acceleration = gravity, angular velocity constant.
    With `friction` >= 0 and `planar`, B slides instead: horizontal deceleration μ g along its velocity."""

    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    planar: bool = False
    friction: float = 0.0
    gravity: np.ndarray = field(default_factory=lambda: GRAVITY.copy())

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        (b,) = self.frames
        ts = np.asarray(self.slices[::6], dtype=int)  # (m,)
        times = np.concatenate(([0.0], self.times))  # slice −1 (the prefix) at time 0
        h1, h2 = times[ts + 1] - times[ts], times[ts + 2] - times[ts + 1]
        hm = 0.5 * (h1 + h2)
        c_prev, c_mid, c_next = 1.0 / (h1 * hm), -(1.0 / h1 + 1.0 / h2) / hm, 1.0 / (h2 * hm)
        P = {k: pk.pos(b, k) for k in range(ts[0] - 1, ts[-1] + 2)} if len(ts) else {}
        R = {k: pk.rot(b, k) for k in P}
        Pm, P0, Pp = (np.array([P[t + o] for t in ts]) for o in (-1, 0, 1))  # (m, 3)
        Rm, R0, Rp = (np.array([R[t + o] for t in ts]) for o in (-1, 0, 1))  # (m, 3, 3)
        acc = c_prev[:, None] * Pm + c_mid[:, None] * P0 + c_next[:, None] * Pp
        r2, D2 = rotation_errors(R0, Rp)
        r1, D1 = rotation_errors(Rm, R0)
        w_rate = r2 / h2[:, None] - r1 / h1[:, None]  # change of angular velocity (body frames), zero in free flight
        target = np.broadcast_to(self.gravity, acc.shape).copy()
        dtarget = np.zeros((len(ts), 3, 3))  # d target / d v(t→t+1)
        if self.planar:
            target[:] = 0.0
            v = (Pp - P0) / h2[:, None]
            speed = np.linalg.norm(v[:, :2], axis=1)
            moving = (speed > 1e-6) if self.friction > 0 else np.zeros(len(ts), dtype=bool)
            if moving.any():  # Coulomb: deceleration μ g against the motion
                u = v[moving, :2] / speed[moving, None]
                target[moving, :2] = -self.friction * 9.81 * u
                dtarget[moving, :2, :2] = -self.friction * 9.81 * (np.eye(2) - u[:, :, None] * u[:, None, :]) \
                    / speed[moving, None, None]
        values = np.hstack((acc - target, w_rate)).ravel()
        blocks = []
        eye = np.eye(3)
        for i, t in enumerate(ts):
            for k, c, dv, Dw in ((t - 1, c_prev[i], 0.0, D1[i] / h1[i]),
                                 (t, c_mid[i], -1.0 / h2[i], -D2[i] / h2[i] - D1[i] / h1[i]),
                                 (t + 1, c_next[i], 1.0 / h2[i], D2[i] / h2[i])):
                if k < 0:
                    continue
                Jp, Jw = pk.jpos(b, k), pk.jang(b, k)
                blocks.append((6 * i, pk.columns(k), self.scale * np.vstack(((c * eye - dv * dtarget[i]) @ Jp,
                                                                             Dw @ Jw))))
        return self.scale * values, blocks


@dataclass(repr=False)
class Overlap(Term):
    """Attach quality at slice s: B's origin offset from A's across the contact face,
    (I − n nᵀ)(p_B − p_A) (3 rows), n = R_A e_k the normal of the face of A's box through which the
    direction to B leaves (k the axis maximising |(R_Aᵀ(p_B − p_A))_k| / half_k). Zero when two regions
    meet face to face and centred; it grows as they slide towards edge or corner contact, where the
    overlap shrinks. n turns with A (dn = ω_A × n), so the Jacobian is exact where k does not change."""

    half: np.ndarray = field(default_factory=lambda: np.ones(3))  # A's box half-sizes [m]
    s: int = 0

    def _normal(self, pk: PathKinematics) -> tuple[np.ndarray, np.ndarray]:
        """d = p_B − p_A and the face normal n."""
        a, b = self.frames
        R = pk.rot(a, self.s)
        d = pk.pos(b, self.s) - pk.pos(a, self.s)
        return d, R[:, int(np.argmax(np.abs(R.T @ d) / self.half))]

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        a, b = self.frames
        s = self.s
        d, n = self._normal(pk)
        value = d - n * (n @ d)
        Jw = pk.jang(a, s)
        J = ((np.eye(3) - np.outer(n, n)) @ (pk.jpos(b, s) - pk.jpos(a, s))
             + (n @ d) * (_skew(n) @ Jw) + np.outer(n, np.cross(d, n)) @ Jw)
        return self.scale * value, [(0, pk.columns(s), self.scale * J)]


CORE_ROUNDING = 0.005  # [m] how far from a core box's edges the hit direction starts to turn
SHARP_ROUNDING = 1e-5  # [m] the rounding a hit's solution is sharpened to


@dataclass(repr=False)
class Impulse(Term):
    """A hit at slice s: m_A Δv_A + m_B Δv_B = 0 (3 rows) and Δv_B along the contact direction (3 rows
    u × Δv_B, rank 2), u from A's core box to B's origin (`_hit_direction`); Δv = v(s→s+1) − v(s−1→s).
    `planar`: B slides on a horizontal table after the blow J u (J >= 0), and the table takes up its
    vertical part on B. Then m_B Δv_B,xy = J u_xy and m_A Δv_A = −J u, so the rows are horizontal
    momentum (2 rows), Δv_B along u_xy (1 row, u_x Δv_By − u_y Δv_Bx) and A's vertical change with
    J = m_B u_xy · Δv_B / |u_xy|² (1 row, m_A Δv_Az |u_xy|² + m_B (u_xy · Δv_B) u_z): a blow from a
    little above or below still sets B sliding, at the price of A's vertical velocity."""

    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    masses: tuple[float, float] = (1.0, 1.0)
    s: int = 0
    core: tuple = (np.zeros(3), np.zeros(3))  # A's core box: centre, half extents in A's coordinates [m]
    planar: bool = False
    rounding: float = CORE_ROUNDING  # [m] of the core box's edges (`_hit_direction`)

    def hit(self, pk: PathKinematics) -> tuple[dict[int, float], np.ndarray, np.ndarray, np.ndarray]:
        """The shared pieces: coefficients of p(s−1), p(s), p(s+1) in Δv, Δv_B (3,), the unit
        direction u (3,) and du/dx (3, n_s) at slice s."""
        b = self.frames[1]
        s = self.s
        h1 = self.times[s] - (self.times[s - 1] if s >= 1 else 0.0)
        h2 = self.times[s + 1] - self.times[s]
        coef = {s + 1: 1.0 / h2, s: -1.0 / h2 - 1.0 / h1, s - 1: 1.0 / h1}
        dvb = sum(c * pk.pos(b, k) for k, c in coef.items())
        u, du = _hit_direction(pk, self.frames, s, self.core, self.rounding)
        return coef, dvb, u, du

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        a, b = self.frames
        coef, dvb, u, du = self.hit(pk)
        ma, mb = self.masses
        dva = sum(c * pk.pos(a, k) for k, c in coef.items())
        values, by_a, by_b, by_u = self.exchange(dva, dvb, u)
        blocks = []
        for k, c in coef.items():
            Ja, Jb = pk.jpos(a, k), pk.jpos(b, k)
            if Ja is not None:
                blocks.append((0, pk.columns(k), self.scale * c * (by_a @ Ja + by_b @ Jb)))
        blocks.append((0, pk.columns(self.s), self.scale * by_u @ du))
        return self.scale * values, blocks

    def exchange(self, dva: np.ndarray, dvb: np.ndarray, u: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The rows' values and their derivatives by Δv_A, Δv_B and u (each (rows, 3))."""
        ma, mb = self.masses
        if not self.planar:
            values = np.concatenate((ma * dva + mb * dvb, np.cross(u, dvb)))
            zero = np.zeros((3, 3))
            return (values, np.vstack((ma * np.eye(3), zero)), np.vstack((mb * np.eye(3), _skew(u))),
                    np.vstack((zero, -_skew(dvb))))
        flat = u[0] ** 2 + u[1] ** 2
        push = u[0] * dvb[0] + u[1] * dvb[1]
        values = np.array([ma * dva[0] + mb * dvb[0], ma * dva[1] + mb * dvb[1],
                           u[0] * dvb[1] - u[1] * dvb[0], ma * dva[2] * flat + mb * push * u[2]])
        by_a = np.array([[ma, 0.0, 0.0], [0.0, ma, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, ma * flat]])
        by_b = np.array([[mb, 0.0, 0.0], [0.0, mb, 0.0], [-u[1], u[0], 0.0], [mb * u[2] * u[0], mb * u[2] * u[1], 0.0]])
        by_u = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [dvb[1], -dvb[0], 0.0],
                         [2 * ma * dva[2] * u[0] + mb * dvb[0] * u[2], 2 * ma * dva[2] * u[1] + mb * dvb[1] * u[2],
                          mb * push]])
        return values, by_a, by_b, by_u


def _hit_direction(pk: PathKinematics, frames: tuple[str, ...], s: int,
                   core: tuple[np.ndarray, np.ndarray], rounding: float) -> tuple[np.ndarray, np.ndarray]:
    """u = (p_B − w)/|p_B − w| (3,) from w, about the point of A's core box (centre, half extents in
    A's coordinates) nearest to B's origin, and du/dx (3, n_s) exactly. w slides along the faces as B
    moves, so that where B lies over a face u is that face's normal and B's motion leaves it unchanged
    (a point fixed on A would turn u with every move of B across the face). The clamp to the box is
    smoothed over `rounding` [m] (clip(l) = l − relu(l − h) + relu(−l − h) with softplus for relu):
    an exact clamp turns u with a kink at the edges, where Gauss–Newton steps stall; a solution is
    then sharpened with a small rounding, so that u is the contact normal."""
    a, b = frames
    centre, half = core
    Ra, q = pk.rot(a, s), pk.pos(b, s) - pk.pos(a, s)
    local = Ra.T @ q - centre
    k = rounding
    above, below = (local - half) / k, (-local - half) / k
    clamped = local - k * np.logaddexp(0.0, above) + k * np.logaddexp(0.0, below)
    slope = 1.0 - np.exp(-np.logaddexp(0.0, -above)) - np.exp(-np.logaddexp(0.0, -below))  # 1 − σ − σ
    offset = Ra @ (clamped + centre)  # w − p_A
    r = q - offset
    length = max(float(np.linalg.norm(r)), 1e-9)
    u = r / length
    P = (Ra * slope) @ Ra.T  # dw = dp_A + ω × (w − p_A) + P (dp_B − dp_A + q × ω)
    dr = (np.eye(3) - P) @ (pk.jpos(b, s) - pk.jpos(a, s)) + (_skew(offset) - P @ _skew(q)) @ pk.jang(a, s)
    return u, (np.eye(3) - np.outer(u, u)) @ dr / length


def _keyframe_velocity(pk: PathKinematics, frame: str, s0: int, s1: int, T: float, gravity: np.ndarray,
                       at_end: bool) -> tuple[np.ndarray, np.ndarray]:
    """A frame's velocity from its keyframes s0 and s1 alone: in free flight for T seconds (T > 0) the
    parabola's, at its start (p(s1) − p(s0))/T − g T/2 or at its end (p(s1) − p(s0))/T + g T/2 [m/s];
    sliding (T = 0) its horizontal displacement, which points the same way [m]. Returns it and the
    per-coordinate factor of dp(s1) in it (that of dp(s0) is its negative)."""
    factor = np.ones(3) / T if T > 0 else np.array([1.0, 1.0, 0.0])
    v = (pk.pos(frame, s1) - pk.pos(frame, s0)) * factor
    if T > 0:
        v = v + (0.5 if at_end else -0.5) * T * gravity
    return v, factor


@dataclass(repr=False)
class HitDirection(Term):
    """Where the keyframe levels have no velocities: a resting B struck by A at slice s leaves along
    the contact direction u. For a slide (`flight_time` 0), B's horizontal displacement d = p_B(e) −
    p_B(s) to slice e (where the slide ends) points along u's horizontal part: kind "eq" is the row
    u_x d_y − u_y d_x = 0 [m] and kind "ineq" the row `lean` |d|_ε − u_xy · d <= 0 with |d|_ε =
    √(|d|² + ε²), which also keeps the blow from coming from above or below (a vertical u would meet
    the first row trivially) and asks for a displacement of about ε at least. For a flight of
    `flight_time` T from s to e, d is the launch velocity (p_B(e) − p_B(s))/T − g T/2 [m/s] that the
    parabola needs, and the rows are 3-D: u × d = 0 (3 rows) and `lean` |d|_ε − u · d <= 0, so a
    ball caught a second and a half later must have been struck from below. All rows are smooth in
    d, also where B has not moved yet (a start guess), which a unit direction d/|d| is not. Exact for
    free flight and for sliding under Coulomb friction, neither of which turns a body sideways."""

    s: int = 0
    e: int = 0
    core: tuple = (np.zeros(3), np.zeros(3))  # as in Impulse
    rounding: float = CORE_ROUNDING
    lean: float = 0.7  # least part of u along the travel direction (cos 45°)
    epsilon: float = 1e-3  # [m] or [m/s]
    flight_time: float = 0.0  # [s] from s to e when B flies; 0: B slides
    gravity: np.ndarray = field(default_factory=lambda: GRAVITY.copy())

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        b = self.frames[1]
        u, du = _hit_direction(pk, self.frames, self.s, self.core, self.rounding)
        T = self.flight_time
        keep = np.ones(3) if T > 0 else np.array([1.0, 1.0, 0.0])  # a slide: horizontal parts only
        d, factor = _keyframe_velocity(pk, b, self.s, self.e, T, self.gravity, at_end=False)
        uu = u * keep
        if self.kind == "eq":
            value, by_u, by_d = np.cross(uu, d), -_skew(d), _skew(uu)
            if T <= 0:  # only the vertical component of u_xy × d_xy is not zero
                value, by_u, by_d = value[2:], by_u[2:], by_d[2:]
        else:
            length = float(np.sqrt(d @ d + self.epsilon ** 2))
            value, by_u, by_d = np.array([self.lean * length - uu @ d]), -d[None], (self.lean * d / length - uu)[None]
        by_u, by_d = by_u * keep, by_d * factor
        blocks = [(0, pk.columns(self.s), self.scale * (by_u @ du - by_d @ pk.jpos(b, self.s)))]
        if pk.jpos(b, self.e) is not None:
            blocks.append((0, pk.columns(self.e), self.scale * (by_d @ pk.jpos(b, self.e))))
        return self.scale * value, blocks


@dataclass(repr=False)
class DropFromRest(Term):
    """Where the keyframe levels have no velocities: B, let go without a blow (a piece broken off),
    starts its flight at rest, so its next keyframe e lies a free fall of `flight_time` T below
    where it was let go at slice s: the launch velocity (p_B(e) − p_B(s))/T − g T/2 = 0 [m/s]
    (3 rows). The path level's flight then starts from a height it can fall in that time."""

    s: int = 0
    e: int = 0
    flight_time: float = 1.0  # [s]
    gravity: np.ndarray = field(default_factory=lambda: GRAVITY.copy())

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        (b,) = self.frames
        T = self.flight_time
        value = (pk.pos(b, self.e) - pk.pos(b, self.s)) / T - 0.5 * T * self.gravity
        blocks = [(0, pk.columns(self.s), -self.scale * pk.jpos(b, self.s) / T)]
        if pk.jpos(b, self.e) is not None:
            blocks.append((0, pk.columns(self.e), self.scale * pk.jpos(b, self.e) / T))
        return self.scale * value, blocks


@dataclass(repr=False)
class ImpulseSign(Term):
    """A hit pushes, never pulls: −u · Δv_B <= 0 with u and Δv_B as in `Impulse`. For a `planar`
    impulse, as the keyframe levels' `HitDirection` asks: `lean` |Δv_B,xy|_ε − u_xy · Δv_B <= 0, a
    blow that is mostly horizontal (|u_xy| >= lean), not one that presses B into its table."""

    impulse: Impulse | None = None
    lean: float = 0.7
    epsilon: float = 1e-3  # [m/s]

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        imp = self.impulse
        b = imp.frames[1]
        coef, dvb, u, du = imp.hit(pk)
        if imp.planar:
            flat = np.array([dvb[0], dvb[1], 0.0])
            length = float(np.sqrt(flat @ flat + self.epsilon ** 2))
            value = self.lean * length - u @ flat
            by_b, by_u = self.lean * flat / length - np.array([u[0], u[1], 0.0]), -flat
        else:
            value, by_b, by_u = -u @ dvb, -u, -dvb
        blocks = [(0, pk.columns(k), self.scale * c * (by_b @ pk.jpos(b, k))[None])
                  for k, c in coef.items() if pk.jpos(b, k) is not None]
        blocks.append((0, pk.columns(imp.s), self.scale * (by_u @ du)[None]))
        return self.scale * np.array([value]), blocks


@dataclass(repr=False)
class ImpulseEnergy(Term):
    """A blow adds no energy. A's point at B's centre closes in on B at w = u · (v_q − v_B⁻) before it
    (v_q: where that point of A, turning with A, was at slice s−1, (p_B(s) − p_A(s−1) − R_A(s−1) R_A(s)ᵀ
    (p_B(s) − p_A(s)))/h1; v_B⁻ = (p_B(s) − p_B(s−1))/h1), so a swung stick strikes with its tip's speed.
    Newton's law of restitution with e <= 1 bounds the impulse along u by J <= 2 w M, M = 1/(1/m_A +
    f/m_B), f = 1 (f = |u_xy|² for a `planar` blow, the table taking up B's vertical part), with A's
    momentum as `Impulse` has it. The row, in m/s as J/m_B = u · Δv_B (planar: u_xy · Δv_B / f):
    J/m_B − 2 k w <= 0 with k = M/m_B = 1/(m_B/m_A + f). With J >= 0 (`ImpulseSign`) it asks w >= 0: a
    tool that stands still or draws back strikes nothing (momentum alone lets a ball leap off a bat at
    rest)."""

    impulse: Impulse | None = None

    def blow(self, u: np.ndarray, dvb: np.ndarray) -> tuple[float, np.ndarray, np.ndarray, float, np.ndarray]:
        """J/m_B with its derivatives by u and Δv_B, and k with its derivative by u."""
        ma, mb = self.impulse.masses
        if not self.impulse.planar:
            return float(u @ dvb), dvb, u, 1.0 / (mb / ma + 1.0), np.zeros(3)
        flat_u = np.array([u[0], u[1], 0.0])
        f = float(flat_u @ flat_u)
        j = float(flat_u @ dvb) / f
        k = 1.0 / (mb / ma + f)
        return (j, np.array([dvb[0], dvb[1], 0.0]) / f - 2.0 * j / f * flat_u, flat_u / f, k,
                -2.0 * k * k * flat_u)

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        imp = self.impulse
        a, b = imp.frames
        s = imp.s
        coef, dvb, u, du = imp.hit(pk)
        h1 = imp.times[s] - (imp.times[s - 1] if s >= 1 else 0.0)
        r = pk.pos(b, s) - pk.pos(a, s)
        M = pk.rot(a, s - 1) @ pk.rot(a, s).T
        Mr = M @ r
        closing = (pk.pos(b, s - 1) - pk.pos(a, s - 1) - Mr) / h1
        w = float(u @ closing)
        j, dj_du, dj_dvb, k, dk_du = self.blow(u, dvb)
        c = 2.0 * k / h1  # the row's −d(2 k w) per unit of d(h1 closing)
        uM = u @ M
        # gradients of the row by p_A, p_B and ω_A at slices s − 1 and s (through w), and by p_B through Δv_B
        by = {s - 1: (c * u, -c * u, -c * (u @ _skew(Mr))), s: (-c * uM, c * uM, c * (uM @ _skew(r)))}
        blocks = [(0, pk.columns(s), self.scale * (dj_du - 2.0 * (w * dk_du + k * closing))[None] @ du)]
        for slice_, c_dv in coef.items():
            by_a, by_b, by_turn = by.get(slice_, (None, np.zeros(3), None))
            parts = [(by_b + c_dv * dj_dvb, pk.jpos(b, slice_))]
            if by_a is not None:
                parts += [(by_a, pk.jpos(a, slice_)), (by_turn, pk.jang(a, slice_))]
            grad = sum(g @ J for g, J in parts if J is not None)
            if not np.isscalar(grad):
                blocks.append((0, pk.columns(slice_), self.scale * grad[None]))
        return self.scale * np.array([j - 2.0 * k * w]), blocks


@dataclass(repr=False)
class StrikerApproach(Term):
    """Where the keyframe levels have no velocities but A's own are known: A strikes the resting B at
    slice s from a free flight or a slide that began at slice s0, so it must be moving towards B,
    u · v_A >= 0 (1 row, −u · v_A <= 0). In flight for T = t_s − t_s0, v_A = (p_A(s) − p_A(s0))/T + g T/2
    [m/s]; sliding, v_A points along p_A(s) − p_A(s0) (horizontal) [m]. A stick thrown from beside the
    robot moves away from it, so it cannot knock a ball back towards the robot."""

    s: int = 0
    s0: int = 0
    core: tuple = (np.zeros(3), np.zeros(3))
    rounding: float = CORE_ROUNDING
    flight_time: float = 0.0  # [s]; 0: A slides
    gravity: np.ndarray = field(default_factory=lambda: GRAVITY.copy())

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        a = self.frames[0]
        u, du = _hit_direction(pk, self.frames, self.s, self.core, self.rounding)
        v, factor = _keyframe_velocity(pk, a, self.s0, self.s, self.flight_time, self.gravity, at_end=True)
        by_v = -(u * factor)[None]  # d(−u · v)/dp_A(s)
        blocks = [(0, pk.columns(self.s), self.scale * (-v[None] @ du + by_v @ pk.jpos(a, self.s)))]
        J0 = pk.jpos(a, self.s0)
        if J0 is not None:
            blocks.append((0, pk.columns(self.s0), self.scale * (-by_v @ J0)))
        return self.scale * np.array([-float(u @ v)]), blocks


# --------------------------------------------------------------------------- collisions

@dataclass
class _Seen:
    """What coal last found for each row of one collision term in one mode tree: the distance (−inf
    before any query) at b's pose (R, p) relative to a, so that a later row whose pose moved less than
    that distance's excess over `broad` skips the query (`_pair_gaps`)."""

    distance: np.ndarray  # (k,)
    R: np.ndarray  # (k, 3, 3)
    p: np.ndarray  # (k, 3)

    @classmethod
    def empty(cls, k: int) -> _Seen:
        return cls(np.full(k, -np.inf), np.tile(np.eye(3), (k, 1, 1)), np.zeros((k, 3)))


def _pair_gaps(term, kin, r: np.ndarray, p: np.ndarray, frames: np.ndarray, ia: np.ndarray, ib: np.ndarray,
               seen: _Seen) -> tuple[np.ndarray, np.ndarray]:
    """margin − min(d, broad) (k,) of pairs p at rows r of `kin`, and its Jacobian (k, n) w.r.t. kin's
    configuration (zero where d >= broad); `frames`: the indices in kin's model of the frames that ia and
    ib point into; `seen`: coal's last results for these rows, updated.

    A row skips coal when a lower bound of its distance is beyond `broad`: its bounding spheres' gap,
    its bounding boxes' (`box_gaps`, far tighter above a wide table), or the last distance coal found
    less how far b's points can have moved relative to a since (|Δp| + 2 sin(θ/2)·ρ_b, θ the relative
    rotation's change, ρ_b the reach of b's points from its frame: 1-Lipschitz). Every such row is
    `broad`, as a queried row beyond it is: the values do not depend on which rows were skipped."""
    poses = kin.frame_poses(frames)  # (K, S_j, 3, 4)
    Ra, Rb, Pa, Pb = poses[ia, r, :, :3], poses[ib, r, :, :3], poses[ia, r, :, 3], poses[ib, r, :, 3]
    sa, sb = term.spheres[p, 0], term.spheres[p, 1]  # (k, 4)
    centres = Pb + np.einsum("kij,kj->ki", Rb, sb[:, :3]) - Pa - np.einsum("kij,kj->ki", Ra, sa[:, :3])
    dist = np.full(len(r), term.broad)
    near = np.nonzero(np.sqrt(np.einsum("ki,ki->k", centres, centres)) - sa[:, 3] - sb[:, 3] <= term.broad)[0]
    if len(near) and len(term.boxes):
        boxes = term.boxes[p[near]]
        near = near[box_gaps(Ra[near], Pa[near], boxes[:, 0], Rb[near], Pb[near], boxes[:, 1]) <= term.broad]
    if len(near):
        Rn = Ra[near]
        R_rel = np.einsum("kji,kjl->kil", Rn, Rb[near])  # b's pose in a's coordinates
        p_rel = np.einsum("kji,kj->ki", Rn, Pb[near] - Pa[near])
        turn = np.sqrt(np.maximum(3.0 - np.einsum("kij,kij->k", seen.R[near], R_rel), 0.0))  # 2 sin(θ/2)
        reach = np.linalg.norm(sb[near, :3], axis=1) + sb[near, 3]
        moved = np.linalg.norm(p_rel - seen.p[near], axis=1) + turn * reach
        ask = seen.distance[near] - moved <= term.broad
        near, R_rel, p_rel = near[ask], R_rel[ask], p_rel[ask]
    if not len(near):
        return term.margin - dist, np.zeros((len(r), kin.model.n_vars))
    queries = term.queries
    found = [queries[q].relative(R_j, p_j) for q, R_j, p_j in zip(p[near].tolist(), R_rel, p_rel)]
    d = np.array([f[0] for f in found])
    seen.distance[near], seen.R[near], seen.p[near] = d, R_rel, p_rel
    close = d < term.broad
    near, d = near[close], d[close]
    dist[near] = d
    # a's witness point and the normal, in a's coordinates, then in the world's
    local = np.array([(w, n) for (_, w, n), c in zip(found, close) if c]).reshape(-1, 2, 3)
    world = np.einsum("kij,kwj->kwi", Ra[near], local)
    pa = Pa[near] + world[:, 0]
    normal = world[:, 1]
    pb = pa + d[:, None] * normal
    both = kin.point_jacobian_along(np.concatenate((frames[ib[near]], frames[ia[near]])), np.concatenate((r[near],
                                    r[near])), np.concatenate((pb, pa)), np.concatenate((normal, normal)))
    J = np.zeros((len(r), kin.model.n_vars))
    J[near] = both[:len(near)] - both[len(near):]
    return term.margin - dist, -J  # d distance = n·(J_b(p_b) − J_a(p_a)), through the witness points


@dataclass(repr=False)
class Collisions(Term):
    """Every watched collision pair at its slices in one term, evaluated in one batch per mode tree.

    Rows (pair-major, `pair_slices[p]` for pair p): hard (kind "ineq") margin − d <= 0, or penalty
    (kind "sos") max(0, margin − d), with d coal's signed distance clamped at `broad` [m]: a row farther
    apart is `broad`, without a gradient, and skips coal when a lower bound shows it (its bounding
    spheres, centre in the frame's coordinates and radius, or boxes, or coal's last distance less how
    far the pose moved since: `_pair_gaps`). `broad` must be at least the margin, so that such rows are
    inactive (a penalty's rows are then exactly zero, as with coal's distance). Other rows: one coal
    query each, Jacobian n·(J_b(p_b) − J_a(p_a)) through the witness points."""

    pairs: list = field(default_factory=list)  # [(frame a, frame b)]
    pair_slices: list = field(default_factory=list)  # per pair, its slices
    queries: list = field(default_factory=list)  # per pair, a kin.distance.DistanceQuery
    spheres: np.ndarray = field(default_factory=lambda: np.zeros((0, 2, 4)))  # (P, 2, 4): (centre, radius) of a, b
    boxes: np.ndarray = field(default_factory=lambda: np.zeros((0, 2, 6)))  # (P, 2, 6): `bounding_box` of a, b
    margin: float = 0.002  # [m]
    broad: float = 0.05  # [m]
    _plans: dict = field(default_factory=dict)

    def row_groups(self) -> list[tuple[tuple[str, ...], int, int]]:
        ends = np.cumsum([len(s) for s in self.pair_slices])
        return [(pair, int(e - len(s)), int(e)) for pair, s, e in zip(self.pairs, self.pair_slices, ends)]

    def _plan(self, pk: PathKinematics) -> list:
        """Per tree j: (j, rows (k,), pairs (k,), rows in the tree (k,), frame indices (K,), a and b in
        them (k,), what coal found at these rows (`_Seen`))."""
        key = id(pk.layout)
        plan = self._plans.get(key)
        if plan is None:
            pair = np.repeat(np.arange(len(self.pairs)), [len(s) for s in self.pair_slices])
            s = np.asarray(self.slices, dtype=int)
            trees = pk.layout.tree_of[s] if len(s) else np.zeros(0, int)
            plan = []
            for j in np.unique(trees):
                rows = np.nonzero(trees == j)[0]
                p = pair[rows]
                used = sorted({f for q in np.unique(p) for f in self.pairs[q]})
                at = {f: i for i, f in enumerate(used)}
                ia = np.array([at[self.pairs[q][0]] for q in p])
                ib = np.array([at[self.pairs[q][1]] for q in p])
                plan.append((int(j), rows, p, s[rows] - pk.layout.trees[j].first,
                             pk.layout.trees[j].model.frame_index(used), ia, ib, _Seen.empty(len(rows))))
            self._plans = {key: plan}
        return plan

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        gap = np.empty(self.rows)  # margin − d
        blocks: list[Block] = []
        penalty = self.kind == "sos"
        for j, rows, p, r, frames, ia, ib, seen in self._plan(pk):
            g, J = _pair_gaps(self, pk.kins[j], r, p, frames, ia, ib, seen)
            gap[rows] = g
            weight = np.where(g > 0, self.scale, 0.0) if penalty else np.full(len(g), self.scale)
            blocks.append((rows, pk.layout.index[j][r], weight[:, None] * J))
        return self.scale * (np.maximum(gap, 0.0) if penalty else gap), blocks

    def __repr__(self) -> str:
        return f"Collisions({self.kind}: {len(self.pairs)} pairs, {self.rows} rows, margin {self.margin:g} m)"


@dataclass(repr=False)
class MidpointCollisions(Term):
    """Collision pairs halfway between consecutive slices s and s + 1 (hard: margin − d <= 0), so that
    nothing passes through an obstacle between two slices where both are clear.

    The midpoint configuration is the average of the two slices' configurations, in slice s's tree:
    within one tree x[index[s]] and x[index[s + 1]]; across a switch at s + 1 the world just before it
    (slice s's tree with slice s + 1's robot joints, `Layout.before_switch`), which a NoJump makes
    equal to slice s + 1's world; for s = −1 the start configuration and slice 0. Robot frames are then
    exactly where joint-linear interpolation puts them; objects held in one tree move with the hand (a
    second-order difference from a lerp of their world poses, which `collisions_missed` checks).
    Jacobian: half of the midpoint's configuration Jacobian on each slice's columns (none for the
    start). `slices` holds s for each row (pair-major as in Collisions; s = −1 reported as 0)."""

    pairs: list = field(default_factory=list)  # [(frame a, frame b)]
    intervals: list = field(default_factory=list)  # per pair, its first slices s (−1 .. T − 2)
    queries: list = field(default_factory=list)  # per pair, a kin.distance.DistanceQuery
    spheres: np.ndarray = field(default_factory=lambda: np.zeros((0, 2, 4)))  # as in Collisions
    boxes: np.ndarray = field(default_factory=lambda: np.zeros((0, 2, 6)))  # as in Collisions
    margin: float = 0.002  # [m]
    broad: float = 0.05  # [m]
    _plans: dict = field(default_factory=dict)

    def row_groups(self) -> list[tuple[tuple[str, ...], int, int]]:
        ends = np.cumsum([len(s) for s in self.intervals])
        return [(pair, int(e - len(s)), int(e)) for pair, s, e in zip(self.pairs, self.intervals, ends)]

    def _plan(self, pk: PathKinematics) -> list:
        """Per tree j of slice s: (j, rows, pairs, midpoints (k,), their rows in `pk.midpoints(j)` (k,),
        frame indices, ia, ib, start columns (M, n_j), end columns (M, n_j), start weights (M,), what coal
        found at these rows (`_Seen`)) with midpoint m between start and end columns."""
        key = id(pk.layout)
        plan = self._plans.get(key)
        if plan is None:
            layout = pk.layout
            pair = np.repeat(np.arange(len(self.pairs)), [len(s) for s in self.intervals])
            first = np.array([s for ss in self.intervals for s in ss], dtype=int)
            trees = layout.tree_of[np.maximum(first, 0)] if len(first) else np.zeros(0, int)
            plan = []
            for j in np.unique(trees):
                rows = np.nonzero(trees == j)[0]
                mids = sorted(set(first[rows].tolist()))
                at_mid = {s: m for m, s in enumerate(mids)}
                ca, cb, wa = [], [], []
                for s in mids:
                    _, start, end = layout.midpoint_columns(s)
                    cb.append(end)
                    ca.append(end if start is None else start)
                    wa.append(0.0 if start is None else 1.0)
                p = pair[rows]
                used = sorted({f for q in np.unique(p) for f in self.pairs[q]})
                at = {f: i for i, f in enumerate(used)}
                ia = np.array([at[self.pairs[q][0]] for q in p])
                ib = np.array([at[self.pairs[q][1]] for q in p])
                m = np.array([at_mid[s] for s in first[rows]])
                at_row = np.array([layout.batches[j].mid_row[s] for s in first[rows]])  # in `pk.midpoints(j)`
                plan.append((int(j), rows, p, m, at_row, layout.trees[j].model.frame_index(used), ia, ib, np.array(ca),
                             np.array(cb), np.array(wa), _Seen.empty(len(rows))))
            self._plans = {key: plan}
        return plan

    def evaluate(self, pk: PathKinematics) -> tuple[np.ndarray, list[Block]]:
        gap = np.empty(self.rows)
        blocks: list[Block] = []
        for j, rows, p, m, at_row, frames, ia, ib, ca, cb, wa, seen in self._plan(pk):
            g, J = _pair_gaps(self, pk.midpoints(j), at_row, p, frames, ia, ib, seen)
            gap[rows] = g
            half = 0.5 * self.scale * J
            blocks.append((rows, np.hstack((ca[m], cb[m])), np.hstack((wa[m, None] * half, half))))
        return self.scale * gap, blocks

    def __repr__(self) -> str:
        return f"MidpointCollisions({len(self.pairs)} pairs, {self.rows} rows, margin {self.margin:g} m)"
