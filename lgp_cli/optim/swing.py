"""A path start guess that swings: a held tool that comes to its blow from the far side is drawn back
along the blow's direction over the slices before it, so that it closes in at the speed the blow needs
(`ImpulseEnergy`).

Interpolated keyframes bring a tool to its contact along the way it travelled between them. When that
way runs against the blow (06: the box reaches past the ball to knock it back towards the other hand),
the solver does not find the wind-up on its own: the path ended 7 mm off after 16 s; from the drawn
back guess it holds after 3.4 s. A tool that arrives along the blow, however slowly (04's stick), is
left as it is: the solve swings it on its own (2.1 s; 6.8 s from a drawn back guess).
"""

from __future__ import annotations

import numpy as np

from .build import Problem
from .evaluation import PathKinematics
from .features import ImpulseEnergy

WINDUP_SLICES = 3  # slices before the blow over which the tool closes in at the needed speed
SPEED_MARGIN = 1.25  # the closing speed aimed at, over the least the blow needs
IK_STEPS = 6  # damped least-squares steps on the arm's joints that put the tool where it is drawn back to
IK_DAMPING = 0.05  # [m] of the damped least squares


def wound_up(problem: Problem, x: np.ndarray) -> np.ndarray | None:
    """x with every held tool that the start guess moves away from its blow's direction u (closing speed
    w < 0) drawn back, at the WINDUP_SLICES slices before the blow, to where it closes in along u at
    SPEED_MARGIN times the least speed the blow needs; the arm's joints follow by damped least squares,
    within their limits. None if no blow needs it."""
    layout = problem.layout
    pk = PathKinematics(layout, x)
    targets: dict[int, tuple[str, np.ndarray]] = {}  # slice -> (tool frame, where the tool should be)
    for term in (t for t in problem.terms if isinstance(t, ImpulseEnergy)):
        imp = term.impulse
        a, s = imp.frames[0], imp.s
        _, dvb, u, _ = imp.hit(pk)
        j, _, _, k, _ = term.blow(u, dvb)
        if term.evaluate(pk)[0][0] <= j:  # the tool closes in (row j − 2 k w): the solve swings it on its own
            continue
        speed = SPEED_MARGIN * j / (2.0 * k)
        for slice_ in range(max(s - WINDUP_SLICES, 0), s):
            if _robot_part(pk, a, slice_, layout.n_robot) is not None:
                targets[slice_] = (a, pk.pos(a, s) - u * speed * (imp.times[s] - imp.times[slice_]))
    if not targets:
        return None
    x = x.copy()
    for _ in range(IK_STEPS):
        pk = PathKinematics(layout, x)
        for slice_, (frame, target) in targets.items():
            J = _robot_part(pk, frame, slice_, layout.n_robot)
            step = J.T @ np.linalg.solve(J @ J.T + IK_DAMPING ** 2 * np.eye(3), target - pk.pos(frame, slice_))
            cols = layout.slice_columns(slice_)[:layout.n_robot]
            x[cols] = np.clip(x[cols] + step, layout.lb[cols], layout.ub[cols])
    return x


def _robot_part(pk: PathKinematics, frame: str, s: int, n_robot: int) -> np.ndarray | None:
    """(3, n_robot) how the frame's position moves with the robot's joints at slice s, None if it does
    not (the tool is not held there)."""
    J = pk.jpos(frame, s)
    if J is None or not np.any(J[:, :n_robot]):
        return None
    return J[:, :n_robot]
