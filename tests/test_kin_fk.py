"""Forward kinematics of the Baxter scene: agreement with yourdfpy, and every Jacobian against finite differences."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lgp_cli.kin.fk import forward
from lgp_cli.kin.model import build_model
from lgp_cli.lang.scene import load_scene
from lgp_cli.lang.urdf import resolve_package_url

FIXTURE = Path(__file__).resolve().parent / "fixtures" / "kin_baxter.g"
URDF = "package://example-robot-data/robots/baxter_description/urdf/baxter.urdf"
ARM_JOINTS = [f"{side}_{j}" for side in ("right", "left") for j in ("s0", "s1", "e0", "e1", "w0", "w1", "w2")]


@pytest.fixture(scope="module")
def scene():
    return load_scene(FIXTURE)


@pytest.fixture(scope="module")
def model(scene):
    return build_model(scene)


def fd_jacobians(model, q: np.ndarray, h: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """Central differences of every frame's position and of its world rotation vector: (S, F, 3, n) each."""
    base = forward(model, q)
    R0T = np.swapaxes(base.rot, -1, -2)
    Jp = np.zeros(base.pos.shape + (model.n_vars,))
    Jw = np.zeros_like(Jp)
    for j in range(model.n_vars):
        dq = np.zeros(model.n_vars)
        dq[j] = h
        plus, minus = forward(model, q + dq), forward(model, q - dq)
        Jp[..., j] = (plus.pos - minus.pos) / (2 * h)
        W = (plus.rot - minus.rot) / (2 * h) @ R0T  # skew(ω)
        Jw[..., j] = np.stack((W[..., 2, 1], W[..., 0, 2], W[..., 1, 0]), axis=-1)
    return Jp, Jw


def assert_close_relative(J: np.ndarray, J_fd: np.ndarray, rtol: float = 1e-6) -> None:
    scale = max(1.0, float(np.abs(J_fd).max()))
    assert np.abs(J - J_fd).max() <= rtol * scale, np.abs(J - J_fd).max()


def test_the_baxter_arms_agree_with_yourdfpy_at_random_configurations(model):
    yourdfpy = pytest.importorskip("yourdfpy")
    urdf = yourdfpy.URDF.load(str(resolve_package_url(URDF)), load_meshes=False, build_scene_graph=True)
    base = np.eye(4)
    base[:3, 3] = (-0.4, 0.0, 1.0)  # the fixture's X of the robot
    links = ["right_upper_shoulder", "right_lower_elbow", "right_wrist", "right_hand_link", "right_gripper",
             "left_upper_forearm", "left_wrist", "left_hand_link", "left_gripper", "r_gripper_l_finger_tip"]
    rng = np.random.default_rng(7)
    for _ in range(5):
        cfg = {}
        q = model.q0.copy()
        for name in ARM_JOINTS:
            lo, hi = model.limits[model.block(name).start]
            cfg[name] = q[model.block(name).start] = rng.uniform(lo, hi)
        urdf.update_cfg(cfg)
        kin = forward(model, q)
        for link in links:
            T = base @ urdf.get_transform(link, "base")
            assert np.abs(kin.position(link)[0] - T[:3, 3]).max() < 1e-9
            assert np.abs(kin.rotation(link)[0] - T[:3, :3]).max() < 1e-9


def test_a_gripper_frame_rides_on_its_wrist_at_its_relative_pose(model, scene):
    from lgp_cli.kin.so3 import pose_arrays

    kin = forward(model)
    p, R = pose_arrays(scene.frames["baxterR"].Q)
    wrist_R, wrist_p = kin.rotation("right_wrist")[0], kin.position("right_wrist")[0]
    assert np.allclose(kin.position("baxterR")[0], wrist_p + wrist_R @ p)
    assert np.allclose(kin.rotation("baxterR")[0], wrist_R @ R)


def test_batched_slices_equal_one_slice_at_a_time(model):
    rng = np.random.default_rng(1)
    q = model.q0 + 0.3 * rng.standard_normal((6, model.n_vars))
    batch = forward(model, q)
    for s in range(6):
        single = forward(model, q[s])
        assert np.allclose(batch.pos[s], single.pos[0]) and np.allclose(batch.rot[s], single.rot[0])


def test_every_frame_jacobian_of_baxter_agrees_with_finite_differences(model):
    rng = np.random.default_rng(2)
    q = model.q0 + 0.4 * rng.standard_normal((3, model.n_vars))
    kin = forward(model, q)
    every = list(range(len(model.frames)))
    Jp_fd, Jw_fd = fd_jacobians(model, q)
    assert_close_relative(kin.jacobian_pos(every), Jp_fd)
    assert_close_relative(kin.jacobian_ang(every), Jw_fd)


def test_point_link_quaternion_and_relative_jacobians_agree_with_finite_differences(model):
    rng = np.random.default_rng(3)
    q = model.q0 + 0.4 * rng.standard_normal((2, model.n_vars))
    kin = forward(model, q)
    h = 1e-6
    offset = np.array([0.03, -0.02, 0.05])

    def features(k):
        p = k.position("right_hand_link") + np.einsum("sij,j->si", k.rotation("right_hand_link"), offset)
        rel_p, _ = k.relative_position("left_wrist", "baxterR")
        rel_R, _ = k.relative_rotation("left_wrist", "baxterR")
        return p, k.quaternion("baxterR"), rel_p, rel_R

    Jpoint = kin.point_jacobian("right_hand_link", features(kin)[0])
    Jquat = kin.quaternion_jacobian("baxterR")
    Jrel = kin.relative_position("left_wrist", "baxterR")[1]
    rel_R0, Jrel_w = kin.relative_rotation("left_wrist", "baxterR")
    for j in range(model.n_vars):
        dq = np.zeros(model.n_vars)
        dq[j] = h
        fp, fm = features(forward(model, q + dq)), features(forward(model, q - dq))
        assert np.allclose(Jpoint[..., j], (fp[0] - fm[0]) / (2 * h), atol=1e-7)
        assert np.allclose(Jquat[..., j], (fp[1] - fm[1]) / (2 * h), atol=1e-7)
        assert np.allclose(Jrel[..., j], (fp[2] - fm[2]) / (2 * h), atol=1e-7)
        W = (fp[3] - fm[3]) / (2 * h) @ np.swapaxes(rel_R0, -1, -2)  # skew of the relative rate, in a's frame
        assert np.allclose(Jrel_w[..., j], np.stack((W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]), -1), atol=1e-7)


def test_a_point_jacobian_along_a_direction_is_one_row_of_the_dense_point_jacobian(model):
    """Collision rows take d (u·x)/dq for single (frame, slice, point) triples: the same numbers as
    the dense point Jacobians, contracted with u, for frames on either arm and on the world."""
    rng = np.random.default_rng(6)
    kin = forward(model, model.q0 + 0.4 * rng.standard_normal((3, model.n_vars)))
    names = ["right_hand_link", "left_wrist", "baxterR", model.frames[0].name]
    idx = model.frame_index(names * 2)
    slices = rng.integers(0, 3, len(idx))
    points, directions = rng.standard_normal((len(idx), 3)), rng.standard_normal((len(idx), 3))
    rows = kin.point_jacobian_along(idx, slices, points, directions)
    for i, (f, s) in enumerate(zip(idx, slices, strict=True)):
        dense = kin.point_jacobian(int(f), np.broadcast_to(points[i], (3, 3)))[s]  # (3, n)
        assert np.allclose(rows[i], directions[i] @ dense, atol=1e-12)
    assert np.any(rows)


def test_link_jacobian_lists_every_nonzero_column_of_every_link(model):
    rng = np.random.default_rng(4)
    q = model.q0 + 0.3 * rng.standard_normal((2, model.n_vars))
    kin = forward(model, q)
    links = model.link_frames
    dense = np.concatenate((kin.jacobian_pos(links), kin.jacobian_ang(links)), axis=2)  # (S, L, 6, n)
    for c, (k, var) in enumerate(zip(model.pair_link, model.pair_var, strict=True)):
        assert np.allclose(kin.link_jacobian[c], dense[:, k, :, var])
    assert np.count_nonzero(np.abs(dense).sum(axis=(0, 2)) > 0) <= len(model.pair_link)


def test_frames_are_named_in_errors_with_suggestions(model):
    from lgp_cli.kin.errors import KinError

    with pytest.raises(KinError, match="did you mean right_wrist"):
        model.frame_index("right_wirst")
    with pytest.raises(KinError, match="known: .*right_s0"):
        model.block("nojoint")
    with pytest.raises(KinError, match="takes 1 numbers"):
        model.configuration({"right_s0": [1.0, 2.0]})
