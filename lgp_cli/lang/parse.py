"""Reading `.g` text into a Graph: Lark parse, parent resolution, Include, Delete and Edit.

Processing follows RAI's `Graph::read`: Include splices the included file in place, Delete removes
matching nodes read so far, and Edit nodes are merged into their targets once the file (or
subgraph) has been read completely.
"""

from __future__ import annotations

import difflib
import functools
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import lark

from ..errors import LangError, SourcePos
from .graph import Angle, FileToken, Graph, Node, Value

# An expander turns a special statement (e.g. `robot`) into `.g` text read in its place.
Expander = Callable[[Node], "Expansion"]


@dataclass(frozen=True)
class Expansion:
    text: str
    origin: str  # shown as the file name in errors inside the generated text


_TERMINAL_NAMES = {
    "KEYS": "a name",
    "PARENT_WORD": "a name",
    "NUMBER": "a number",
    "WORD": "a word",
    "STRING": 'a "string"',
    "FILE": "a 'file name'",
    "ANGLE": "a <...> value",
    "LPAR": "'('",
    "RPAR": "')'",
    "LBRACE": "'{'",
    "RBRACE": "'}'",
    "LSQB": "'['",
    "RSQB": "']'",
    "EQUAL": "'='",
    "COLON": "':'",
    "BANG": "'!'",
    "TILDE": "'~'",
    "COMMA": "','",
    "SEMICOLON": "';'",
    "_NL": "end of line",
    "$END": "end of file",
}


@functools.lru_cache(maxsize=1)
def _parser() -> lark.Lark:
    grammar = resources.files("lgp_cli.grammar").joinpath("g.lark").read_text()
    return lark.Lark(grammar, parser="lalr", lexer="contextual", propagate_positions=True)


def _describe(expected: set[str]) -> str:
    names = sorted({_TERMINAL_NAMES.get(e, e) for e in expected})
    return ", ".join(names)


def _unclosed_bracket(text: str) -> tuple[int, int, str] | None:
    """Line, column and character of the last bracket left open, ignoring strings and comments."""
    stack: list[tuple[int, int, str]] = []
    pairs = {")": "(", "]": "[", "}": "{"}
    line, col, quote = 1, 0, ""
    in_comment = False
    for ch in text:
        col += 1
        if ch == "\n":
            line, col, in_comment = line + 1, 0, False
            continue
        if in_comment:
            continue
        if quote:
            quote = "" if ch == quote else quote
            continue
        if ch in "\"'":
            quote = ch
        elif ch == "<":
            quote = ">"
        elif ch == "#":
            in_comment = True
        elif ch in "([{":
            stack.append((line, col, ch))
        elif ch in ")]}" and stack and stack[-1][2] == pairs[ch]:
            stack.pop()
    return stack[-1] if stack else None


@dataclass
class _Source:
    path: str
    text: str
    lines: list[str] = field(init=False)

    def __post_init__(self) -> None:
        self.lines = self.text.splitlines()

    def pos(self, line: int, col: int) -> SourcePos:
        text = self.lines[line - 1] if 0 < line <= len(self.lines) else ""
        return SourcePos(self.path, line, col, text)


class _Reader:
    def __init__(self, expanders: Mapping[str, Expander]) -> None:
        self.expanders = expanders
        self.include_stack: list[str] = []
        self.warnings: list[str] = []

    # -- entry points ------------------------------------------------------------------
    def read_file(self, path: str | Path, graph: Graph, at: SourcePos | None = None) -> None:
        path = os.path.normpath(str(path))
        if path in self.include_stack:
            raise LangError(f"'{path}' includes itself (through {' -> '.join(self.include_stack)})", at)
        try:
            text = Path(path).read_text()
        except FileNotFoundError:
            raise LangError(f"no such file: '{path}'", at) from None
        except (OSError, UnicodeDecodeError) as exc:
            raise LangError(f"cannot read '{path}': {exc}", at) from None
        self.include_stack.append(path)
        try:
            self.read_text(text, path, graph)
        finally:
            self.include_stack.pop()

    def read_text(self, text: str, path: str, graph: Graph) -> None:
        src = _Source(path, text)
        tree = self._parse(src)
        self._read_items(tree.children, graph, src)

    # -- parsing -----------------------------------------------------------------------
    def _parse(self, src: _Source) -> lark.Tree:
        try:
            return _parser().parse(src.text + "\n")
        except lark.UnexpectedToken as exc:
            token = exc.token
            if token.type == "$END":
                open_ = _unclosed_bracket(src.text)
                if open_ is not None:
                    line, col, ch = open_
                    raise LangError(f"'{ch}' is never closed", src.pos(line, col)) from None
                line = len(src.lines) or 1
                raise LangError(
                    f"unexpected end of file; expected {_describe(exc.expected)}",
                    src.pos(line, len(src.lines[-1]) + 1 if src.lines else 1),
                ) from None
            shown = "end of line" if token.type == "_NL" else f"'{token}'"
            raise LangError(
                f"unexpected {shown}; expected {_describe(exc.expected)}",
                src.pos(token.line, token.column),
            ) from None
        except lark.UnexpectedCharacters as exc:
            raise LangError(
                f"unexpected character {src.text[exc.pos_in_stream]!r}", src.pos(exc.line, exc.column)
            ) from None
        except lark.UnexpectedEOF as exc:  # pragma: no cover - LALR reports UnexpectedToken
            raise LangError(f"unexpected end of file; expected {_describe(set(exc.expected))}") from None

    # -- building ----------------------------------------------------------------------
    def _read_items(self, items: list, graph: Graph, src: _Source) -> None:
        first_new = len(graph.nodes)
        for item in items:
            if self._read_node(item, graph, src) == "Quit":
                break
        edits = [n for n in graph.nodes[first_new:] if n.keys and n.keys[0] == "Edit"]
        for edit in edits:
            self._apply_edit(edit, graph)

    def _read_node(self, tree: lark.Tree, graph: Graph, src: _Source) -> str | None:
        meta = tree.meta
        pos = src.pos(meta.line, meta.column)
        children = list(tree.children)
        keys: list[str] = []
        if tree.data == "keyed_node":
            keys_token = children.pop(0)
            keys = [k.strip('"') for k in str(keys_token).split()]
        parents: list[Node] = []
        words: list[lark.Token] = []
        if children and isinstance(children[0], lark.Tree) and children[0].data == "parents":
            words = [p.children[0] for p in children.pop(0).children]
            parents = [self._resolve(w, graph, src) for w in words]
        value_tree = children[0] if children else None

        if keys == ["Quit"]:
            return "Quit"
        node = Node(keys, parents, True, pos)
        node.parent_words = [str(w) for w in words] if parents else []
        graph.append(node)  # before the value: a rule's body may name the rule itself
        if value_tree is not None:
            node.value = self._value(value_tree, graph, src, owner=node)

        if keys == ["Include"] or keys == ["ChDir"]:
            graph.remove(node)
            if keys == ["Include"]:
                self.read_file(self._include_path(node, src), graph, at=pos)
        elif keys and keys[0] == "Delete":
            graph.remove(node)
            targets = keys[1:] if len(keys) > 1 else [node.value] if isinstance(node.value, str) else []
            if not targets:
                raise LangError("Delete needs the keys of the nodes to delete", pos)
            for victim in graph.find_all(*targets):
                graph.remove(victim)
        elif keys and keys[0] in self.expanders and graph.owner is None:
            expansion = self.expanders[keys[0]](node)
            self.read_text(expansion.text, expansion.origin, graph)
        return None

    def _include_path(self, node: Node, src: _Source) -> str:
        value = node.value
        if isinstance(value, FileToken):
            return value.resolved()
        if isinstance(value, (Angle, str)):
            name = value.text if isinstance(value, Angle) else value
            return os.path.join(os.path.dirname(src.path), name)
        raise LangError("Include needs a file name: Include='file.g'", node.pos)

    def _resolve(self, token: lark.Token, graph: Graph, src: _Source) -> Node:
        word = str(token)
        hit = graph.resolve(word)
        if hit is not None:
            return hit
        if word.startswith("-") and word[1:].isdigit() and int(word[1:]) <= len(graph.nodes):
            return graph.nodes[int(word)]
        names: set[str] = set()
        scope: Graph | None = graph
        while scope is not None:
            names.update(k for n in scope.nodes for k in n.keys)
            scope = scope.enclosing
        close = difflib.get_close_matches(word, sorted(names), n=3)
        hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
        raise LangError(f"unknown name '{word}' (not declared before this line){hint}",
                        src.pos(token.line, token.column))

    def _value(self, tree: lark.Tree, graph: Graph, src: _Source, owner: Node) -> Value:
        kind = tree.data
        if kind == "subgraph":
            sub = Graph(owner=owner)
            owner.value = sub
            self._read_items(tree.children, sub, src)
            return sub
        if kind == "array":
            return self._array(tree, src)
        return self._scalar(tree, src)

    def _scalar(self, tree: lark.Tree, src: _Source) -> Value:
        kind = tree.data
        if kind == "bang":
            return False
        if kind == "tilde":
            return True
        token = tree.children[0]
        text = str(token)
        if kind == "number":
            return float(text)
        if kind == "word":
            return {"true": True, "false": False, "True": True, "False": False}.get(text, text)
        if kind == "string":
            return text[1:-1]
        if kind == "file":
            return FileToken(text[1:-1], os.path.dirname(src.path))
        if kind == "angle":
            return Angle(text[1:-1].strip())
        raise AssertionError(f"unhandled value kind {kind}")  # pragma: no cover

    def _array(self, tree: lark.Tree, src: _Source) -> tuple:
        items: list = []
        for child in tree.children:
            if child.data == "array":
                items.append(self._array(child, src))
            else:
                items.append(self._scalar(lark.Tree(child.data.removeprefix("element_"), child.children), src))
        kinds = {tuple if isinstance(v, tuple) else float if isinstance(v, float) else str for v in items}
        if len(kinds) > 1:
            raise LangError("an array mixes numbers, words and sub-arrays", src.pos(tree.meta.line, tree.meta.column))
        if any(isinstance(v, bool) for v in items):
            return tuple(str(v).lower() if isinstance(v, bool) else v for v in items)
        return tuple(items)

    # -- Edit --------------------------------------------------------------------------
    def _apply_edit(self, edit: Node, graph: Graph) -> None:
        graph.remove(edit)
        if edit.parents:
            targets = list(edit.parents)
        else:
            words = edit.keys[1:]
            targets = [n for n in graph.find_all(*words)
                       if n.keys[:1] != ["Edit"] and isinstance(n.value, Graph) == isinstance(edit.value, Graph)]
        if not targets:
            where = f" ({edit.pos})" if edit.pos else ""
            self.warnings.append(f"Edit {' '.join(edit.keys[1:])}{where} matches no node; ignored")
            return
        for target in targets:
            _merge_into(target, edit.value)


def _merge_into(target: Node, value: Value) -> None:
    if isinstance(target.value, Graph) and isinstance(value, Graph):
        for entry in list(value.nodes):
            same = next((n for n in target.value.nodes if n.keys == entry.keys
                         and isinstance(n.value, Graph) == isinstance(entry.value, Graph)), None)
            if same is None:
                copy = Node(list(entry.keys), list(entry.parents), entry.value, entry.pos)
                target.value.append(copy)
                if isinstance(copy.value, Graph):
                    copy.value.owner = copy
            elif isinstance(same.value, Graph) and isinstance(entry.value, Graph):
                _merge_into(same, entry.value)
            else:
                same.value = entry.value
                same.parents = list(entry.parents)
    else:
        target.value = value


def read_graph(path: str | Path, expanders: Mapping[str, Expander] | None = None) -> Graph:
    """Read a `.g` file (with its includes) into a Graph; raises LangError with the position."""
    reader = _Reader(expanders or {})
    graph = Graph()
    reader.read_file(path, graph)
    graph.warnings = reader.warnings
    return graph


def parse_graph(text: str, path: str = "<string>", expanders: Mapping[str, Expander] | None = None) -> Graph:
    """Read `.g` text; includes are resolved relative to the directory of `path`."""
    reader = _Reader(expanders or {})
    graph = Graph()
    reader.read_text(text, path, graph)
    graph.warnings = reader.warnings
    return graph
