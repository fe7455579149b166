"""Signed distances against closed forms, and their Jacobians against finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from lgp_cli.kin.distance import DistanceQuery, PairSet, bounding_box, box_gaps, distance_jacobian, signed_distance
from lgp_cli.kin.fk import forward
from lgp_cli.kin.model import KinFrame, KinJoint, KinModel
from lgp_cli.kin.shapes import CollisionShape, coal_geometry, half_height, resting_height
from lgp_cli.kin.so3 import axis_angle_matrix
from lgp_cli.lang.scene import JointType, Shape, ShapeType

I3 = np.eye(3)


def geometry(kind: ShapeType, *size: float):
    return coal_geometry(Shape(kind, tuple(size)))


def rotation(rng: np.random.Generator) -> np.ndarray:
    axis = rng.standard_normal(3)
    return axis_angle_matrix(axis / np.linalg.norm(axis), np.array(rng.uniform(-np.pi, np.pi)))


def test_sphere_sphere_distance_points_and_normal():
    query = DistanceQuery(geometry(ShapeType.sphere, 0.1), geometry(ShapeType.sphere, 0.2))
    rng = np.random.default_rng(0)
    for gap in (0.5, 0.01, 0.0, -0.05):
        direction = rng.standard_normal(3)
        direction /= np.linalg.norm(direction)
        a = rng.uniform(-1, 1, 3)
        b = a + (0.3 + gap) * direction
        hit = query(rotation(rng), a, rotation(rng), b)
        assert hit.distance == pytest.approx(gap, abs=1e-9)
        assert np.allclose(hit.normal, direction, atol=1e-9)
        assert np.allclose(hit.point_a, a + 0.1 * direction, atol=1e-9)
        assert np.allclose(hit.point_b, b - 0.2 * direction, atol=1e-9)
        assert hit.distance == pytest.approx(hit.normal @ (hit.point_b - hit.point_a), abs=1e-12)


def test_a_query_keeps_its_shapes_alive_and_its_results_apart():
    """coal's functor holds the shapes by pointer and its result's normal is a view: a query built
    from temporaries must not crash, and an earlier result must keep its own normal."""
    query = DistanceQuery(geometry(ShapeType.box, 0.1, 0.1, 0.1), geometry(ShapeType.box, 0.1, 0.1, 0.1))
    first = query.relative(I3, np.array([0.3, 0.0, 0.0]))
    hit = query(I3, np.zeros(3), I3, np.array([0.3, 0.0, 0.0]))
    second = query.relative(I3, np.array([0.0, 0.3, 0.0]))
    assert np.allclose(first[2], [1.0, 0.0, 0.0]) and np.allclose(hit.normal, [1.0, 0.0, 0.0])
    assert np.allclose(second[2], [0.0, 1.0, 0.0])
    assert first[0] == pytest.approx(0.2, abs=1e-9) and second[0] == pytest.approx(0.2, abs=1e-9)


def box_point_distance(half: np.ndarray, x: np.ndarray) -> float:
    """Signed distance of point x (box coordinates) to an axis-aligned box of half extents `half`."""
    outside = np.maximum(np.abs(x) - half, 0.0)
    if outside.any():
        return float(np.linalg.norm(outside))
    return -float(np.min(half - np.abs(x)))


@pytest.mark.parametrize("radius", [0.0, 0.02])
def test_sphere_box_and_sphere_ssbox_match_the_closed_form(radius):
    size = np.array([0.4, 0.3, 0.2])
    box = geometry(ShapeType.ssBox, *size, radius) if radius else geometry(ShapeType.box, *size)
    query = DistanceQuery(box, geometry(ShapeType.sphere, 0.05))
    rng = np.random.default_rng(1)
    for _ in range(40):
        R, p = rotation(rng), rng.uniform(-0.5, 0.5, 3)
        local = rng.uniform(-0.5, 0.5, 3)
        expected = box_point_distance(size / 2 - radius, local) - radius - 0.05
        hit = query(R, p, I3, p + R @ local)
        if expected < -radius - 0.05 + 1e-3:  # sphere centre deep inside: skip the ambiguous region
            continue
        assert hit.distance == pytest.approx(expected, abs=1e-8)


def test_box_box_face_contact_and_penetration_depth():
    lower, upper = geometry(ShapeType.box, 1.0, 1.0, 0.2), geometry(ShapeType.box, 0.3, 0.2, 0.1)
    query = DistanceQuery(lower, upper)
    for gap in (0.2, 0.001, 0.0, -0.01, -0.04):
        centre = np.array([0.1, -0.2, 0.1 + 0.05 + gap])
        hit = query(I3, np.zeros(3), I3, centre)
        assert hit.distance == pytest.approx(gap, abs=1e-8)
        assert np.allclose(hit.normal, (0, 0, 1), atol=1e-4)  # at exact contact GJK's normal is approximate
        assert hit.point_a[2] == pytest.approx(0.1, abs=1e-8) and hit.point_b[2] == pytest.approx(0.1 + gap, abs=1e-8)


def test_ssbox_ssbox_contact_includes_both_radii():
    a, b = geometry(ShapeType.ssBox, 2.0, 3.0, 0.04, 0.02), geometry(ShapeType.ssBox, 0.06, 0.06, 0.06, 0.02)
    hit = DistanceQuery(a, b)(I3, np.array([0.8, 0, 0.7]), I3, np.array([0.8, 0.7, 0.75 + 0.003]))
    assert hit.distance == pytest.approx(0.003, abs=1e-8)  # the ball resting on the table, lifted 3 mm


def test_capsule_and_cylinder_against_a_sphere():
    sphere = geometry(ShapeType.sphere, 0.05)
    capsule = DistanceQuery(geometry(ShapeType.capsule, 0.4, 0.1), sphere)
    cylinder = DistanceQuery(geometry(ShapeType.cylinder, 0.4, 0.1), sphere)
    above = np.array([0.0, 0.0, 0.2 + 0.3])  # on the axis, beyond the end
    side = np.array([0.3, 0.0, 0.1])  # beside the body
    assert capsule(I3, np.zeros(3), I3, above).distance == pytest.approx(0.3 - 0.1 - 0.05, abs=1e-8)
    assert cylinder(I3, np.zeros(3), I3, above).distance == pytest.approx(0.3 - 0.05, abs=1e-8)
    assert capsule(I3, np.zeros(3), I3, side).distance == pytest.approx(0.3 - 0.1 - 0.05, abs=1e-8)
    assert cylinder(I3, np.zeros(3), I3, side).distance == pytest.approx(0.3 - 0.1 - 0.05, abs=1e-8)


def test_resting_heights_follow_the_shapes_z_extents():
    table, ball = Shape(ShapeType.ssBox, (2.0, 3.0, 0.04, 0.02)), Shape(ShapeType.ssBox, (0.06, 0.06, 0.06, 0.02))
    assert resting_height(table, ball) == pytest.approx(0.05)
    assert half_height(Shape(ShapeType.capsule, (0.4, 0.1))) == pytest.approx(0.3)
    assert half_height(Shape(ShapeType.sphere, (0.1,))) == pytest.approx(0.1)


def two_bodies(shape_a: Shape, shape_b: Shape) -> tuple[KinModel, CollisionShape, CollisionShape]:
    """A free body on a hinge arm and a free body: distance Jacobians through several joint types."""
    frames = [
        KinFrame("arm", None, joint=KinJoint(JointType.hingeZ, "arm")),
        KinFrame("slide", "arm", joint=KinJoint(JointType.transX, "slide")),
        KinFrame("a", "slide", joint=KinJoint(JointType.free, "a")),
        KinFrame("b", None, joint=KinJoint(JointType.free, "b")),
    ]
    model = KinModel(frames)
    A = CollisionShape("a", model.index["a"], shape_a, coal_geometry(shape_a))
    B = CollisionShape("b", model.index["b"], shape_b, coal_geometry(shape_b))
    return model, A, B


@pytest.mark.parametrize("pair", [
    (Shape(ShapeType.sphere, (0.1,)), Shape(ShapeType.sphere, (0.05,))),
    (Shape(ShapeType.ssBox, (0.3, 0.2, 0.1, 0.02)), Shape(ShapeType.sphere, (0.05,))),
    (Shape(ShapeType.ssBox, (0.3, 0.2, 0.1, 0.02)), Shape(ShapeType.ssBox, (0.1, 0.2, 0.15, 0.03))),
    (Shape(ShapeType.capsule, (0.3, 0.05)), Shape(ShapeType.ssBox, (0.1, 0.2, 0.15, 0.03))),
], ids=["sphere-sphere", "ssbox-sphere", "ssbox-ssbox", "capsule-ssbox"])
@pytest.mark.parametrize("gap", [0.07, -0.02], ids=["apart", "penetrating"])
def test_distance_jacobian_agrees_with_finite_differences(pair, gap):
    model, A, B = two_bodies(*pair)
    rng = np.random.default_rng(int(gap * 100) + 7)
    q = model.q0.copy()
    q[model.block("arm").slice] = 0.4
    q[model.block("slide").slice] = 0.5
    quat_a, quat_b = rng.standard_normal(4), rng.standard_normal(4)
    q[model.block("a").slice] = (0.1, 0.0, 0.0, *(quat_a / np.linalg.norm(quat_a)))
    kin = forward(model, q)
    pa = kin.position("a")[0]
    q[model.block("b").slice] = (*(pa + (0.0, 0.0, 0.0)), *(quat_b / np.linalg.norm(quat_b)))
    # move b along a random direction until the requested gap
    direction = np.array([0.3, 0.5, 0.81]) / np.linalg.norm([0.3, 0.5, 0.81])
    lo, hi = 0.0, 2.0
    for _ in range(60):
        mid = (lo + hi) / 2
        q[model.block("b").start:model.block("b").start + 3] = pa + mid * direction
        d = signed_distance(A, B, forward(model, q)).distance
        lo, hi = (mid, hi) if d < gap else (lo, mid)
    kin = forward(model, q)
    hit = signed_distance(A, B, kin)
    assert hit.distance == pytest.approx(gap, abs=1e-6)
    J = distance_jacobian(kin, A, B, hit)
    h = 1e-5
    for j in range(model.n_vars):
        dq = np.zeros(model.n_vars)
        dq[j] = h
        fd = (signed_distance(A, B, forward(model, q + dq)).distance
              - signed_distance(A, B, forward(model, q - dq)).distance) / (2 * h)
        assert J[j] == pytest.approx(fd, abs=1e-5), model.var_names[j]


def test_pair_sets_batch_over_slices_and_pairs():
    model, A, B = two_bodies(Shape(ShapeType.sphere, (0.1,)), Shape(ShapeType.box, (0.2, 0.2, 0.2)))
    rng = np.random.default_rng(3)
    q = np.tile(model.q0, (4, 1))
    q[:, model.block("b").start:model.block("b").start + 3] = rng.uniform(0.5, 1.0, (4, 3))
    kin = forward(model, q)
    pairs = PairSet([(A, B), (B, A)])
    result = pairs.distances(kin)
    J = pairs.jacobian(kin, result)
    assert result.distance.shape == (4, 2) and J.shape == (4, 2, model.n_vars)
    assert np.allclose(result.distance[:, 0], result.distance[:, 1])
    for s in range(4):
        hit = signed_distance(A, B, kin, s)
        assert result.distance[s, 0] == pytest.approx(hit.distance)
        assert np.allclose(J[s, 0], distance_jacobian(kin, A, B, hit, s))
        assert np.allclose(J[s, 0], J[s, 1])


def test_bounding_box_gaps_bound_every_distance_from_below_and_are_tight_along_a_face():
    """Collision pairs are pruned where the boxes' gap exceeds 15 cm, before coal is asked: the gap must
    never exceed the true distance (rounded boxes, capsules, cylinders, spheres, at random poses), and a
    hand above a wide table must be seen as far as it is, which bounding spheres are not."""
    shapes = [geometry(ShapeType.box, 1.0, 0.6, 0.05), geometry(ShapeType.ssBox, 0.3, 0.1, 0.06, 0.02),
              geometry(ShapeType.sphere, 0.05), geometry(ShapeType.capsule, 0.4, 0.03),
              geometry(ShapeType.cylinder, 0.2, 0.05)]
    rng = np.random.default_rng(8)
    for a in shapes:
        for b in shapes:
            query, box_a, box_b = DistanceQuery(a, b), bounding_box(a), bounding_box(b)
            for _ in range(50):
                Ra, Rb, pa, pb = rotation(rng), rotation(rng), rng.uniform(-0.6, 0.6, 3), rng.uniform(-0.6, 0.6, 3)
                bound = box_gaps(Ra[None], pa[None], box_a[None], Rb[None], pb[None], box_b[None])[0]
                assert bound <= query(Ra, pa, Rb, pb).distance + 1e-9
    table, hand = geometry(ShapeType.box, 2.0, 2.0, 0.04), geometry(ShapeType.sphere, 0.03)
    above = box_gaps(I3[None], np.zeros((1, 3)), bounding_box(table)[None], I3[None], np.array([[0.9, 0.9, 0.15]]),
                     bounding_box(hand)[None])[0]
    assert above == pytest.approx(0.15 - 0.02 - 0.03, abs=1e-12)
