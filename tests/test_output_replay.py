"""replay.html: frame poses per slice (recorded, offset from a recorded ancestor, or forward kinematics) and
an animation of transforms only, on the robot-free toy scene (the Baxter page is checked in test_output_write)."""

from __future__ import annotations

import numpy as np
import pytest
import umsgpack

from lgp_cli.errors import LgpError
from lgp_cli.kin.fk import forward
from lgp_cli.kin.model import build_model
from lgp_cli.kin.so3 import quat_to_matrix
from lgp_cli.lang.scene import load_scene
from lgp_cli.optim.result import LevelResult, Plan, Trajectory
from lgp_cli.output.replay import HOLD, build_replay, frame_poses, render_replay
from lgp_cli.output.scene_html import build_page

T = 8


def yaw(angle: np.ndarray) -> np.ndarray:
    """(T, 4) quaternions (w, x, y, z) about z."""
    return np.stack((np.cos(angle / 2), 0 * angle, 0 * angle, np.sin(angle / 2)), axis=1)


@pytest.fixture
def toy(toy_scene):
    scene = load_scene(toy_scene)
    model = build_model(scene)
    kin = forward(model)
    start = np.hstack((kin.position("nostick")[0], kin.quaternion("nostick")[0]))
    poses = np.tile(start, (T, 1))
    poses[:, 0] += np.linspace(0, 0.5, T)  # slides 0.5 m along x
    poses[:, 3:] = yaw(np.linspace(0, 0.8, T))  # and turns by 0.8 rad
    traj = Trajectory(np.linspace(0, 1.4, T), (), np.zeros((T, 0)), {"nostick": poses}, keyframes=(3, T - 1))
    plan = Plan(str(toy_scene), "d.g", ("(grasp baxterR stick)", "(place stick table1)"), (),
                [LevelResult("path", True, "ok", 0.25, 0.0, 0.0, 3, 0.1, 1e-3)], traj)
    return scene, model, kin, plan


def test_children_of_a_recorded_frame_keep_their_offset_and_others_follow_kinematics(toy):
    scene, model, kin, plan = toy
    pos, quat = frame_poses(scene, model, plan.trajectory, ["stickTip", "redBall", "nostick"])
    rec = plan.trajectory.objects["nostick"]
    assert np.allclose(pos[:, 2], rec[:, :3]) and np.allclose(np.abs(np.sum(quat[:, 2] * rec[:, 3:], axis=1)), 1)
    offset = kin.rotation("nostick")[0].T @ (kin.position("stickTip")[0] - kin.position("nostick")[0])
    assert np.allclose(pos[:, 0], rec[:, :3] + quat_to_matrix(rec[:, 3:]) @ offset)
    assert np.allclose(pos[:, 1], kin.position("redBall")[0])  # not recorded: where the scene puts it
    assert (np.sum(quat[1:] * quat[:-1], axis=-1) >= 0).all()  # no sign flips for the interpolation


def test_the_animation_moves_transforms_only_and_geometry_is_sent_once(toy):
    scene, model, _, plan = toy
    replay = build_replay(plan, scene, model)
    commands = [umsgpack.unpackb(c) for c in replay.page.commands]
    static = [umsgpack.unpackb(c) for c in build_page(scene, model).commands]
    kinds = [c["type"] for c in commands]
    assert kinds.count("set_object") == [c["type"] for c in static].count("set_object")
    assert kinds.count("set_animation") == 1 and kinds[-1] == "set_animation"
    anim = commands[-1]
    paths = sorted(a["path"] for a in anim["animations"])
    assert paths == ["/lgp/objects/stick", "/lgp/objects/stickTip"]  # only what moves
    track = anim["animations"][0]["clip"]["tracks"][0]
    assert anim["animations"][0]["clip"]["fps"] == 1  # key times are seconds
    assert len(track["keys"]) == T + 1 and track["keys"][-1]["time"] == pytest.approx(1.4 + HOLD)
    assert replay.actions == [("(grasp baxterR stick)", pytest.approx(0.6)), ("(place stick table1)", 1.4)]
    text = render_replay(replay)
    assert "LGP_REPLAY" in text and "(place stick table1)" in text and "cost = 0.25 (path level, feasible)" in text


def test_a_plan_without_trajectory_shows_the_scene_and_the_verdict(toy):
    scene, model, _, plan = toy
    plan.trajectory = None
    plan.levels = [LevelResult("pose", False, "Infeasible", 3.0, 0.2, 0.0, 9, 0.1, 1e-3)]
    replay = build_replay(plan, scene, model)
    assert all(umsgpack.unpackb(c)["type"] != "set_animation" for c in replay.page.commands)
    assert replay.actions == [("(grasp baxterR stick)", None), ("(place stick table1)", None)]
    assert replay.verdict.startswith("infeasible at the pose level")


def test_a_joint_the_scene_does_not_have_is_reported(toy):
    scene, model, _, plan = toy
    plan.trajectory = Trajectory(plan.trajectory.times, ("right_s9",), np.zeros((T, 1)), {})
    with pytest.raises(LgpError, match="trajectory joint 'right_s9' is not a joint of the scene"):
        build_replay(plan, scene, model)
