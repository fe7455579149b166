"""Kinematic switches: re-parented objects keep their pose, carry their rigid group, and have exact Jacobians."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lgp_cli.kin.errors import KinError
from lgp_cli.kin.fk import forward
from lgp_cli.kin.model import build_model
from lgp_cli.kin.switch import Init, Switch, apply_switch, free_flight, free_relative, mode_trees, planar_on, tree_at
from lgp_cli.kin.world import World
from lgp_cli.lang.scene import JointType, load_scene
from lgp_cli.lang.transform import Pose

FIXTURE = Path(__file__).resolve().parent / "fixtures" / "kin_baxter.g"


@pytest.fixture(scope="module")
def world():
    return World(load_scene(FIXTURE))


@pytest.fixture(scope="module")
def three_objects(world):
    """The benchmark's tree: redBall held by the right gripper, the hook lying on the table, box1 flying."""
    model = apply_switch(world.model, free_relative("redBall", "baxterR"))
    model = apply_switch(model, world.place_on("stickTip", "table1"))
    return apply_switch(model, free_flight("box1"))


def test_a_switch_keeps_every_frame_where_it_was(world, three_objects):
    before, after = forward(world.model), forward(three_objects)
    assert np.allclose(before.pos, after.pos) and np.allclose(before.rot, after.rot)


def test_switched_objects_get_named_variable_blocks(world, three_objects):
    assert three_objects.n_vars == world.model.n_vars + 7 + 3 + 7
    assert three_objects.block("redBall").type == JointType.free
    assert three_objects.block("stickTip").labels == ("stickTip.x", "stickTip.y", "stickTip.phi")
    assert three_objects.var_names[: world.model.n_vars] == world.model.var_names  # robot first, unchanged


def test_grasping_a_shape_carries_its_whole_rigid_group(three_objects):
    """stickTip hangs below stick; switching stickTip re-roots the hook, so the shaft moves with the tip."""
    q = three_objects.q0.copy()
    q[three_objects.block("stickTip").slice] += (0.1, -0.05, 0.3)
    kin0, kin1 = forward(three_objects), forward(three_objects, q)
    rel0 = kin0.relative_position("stickTip", "stick")[0]
    rel1 = kin1.relative_position("stickTip", "stick")[0]
    assert np.allclose(rel0, rel1)
    assert not np.allclose(kin0.position("stick"), kin1.position("stick"))
    assert three_objects.frames[three_objects.index["stick"]].parent == "stickTip"


def test_a_held_object_moves_with_the_arm_and_a_flying_one_does_not(three_objects):
    q = three_objects.q0.copy()
    q[three_objects.block("right_s0").start] += 0.4
    kin0, kin1 = forward(three_objects), forward(three_objects, q)
    assert not np.allclose(kin0.position("redBall"), kin1.position("redBall"))
    assert np.allclose(kin0.position("box1"), kin1.position("box1"))
    assert np.allclose(kin0.relative_position("baxterR", "redBall")[0], kin1.relative_position("baxterR", "redBall")[0])


def test_placing_projects_onto_the_table_plane(world):
    model = apply_switch(world.model, world.place_on("box1", "table1"))
    kin = forward(model)
    assert kin.position("box1")[0, 2] == pytest.approx(0.7 + 0.02 + 0.05)
    tilted = apply_switch(world.model, Switch("box1", None, JointType.free))
    q = tilted.configuration({"box1": (1.0, 0.2, 1.5, 0.96, 0.2, 0.1, 0.15)})
    placed = apply_switch(tilted, planar_on("box1", "table1", 0.07), q)
    R = forward(placed).rotation("box1")[0]
    assert np.allclose(R[:, 2], (0, 0, 1))  # upright after projection
    assert np.allclose(forward(placed).position("box1")[0, :2], (1.0, 0.2))


def test_breaking_a_piece_off_cuts_only_that_piece(world):
    model = apply_switch(world.model, Switch("stickTip", None, JointType.free, whole_group=False))
    assert model.frames[model.index["stick"]].parent == "table1"
    q = model.configuration({"stickTip": (0.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0)})
    kin = forward(model, q)
    assert np.allclose(kin.position("stickTip")[0], (0, 0, 2))
    assert np.allclose(kin.position("stick")[0], forward(world.model).position("stick")[0])


def test_zero_init_and_a_fixed_pre_transform(world):
    sw = Switch("redBall", "baxterL", JointType.transXYPhi, pre=Pose((0.0, 0.0, 0.1)), init=Init.zero)
    kin = forward(apply_switch(world.model, sw))
    gripper_R, gripper_p = kin.rotation("baxterL")[0], kin.position("baxterL")[0]
    assert np.allclose(kin.position("redBall")[0], gripper_p + gripper_R @ (0, 0, 0.1))


def test_a_frame_cannot_hang_below_itself(world):
    with pytest.raises(KinError, match="moves with it"):
        apply_switch(world.model, free_relative("stick", "stickTip"))
    with pytest.raises(KinError, match="unknown frame"):
        apply_switch(world.model, free_flight("redBal"))


def test_every_jacobian_of_a_re_parented_tree_agrees_with_finite_differences(three_objects):
    model = three_objects
    rng = np.random.default_rng(5)
    q = np.tile(model.q0, (2, 1)) + 0.3 * rng.standard_normal((2, model.n_vars))
    kin = forward(model, q)
    idx = model.frame_index(["redBall", "stick", "stickTip", "box1", "baxterR", "right_wrist", "left_gripper"])
    Jp, Jw = kin.jacobian_pos(idx), kin.jacobian_ang(idx)
    h = 1e-6
    for j in range(model.n_vars):
        dq = np.zeros(model.n_vars)
        dq[j] = h
        plus, minus = forward(model, q + dq), forward(model, q - dq)
        dp = (plus.position(idx) - minus.position(idx)) / (2 * h)
        W = (plus.rotation(idx) - minus.rotation(idx)) / (2 * h) @ np.swapaxes(kin.rotation(idx), -1, -2)
        dw = np.stack((W[..., 2, 1], W[..., 0, 2], W[..., 1, 0]), axis=-1)
        assert np.abs(Jp[..., j] - dp).max() <= 1e-6 * max(1.0, np.abs(dp).max())
        assert np.abs(Jw[..., j] - dw).max() <= 1e-6 * max(1.0, np.abs(dw).max())


def test_mode_trees_give_the_tree_of_each_slice(world):
    switches = [(3, free_relative("redBall", "baxterR")), (7, free_flight("redBall")),
                (7, world.place_on("box1", "table1"))]
    trees = mode_trees(world.model, switches, n_slices=10)
    assert [(t.first, t.last) for t in trees] == [(0, 2), (3, 6), (7, 9)]
    assert tree_at(trees, 0).model is world.model
    assert tree_at(trees, 5).model.frames[tree_at(trees, 5).model.index["redBall"]].parent == "baxterR"
    last = tree_at(trees, 9).model
    assert last.frames[last.index["redBall"]].parent is None and last.block("box1").type == JointType.transXYPhi
    assert np.allclose(forward(last).position("redBall"), forward(world.model).position("redBall"))
    with pytest.raises(KinError):
        tree_at(trees, 10)


def test_the_base_model_is_unchanged_by_switching(world):
    fresh = build_model(world.scene)
    apply_switch(world.model, free_flight("redBall"))
    assert world.model.var_names == fresh.var_names
    assert world.model.frames == fresh.frames


def test_mode_trees_remember_the_trees_of_a_switch_sequence_they_built_before(world):
    """A search builds the trees of the same skeleton prefixes again and again: the second time the
    same switches give the very same models, equal to a fresh build, and a different sequence its own;
    the configuration models share cannot be written to."""
    first = [(3, free_relative("redBall", "baxterR")), (7, free_flight("redBall"))]
    trees = mode_trees(world.model, first, n_slices=10)
    again = mode_trees(world.model, first, n_slices=12)
    assert [t.model for t in again] == [t.model for t in trees] and again[-1].last == 11
    fresh = apply_switch(apply_switch(world.model, first[0][1]), first[1][1])
    assert trees[-1].model.frames == fresh.frames and np.array_equal(trees[-1].model.q0, fresh.q0)
    other = mode_trees(world.model, [first[0], (7, world.place_on("redBall", "table1"))], n_slices=10)
    assert other[1].model is trees[1].model and other[2].model is not trees[2].model
    assert other[2].model.block("redBall").type == JointType.transXYPhi
    with pytest.raises(ValueError):
        trees[-1].model.q0[0] = 1.0
