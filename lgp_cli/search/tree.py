"""The search tree: one node per skeleton prefix, with its logic state and the bounds computed on it."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..logic.engine import State, Successor
from ..optim.result import LevelResult


@dataclass(eq=False)
class Node:
    id: int
    parent: Node | None
    step: Successor | None  # the decision that led here (None at the root)
    state: State
    depth: int
    revisits: int = 0  # steps on the path back to a logic state met before on it (a loop: `Search.rank`)
    launches: int = 0  # decisions on the path that set objects the goal does not name moving (`Search.rank`)
    goal_chain: tuple[str, ...] = ()  # the decisions on the path that name an object of the goal (`GOAL_CHAIN_RANK`)
    children: list[Node] = field(default_factory=list)
    expanded: bool = False
    infeasible: bool = False
    why: str = ""  # the first reason this node (or an ancestor) was ruled out
    results: dict[str, LevelResult] = field(default_factory=dict)
    known_after: dict[str, float] = field(default_factory=dict)  # level -> [s] since the search began

    @property
    def terminal(self) -> bool:
        return self.step is not None and self.step.quit

    @property
    def decision(self) -> str:
        return str(self.step.decision) if self.step is not None else ""

    def path(self) -> list[Node]:
        """Root to this node, root excluded."""
        out: list[Node] = []
        node: Node | None = self
        while node is not None and node.step is not None:
            out.append(node)
            node = node.parent
        return out[::-1]

    def skeleton(self) -> tuple[str, ...]:
        return tuple(n.decision for n in self.path())

    def subtree(self) -> list[Node]:
        out, stack = [], [self]
        while stack:
            node = stack.pop()
            out.append(node)
            stack.extend(node.children)
        return out

    def __repr__(self) -> str:
        flags = "T" if self.terminal else ""
        flags += "x" if self.infeasible else ""
        return f"Node({self.id} {' '.join(self.skeleton()) or 'root'} {flags})"
