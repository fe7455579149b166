"""plan.json: the document validates against the shipped schema, round-trips exactly, hashes its inputs
with their includes, never writes NaN, and `read_plan` rejects bad files with a clear LgpError."""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path

import jsonschema
import numpy as np
import pytest

from lgp_cli import __version__
from lgp_cli.errors import LgpError
from lgp_cli.optim.result import Event, LevelResult, ModeSegment, Plan, Trajectory, Violation
from lgp_cli.output.plan_json import dumps_plan, includes_of, plan_document, read_plan, schema


def level(name: str, feasible: bool = True, **kw) -> LevelResult:
    values = dict(status="Optimal Solution Found.", cost=0.5, max_eq=1e-7, max_ineq=0.0, iterations=12,
                  seconds=0.02, tolerance=1e-3, n_vars=40)
    values.update(kw)
    return LevelResult(name, feasible, **values)


def make_plan(scene: Path, domain: Path, T: int = 6, seed: int = 0) -> Plan:
    rng = np.random.default_rng(seed)
    times = np.cumsum(rng.uniform(0.05, 0.3, T)) - 0.05
    times[0] = 0.0
    quat = rng.normal(size=(T, 4))
    ball = np.hstack((rng.normal(size=(T, 3)), quat / np.linalg.norm(quat, axis=1, keepdims=True)))
    traj = Trajectory(times, ("j1", "j2"), rng.normal(size=(T, 2)), {"ball": ball},
                      (ModeSegment("ball", "stable", "gripper", 2, T - 1),),
                      (Event("touch", ("gripper", "ball"), 2, 1),), (2, T - 1))
    return Plan(str(scene), str(domain), ("(grasp gripper ball)", "(place ball table)"),
                (("stable", ("gripper", "ball"), 1.0, -1.0), ("touch", ("gripper", "ball"), 1.0, 1.0)),
                [level("pose"), level("sequence"), level("path")], traj,
                settings={"gravity": 9.81, "levels": ("pose", "path"), "step": np.float64(0.1)},
                timings={"pose": 0.01, "path": 0.3, "total": 0.4}, search={"nodes": np.int64(7)})


@pytest.fixture
def files(tmp_path: Path, monkeypatch) -> tuple[Path, Path]:
    """A scene including a robot file that includes a second file (and, cyclically, the scene)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "scenes" / "robots").mkdir(parents=True)
    (tmp_path / "scenes" / "tasks").mkdir()
    (tmp_path / "scenes" / "tasks" / "one.g").write_text("# a task\nInclude='../robots/arm.g'\nbody a { }\n")
    (tmp_path / "scenes" / "robots" / "arm.g").write_text("Include=<hand.g>\nbody b { }\n")
    (tmp_path / "scenes" / "robots" / "hand.g").write_text("Include='../tasks/one.g'\n# Include='nothere.g'\n")
    (tmp_path / "domain.g").write_text("FOL_World{}\n")
    return Path("scenes/tasks/one.g"), Path("domain.g")


def test_the_document_validates_and_names_format_version_and_inputs(files):
    scene, domain = files
    doc = plan_document(make_plan(scene, domain))
    jsonschema.Draft202012Validator(schema()).validate(doc)
    assert (doc["format"], doc["version"], doc["lgp_version"]) == ("lgp-plan", 1, __version__)
    assert doc["inputs"]["scene"]["path"] == "scenes/tasks/one.g"  # as given
    assert doc["inputs"]["scene"]["sha256"] == hashlib.sha256(scene.read_bytes()).hexdigest()
    assert doc["inputs"]["domain"] == {"path": "domain.g", "sha256": hashlib.sha256(domain.read_bytes()).hexdigest(),
                                       "includes": []}


def test_includes_are_found_recursively_relative_to_each_file_once(files):
    scene, _ = files
    assert includes_of(scene) == ["scenes/robots/arm.g", "scenes/robots/hand.g"]
    doc = plan_document(make_plan(*files))
    hashes = {i["path"]: i["sha256"] for i in doc["inputs"]["scene"]["includes"]}
    assert hashes["scenes/robots/hand.g"] == hashlib.sha256(Path("scenes/robots/hand.g").read_bytes()).hexdigest()


def test_actions_carry_name_args_phase_and_keyframe_time_and_slice(files):
    plan = make_plan(*files)
    actions = plan_document(plan)["skeleton"]["actions"]
    assert actions[0] == {"index": 1, "action": "(grasp gripper ball)", "name": "grasp", "args": ["gripper", "ball"],
                          "phase": 1.0, "time": float(plan.trajectory.times[2]), "slice": 2}
    assert actions[1]["slice"] == len(plan.trajectory.times) - 1
    entries = plan_document(plan)["skeleton"]["entries"]
    assert entries[0] == {"symbol": "stable", "frames": ["gripper", "ball"], "start": 1.0, "end": -1.0}


def test_the_file_round_trips_every_number_exactly(files, tmp_path):
    plan = make_plan(*files)
    path = tmp_path / "plan.json"
    path.write_text(dumps_plan(plan_document(plan)))
    doc = read_plan(path)
    assert doc == json.loads(json.dumps(plan_document(plan)))
    traj = doc["trajectory"]
    assert traj["level"] == "path"
    assert np.array_equal(np.array(traj["times"]), plan.trajectory.times)
    assert np.array_equal(np.array(traj["joints"]), plan.trajectory.joints)
    assert np.array_equal(np.array(traj["objects"]["ball"]), plan.trajectory.objects["ball"])
    assert traj["modes"] == [{"frame": "ball", "kind": "stable", "parent": "gripper", "start": 2, "end": 5}]
    assert doc["settings"] == {"gravity": 9.81, "levels": ["pose", "path"], "step": 0.1}
    assert doc["search"] == {"nodes": 7}


def test_non_finite_numbers_never_reach_the_file(files, tmp_path):
    plan = make_plan(*files)
    plan.levels[-1] = level("path", feasible=False, cost=math.nan, max_eq=math.inf,
                            violations=(Violation("inside", ("gripper", "ball"), 3, math.inf),))
    plan.timings["broken"] = math.inf
    plan.settings["limit"] = -math.inf
    doc = plan_document(plan)
    text = dumps_plan(doc)  # validated, and json refuses NaN itself (allow_nan=False)
    assert "NaN" not in text and "Infinity" not in text
    assert doc["cost"] is None and doc["feasible"] is False
    assert doc["levels"][-1]["cost"] is None and doc["levels"][-1]["max_eq"] is None
    assert doc["levels"][-1]["violations"][0]["amount"] is None
    assert "broken" not in doc["timings"] and doc["settings"]["limit"] is None


def test_a_trajectory_with_nan_is_written_as_none_found(files):
    plan = make_plan(*files)
    plan.trajectory.joints[1, 0] = math.nan
    doc = plan_document(plan)
    assert doc["trajectory"] is None
    assert [a["time"] for a in doc["skeleton"]["actions"]] == [None, None]
    jsonschema.Draft202012Validator(schema()).validate(doc)


@pytest.mark.parametrize("text, message", [
    ("{", "not valid JSON"),
    ('{"format": "lgp-plan", "version": NaN}', "NaN is not a JSON number"),
    ("[]", "not an lgp plan"),
])
def test_read_plan_rejects_files_that_are_not_plans(tmp_path, text, message):
    path = tmp_path / "plan.json"
    path.write_text(text)
    with pytest.raises(LgpError, match=message):
        read_plan(path)


def test_read_plan_names_the_place_of_a_schema_violation(files, tmp_path):
    doc = plan_document(make_plan(*files))
    doc["version"] = 2
    doc["levels"][0]["iterations"] = -1
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(LgpError, match=r"plan.json: not an lgp plan .* at (version|levels\[0\]\.iterations)"):
        read_plan(path)
    with pytest.raises(LgpError, match="cannot read plan"):
        read_plan(tmp_path / "missing.json")


def test_an_unreadable_input_is_an_error_not_a_bad_hash(tmp_path):
    plan = make_plan(tmp_path / "gone.g", tmp_path / "gone-too.g")
    with pytest.raises(LgpError, match="cannot hash input file .*gone.g"):
        plan_document(plan)
