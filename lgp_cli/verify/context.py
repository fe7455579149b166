"""Everything a check reads, built once per plan: the plan data, the scene's world, the motion and its
poses at every slice, the scene's start poses, masses and the tolerance."""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..kin.world import World
from ..lang.scene import DEFAULT_MASS, Scene
from .errors import VerifyError
from .geometry import Group, group_of
from .motion import Motion, Points, Snapshot, home_snapshot
from .plan_file import KeyEvent, Physics, PlanData, Segment

MODE_KINDS = ("stable", "stableOn", "dynamic", "dynamicOn", "initial")


@dataclass(eq=False)
class Context:
    """The inputs of every check (see module docstring); `slices` holds poses at the T plan slices."""

    plan: PlanData
    world: World
    motion: Motion
    tolerance: float
    substeps: int

    @property
    def scene(self) -> Scene:
        return self.world.scene

    @property
    def physics(self) -> Physics:
        return self.plan.physics

    @property
    def times(self) -> np.ndarray:
        return self.plan.times

    @cached_property
    def slices(self) -> Snapshot:
        return self.motion.at(Points.slices(self.plan.slices))

    @cached_property
    def home(self) -> Snapshot:
        return home_snapshot(self.world.model, self.world.home)

    def segments(self, *kinds: str) -> list[Segment]:
        return [m for m in self.plan.modes if m.kind in kinds]

    def events(self, symbol: str) -> list[KeyEvent]:
        return [e for e in self.plan.events if e.symbol == symbol]

    def physics_span(self, seg: Segment) -> tuple[int, int] | None:
        """Slices (first, last) whose positions enter a dynamic mode's finite differences, or None if too
        few: the mode's own slices, and the slice before it (the release: velocity may not jump when
        the frame is let go) unless an impulse on the frame at that slice or the mode's first changes it."""
        hits = {e.slice for e in self.events("impulse") if seg.frame in e.frames}
        first = seg.start - 1 if seg.start >= 1 and not hits & {seg.start - 1, seg.start} else seg.start
        return (first, seg.end) if seg.end - first >= 2 else None

    def mass(self, frame: str) -> float:
        """[kg] from the scene's `mass=`, default lgp_cli.lang.scene.DEFAULT_MASS."""
        m = self.scene.frames[frame].mass
        return float(m) if m is not None else DEFAULT_MASS

    def group(self, frame: str) -> Group:
        return group_of(self.world.model, self.motion.is_robot, frame)


def _check_names(plan: PlanData, scene: Scene) -> None:
    def need(name: str, where: str) -> None:
        if name not in scene.frames:
            close = difflib.get_close_matches(name, list(scene.frames), n=3)
            hint = f"; did you mean {', '.join(close)}?" if close else ""
            raise VerifyError(f"{plan.path}: {where} names frame '{name}', which is not in the scene "
                              f"{plan.scene_path}{hint}")

    for i, m in enumerate(plan.modes):
        need(m.frame, f"trajectory.modes[{i}]")
        if m.parent is not None:
            need(m.parent, f"trajectory.modes[{i}]")
    for i, e in enumerate(plan.events):
        for f in e.frames:
            need(f, f"trajectory.events[{i}] ({e.symbol})")


def build_context(plan: PlanData, world: World, tolerance: float, substeps: int) -> Context:
    """Check the plan's names against the scene and set up the motion; raises VerifyError."""
    _check_names(plan, world.scene)
    shaped = frozenset(f.name for f in world.scene.frames.values() if f.shape is not None)
    motion = Motion(world.model, world.home, plan, shaped, world.scene)
    return Context(plan, world, motion, tolerance, substeps)
