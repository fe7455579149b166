"""Scene files: statements, transforms, joints, the URDF robot statement."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from conftest import SCENES

from lgp_cli.lang.scene import JointType, ShapeType, load_scene
from lgp_cli.lang.transform import Pose, parse_transform, quat_from_axis_angle


def test_transform_tokens_compose_left_to_right():
    pose = parse_transform("T t(1 0 0) d(90 0 0 1) t(1 0 0)")
    assert np.allclose(pose.pos, (1, 1, 0)) and np.allclose(pose.quat, quat_from_axis_angle(math.pi / 2, (0, 0, 1)))
    assert np.allclose(parse_transform("t(0 0 .02) t(.0 .7 .03)").pos, (0, 0.7, 0.05))
    bare = parse_transform("1 2 3 1 0 0 0")
    assert bare == Pose((1.0, 2.0, 3.0), (1.0, 0.0, 0.0, 0.0))
    assert np.allclose(parse_transform("E(0 0 1.5707963267948966)").quat, parse_transform("d(90 0 0 1)").quat)
    assert np.allclose(parse_transform("r(1 1 0 0)").quat, quat_from_axis_angle(1.0, (1, 0, 0)))


def test_pose_inverse_and_composition():
    a = parse_transform("t(.3 -.2 1) d(30 1 2 3)")
    ident = a * a.inverse()
    assert np.allclose(ident.pos, 0, atol=1e-12) and np.isclose(abs(ident.quat[0]), 1)


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "scene.g"
    path.write_text(text)
    return path


def test_statements_shapes_joints_and_absolute_poses(tmp_path: Path):
    scene = load_scene(write(tmp_path, """
body table { type=ssBox X=<T t(0 0 .7)> size=[2 3 .04 .02] contact logical={ table } }
frame f (table) { X=<T t(1 0 1)> }
shape s (f) { type=ST_sphere size=[.1] rel=<T t(0 0 .1)> }
body ball { type=9 size=[.1 .1 .1 .05] mass=.2 }
joint hinge (table ball) { type=JT_hingeZ from=<T t(0 0 .1)> q=.5 limits=[-1 1] ctrl_H=.1 }
body b2 { }
joint (table b2) { type=transXYPhi to=<T t(0 0 .3)> }
"""))
    f = scene.frames
    assert f["table"].shape.type is ShapeType.ssBox and f["table"].shape.radius == 0.02 and f["table"].shape.contact
    assert np.allclose(f["f"].Q.pos, (1, 0, 0.3))  # X given absolutely, stored relative to the table
    assert np.allclose(scene.world_pose("s").pos, (1, 0, 1.1))
    hinge = f["ball"].joint
    assert f["ball"].parent == "table" and hinge.type is JointType.hingeZ and hinge.q == (0.5,)
    assert hinge.limits == (-1.0, 1.0) and hinge.ctrl_H == 0.1 and f["ball"].mass == 0.2
    assert f["b2"].parent == "table>b2" and f["table>b2"].joint.type is JointType.transXYPhi  # `to=` carrier
    assert np.allclose(f["b2"].Q.pos, (0, 0, 0.3))


def test_a_joint_without_room_to_move_is_rigid_at_its_value(tmp_path: Path):
    scene = load_scene(write(tmp_path, "body a { }\nbody b { }\njoint (a b) { type=transY limits=[.02 .02] }\n"))
    assert scene.frames["b"].joint.type is JointType.rigid and np.allclose(scene.frames["b"].Q.pos, (0, 0.02, 0))


def test_new_dialect_frames(tmp_path: Path):
    scene = load_scene(write(tmp_path, "base: { }\nego(base): { shape: ssBox, size: [.2 .2 .02 .01], "
                                       "joint: transXY, Q: [1 2 0], logical: { is_gripper } }\n"))
    ego = scene.frames["ego"]
    assert ego.parent == "base" and ego.joint.type is JointType.transXY and ego.logical == ("is_gripper",)
    assert np.allclose(ego.Q.pos, (1, 2, 0))


def test_unknown_attribute_close_to_a_known_one_warns(tmp_path: Path):
    scene = load_scene(write(tmp_path, "body a { type=box size=[1 1 1] colour=[1 0 0] }\n"))
    assert any("did you mean 'color'" in w for w in scene.warnings)


@pytest.fixture(scope="module")
def baxter_scene():
    return load_scene(SCENES / "robots" / "baxter.g")


def test_robot_statement_gives_urdf_links_joints_limits_and_home_posture(baxter_scene):
    frames = baxter_scene.frames
    (robot,) = baxter_scene.robots
    assert robot.name == "baxter" and "right_wrist" in robot.links and len(robot.links) == 57
    s0 = frames["right_upper_shoulder"].joint
    assert s0.name == "right_s0" and s0.type is JointType.hingeX and s0.axis == (0.0, 0.0, 1.0)
    assert s0.q == (0.08,) and s0.robot and s0.limits == pytest.approx((-1.70167993878, 1.70167993878))
    assert frames["head"].joint.type is JointType.rigid
    assert np.allclose(baxter_scene.world_pose("base").pos, (-0.4, 0, 1.0))
    arm = [f for f in frames.values() if f.joint is not None and f.joint.robot]
    assert len(arm) == 14
    collision = [f for f in frames.values() if f.shape is not None and f.shape.contact and f.parent in robot.links]
    assert collision and all(not f.shape.visual_only for f in collision)
    assert frames["baxterR"].logical == ("gripper",) and frames["baxterR"].parent == "right_gripper"


@pytest.mark.parametrize("path", sorted(SCENES.rglob("*.g")), ids=lambda p: p.name)
def test_every_shipped_scene_loads(path: Path):
    scene = load_scene(path)
    assert scene.frames and not [w for w in scene.warnings if "did you mean" in w]
