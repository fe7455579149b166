"""The output folder of a solved skeleton on problem 05 (a synthetic plan: 20 slices, both arms moving a
little, the blue ball flying along a line): plan.json valid and round-tripping, plan.txt, a replay
that animates in headless Chromium, and writes that fail leaving nothing behind."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import jsonschema
import numpy as np
import pytest

from lgp_cli.errors import LgpError
from lgp_cli.kin.fk import forward
from lgp_cli.kin.model import build_model
from lgp_cli.lang.scene import load_scene
from lgp_cli.optim.result import Event, LevelResult, ModeSegment, Plan, Trajectory
from lgp_cli.output import write as write_module
from lgp_cli.output.plan_json import read_plan, schema
from lgp_cli.output.write import FILES, write_plan

ROOT = Path(__file__).resolve().parent.parent
SCENE = "scenes/tool_use/problem-05.g"
DOMAIN = "domains/tool_use.g"
ACTIONS = ("(grasp baxterL blueBall)", "(throw baxterL blueBall)", "(place3 blueBall bucket)")
T = 20
END = 2.0  # [s]


def synthetic_plan(scene) -> Plan:
    model = build_model(scene)
    times = np.linspace(0.0, END, T)
    ramp = np.linspace(0.0, 1.0, T)[:, None]
    names = model.var_names  # Baxter's 14 arm joints
    joints = model.q0 + 0.35 * ramp * np.where(np.arange(len(names)) % 2, 1.0, -1.0)  # (T, 14) [rad]
    kin = forward(model)
    ball0 = np.hstack((kin.position("blueBall")[0], kin.quaternion("blueBall")[0]))
    ball = np.tile(ball0, (T, 1))
    ball[:, :3] += ramp * np.array([0.8, -1.3, 0.25])  # towards the bucket
    traj = Trajectory(times, names, joints, {"blueBall": ball, "bucket": np.tile(
        np.hstack((kin.position("bucket")[0], kin.quaternion("bucket")[0])), (T, 1))},
        (ModeSegment("blueBall", "stable", "baxterL", 6, 12), ModeSegment("blueBall", "flight", None, 13, 19)),
        (Event("touch", ("baxterL", "blueBall"), 6, 1), Event("inside", ("blueBall", "bucket"), 19, 3)), (6, 12, 19))
    levels = [LevelResult(name, True, "Optimal Solution Found.", 1.234, 2e-5, 0.0, 25, 0.05, 1e-3, 300)
              for name in ("pose", "sequence", "path")]
    return Plan(SCENE, DOMAIN, ACTIONS, (("stable", ("baxterL", "blueBall"), 1.0, 2.0),
                                         ("dynamic", ("blueBall",), 2.0, 3.0)),
                levels, traj, settings={"gravity": 9.81, "collisions": "hard"},
                timings={"pose": 0.01, "sequence": 0.1, "path": 0.5, "total": 0.7})


@pytest.fixture(scope="module")
def scene():
    return load_scene(ROOT / SCENE)


@pytest.fixture(scope="module")
def written(scene, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("solve") / "out"
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(ROOT)  # inputs are recorded as given, relative to the current directory
        paths = write_plan(synthetic_plan(scene), out, scene)
    assert paths == [out / name for name in FILES]
    return out


def test_plan_json_validates_against_the_schema_and_round_trips(written, scene):
    doc = json.loads((written / "plan.json").read_text())
    jsonschema.Draft202012Validator(schema()).validate(doc)
    assert read_plan(written / "plan.json") == doc
    plan = synthetic_plan(scene)
    assert np.array_equal(np.array(doc["trajectory"]["joints"]), plan.trajectory.joints)
    assert np.array_equal(np.array(doc["trajectory"]["objects"]["blueBall"]), plan.trajectory.objects["blueBall"])
    assert doc["inputs"]["scene"]["path"] == SCENE
    assert [i["path"] for i in doc["inputs"]["scene"]["includes"]] == ["scenes/robots/baxter.g"]
    assert [(a["name"], a["slice"], a["time"]) for a in doc["skeleton"]["actions"]] == [
        ("grasp", 6, plan.trajectory.times[6]), ("throw", 12, plan.trajectory.times[12]), ("place3", 19, END)]


def test_plan_txt_lists_the_actions_and_the_cost(written):
    assert (written / "plan.txt").read_text().splitlines() == [*ACTIONS, "; cost = 1.234 (path level, feasible)"]


def test_the_replay_is_self_contained_small_and_animates_transforms_only(written):
    page = written / "replay.html"
    text = page.read_text()
    assert page.stat().st_size < 20e6
    assert "MeshCat.Viewer" in text and "LGP_REPLAY" in text
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=", text)  # nothing fetched, no CDN
    assert all(a in text for a in ACTIONS)


def test_a_failing_write_leaves_no_folder_and_no_temporary_files(scene, tmp_path, monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("renderer failed")

    monkeypatch.chdir(ROOT)
    monkeypatch.setattr(write_module, "replay_html", broken)  # after plan.json and plan.txt are written
    with pytest.raises(RuntimeError, match="renderer failed"):
        write_plan(synthetic_plan(scene), tmp_path / "out", scene)
    assert list(tmp_path.iterdir()) == []


def test_a_failing_rewrite_keeps_the_previous_folder_as_it_was(scene, written, tmp_path, monkeypatch):
    out = tmp_path / "out"
    shutil.copytree(written, out)
    (out / "notes.md").write_text("mine")
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    plan = synthetic_plan(scene)
    plan.scene = str(tmp_path / "vanished.g")
    with pytest.raises(LgpError, match="cannot hash input file"):
        write_plan(plan, out, scene)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
    monkeypatch.chdir(ROOT)
    plan.scene, plan.actions = SCENE, ACTIONS[:1]
    write_plan(plan, out, scene)  # a rewrite replaces our files and keeps the others
    assert (out / "plan.txt").read_text().startswith(ACTIONS[0] + "\n;")
    assert (out / "notes.md").read_text() == "mine"


def test_an_output_path_that_is_a_file_is_refused(scene, tmp_path):
    (tmp_path / "out").write_text("x")
    with pytest.raises(LgpError, match="exists and is not a folder"):
        write_plan(synthetic_plan(scene), tmp_path / "out", scene)


def open_at(page: Path, t: float, *mode: str) -> subprocess.CompletedProcess:
    """Chromium on `page` opened paused at animation time t [s] (the page reads `#t=`)."""
    with tempfile.TemporaryDirectory() as profile:
        return subprocess.run(
            ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-quic",
             "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={profile}", "--window-size=1280,800", "--virtual-time-budget=3000", *mode,
             f"{page.as_uri()}#t={t}"],
            check=True, capture_output=True, text=True, timeout=120)


@pytest.mark.skipif(shutil.which("chromium") is None,
                    reason="Debian chromium is not installed (.ci/run installs it): cannot render the replay")
def test_headless_chromium_shows_the_animation_moving_and_the_current_action(written, tmp_path):
    from PIL import Image

    page = written / "replay.html"
    pictures = []
    for t in (0.0, END):
        png = tmp_path / f"t{t}.png"
        open_at(page, t, f"--screenshot={png}")
        pictures.append(np.asarray(Image.open(png).convert("RGB"), dtype=float))
    first, last = pictures
    for pixels in pictures:
        assert pixels.std() > 20  # not a blank canvas
        red = (pixels[..., 0] > 90) & (pixels[..., 1] < 50) & (pixels[..., 2] < 50)
        assert red.mean() > 0.005, f"red pixels {red.mean():.4f}"  # Baxter is drawn
    changed = np.abs(first - last).max(axis=-1) > 30
    assert changed.mean() > 0.002, f"only {changed.mean():.4%} of the pixels differ between t=0 and t={END}"
    dom = open_at(page, 1.0, "--dump-dom").stdout  # between the keyframes of actions 1 (0.63 s) and 2 (1.26 s)
    body = re.search(r"<body[^>]*>", dom).group(0)
    assert 'data-lgp-time="1.000"' in body and 'data-lgp-action="2"' in body
    assert re.search(r'<li class="now">\(throw baxterL blueBall\)', dom)


def test_plans_of_one_scene_sharing_a_mesh_library_read_each_mesh_file_once(scene, tmp_path, monkeypatch):
    """`lgp solve` writes every solution's replay with one MeshLibrary: the robot's mesh files are read
    for the first replay only, and the replays are as written each on its own (up to meshcat's random
    object ids, which have a fixed length)."""
    from lgp_cli.kin import meshes as meshes_module

    read = []
    real = meshes_module.read_mesh
    monkeypatch.setattr(meshes_module, "read_mesh", lambda path: read.append(str(path)) or real(path))
    monkeypatch.chdir(ROOT)
    plan = synthetic_plan(scene)
    alone = (write_plan(plan, tmp_path / "alone", scene)[2]).read_text()
    files = len(set(read))
    assert files > 0 and len(read) == files  # one replay reads each file once
    shared = meshes_module.MeshLibrary()
    first = write_plan(plan, tmp_path / "sol-1", scene, meshes=shared)[2].read_text()
    second = write_plan(plan, tmp_path / "sol-2", scene, meshes=shared)[2].read_text()
    assert len(read) == 2 * files  # the first shared replay read them; the second none
    assert len(first) == len(second) == len(alone)
