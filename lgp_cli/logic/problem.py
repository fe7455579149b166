"""A scene and a domain joined: the compiled logic and its start state."""

from __future__ import annotations

from dataclasses import dataclass

from ..lang.domain import Domain
from ..lang.scene import Scene
from .engine import Logic, State
from .scene_facts import scene_facts, scene_symbols


@dataclass
class Problem:
    scene: Scene
    domain: Domain
    logic: Logic
    start: State

    def __repr__(self) -> str:
        return f"Problem({self.scene.path} with {self.domain.path}: {len(self.start)} start facts)"


def make_problem(scene: Scene, domain: Domain, cache_successors: bool = True) -> Problem:
    logic = Logic(domain, extra_symbols=scene_symbols(scene), cache_successors=cache_successors)
    start = logic.initial_state((terms, True) for terms in scene_facts(scene))
    return Problem(scene, domain, logic, start)
