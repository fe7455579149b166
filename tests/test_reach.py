"""The arms' reach bound (`kin.reach`) and the keyframes it rules out before a solve (`optim.reach`)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import DOMAINS, SCENES

from lgp_cli.kin.fk import forward
from lgp_cli.kin.model import KinFrame, KinJoint, KinModel
from lgp_cli.kin.reach import reach_bound
from lgp_cli.kin.world import World
from lgp_cli.lang.domain import load_domain
from lgp_cli.lang.scene import JointType, load_scene
from lgp_cli.lang.transform import Pose
from lgp_cli.logic.problem import make_problem
from lgp_cli.logic.walk import follow, parse_decisions
from lgp_cli.optim.build import Settings, build_problem
from lgp_cli.optim.nlp import SolverOptions
from lgp_cli.optim.reach import out_of_reach
from lgp_cli.optim.skeleton import build_skeleton
from lgp_cli.optim.solve import optimize_skeleton


def planar_arm(second: JointType = JointType.hingeZ) -> KinModel:
    """A hinge at the origin, a 1 m link, a second joint, a 0.5 m link to the hand."""
    return KinModel([
        KinFrame("shoulder", None, joint=KinJoint(JointType.hingeZ, "shoulder")),
        KinFrame("elbow", "shoulder", Pose((1.0, 0.0, 0.0)), joint=KinJoint(second, "elbow")),
        KinFrame("hand", "elbow", Pose((0.5, 0.0, 0.0))),
    ])


def test_a_planar_arm_reaches_exactly_the_sum_of_its_links():
    model = planar_arm()
    bound = reach_bound(model, forward(model), "hand")
    assert bound.radius == pytest.approx(1.0) and bound.length == pytest.approx(0.5)
    assert bound.gap(np.array([3.0, 0.0, 0.0])) == pytest.approx(1.5)
    assert bound.gap(np.array([0.0, 1.5, 0.0])) == pytest.approx(0.0, abs=1e-12)  # stretched out
    assert bound.gap(np.array([0.5, 0.0, 0.0])) == pytest.approx(0.0, abs=1e-12)  # folded back
    assert bound.gap(np.array([0.0, 0.0, 0.0])) == pytest.approx(0.5)  # the hand stays 0.5 m from the shoulder
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, size=(500, 2))
    assert max(bound.gap(p) for p in forward(model, q).position("hand")) <= 1e-12


def test_a_chain_with_a_slider_has_no_bound():
    model = planar_arm(JointType.transX)
    assert reach_bound(model, forward(model), "hand") is None


def two_sticks(skeleton: str, level: str = "pose"):
    scene = load_scene(SCENES / "creation" / "two-sticks.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_creation.g"))
    steps = follow(problem.logic, problem.start, parse_decisions(skeleton))
    world = World(scene)
    return world, steps, build_problem(world, build_skeleton([s.geometry for s in steps]),
                                       [s.decision.rule for s in steps], level, Settings())


def test_one_short_piece_cannot_touch_the_ball_but_two_joined_are_not_ruled_out():
    world, _, short = two_sticks("(grasp baxterR shaftB) (push shaftB redBall table1) (grasp baxterL redBall)")
    (far,) = out_of_reach(world, short)  # the later grasp is of a ball the push has moved: not bounded
    assert far.feature == "out of reach (touch)" and far.frames == ("shaftB", "redBall") and far.slice == 1
    assert 0.05 < far.amount < 0.1  # the scene's comment: at least 8 cm short, less the slack's 2 cm
    world, _, joined = two_sticks("(grasp baxterL shaftA) (attach endA baseB baxterL) (push shaftB redBall table1) "
                                  "(grasp baxterR redBall)")
    assert out_of_reach(world, joined) == []
    world, _, grasp = two_sticks("(grasp baxterR redBall)")
    (far,) = out_of_reach(world, grasp)
    assert far.feature == "out of reach (inside)" and far.amount > 0.4


def test_an_out_of_reach_keyframe_level_is_decided_without_a_solve():
    world, steps, _ = two_sticks("(grasp baxterR shaftB) (push shaftB redBall table1) (grasp baxterL redBall)")
    plan = optimize_skeleton(world, "two-sticks.g", "tool_creation.g", [str(s.decision) for s in steps],
                             [s.geometry for s in steps], options=SolverOptions.as_lgp_solve(), build_up=True)
    (pose,) = plan.levels
    assert not pose.feasible and pose.iterations == 0 and "out of reach" in pose.status
    assert pose.violations[0].feature == "out of reach (touch)"


def test_a_touch_by_the_hand_itself_is_not_bounded():
    """The fingers reach beyond the gripper point, so the bound says nothing about a hand's own touch."""
    from dataclasses import replace

    world, _, grasp = two_sticks("(grasp baxterR redBall)")
    inside = next(e for e in grasp.entries if e.symbol == "inside")
    grasp.entries = [replace(inside, symbol="touch")]
    assert out_of_reach(world, grasp) == []


def problem_06(skeleton: str, level: str = "pose"):
    scene = load_scene(SCENES / "tool_use" / "problem-06.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    steps = follow(problem.logic, problem.start, parse_decisions(skeleton))
    world = World(scene)
    return world, steps, build_problem(world, build_skeleton([s.geometry for s in steps]),
                                       [s.decision.rule for s in steps], level, Settings())


def test_a_held_object_cannot_be_put_down_over_a_support_beyond_reach_but_over_one_within():
    """06's bucket lies beyond either arm's reach: the box put on it is ruled out at the place keyframe
    (where the hand still holds it), the box put back on the table is not, nor is the ball's landing
    after a throw (nothing holds it)."""
    world, _, far_place = problem_06("(grasp baxterR box) (place baxterR box bucket)")
    (far,) = out_of_reach(world, far_place)
    assert far.feature == "out of reach (above)" and far.frames == ("box", "bucket") and far.slice == 1
    assert 0.1 < far.amount < 0.3
    world, _, near_place = problem_06("(grasp baxterR box) (place baxterR box table1)")
    assert out_of_reach(world, near_place) == []
    world, _, landing = problem_06("(grasp baxterR box) (handover baxterR box baxterL) (hitSlide box blueBall table1) "
                                   "(grasp baxterR blueBall) (throw baxterR blueBall) (place3 blueBall bucket)")
    assert out_of_reach(world, landing) == []


def test_the_column_bound_holds_for_random_arm_configurations():
    """No configuration within the joint limits brings the gripper closer, across, to the column over
    the bucket than the circle-to-column bound less the arm's length says (and it is tight to 10 cm)."""
    from lgp_cli.optim.reach import _circle_to_column

    world, _, _ = problem_06("(grasp baxterR box)")
    model = world.model
    q = np.random.default_rng(0).uniform(model.limits[:, 0], model.limits[:, 1], size=(4000, model.n_vars))
    kin = forward(model, q)
    rotation, position = world.home.rotation("bucket")[0], world.home.position("bucket")[0]
    half = 0.5 * np.asarray(world.scene.frames["bucket"].shape.size[:2])
    for gripper in ("baxterL", "baxterR"):
        bound = reach_bound(model, world.home, gripper)
        lower = _circle_to_column(world, bound, "bucket") - bound.length
        local = (kin.position(gripper) - position) @ rotation
        across = np.linalg.norm(np.maximum(np.abs(local[:, :2]) - half, 0.0), axis=1)
        assert across.min() >= lower - 1e-9 and across.min() < lower + 0.1
