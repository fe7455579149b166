"""`lgp verify` on the command line: exit 0 for a valid plan, 1 for an invalid one (naming the kind,
frames and slice), 2 for input it cannot read, with a message and no traceback."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner
from test_verify_support import SCENE, at_home, throw

from lgp_cli.cli import main
from lgp_cli.verify import load_world


@pytest.fixture(scope="module")
def world():
    return load_world(SCENE)


def verify(*args: str):
    return CliRunner().invoke(main, ["verify", *args])


def assert_clean_error(result, *words: str) -> None:
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    for word in words:
        assert word in result.stderr, result.stderr


def test_a_valid_plan_exits_0(world, tmp_path):
    result = verify(str(throw(world).write(tmp_path / "plan.json")))
    assert result.exit_code == 0, result.output
    assert "valid: no violation" in result.stdout
    assert "flight:" in result.stdout


def test_an_invalid_plan_exits_1_and_names_frames_and_slice(world, tmp_path):
    result = verify(str(throw(world, flight=0.2, n_flight=3).write(tmp_path / "plan.json")))
    assert result.exit_code == 1
    line = next(x for x in result.stdout.splitlines() if x.strip().startswith("collision:"))
    assert "FAIL" in line and "ball, wall" in line and "slice 5.5" in line
    assert "INVALID: collision" in result.stdout


def test_json_output_and_options(world, tmp_path):
    result = verify(str(throw(world, g=4.9).write(tmp_path / "plan.json")), "--json", "--substeps", "2",
                    "--tolerance", "0.01")
    doc = json.loads(result.stdout)
    assert result.exit_code == 0 and doc["valid"]  # 6 mm off the parabola is within 1 cm
    assert doc["substeps"] == 2 and doc["tolerance"] == 0.01
    assert doc["kinds"]["flight"]["worst"]["frames"] == ["ball"]
    result = verify(str(tmp_path / "plan.json"), "--json")
    doc = json.loads(result.stdout)
    assert result.exit_code == 1 and doc["failed"] == ["flight"]
    assert doc["violations"][0]["kind"] == "flight"


def test_a_relative_scene_path_is_found_next_to_the_plan(world, tmp_path, monkeypatch):
    plan = tmp_path / "out" / "plan.json"
    plan.parent.mkdir()
    (plan.parent / "repo").symlink_to(SCENE.parents[3], target_is_directory=True)
    doc = at_home(world, 3).doc()
    doc["inputs"]["scene"]["path"] = "repo/tests/fixtures/verify/scene.g"
    plan.write_text(json.dumps(doc))
    monkeypatch.chdir(tmp_path)  # where repo/... does not exist
    result = verify(str(plan))
    assert result.exit_code == 0, result.output


def test_a_changed_scene_is_a_warning(world, tmp_path):
    doc = at_home(world, 3).doc()
    doc["inputs"]["scene"]["sha256"] = "0" * 64
    (tmp_path / "plan.json").write_text(json.dumps(doc))
    result = verify(str(tmp_path / "plan.json"))
    assert result.exit_code == 0
    assert "warning: scene" in result.stderr and "changed" in result.stderr


def test_a_plan_without_trajectory_is_invalid(world, tmp_path):
    doc = at_home(world, 3).doc()
    doc["trajectory"] = None
    (tmp_path / "plan.json").write_text(json.dumps(doc))
    result = verify(str(tmp_path / "plan.json"))
    assert result.exit_code == 1 and "INVALID" in result.stdout and "no trajectory" in result.stdout


@pytest.mark.parametrize("edit, words", [
    (lambda d: "{ not json", ["plan.json:1:3", "not valid JSON"]),
    (lambda d: d.pop("trajectory") and d, ["schema", "trajectory"]),
    (lambda d: d["trajectory"]["joints"].pop() and d, ["trajectory.joints has shape"]),
    (lambda d: d["trajectory"]["joint_names"].__setitem__(0, "right_s9") or d, ["right_s9", "known:"]),
    (lambda d: d["trajectory"]["modes"].__setitem__(0, {**d["trajectory"]["modes"][0], "frame": "bal"}) or d,
     ["'bal'", "did you mean ball"]),
    (lambda d: d["trajectory"]["times"].__setitem__(1, 0.0) or d, ["increase strictly"]),
    (lambda d: d["inputs"]["scene"].__setitem__("path", "nowhere.g") or d, ["nowhere.g", "not found"]),
])
def test_unreadable_input_exits_2_with_a_message(world, tmp_path, edit, words):
    doc = edit(at_home(world, 3).doc())
    (tmp_path / "plan.json").write_text(doc if isinstance(doc, str) else json.dumps(doc))
    assert_clean_error(verify(str(tmp_path / "plan.json")), *words)


def test_a_missing_plan_file_exits_2(tmp_path):
    assert_clean_error(verify(str(tmp_path / "none.json")), "cannot read plan")


def test_a_broken_scene_exits_2_with_its_position(world, tmp_path):
    scene = tmp_path / "broken.g"
    scene.write_text("body a { type=ST_bx size=[.1 .1 .1] }\n")
    doc = at_home(world, 3).doc(scene)
    (tmp_path / "plan.json").write_text(json.dumps(doc))
    result = verify(str(tmp_path / "plan.json"))
    assert_clean_error(result, "broken.g:1", "ST_bx")


def test_help_lists_the_options():
    result = verify("--help")
    assert result.exit_code == 0
    for option in ("--tolerance", "--substeps", "--json"):
        assert option in result.output
    assert Path(SCENE).is_file()
