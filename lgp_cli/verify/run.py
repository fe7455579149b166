"""`lgp verify` as a library call: read a plan, load its scene, run every check, return the Report."""

from __future__ import annotations

from pathlib import Path

from ..kin.world import World
from ..lang.scene import load_scene
from .checks import CHECKS
from .context import build_context
from .plan_file import PlanData, read_plan
from .report import Report, Unchecked

DEFAULT_TOLERANCE = 1e-3  # the optimizer's feasibility tolerance [m, rad, m/s, kg·m/s]
DEFAULT_SUBSTEPS = 1  # collision points inside each interval between slices (1 = the midpoint)


def load_world(scene_path: str | Path) -> World:
    """The scene's World (kinematics and collision geometry); raises LangError or KinError."""
    return World(load_scene(scene_path))


def verify_plan(plan: PlanData, world: World, tolerance: float = DEFAULT_TOLERANCE,
                substeps: int = DEFAULT_SUBSTEPS) -> Report:
    """Every check of CHECKS on a plan already read, against `world` built from the plan's scene."""
    if tolerance <= 0 or substeps < 1:
        raise ValueError("tolerance must be > 0 and substeps >= 1")
    ctx = build_context(plan, world, tolerance, substeps)
    report = Report(str(plan.path), str(plan.scene_path), plan.slices, float(plan.times[-1] - plan.times[0]),
                    tolerance, substeps, warnings=[*plan.warnings, *ctx.motion.warnings])
    for check in CHECKS.values():
        for item in check(ctx):
            if isinstance(item, Unchecked):
                report.unchecked.append(item.note)
            else:
                report.findings.append(item)
    return report


def verify_file(path: str | Path, tolerance: float = DEFAULT_TOLERANCE, substeps: int = DEFAULT_SUBSTEPS,
                world: World | None = None) -> Report:
    """Read `path` and verify it. `world`: one already built from the plan's scene file (saves the scene
    load in batch runs and tests); default: load the scene the plan names. Raises VerifyError (bad plan),
    LangError (bad scene), KinError."""
    plan = read_plan(path)
    return verify_plan(plan, world if world is not None else load_world(plan.scene_path), tolerance, substeps)
