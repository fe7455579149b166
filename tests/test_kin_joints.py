"""Every joint type: motions, Jacobians against finite differences, mimic joints, and joint values from poses."""

from __future__ import annotations

import numpy as np
import pytest

from lgp_cli.kin.fk import forward
from lgp_cli.kin.joints import MOTIONS, default_q
from lgp_cli.kin.model import KinFrame, KinJoint, KinModel
from lgp_cli.kin.switch import joint_value
from lgp_cli.lang.scene import JointType
from lgp_cli.lang.transform import Pose, quat_from_rpy

MOVING = [t for t in JointType if t.dofs > 0]


def offset(i: int) -> Pose:
    """A different non-trivial fixed transform between consecutive joints."""
    return Pose((0.1 * np.cos(i), 0.05 + 0.02 * i, 0.1 * np.sin(i)), quat_from_rpy(0.3 * i, -0.2 * i, 0.1 + 0.25 * i))


def chain(types: list[JointType], axes: dict[int, tuple[float, float, float]] | None = None) -> KinModel:
    """world -> j0 -> j1 -> ... -> tip, plus a rigid joint and a joint-less frame at the end."""
    frames, parent = [], None
    for i, t in enumerate(types):
        axis = (axes or {}).get(i)
        frames.append(KinFrame(f"j{i}", parent, offset(i), KinJoint(t, f"joint{i}", axis=axis)))
        parent = f"j{i}"
    frames.append(KinFrame("fixed", parent, offset(len(types)), KinJoint(JointType.rigid, "fixed")))
    frames.append(KinFrame("tip", "fixed", offset(len(types) + 1)))
    return KinModel(frames)


def random_q(model: KinModel, slices: int, rng: np.random.Generator) -> np.ndarray:
    q = np.tile(model.q0, (slices, 1)) + 0.5 * rng.standard_normal((slices, model.n_vars))
    return q


def fd_check(model: KinModel, q: np.ndarray, h: float = 1e-6, rtol: float = 1e-6) -> None:
    kin = forward(model, q)
    every = list(range(len(model.frames)))
    Jp, Jw = kin.jacobian_pos(every), kin.jacobian_ang(every)
    R0T = np.swapaxes(kin.rot, -1, -2)
    for j in range(model.n_vars):
        dq = np.zeros(model.n_vars)
        dq[j] = h
        plus, minus = forward(model, q + dq), forward(model, q - dq)
        dp = (plus.pos - minus.pos) / (2 * h)
        W = (plus.rot - minus.rot) / (2 * h) @ R0T
        dw = np.stack((W[..., 2, 1], W[..., 0, 2], W[..., 1, 0]), axis=-1)
        scale = max(1.0, float(np.abs(dp).max()), float(np.abs(dw).max()))
        assert np.abs(Jp[..., j] - dp).max() <= rtol * scale, (model.var_names[j], np.abs(Jp[..., j] - dp).max())
        assert np.abs(Jw[..., j] - dw).max() <= rtol * scale, (model.var_names[j], np.abs(Jw[..., j] - dw).max())


@pytest.mark.parametrize("jtype", MOVING, ids=lambda t: t.name)
def test_each_joint_type_jacobian_agrees_with_finite_differences(jtype):
    axes = {1: (0.3, -0.5, 0.8)} if jtype.dofs == 1 else None
    model = chain([JointType.hingeY, jtype, JointType.hingeX], axes)
    fd_check(model, random_q(model, 3, np.random.default_rng(jtype.value)))


def test_a_chain_of_every_joint_type_agrees_with_finite_differences():
    model = chain(MOVING, {0: (1.0, 1.0, 0.0), 4: (0.0, -0.6, 0.8)})
    assert model.n_vars == sum(t.dofs for t in MOVING)
    fd_check(model, random_q(model, 4, np.random.default_rng(11)))


def test_every_joint_type_has_a_motion_and_unit_quaternions_by_default():
    assert set(MOVING) == set(MOTIONS)
    assert default_q(JointType.free) == (0, 0, 0, 1, 0, 0, 0)
    assert default_q(JointType.XBall) == (0, 1, 0, 0, 0)
    assert default_q(JointType.transXYPhi) == (0, 0, 0)


def test_the_zero_configuration_of_each_joint_is_the_identity():
    for jtype in MOVING:
        lm = MOTIONS[jtype](np.array(default_q(jtype), dtype=float)[None, None], np.array([[0.0, 0.0, 1.0]]))
        assert np.allclose(lm.R, np.eye(3)) and np.allclose(lm.t, 0.0), jtype


def test_quaternion_joints_normalize_and_ignore_the_radial_direction():
    model = chain([JointType.free])
    q = np.array([[0.1, 0.2, 0.3, 2.0, 0.4, -0.2, 0.6]])
    kin = forward(model, q)
    unit = q.copy()
    unit[0, 3:] /= np.linalg.norm(unit[0, 3:])
    assert np.allclose(kin.rot, forward(model, unit).rot)
    radial = np.zeros(7)
    radial[3:] = q[0, 3:]
    assert np.allclose(kin.jacobian_ang("tip")[0] @ radial, 0.0)


def test_mimic_joints_follow_their_target_with_multiplier_and_offset():
    frames = [
        KinFrame("base", None, offset(0), KinJoint(JointType.hingeZ, "drive")),
        KinFrame("left", "base", offset(1), KinJoint(JointType.transY, "left")),
        KinFrame("right", "base", offset(2), KinJoint(JointType.transY, "right", mimic="left", multiplier=-1.0)),
        # a mimic on the same chain as its target: both columns land on one variable and add up
        KinFrame("again", "left", offset(3), KinJoint(JointType.transY, "again", mimic="left", multiplier=0.5,
                                                          offset=0.01)),
        KinFrame("tip", "again", offset(4)),
    ]
    model = KinModel(frames)
    assert model.var_names == ("drive", "left") and not model.pairs_unique
    q = np.array([[0.3, 0.02]])
    kin = forward(model, q)
    manual = KinModel([frames[0], frames[1], KinFrame("right", "base", offset(2), KinJoint(JointType.transY, "r"))])
    qm = np.array([[0.3, 0.02, -0.02]])
    assert np.allclose(kin.position("right"), forward(manual, qm).position("right"))
    fd_check(model, np.array([[0.3, 0.02], [-0.5, 0.01]]))


@pytest.mark.parametrize("jtype", MOVING, ids=lambda t: t.name)
def test_joint_value_inverts_the_motion(jtype):
    rng = np.random.default_rng(jtype.value + 100)
    q = np.array(default_q(jtype)) + 0.4 * rng.standard_normal(jtype.dofs)
    axis = np.array([0.0, 0.6, 0.8])
    lm = MOTIONS[jtype](q[None, None], axis[None])
    back = np.array(joint_value(jtype, tuple(axis), lm.t[0, 0], lm.R[0, 0]))
    again = MOTIONS[jtype](back[None, None], axis[None])
    assert np.allclose(again.R, lm.R) and np.allclose(again.t, lm.t)


def test_rotation_matrices_and_quaternions_convert_both_ways_in_every_branch():
    """Shepperd's method picks the largest of w, x, y, z to divide by: half turns about each axis take
    the other branches. One matrix (plain floats) and a batch give the same quaternion, w >= 0."""
    from lgp_cli.kin.so3 import matrix_to_quat, quat_to_matrix

    rng = np.random.default_rng(12)
    q = rng.standard_normal((200, 4))
    q[:4] = [[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, 0.0]]
    q[4:8] = q[:4] + 0.01 * rng.standard_normal((4, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q *= np.where(q[:, :1] < 0, -1.0, 1.0)
    R = quat_to_matrix(q)
    assert np.allclose(R @ np.swapaxes(R, 1, 2), np.eye(3), atol=1e-12)
    batch = matrix_to_quat(R)
    one = np.array([matrix_to_quat(r) for r in R])
    assert np.allclose(batch, one, atol=1e-12) and np.all(batch[:, 0] >= 0)
    assert np.allclose(quat_to_matrix(batch), R, atol=1e-12)
    assert np.allclose(batch[8:], q[8:], atol=1e-12)  # w > 0 there: the same quaternion, not only the same rotation
