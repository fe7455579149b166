"""Shared fixtures: paths of the shipped files and small toy scenes written per test."""

from __future__ import annotations

from pathlib import Path

import pytest

from lgp_cli.optim.process import prepare_process

ROOT = Path(__file__).resolve().parent.parent
DOMAINS = ROOT / "domains"
SCENES = ROOT / "scenes"
FIXTURES = Path(__file__).resolve().parent / "fixtures"

# A table, a gripper frame, an L-hook and a ball: the stick-and-ball problem without the robot,
# so logic tests load in milliseconds.
TOY_SCENE = """
body world { }
shape baxterR (world) { type=marker size=[.05] logical={ gripper } }
shape baxterL (world) { type=marker size=[.05] logical={ gripper } }
body table1 { type=ssBox X=<T t(.8 0 .7)> size=[2. 3. .04 .02] contact logical={ table } }
body nostick { }
shape stick (nostick) { type=ssBox size=[.8 .025 .04 .01] contact logical={ object } }
shape stickTip (nostick) { rel=<T t(.4 .1 0) d(90 0 0 1)> type=ssBox size=[.2 .026 .04 .01] contact
                           logical={ object, pusher } }
joint (table1 nostick) { from=<T t(0 0 .02) t(-.2 -.7 .02)> type=JT_rigid }
body redBall { type=ssBox size=[.06 .06 .06 .03] contact logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(0 .7 .03)> type=JT_rigid }
"""


@pytest.fixture(autouse=True, scope="session")
def _as_lgp_solve_computes():
    prepare_process()


@pytest.fixture
def toy_scene(tmp_path: Path) -> Path:
    path = tmp_path / "toy.g"
    path.write_text(TOY_SCENE)
    return path


def shipped_g_files() -> list[Path]:
    return sorted([*DOMAINS.glob("*.g"), *SCENES.rglob("*.g"), *FIXTURES.rglob("*.g")])
