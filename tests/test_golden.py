"""End to end: `lgp solve --skeleton` on shipped problems, checked by `lgp verify` (structure and
tolerances, not raw floats); reports, exit statuses, files."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from conftest import DOMAINS, SCENES

from lgp_cli.cli import main


def run(*args) -> object:
    result = CliRunner().invoke(main, [str(a) for a in args])
    assert result.exception is None or isinstance(result.exception, SystemExit), result.output
    return result


def solved_and_verified(scene: Path, domain: Path, skeleton: str, out: Path) -> tuple[dict, str]:
    """`lgp solve --skeleton` into out, which must find the path feasible, and `lgp verify`, which must
    accept it: the plan document and the checker's report."""
    solved = run("solve", scene, domain, "--skeleton", skeleton, "-o", out)
    assert solved.exit_code == 0, solved.output
    checked = run("verify", out / "plan.json")
    assert checked.exit_code == 0, checked.output
    return json.loads((out / "plan.json").read_text()), checked.output


THROW = "(grasp baxterL blueBall) (throw baxterL blueBall) (place3 blueBall bucket)"


def test_problem_05_throw_is_feasible_verified_and_lands_on_the_bucket(tmp_path: Path):
    out = tmp_path / "p05"
    solved = run("solve", SCENES / "tool_use" / "problem-05.g", DOMAINS / "tool_use.g", "--skeleton", THROW,
                 "-o", out)
    assert solved.exit_code == 0, solved.output
    assert {p.name for p in out.iterdir()} == {"plan.json", "plan.txt", "replay.html"}
    doc = json.loads((out / "plan.json").read_text())
    assert [lv["level"] for lv in doc["levels"]] == ["pose", "sequence", "path"]
    assert all(lv["feasible"] and lv["max_eq"] <= 1e-3 and lv["max_ineq"] <= 1e-3 for lv in doc["levels"])
    checked = run("verify", out / "plan.json")
    assert checked.exit_code == 0, checked.output
    ball = doc["trajectory"]["objects"]["blueBall"][-1]
    bucket = doc["trajectory"]["objects"]["bucket"][-1]
    assert abs(ball[0] - bucket[0]) <= 0.15 and abs(ball[1] - bucket[1]) <= 0.15  # on the .3 m plate
    assert (out / "plan.txt").read_text().splitlines()[-1].startswith("; cost = ")


KNOCK_THEN_THROW = ("(grasp baxterR box) (handover baxterR box baxterL) (hitSlide box blueBall table1) "
                    "(grasp baxterR blueBall) (throw baxterR blueBall) (place3 blueBall bucket)")


def test_problem_06_box_knocks_the_ball_to_the_other_hand_which_throws_it_onto_the_bucket(tmp_path: Path):
    doc, _ = solved_and_verified(SCENES / "tool_use" / "problem-06.g", DOMAINS / "tool_use.g", KNOCK_THEN_THROW,
                                 tmp_path / "p06")
    # the path holds from the first start guess: the box's drawn-back swing keeps its energy row from
    # the start (left out, the solve slowed the swing down, and the sharpened re-solve stuck 4 cm off)
    path = doc["levels"][2]["status"]
    assert "start guess" not in path and "afresh" not in path, path
    objects = doc["trajectory"]["objects"]
    start, ball, bucket = objects["blueBall"][0], objects["blueBall"][-1], objects["bucket"][-1]
    assert abs(ball[0] - bucket[0]) <= 0.15 and abs(ball[1] - bucket[1]) <= 0.15  # on the .3 m plate
    grasped = next(e["slice"] for e in doc["trajectory"]["events"] if e["frames"] == ["baxterR", "blueBall"])
    at_grasp = objects["blueBall"][grasped]
    assert np.hypot(at_grasp[0] - start[0], at_grasp[1] - start[1]) >= 0.05  # knocked towards baxterR


def test_an_out_of_reach_grasp_is_reported_infeasible_not_as_an_error(tmp_path: Path):
    out = tmp_path / "p01"
    result = run("solve", SCENES / "tool_use" / "problem-01.g", DOMAINS / "tool_use.g",
                 "--skeleton", "(grasp baxterR redBall)", "--level", "pose", "-o", out)
    assert result.exit_code == 3, result.output
    assert "INFEASIBLE" in result.output and "violated:" in result.output
    trailer = [line for line in (out / "plan.txt").read_text().splitlines() if line.startswith(";")]
    assert trailer[0].startswith("; infeasible at the pose level")


def test_an_action_that_does_not_apply_is_bad_input(tmp_path: Path):
    result = run("solve", SCENES / "tool_use" / "problem-01.g", DOMAINS / "tool_use.g",
                 "--skeleton", "(grasp baxterR stick) (grasp baxterR redBall)", "-o", tmp_path / "x")
    assert result.exit_code == 2
    assert "action 2 (grasp baxterR redBall) does not apply: (busy baxterR) holds" in result.output
    assert not (tmp_path / "x").exists()


PUSH = "(grasp baxterR stick) (push stickTip redBall table1) (grasp baxterL redBall)"


@pytest.fixture(scope="module")
def solve_once(tmp_path_factory):
    """`lgp solve --skeleton` of a scene, solved once per module: tests that read the same plan share it."""
    cache: dict = {}

    def solve(scene: Path, domain: Path, skeleton: str) -> tuple[object, Path]:
        key = (str(scene), str(domain), skeleton)
        if key not in cache:
            out = tmp_path_factory.mktemp("plan")
            cache[key] = (run("solve", scene, domain, "--skeleton", skeleton, "-o", out), out)
        return cache[key]

    return solve
HIT_SLIDE = "(grasp baxterR stick1) (hitSlide stick1 redBall table1) (grasp baxterL redBall)"


@pytest.mark.parametrize("problem_file,skeleton", [("problem-01.g", PUSH), ("problem-04.g", HIT_SLIDE)])
def test_the_ball_is_brought_feasibly_verified_into_the_left_gripper(solve_once, problem_file: str, skeleton: str):
    """Problem 01 pushed with the hook; problem 04 struck with the straight stick so that it slides
    into reach."""

    from lgp_cli.kin.fk import forward
    from lgp_cli.kin.so3 import quat_to_matrix
    from lgp_cli.kin.world import World
    from lgp_cli.lang.scene import load_scene

    scene_path = SCENES / "tool_use" / problem_file
    solved, out = solve_once(scene_path, DOMAINS / "tool_use.g", skeleton)
    assert solved.exit_code == 0, solved.output
    doc = json.loads((out / "plan.json").read_text())
    assert [lv["level"] for lv in doc["levels"]] == ["pose", "sequence", "path"]
    assert all(lv["feasible"] and lv["max_eq"] <= 1e-3 and lv["max_ineq"] <= 1e-3 for lv in doc["levels"])
    checked = run("verify", out / "plan.json")  # collisions at the slices and halfway between them
    assert checked.exit_code == 0, checked.output
    traj = doc["trajectory"]
    last = [m for m in traj["modes"] if m["frame"] == "redBall"][-1]
    assert (last["kind"], last["parent"], last["end"]) == ("stable", "baxterL", len(traj["times"]) - 1)
    model = World(load_scene(scene_path)).model
    q = model.q0.copy()
    for name, value in zip(traj["joint_names"], traj["joints"][-1]):
        q[model.block(name).start] = value
    gripper = forward(model, q[None]).position("baxterL")[0]
    ball = np.asarray(traj["objects"]["redBall"][-1])
    inside = quat_to_matrix(ball[None, 3:])[0].T @ (gripper - ball[:3])  # in the ball's coordinates
    assert np.abs(inside).max() <= 0.02 + 1e-3  # the gripper point inside the 4 cm ball


def test_a_hit_conserves_the_momentum_of_stick_and_ball_in_the_slice_arithmetic(tmp_path: Path):
    """Problem 04's hitSlide at a tolerance of 1e-5: from the written slices, the horizontal momentum
    of stick and ball (the table takes up the vertical part of the blow on the ball) is the same
    before and after the hit to 1e-6 kg·m/s, and the ball leaves along the contact normal."""

    out = tmp_path / "hit"
    solved = run("solve", SCENES / "tool_use" / "problem-04.g", DOMAINS / "tool_use.g", "--skeleton", HIT_SLIDE,
                 "--tolerance", "1e-5", "-o", out)
    assert solved.exit_code == 0, solved.output
    traj = json.loads((out / "plan.json").read_text())["trajectory"]
    (hit,) = [e for e in traj["events"] if e["symbol"] == "impulse"]
    s, t = hit["slice"], np.asarray(traj["times"])

    def velocity_change(frame: str) -> np.ndarray:
        p = np.asarray(traj["objects"][frame])[:, :3]
        return (p[s + 1] - p[s]) / (t[s + 1] - t[s]) - (p[s] - p[s - 1]) / (t[s] - t[s - 1])

    stick, ball = velocity_change("stick1"), velocity_change("redBall")  # both 1 kg
    assert np.linalg.norm(ball[:2]) > 0.1  # a real blow: the ball leaves at more than 10 cm/s
    assert np.abs(stick[:2] + ball[:2]).max() <= 1e-6
    assert abs(ball[2]) <= 1e-9  # it slides
    checked = run("verify", out / "plan.json", "--tolerance", "1e-5")
    assert checked.exit_code == 0, checked.output


ATTACH = "(grasp baxterL shaftA) (attach endA baseB baxterL) (push shaftB redBall table1) (grasp baxterR redBall)"


def test_two_short_sticks_joined_end_to_end_bring_the_ball_into_reach(tmp_path: Path):
    """The attach plan of the two-sticks scene: feasible on the path, accepted by `lgp verify` (which
    checks that the joined pieces keep their relative pose and touched when joined), the ball ends in
    the right gripper."""
    plan, report = solved_and_verified(SCENES / "creation" / "two-sticks.g", DOMAINS / "tool_creation.g", ATTACH,
                                       tmp_path / "attach")
    assert "attach touch" in report and "not applicable" not in report.split("attach touch")[1][:40]
    traj = plan["trajectory"]
    last = [m for m in traj["modes"] if m["frame"] == "redBall"][-1]
    assert (last["kind"], last["parent"]) == ("stable", "baxterR")


BREAK = ("(grasp baxterL shaftA) (break endA baseB baxterL) (place3 baseB table1) (attach endA baseB baxterL) "
         "(push shaftB redBall table1) (grasp baxterR redBall)")


def test_a_folded_tool_broken_and_joined_again_in_line_brings_the_ball_into_reach(tmp_path: Path):
    """Break then attach: the stick folded alongside the held one is broken off, falls from rest onto
    the table (its landing lasts `drop`, 0.3 s), is attached in line and pushes the ball in; feasible
    on the path with hard collisions, accepted by `lgp verify` (free fall, the attach's touch, the
    pieces apart, no cut across the break), the ball in the right gripper."""
    plan, _ = solved_and_verified(SCENES / "obstacles" / "awkward-folded-sticks.g", DOMAINS / "tool_creation.g",
                                  BREAK, tmp_path / "break")
    traj = plan["trajectory"]
    modes = [m for m in traj["modes"] if m["frame"] == "baseB"]
    assert [(m["kind"], m["parent"]) for m in modes] == [("initial", "stickA"), ("dynamic", None),
                                                         ("stableOn", "table1"), ("stable", "endA")]
    times = np.asarray(traj["times"])
    assert times[modes[2]["start"]] - times[modes[1]["start"]] == pytest.approx(0.3)  # the fall
    last = [m for m in traj["modes"] if m["frame"] == "redBall"][-1]
    assert (last["kind"], last["parent"]) == ("stable", "baxterR")


def test_the_parts_of_a_held_hook_move_rigidly_between_slices_in_lgp_verify(solve_once):
    """The hook's tip has no mode of its own (its shaft is grasped): between slices it swings with
    the shaft and the hand, as the optimizer has it, instead of cutting the chord of its own poses."""

    from lgp_cli.verify.context import build_context
    from lgp_cli.verify.motion import Points
    from lgp_cli.verify.plan_file import read_plan
    from lgp_cli.verify.run import load_world

    solved, out = solve_once(SCENES / "tool_use" / "problem-01.g", DOMAINS / "tool_use.g", PUSH)
    assert solved.exit_code == 0, solved.output
    plan = read_plan(out / "plan.json")
    ctx = build_context(plan, load_world(SCENES / "tool_use" / "problem-01.g"), 1e-3, 4)
    snap = ctx.motion.at(Points.with_substeps(plan.slices, 4))
    shaft, tip = snap.model.index["stick"], snap.model.index["stickTip"]
    relative = np.einsum("pji,pjk->pik", snap.rot[:, shaft], snap.rot[:, tip])
    offset = np.einsum("pji,pj->pi", snap.rot[:, shaft], snap.pos[:, tip] - snap.pos[:, shaft])
    assert np.abs(relative - relative[0]).max() < 1e-9 and np.abs(offset - offset[0]).max() < 1e-9
    moved = np.linalg.norm(snap.pos[:, tip] - snap.pos[0, tip], axis=1).max()
    assert moved > 0.3  # the hook does swing round


THROW_AWAY = "(grasp baxterR stick) (push stick redBall table1) (throw baxterR stick) (grasp baxterL redBall)"


def test_a_tool_thrown_away_is_judged_alike_by_the_optimizer_and_lgp_verify(tmp_path: Path):
    """Across the switch where the stick leaves the hand, `lgp verify` moves it along the chord of its
    world poses; the NLP's midpoints keep it in the hand, and the optimizer checks the chord after the
    solve. On 03's push-then-throw-away skeleton the two agree: a path the optimizer calls feasible is
    valid, and one it rejects for a chord fails `lgp verify` on the same pair by the same depth (the
    search used to report such plans on 01 and 03 as solutions). `test_optim` puts a chord through
    the other hand on purpose."""
    out = tmp_path / "throw-away"
    solved = run("solve", SCENES / "tool_use" / "problem-03.g", DOMAINS / "tool_use.g", "--skeleton", THROW_AWAY,
                 "-o", out)
    path = json.loads((out / "plan.json").read_text())["levels"][-1]
    assert solved.exit_code == (0 if path["feasible"] else 3), solved.output
    chord = [v for v in path["violations"] if v["feature"].startswith("collision across a switch")]
    checked = run("verify", out / "plan.json", "--json")
    assert checked.exit_code == (0 if path["feasible"] else 1), checked.output
    if chord:
        found = {frozenset(v["frames"]): v["amount"] for v in json.loads(checked.output)["violations"]
                 if v["kind"] == "collision" and "between slices" in v["detail"]}
        worst = max(chord, key=lambda v: v["amount"])
        assert found[frozenset(worst["frames"])] == pytest.approx(worst["amount"], rel=5e-3)  # 3 digits


SLIDE_PAST_THE_PLACED_STICK = ("(grasp baxterR stick1) (push stick1 redBall table1) (hitSlide stick1 redBall table1) "
                               "(place baxterR stick1 table1) (grasp baxterL redBall)")


def test_a_ball_sliding_on_while_the_stick_is_put_down_does_not_pass_through_it(tmp_path: Path):
    """04: the struck ball slides on while the stick that struck it is put down. Halfway across that
    switch the optimizer used to hold the ball where it was at the slice before, so the plan came out
    path-feasible with the ball 1.8 cm into the stick between two slices, which `lgp verify` rejects;
    now both see the ball halfway, and the plan the optimizer calls feasible is valid."""
    solved_and_verified(SCENES / "tool_use" / "problem-04.g", DOMAINS / "tool_use.g", SLIDE_PAST_THE_PLACED_STICK,
                        tmp_path / "p04")
