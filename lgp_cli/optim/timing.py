"""Time slicing: the slices of each optimization level and when each action's keyframe happens.

Action k (1-based) ends phase k. Phase k lasts the action's duration D_k [s]. The path level has
`steps` slices per phase, the pose and sequence levels one (the keyframe). Slice -1 (and -2 at the path
level) are prefix slices holding the start configuration at time 0; they are not optimized.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

# Phase durations [s] per action: the time from the previous keyframe to this one. A throw's phase is
# the wind-up and release; a landing's (place3) is the flight before it, and `drop` the fall of a piece
# broken off (let go at rest: 0.3 s is a fall of 0.44 m). `--duration` overrides.
DEFAULT_DURATIONS: dict[str, float] = {
    "grasp": 1.5, "handover": 1.5, "place": 1.5, "graspSlide": 1.5, "push": 1.5, "slideAlong": 1.5,
    "attach": 1.5, "break": 1.0, "hit": 1.0, "hitSlide": 1.0, "hitSlideAndSit": 1.0,
    "throw": 1.2, "place3": 0.8, "drop": 0.3,
}
FALLBACK_DURATION = 1.5  # [s] for actions not listed


def durations_for(actions: Sequence[str], overrides: Mapping[str, float] | None = None,
                  landings: Collection[int] = ()) -> tuple[float, ...]:
    """Phase durations [s] for action names, the overrides winning over the defaults; the actions
    numbered (from 1) in `landings` end a fall from rest and last `drop`."""
    table = {**DEFAULT_DURATIONS, **(overrides or {})}
    return tuple(float(table["drop"] if k in landings else table.get(a, FALLBACK_DURATION))
                 for k, a in enumerate(actions, start=1))


@dataclass(frozen=True)
class TimeGrid:
    level: str
    times: np.ndarray  # (T,) [s] time of each decision slice
    keyframes: tuple[int, ...]  # slice of each action's keyframe
    steps: int  # slices per phase
    order: int  # 1: velocities (pose, sequence), 2: accelerations (path)

    @property
    def T(self) -> int:
        return len(self.times)

    def slice_of(self, phase: float) -> int:
        """The slice at a time given in phases (phase k's end = keyframe k); phase 0 -> -1 (prefix)."""
        s = int(math.floor(phase * self.steps + 0.5)) - 1
        return min(max(s, -1), self.T - 1)

    def dt(self) -> np.ndarray:
        """(T,) [s] time from the previous slice (the prefix is at time 0)."""
        return np.diff(np.concatenate(([0.0], self.times)))

    def __repr__(self) -> str:
        return f"TimeGrid({self.level}: {self.T} slices, {self.steps}/phase, order {self.order})"


def make_grid(level: str, durations: Sequence[float], steps: int = 10) -> TimeGrid:
    """The slices of `level` ("pose", "sequence" or "path") for phases of the given durations [s]."""
    if level not in ("pose", "sequence", "path"):
        raise ValueError(f"unknown level '{level}'; known: pose, sequence, path")
    n = steps if level == "path" else 1
    ends = np.cumsum(durations)
    starts = ends - np.asarray(durations)
    times = np.concatenate([start + (np.arange(n) + 1.0) * (end - start) / n for start, end in zip(starts, ends)])
    keyframes = tuple(k * n - 1 for k in range(1, len(durations) + 1))
    return TimeGrid(level, times, keyframes, n, 2 if level == "path" else 1)
