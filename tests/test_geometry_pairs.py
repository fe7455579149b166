"""Collision shapes of a scene and the pair list with the exclusions a user expects."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lgp_cli.kin.distance import signed_distance
from lgp_cli.kin.errors import KinError
from lgp_cli.kin.fk import forward
from lgp_cli.kin.switch import apply_switch, free_flight, free_relative
from lgp_cli.kin.world import World
from lgp_cli.lang.scene import load_scene

FIXTURE = Path(__file__).resolve().parent / "fixtures" / "kin_baxter.g"


@pytest.fixture(scope="module")
def world():
    return World(load_scene(FIXTURE))


def names(pairs) -> set[frozenset[str]]:
    return {frozenset((a.frame, b.frame)) for a, b in pairs}


def test_every_contact_shape_becomes_collision_geometry(world):
    import coal

    contact = {f.name for f in world.scene.frames.values() if f.shape is not None and f.shape.contact}
    assert {s.frame for s in world.shapes} == contact
    assert isinstance(world.shape("torso_collision0").geometry, coal.ConvexBase)  # a URDF mesh, as its hull
    assert world.shape("redBall").geometry.getSweptSphereRadius() == pytest.approx(0.02)
    with pytest.raises(KinError, match="no contact shape"):
        world.shape("baxterR")


def test_no_pair_lies_on_one_rigid_body(world):
    model = world.model
    for a, b in world.pairs:
        assert model.link_of[a.index] != model.link_of[b.index]
    pairs = names(world.pairs)
    assert frozenset(("stick", "stickTip")) not in pairs  # one hook
    assert frozenset(("table1", "redBall")) not in pairs  # both fixed in the scene as loaded


def test_adjacent_robot_links_and_touching_robot_shapes_are_excluded(world):
    pairs = names(world.pairs)
    assert frozenset(("right_upper_shoulder_collision0", "right_lower_shoulder_collision0")) not in pairs
    assert frozenset(("torso_collision0", "right_upper_shoulder_collision0")) not in pairs
    assert ("torso_collision0", "right_lower_shoulder_collision0") in world.excluded  # overlap at home
    assert frozenset(("right_upper_shoulder_collision0", "right_wrist_collision0")) in pairs
    assert frozenset(("right_wrist_collision0", "left_wrist_collision0")) in pairs


def test_objects_are_tested_against_the_moving_robot_and_once_free_against_everything(world):
    pairs = names(world.pairs)
    assert frozenset(("redBall", "r_gripper_l_finger_tip_collision0")) in pairs
    assert frozenset(("redBall", "torso_collision0")) not in pairs  # both static until a switch
    flying = names(world.pairs_for(apply_switch(world.model, free_flight("redBall"))))
    assert {frozenset(("redBall", "torso_collision0")), frozenset(("redBall", "box1"))} <= flying


def test_a_switched_object_gets_pairs_with_its_old_body(world):
    flying = apply_switch(world.model, free_flight("redBall"))
    assert frozenset(("table1", "redBall")) in names(world.pairs_for(flying))
    held = apply_switch(world.model, free_relative("stick", "baxterR"))
    assert frozenset(("table1", "stickTip")) in names(world.pairs_for(held))
    assert frozenset(("stick", "stickTip")) not in names(world.pairs_for(held))


def test_the_ball_rests_on_the_table_at_zero_distance(world):
    hit = signed_distance(world.shape("table1"), world.shape("redBall"), forward(world.model))
    assert hit.distance == pytest.approx(0.0, abs=1e-8)
    assert np.allclose(hit.normal, (0, 0, 1), atol=1e-4)


def test_home_distances_of_all_pairs_are_finite_and_mostly_positive(world):
    result = world.pair_set().distances(world.home)
    assert np.isfinite(result.distance).all()
    assert (result.distance > -1e-9).mean() > 0.95
