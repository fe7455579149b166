"""The Graph model behind every `.g` file: an ordered list of nodes with keys, parents and a value.

A node's parents are references to earlier nodes (so a Graph is a hypergraph); logic literals such
as `(gripper X)` are keyless nodes whose parents are the predicate and its arguments.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Union

from ..errors import SourcePos


@dataclass(frozen=True)
class FileToken:
    """A `'path'` value: a file name, resolved relative to the directory of the file it was read in."""

    path: str
    base: str = ""

    def resolved(self) -> str:
        import os

        return self.path if os.path.isabs(self.path) or not self.base else os.path.join(self.base, self.path)


@dataclass(frozen=True)
class Angle:
    """A `<...>` value: a transform literal (`<T t(0 0 1)>`, OLD) or a file name (`<x.g>`, NEW)."""

    text: str


Value = Union[bool, float, str, FileToken, Angle, tuple, "Graph"]


@dataclass(eq=False)
class Node:
    keys: list[str]
    parents: list[Node]
    value: Value
    pos: SourcePos | None = None
    graph: Graph | None = field(default=None, repr=False)
    parent_words: list[str] = field(default_factory=list, repr=False)  # as written, for printing

    @property
    def key(self) -> str:
        """The node's name: its last key (RAI's convention), or '' for a keyless node."""
        return self.keys[-1] if self.keys else ""

    def matches(self, *words: str) -> bool:
        return all(w in self.keys for w in words)

    def address(self) -> tuple[int, ...]:
        """Indices from the root graph down to this node; identifies a node independent of names."""
        path: list[int] = []
        node: Node | None = self
        while node is not None and node.graph is not None:
            path.append(node.graph.nodes.index(node))
            node = node.graph.owner
        return tuple(reversed(path))

    def __repr__(self) -> str:
        parents = f"({' '.join(p.key for p in self.parents)})" if self.parents else ""
        return f"Node({' '.join(self.keys)}{parents}={format_value(self.value, 0)})"


class Graph:
    """An ordered node list; a subgraph knows the node that owns it, so name lookup can go upwards."""

    def __init__(self, owner: Node | None = None) -> None:
        self.nodes: list[Node] = []
        self.owner = owner
        self.warnings: list[str] = []  # non-fatal remarks from reading (root graph only)

    def __iter__(self) -> Iterator[Node]:
        return iter(self.nodes)

    def __len__(self) -> int:
        return len(self.nodes)

    def __repr__(self) -> str:
        return f"Graph({len(self.nodes)} nodes)"

    def append(self, node: Node) -> Node:
        node.graph = self
        self.nodes.append(node)
        return node

    def remove(self, node: Node) -> None:
        self.nodes.remove(node)
        node.graph = None

    @property
    def enclosing(self) -> Graph | None:
        return self.owner.graph if self.owner is not None else None

    def find(self, *words: str) -> Node | None:
        """The first node carrying all `words` as keys, in this graph only."""
        for node in self.nodes:
            if node.matches(*words):
                return node
        return None

    def find_all(self, *words: str) -> list[Node]:
        return [n for n in self.nodes if n.matches(*words)]

    def resolve(self, word: str) -> Node | None:
        """RAI's parent lookup: the first node with key `word` here, else in the enclosing graphs."""
        graph: Graph | None = self
        while graph is not None:
            hit = graph.find(word)
            if hit is not None:
                return hit
            graph = graph.enclosing
        return None

    def get(self, key: str, default: Value | None = None) -> Value | None:
        node = self.find(key)
        return default if node is None else node.value

    def keys(self) -> list[str]:
        return [n.key for n in self.nodes]


# --------------------------------------------------------------------------- printing

_BARE_WORD = re.compile(r"[A-Za-z_][^\s,;()\[\]{}=:!'\"<>#~]*\Z")
_KEY_WORD = re.compile(r"[^\s,;()\[\]{}=:!'\"<>#~]+\Z")


def format_number(x: float) -> str:
    if math.isfinite(x) and x == int(x) and abs(x) < 1e15:
        return str(int(x))
    return repr(x)


def format_value(value: Value, indent: int) -> str:
    """The value as it would follow `key=` in a file."""
    if value is True:
        return "true"
    if value is False:
        return "false"
    if isinstance(value, float):
        return format_number(value)
    if isinstance(value, str):
        return value if _BARE_WORD.match(value) and value not in ("true", "false") else f'"{value}"'
    if isinstance(value, FileToken):
        return f"'{value.path}'"
    if isinstance(value, Angle):
        return f"<{value.text}>"
    if isinstance(value, tuple):
        return "[" + " ".join(format_value(v, indent) for v in value) + "]"
    if isinstance(value, Graph):
        if not value.nodes:
            return "{ }"
        inner = format_graph(value, indent + 2)
        return "{\n" + inner + " " * indent + "}"
    raise TypeError(f"cannot format value of type {type(value).__name__}")


def _parent_ref(parent: Node, here: Graph, before: int, written: str | None) -> str:
    """A word that resolves to `parent` from position `before` of graph `here`."""
    candidates = ([written] if written and not written.startswith("-") else []) + list(reversed(parent.keys))
    for word in candidates:
        graph: Graph | None = here
        limit = before
        while graph is not None:
            hit = next((n for n in graph.nodes[:limit] if word in n.keys), None)
            if hit is not None:
                break
            owner = graph.owner
            graph = graph.enclosing
            limit = graph.nodes.index(owner) + 1 if graph is not None and owner is not None else 0
        if hit is parent:
            return word
    if parent.graph is here and parent in here.nodes[:before]:
        return str(here.nodes.index(parent) - before)
    raise ValueError(f"no name resolves to parent {parent!r}")


def format_graph(graph: Graph, indent: int = 0) -> str:
    """Text that parses back to an equal Graph (see `graphs_equal`)."""
    lines = []
    for i, node in enumerate(graph.nodes):
        keys = " ".join(k if _KEY_WORD.match(k) else f'"{k}"' for k in node.keys)
        parents = ""
        if node.parents:
            written = node.parent_words if len(node.parent_words) == len(node.parents) else [None] * len(node.parents)
            parents = "(" + " ".join(_parent_ref(p, graph, i, w) for p, w in zip(node.parents, written)) + ")"
        head = keys + (" " if len(node.keys) > 1 and parents else "") + parents
        if node.value is True:
            text = head if head else "()"
        elif node.value is False:
            text = head + "!"
        elif isinstance(node.value, Graph):
            text = (head + " " if head else "") + format_value(node.value, indent)
        else:
            text = (head + "=" if head else "") + format_value(node.value, indent)
        lines.append(" " * indent + text + "\n")
    return "".join(lines)


def graphs_equal(a: Graph, b: Graph) -> bool:
    """Structural equality: same keys, same values, parents at the same addresses."""
    if len(a.nodes) != len(b.nodes):
        return False
    for x, y in zip(a.nodes, b.nodes):
        if x.keys != y.keys:
            return False
        if [p.address() for p in x.parents] != [p.address() for p in y.parents]:
            return False
        if isinstance(x.value, Graph) or isinstance(y.value, Graph):
            if not (isinstance(x.value, Graph) and isinstance(y.value, Graph)):
                return False
            if not graphs_equal(x.value, y.value):
                return False
        elif isinstance(x.value, FileToken) and isinstance(y.value, FileToken):
            if x.value.path != y.value.path:
                return False
        elif type(x.value) is not type(y.value) or x.value != y.value:
            return False
    return True
