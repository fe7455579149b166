"""The project's error hierarchy: one root type, one subclass per layer.

Only the CLI turns an error into an exit status; library code raises.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class SourcePos:
    """A place in an input file (1-based line and column), with the text of that line."""

    path: str
    line: int
    col: int
    text: str = ""

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.col}"


class LgpError(Exception):
    """Root of every error the planner raises on purpose."""


class LangError(LgpError):
    """Bad input file: syntax, unknown names, wrong attributes. Carries the position."""

    def __init__(self, message: str, pos: SourcePos | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.pos = pos

    def __str__(self) -> str:
        if self.pos is None:
            return self.message
        out = f"{self.pos}: {self.message}"
        if self.pos.text:
            line = self.pos.text.rstrip("\n").expandtabs(1)
            out += f"\n    {line}\n    {' ' * max(self.pos.col - 1, 0)}^"
        return out


class LogicError(LgpError):
    """A domain that is well-formed as a file but meaningless as logic."""


def source_line(path: str | Path, line: int, text: str | None = None) -> str:
    """The text of line `line` (1-based) of a file, or '' when unavailable."""
    try:
        lines = (text if text is not None else Path(path).read_text()).splitlines()
    except OSError:
        return ""
    return lines[line - 1] if 0 < line <= len(lines) else ""
