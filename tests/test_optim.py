"""The optimizer: assembled Jacobians against finite differences, levels solved, physics of a throw."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from conftest import DOMAINS, SCENES

from lgp_cli.kin.world import World
from lgp_cli.lang.domain import load_domain
from lgp_cli.lang.scene import load_scene
from lgp_cli.logic.problem import make_problem
from lgp_cli.logic.walk import follow, parse_decisions
from lgp_cli.optim.build import Settings, build_problem
from lgp_cli.optim.nlp import SolverOptions
from lgp_cli.optim.skeleton import build_skeleton
from lgp_cli.optim.solve import optimize_skeleton

THROW = "(grasp baxterL blueBall) (throw baxterL blueBall) (place3 blueBall bucket)"


@pytest.fixture(scope="module")
def throw_setup():
    scene = load_scene(SCENES / "tool_use" / "problem-05.g")
    problem = make_problem(scene, load_domain(DOMAINS / "tool_use.g"))
    steps = follow(problem.logic, problem.start, parse_decisions(THROW))
    return World(scene), steps


def _dense(nlp, kind: str, x: np.ndarray):
    group = nlp.groups[kind]
    values, data = nlp.evaluate(x)[kind]
    return values, sp.csr_matrix((data, (group.rows, group.cols)), shape=(group.m, nlp.n)).toarray()


@pytest.mark.parametrize("level,steps", [("sequence", 10), ("path", 3)])
def test_assembled_jacobians_match_finite_differences(throw_setup, level: str, steps: int):
    world, plan_steps = throw_setup
    entries = build_skeleton([s.geometry for s in plan_steps])
    problem = build_problem(world, entries, [s.decision.rule for s in plan_steps], level,
                            Settings(steps=steps, collisions="off"))
    nlp = problem.nlp
    x = problem.layout.x0 + 0.05 * np.random.default_rng(3).standard_normal(nlp.n)
    h = 1e-6
    for kind in ("sos", "eq", "ineq"):
        values, J = _dense(nlp, kind, x)
        if not len(values):
            continue
        fd = np.empty_like(J)
        for i in range(nlp.n):
            e = np.zeros(nlp.n)
            e[i] = h
            fd[:, i] = (_dense(nlp, kind, x + e)[0] - _dense(nlp, kind, x - e)[0]) / (2 * h)
        assert np.abs(J - fd).max() <= 1e-6 * max(1.0, np.abs(fd).max()), kind


def test_gauss_newton_hessian_is_twice_the_cost_jacobian_product(throw_setup):
    world, plan_steps = throw_setup
    entries = build_skeleton([s.geometry for s in plan_steps])
    problem = build_problem(world, entries, [s.decision.rule for s in plan_steps], "sequence",
                            Settings(collisions="off"))
    nlp = problem.nlp
    x = problem.layout.x0
    H = sp.coo_matrix((nlp.hessian(x, np.zeros(nlp.m_eq + nlp.m_ineq), 1.0), (nlp.h_rows, nlp.h_cols)),
                      shape=(nlp.n, nlp.n)).toarray()
    Jc = nlp.cost_jacobian(x).toarray()
    expected = np.tril(2 * Jc.T @ Jc) + nlp.damping * np.eye(nlp.n)
    assert np.allclose(H, expected)


def test_pose_and_sequence_levels_of_the_throw_are_feasible(throw_setup):
    world, steps = throw_setup
    plan = optimize_skeleton(world, "p05", "tool_use", [str(s.decision) for s in steps], [s.geometry for s in steps],
                             levels=("pose", "sequence"), settings=Settings(collisions="off"))
    assert [r.level for r in plan.levels] == ["pose", "sequence"]
    assert all(r.feasible and r.max_eq <= 1e-3 and r.max_ineq <= 1e-3 for r in plan.levels), plan.levels
    traj = plan.trajectory
    ball = traj.objects["blueBall"]
    gripper_keyframe = traj.keyframes[0]
    assert np.allclose(ball[gripper_keyframe, :3], ball[0, :3], atol=1e-3)  # grasped where it lay


def test_a_thrown_ball_flies_on_a_parabola_with_real_gravity(throw_setup):
    world, steps = throw_setup
    plan = optimize_skeleton(world, "p05", "tool_use", [str(s.decision) for s in steps], [s.geometry for s in steps],
                             settings=Settings(steps=5, collisions="off"), options=SolverOptions(max_iterations=300))
    path = plan.levels[-1]
    assert path.level == "path" and path.feasible, plan.levels
    traj = plan.trajectory
    flight = next(m for m in traj.modes if m.frame == "blueBall" and m.kind == "dynamic")
    t, p = traj.times, traj.objects["blueBall"][:, :3]
    for k in range(flight.start + 1, flight.end + 1):
        h1, h2 = t[k] - t[k - 1], t[k + 1] - t[k]
        acc = ((p[k + 1] - p[k]) / h2 - (p[k] - p[k - 1]) / h1) / (0.5 * (h1 + h2))
        assert np.allclose(acc, [0, 0, -9.81], atol=1e-4), (k, acc)
    bucket = world.scene.world_pose("bucket").pos
    assert abs(p[-1, 0] - bucket[0]) < 0.15 and abs(p[-1, 1] - bucket[1]) < 0.15
