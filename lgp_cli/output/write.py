"""Write a plan's output folder (plan.json, plan.txt, replay.html) so that a failure leaves nothing half done.

Everything is written into a fresh temporary folder next to OUTDIR (same file system), which then
becomes OUTDIR by one rename. If OUTDIR already exists, each finished file replaces its old version by
an atomic rename and other files in OUTDIR are left alone. On any error the temporary folder is removed
and OUTDIR is as before.
"""

from __future__ import annotations

import os
import secrets
import shutil
from pathlib import Path

from ..kin.meshes import MeshLibrary
from ..lang.scene import Scene
from ..optim.result import Plan
from .meshcat_shapes import DEFAULT_BUDGET, MeshBudget
from .plan_json import OutputError, dumps_plan, plan_document
from .plan_text import plan_text
from .replay import replay_html

FILES = ("plan.json", "plan.txt", "replay.html")


def write_plan(plan: Plan, outdir: str | Path, scene: Scene, budget: MeshBudget = DEFAULT_BUDGET,
               meshes: MeshLibrary | None = None) -> list[Path]:
    """Write OUTDIR/plan.json, plan.txt and replay.html (`scene`: the loaded scene the plan was
    optimized in, for the replay; `meshes`: a library shared by the plans of one scene, so that
    its robot's mesh files are read once, not once per plan). Returns the three paths; raises
    OutputError (or the renderer's error) with OUTDIR untouched."""
    outdir = Path(outdir)
    target = Path(os.path.abspath(outdir))
    if target.exists() and not target.is_dir():
        raise OutputError(f"output folder {outdir} exists and is not a folder")
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.parent / f".{target.name}.{os.getpid()}.{secrets.token_hex(4)}.part"
        tmp.mkdir()  # normal permissions (mkdtemp's would be 0700)
    except OSError as exc:
        raise OutputError(f"cannot create the output folder {outdir}: {exc.strerror or exc}") from None
    try:
        (tmp / "plan.json").write_text(dumps_plan(plan_document(plan)), encoding="utf-8")
        (tmp / "plan.txt").write_text(plan_text(plan), encoding="utf-8")
        (tmp / "replay.html").write_text(replay_html(plan, scene, budget, meshes), encoding="utf-8")
        _publish(tmp, target)
    except OSError as exc:
        raise OutputError(f"cannot write the plan to {outdir}: {exc.strerror or exc}") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return [outdir / name for name in FILES]


def _publish(tmp: Path, outdir: Path) -> None:
    """Make the finished files of `tmp` the contents of OUTDIR."""
    if not outdir.exists():
        try:
            tmp.rename(outdir)
            return
        except OSError:
            if not outdir.is_dir():  # lost a race with a folder created meanwhile: fall through to replace
                raise
    for name in FILES:
        os.replace(tmp / name, outdir / name)

