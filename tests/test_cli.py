"""The command line: `lgp check` and `lgp skeletons` on the shipped problems and a toy scene."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner
from conftest import DOMAINS, FIXTURES, SCENES

from lgp_cli.cli import main

PUSH_PLAN = "(grasp baxterR stick) (push stickTip redBall table1) (grasp baxterL redBall)"
THROW_PLAN = "(grasp baxterL blueBall) (throw baxterL blueBall) (place3 blueBall bucket)"


def run(*args: str):
    result = CliRunner().invoke(main, [str(a) for a in args])
    assert result.exception is None or isinstance(result.exception, SystemExit), result.output
    return result


def test_check_lists_frames_facts_and_start_decisions(toy_scene: Path):
    result = run("check", toy_scene, DOMAINS / "tool_use.g")
    assert result.exit_code == 0, result.output
    out = result.output
    assert "objects: redBall, stick, stickTip" in out
    assert "(on redBall table1)" in out and "(partOf stick stickTip)" in out
    assert "(grasp baxterR stick)   -> (inside baxterR stick) (stable baxterR stick)" in out
    assert "(grasp baxterL redBall)" in out and "[goal]" in out


def test_skeletons_are_listed_shortest_first_with_count_and_time(toy_scene: Path):
    result = run("skeletons", toy_scene, DOMAINS / "tool_use.g", "--depth", "3")
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    plans = [l for l in lines if l.startswith("(")]
    lengths = [l.count(") (") + 1 for l in plans]
    assert lengths == sorted(lengths) and lengths[0] == 1
    assert PUSH_PLAN in plans
    assert lines[-1].startswith(f"# {len(plans)} skeletons of depth <= 3 in ")


def test_skeletons_json_and_limit(toy_scene: Path):
    result = run("skeletons", toy_scene, DOMAINS / "tool_use.g", "--depth", "3", "--limit", "5", "--json")
    doc = json.loads(result.output)
    assert doc["count"] == 5 == len(doc["skeletons"]) and doc["limit"] == 5
    first = doc["skeletons"][0]
    assert first["actions"] == ["(grasp baxterR redBall)"]
    assert first["geometry"] == [["(inside baxterR redBall)", "(stable baxterR redBall)"]]


def test_the_rss_fol_file_plans_the_same_push(toy_scene: Path):
    result = run("skeletons", toy_scene, FIXTURES / "rss" / "fol.g", "--depth", "3")
    assert PUSH_PLAN in result.output.splitlines()


@pytest.mark.parametrize("domain", ["tool_use.g", "tool_creation.g"])
def test_problem_01_lists_the_push_plan(domain: str):
    result = run("skeletons", SCENES / "tool_use" / "problem-01.g", DOMAINS / domain, "--depth", "3")
    assert result.exit_code == 0, result.output
    assert PUSH_PLAN in result.output.splitlines()


def test_problem_05_lists_the_direct_throw():
    result = run("skeletons", SCENES / "tool_use" / "problem-05.g", DOMAINS / "tool_use.g", "--depth", "3")
    assert result.exit_code == 0, result.output
    assert THROW_PLAN in result.output.splitlines()


PIECES = """
body world { }
shape baxterR (world) { type=marker size=[.05] logical={ gripper } }
shape baxterL (world) { type=marker size=[.05] logical={ gripper } }
body table1 { type=ssBox X=<T t(.8 0 .7)> size=[2. 3. .04 .02] contact logical={ table } }
body a { type=ssBox size=[.4 .025 .04 .01] contact logical={ object, attachable } }
joint (table1 a) { from=<T t(0 0 .04) t(-.2 -.5 0)> type=rigid }
body b { type=ssBox size=[.4 .025 .04 .01] contact logical={ object, attachable, pusher } }
joint (table1 b) { from=<T t(0 0 .04) t(-.2 .5 0)> type=rigid }
body redBall { type=ssBox size=[.06 .06 .06 .03] contact logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .05) t(0 .9 0)> type=rigid }
"""


def test_tool_creation_joins_two_pieces_into_a_tool_whose_tip_can_push(tmp_path: Path):
    scene = tmp_path / "pieces.g"
    scene.write_text(PIECES)
    plans = run("skeletons", scene, DOMAINS / "tool_creation.g", "--depth", "4").output.splitlines()
    assert "(grasp baxterR a) (attach a b baxterR) (push b redBall table1) (grasp baxterL redBall)" in plans
    assert "(grasp baxterR a) (push b redBall table1) (grasp baxterL redBall)" not in plans  # b is not held
    with_use = run("skeletons", scene, DOMAINS / "tool_use.g", "--depth", "4").output
    assert "attach" not in with_use


def test_break_separates_an_attached_piece(tmp_path: Path):
    from lgp_cli.lang.domain import load_domain
    from lgp_cli.lang.scene import load_scene
    from lgp_cli.logic.engine import Decision
    from lgp_cli.logic.problem import make_problem

    scene = tmp_path / "pieces.g"
    scene.write_text(PIECES)
    problem = make_problem(load_scene(scene), load_domain(DOMAINS / "tool_creation.g"))
    logic, state = problem.logic, problem.start
    geometry = []
    for text in ["grasp baxterR a", "attach a b baxterR", "break a b baxterR"]:
        rule, *args = text.split()
        succ = logic.apply(state, *logic.find_decision(state, Decision(rule, tuple(args))))
        state, facts = succ.state, set(logic.facts_text(succ.state))
        geometry.append([str(g) for g in succ.geometry])
        if rule == "attach":
            assert {"(attached a b)", "(attached b a)", "(held b)", "(holds baxterR b)"} <= facts
    assert "(held b)" not in facts and "(attached a b)" not in facts and "(animate b)" in facts
    assert geometry[1] == ["(touch a b)", "(overlap a b)", "(stable a b)"] and geometry[2] == ["(dynamic b)"]


def test_a_domain_sets_phase_durations_and_the_command_line_overrides_them(tmp_path: Path):
    domain = tmp_path / "slow.g"
    domain.write_text(f"Include='{DOMAINS / 'tool_use.g'}'\nDurations {{ grasp=2.5 throw=0.9 }}\n")
    skeleton = "(grasp baxterL blueBall) (throw baxterL blueBall)"
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["solve", str(SCENES / "tool_use" / "problem-05.g"), str(domain), "--skeleton",
                                       skeleton, "--level", "sequence", "--duration", "throw=0.7", "-o", str(out)])
    assert result.exit_code == 0, result.output
    plan = json.loads((out / "plan.json").read_text())
    assert plan["settings"]["durations"] == {"grasp": 2.5, "throw": 0.7}
    assert plan["trajectory"]["times"] == pytest.approx([0.0, 2.5, 3.2])


def test_a_sequence_level_that_leaves_a_tool_inside_the_table_says_how_deep(tmp_path: Path):
    """hook-long-tip's pull: the sequence level's collision penalty leaves the hook's tip centimetres
    inside the table; `lgp solve` prints it on the level's line and writes it to plan.json."""
    out = tmp_path / "pull"
    result = run("solve", SCENES / "creation" / "hook-long-tip.g", DOMAINS / "tool_creation.g", "--skeleton",
                 "(grasp baxterL stick) (attach stickEnd tipBase baxterL) (push stickTip redBall table1) "
                 "(grasp baxterR redBall)", "--level", "sequence", "-o", out)
    assert result.exit_code == 0, result.output
    line = next(line for line in result.output.splitlines() if line.startswith("sequence"))
    assert "shapes overlap" in line
    levels = json.loads((out / "plan.json").read_text())["levels"]
    assert levels[0]["overlap"] == 0.0 and levels[1]["overlap"] > 0.02
    assert f"{100 * levels[1]['overlap']:.1f} cm" in line
