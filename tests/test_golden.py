"""End to end: `lgp solve --skeleton` on shipped problems: reports, exit statuses, files."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner
from conftest import DOMAINS, SCENES

from lgp_cli.cli import main


def run(*args) -> object:
    result = CliRunner().invoke(main, [str(a) for a in args])
    assert result.exception is None or isinstance(result.exception, SystemExit), result.output
    return result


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
