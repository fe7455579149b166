"""What an optimization produces: per-level results and the trajectory, as plain data.

These dataclasses are the contract between the optimizer (which fills them), the writers in
`lgp_cli/output` (plan.json, plan.txt, replay.html) and `lgp verify` (which reads plan.json back).
Units: seconds, metres, radians; poses are `x y z qw qx qy qz` in world coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

LEVELS = ("pose", "sequence", "path")


@dataclass(frozen=True)
class Violation:
    """One constraint left violated: which feature, on which frames, at which slice, by how much."""

    feature: str  # e.g. "touch", "inside", "collision", "joint limit"
    frames: tuple[str, ...]
    slice: int
    amount: float  # > 0; equality: |h|, inequality: max(g, 0) [m, rad or feature units]

    def __str__(self) -> str:
        return f"{self.feature}({' '.join(self.frames)}) at slice {self.slice}: {self.amount:.3g}"


@dataclass(frozen=True)
class LevelResult:
    level: str  # one of LEVELS
    feasible: bool  # max_eq and max_ineq below `tolerance`
    status: str  # the solver's own words, e.g. "Optimal Solution Found."
    cost: float  # sum of squared costs at the solution
    max_eq: float  # largest |h| over all equality rows
    max_ineq: float  # largest max(g, 0) over all inequality rows
    iterations: int
    seconds: float
    tolerance: float
    n_vars: int = 0
    violations: tuple[Violation, ...] = ()  # the worst few, largest first
    timed_out: bool = False  # infeasible only because the time limit came first: undecided
    hopeless: bool = False  # so far off (a wreck) that no other start guess is tried
    overlap: float = 0.0  # [m] the deepest overlap of two shapes left where collisions are only a penalty


@dataclass(frozen=True)
class ModeSegment:
    """Frame `frame` is in mode `kind` (a canonical mode symbol, or "initial" for the scene's own
    attachment) relative to `parent` (None = the world) from slice `start` to slice `end`, inclusive."""

    frame: str
    kind: str
    parent: str | None
    start: int
    end: int


@dataclass(frozen=True)
class Event:
    """A keyframe constraint of the skeleton placed on a slice: touch, inside, above, impulse, ..."""

    symbol: str
    frames: tuple[str, ...]
    slice: int
    action: int  # 1-based index of the action it belongs to


@dataclass
class Trajectory:
    times: np.ndarray  # (T,) [s], strictly increasing; slice 0 is the start configuration
    joint_names: tuple[str, ...]
    joints: np.ndarray  # (T, J) robot joint values [rad or m] in joint_names order
    objects: dict[str, np.ndarray]  # frame name -> (T, 7) world pose of every movable object frame
    modes: tuple[ModeSegment, ...] = ()
    events: tuple[Event, ...] = ()
    keyframes: tuple[int, ...] = ()  # slice index of each action's keyframe, in action order

    def __post_init__(self) -> None:
        T = len(self.times)
        if self.joints.shape != (T, len(self.joint_names)):
            raise ValueError(f"joints has shape {self.joints.shape}, expected {(T, len(self.joint_names))}")
        for name, poses in self.objects.items():
            if poses.shape != (T, 7):
                raise ValueError(f"object {name} has poses of shape {poses.shape}, expected {(T, 7)}")


@dataclass
class Plan:
    """A solved (or failed) skeleton: everything plan.json records."""

    scene: str  # path as given
    domain: str
    actions: tuple[str, ...]  # e.g. ("(grasp baxterR stick)", ...)
    entries: tuple[tuple[str, tuple[str, ...], float, float], ...]  # (symbol, frames, start, end) [phases]
    levels: list[LevelResult] = field(default_factory=list)
    trajectory: Trajectory | None = None  # of the highest level computed
    settings: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)  # [s]: "load", "pose", "sequence", "path", "total"
    search: dict | None = None  # search statistics when the plan came from `lgp solve` without a skeleton
    solutions: dict = field(default_factory=dict, repr=False)  # level -> decision vector x (not written out)
    multipliers: dict = field(default_factory=dict, repr=False)  # keyframe level -> its augmented-Lagrangian
    # state (optim.nlp.Multipliers), which the next level continues (not written out)
    resume: object | None = field(default=None, repr=False)  # a path level that ran out of time: where
    # it stopped (optim.solve.PathResume), which a retry given this plan as `earlier` continues (not written out)

    @property
    def feasible(self) -> bool:
        return bool(self.levels) and self.levels[-1].feasible

    @property
    def cost(self) -> float:
        return self.levels[-1].cost if self.levels else float("inf")
