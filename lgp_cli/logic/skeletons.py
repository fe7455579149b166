"""Breadth-first enumeration of symbolic plans: decision sequences that reach (QUIT)."""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass

from .engine import Logic, State, Successor


@dataclass(frozen=True)
class Skeleton:
    """A symbolic plan: its decisions and, per decision, the geometric literals it adds."""

    steps: tuple[Successor, ...]

    @property
    def decisions(self) -> tuple[str, ...]:
        return tuple(str(s.decision) for s in self.steps)

    def __str__(self) -> str:
        return " ".join(self.decisions)

    def __len__(self) -> int:
        return len(self.steps)


@dataclass
class ExpansionStats:
    expanded: int = 0  # nodes whose successors were generated
    generated: int = 0  # child nodes created


def enumerate_skeletons(logic: Logic, start: State, depth: int,
                        stats: ExpansionStats | None = None) -> Iterator[Skeleton]:
    """Plans of at most `depth` decisions, shortest first (breadth-first; a QUIT node is a leaf)."""
    stats = stats if stats is not None else ExpansionStats()
    if logic.is_quit(start):
        yield Skeleton(())
        return
    frontier: deque[tuple[State, tuple[Successor, ...]]] = deque([(start, ())])
    while frontier:
        state, path = frontier.popleft()
        if len(path) >= depth:
            continue
        stats.expanded += 1
        for succ in logic.successors(state):
            stats.generated += 1
            new_path = (*path, succ)
            if succ.quit:
                yield Skeleton(new_path)
            elif len(new_path) < depth:
                frontier.append((succ.state, new_path))
