"""`lgp show`: a self-contained meshcat page of a scene, checked as a file and as a headless-Chromium screenshot."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest
from click.testing import CliRunner

from lgp_cli.cli import main

ROOT = Path(__file__).resolve().parent.parent
FIXTURE = ROOT / "tests" / "fixtures" / "kin_baxter.g"
PROBLEM_01 = ROOT / "scenes" / "tool_use" / "problem-01.g"
SCENE = PROBLEM_01 if PROBLEM_01.exists() else FIXTURE


@pytest.fixture(scope="module")
def page(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("show") / "scene.html"
    result = CliRunner().invoke(main, ["show", str(SCENE), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert f"wrote {out}" in result.output
    return out


def info_of(text: str) -> dict[str, str]:
    return json.loads(re.search(r"const LGP_INFO = (\{.*?\});", text).group(1))


def test_the_page_is_self_contained_and_small(page):
    text = page.read_text()
    assert page.stat().st_size < 20e6
    assert "MeshCat.Viewer" in text and "LGP_COMMANDS" in text
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=", text)  # nothing fetched, no CDN
    assert not list(page.parent.glob("*.part"))


def test_the_page_names_every_drawn_frame_for_the_hover_labels(page):
    info = info_of(page.read_text())
    for frame in ("table1", "redBall", "stick", "stickTip", "right_wrist_visual0", "torso_collision0"):
        assert frame in info
    assert "{object}" in info["redBall"] and "ssBox" in info["redBall"]
    legend = re.search(r'<div id="lgp-legend">(.*?)</div></div>', page.read_text()).group(1)
    assert "redBall" in legend and "gripper" in legend  # the legend lists frames with logic tags


def test_joint_values_move_the_robot_and_unknown_joints_are_reported(tmp_path):
    runner = CliRunner()
    out = tmp_path / "moved.html"
    assert runner.invoke(main, ["show", str(FIXTURE), "-o", str(out), "--q", "right_s0=0.6",
                                "--q", "right_e1=1.2"]).exit_code == 0
    home = tmp_path / "home.html"
    assert runner.invoke(main, ["show", str(FIXTURE), "-o", str(home)]).exit_code == 0
    assert out.read_text() != home.read_text()
    bad = runner.invoke(main, ["show", str(FIXTURE), "-o", str(tmp_path / "x.html"), "--q", "right_s9=1"])
    assert bad.exit_code == 2 and "no joint with DoFs named 'right_s9'" in bad.output
    assert not (tmp_path / "x.html").exists()
    form = runner.invoke(main, ["show", str(FIXTURE), "--q", "right_s0"])
    assert form.exit_code == 2 and "NAME=VALUE" in form.output


def screenshot(html: Path, png: Path, size: str = "1280,800") -> None:
    with tempfile.TemporaryDirectory() as profile:
        subprocess.run(
            ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-quic",
             "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={profile}", f"--screenshot={png}", f"--window-size={size}",
             "--virtual-time-budget=5000", html.as_uri()],
            check=True, capture_output=True, timeout=120)


@pytest.mark.skipif(shutil.which("chromium") is None,
                    reason="Debian chromium is not installed (.ci/run installs it): cannot render the page")
def test_a_headless_chromium_screenshot_shows_the_robot_and_the_table(page, tmp_path):
    import numpy as np
    from PIL import Image

    png = tmp_path / "scene.png"
    screenshot(page, png)
    pixels = np.asarray(Image.open(png).convert("RGB"), dtype=float)
    r, g, b = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    assert pixels.std() > 20  # not a blank canvas
    red = (r > 90) & (g < 50) & (b < 50)  # Baxter's red links (and the red ball)
    grey = (abs(r - g) < 12) & (abs(g - b) < 12) & (r > 40) & (r < 140)  # the dark grey table
    assert red.mean() > 0.005, f"red pixels {red.mean():.4f}"
    assert grey.mean() > 0.05, f"grey pixels {grey.mean():.4f}"
