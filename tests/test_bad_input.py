"""Bad input: `path:line:col: message`, the line with a caret, exit status 2, no traceback."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner
from conftest import DOMAINS, TOY_SCENE

from lgp_cli.cli import main

MINIMAL_DOMAIN = """
QUIT, ANY, INFEASIBLE
geo, stable, inside
gripper, object, held
redBall
Rule { { (held redBall) } { (QUIT) } }
"""

# (what is wrong, file kind, text, message fragment, line, column)
SCENE_CASES = [
    ("unclosed brace", "body a { type=box size=[1 1 1]\nbody b { }\n", "'{' is never closed", 1, 8),
    ("value on the next line", "body a {\n  size=\n  [1 2 3] }\n", "unexpected end of line", 2, 8),
    ("unknown parent", "shape s (nothere) { type=box size=[1 1 1] }\n", "unknown name 'nothere'", 1, 10),
    ("unknown parent with a hint", "body table { }\nshape s (tabel) { type=box size=[1 1 1] }\n",
     "did you mean 'table'", 2, 10),
    ("missing include", "Include='nothere.g'\n", "no such file", 1, 1),
    ("wrong arity of color", "body a { type=box size=[1 1 1] color=[1 0] }\n", "'color' takes 3 or 4 numbers",
     1, 32),
    ("unknown shape type", "body a { type=ST_bx size=[1 2 3] }\n", "unknown shape type 'ST_bx'; known: ST_box", 1, 10),
    ("unknown joint type", "body a { }\nbody b { }\njoint (a b) { type=JT_hinge }\n",
     "unknown joint type 'JT_hinge'", 3, 15),
    ("ssBox needs a radius", "body a { type=ssBox size=[1 1 1] }\n", "a ssBox needs size with 4 numbers", 1, 21),
    ("bad transform", "body a { X=<T t(1 2)> }\n", "t(...) takes 3 numbers", 1, 10),
    ("unknown transform op", "body a { X=<T z(1 2 3)> }\n", "unknown transform operation 'z", 1, 10),
    ("mixed array", "body a { type=box size=[1 a 3] }\n", "an array mixes numbers", 1, 24),
    ("joint q arity", "body a { }\nbody b { }\njoint (a b) { type=hingeX q=[1 2] }\n",
     "has 1 degrees of freedom; q has 2", 3, 27),
    ("joint with one parent", "body a { }\njoint (a) { type=rigid }\n", "takes 2 parent(s)", 2, 1),
    ("frame defined twice", "body a { }\nbody a { }\n", "frame 'a' is defined twice", 2, 1),
    ("unknown statement", "bdy a { }\n", "unknown scene statement 'bdy a'", 1, 1),
    ("stray character", "body a { type=box size=[1 1 1] } }\n", "unexpected '}'", 1, 34),
    ("unknown robot package", "robot r { urdf='package://nothere/robot.urdf' }\n", "cannot find package://nothere",
     1, 1),
]

DOMAIN_CASES = [
    ("unknown geometric symbol", MINIMAL_DOMAIN + "DecisionRule g {\n  X, Y\n  { (gripper X) (object Y) }\n"
     "  { geo(stabel X Y) }\n}\n", "unknown name 'stabel'", 10, 9),
    ("geometric symbol declared but not in the vocabulary", MINIMAL_DOMAIN.replace("stable", "stabel")
     + "DecisionRule g {\n  X, Y\n  { (gripper X) (object Y) }\n  { geo(stabel X Y) }\n}\n",
     "unknown geometric symbol 'stabel'; known: stable", 10, 5),
    ("geo arity", MINIMAL_DOMAIN + "DecisionRule g {\n  X, Y\n  { (gripper X) (object Y) }\n"
     "  { geo(stable X) }\n}\n", "geo(stable ...) takes 2 frame(s), got 1", 10, 5),
    ("unconstrained variable", MINIMAL_DOMAIN + "DecisionRule g {\n  X, Y\n  { (gripper X) (held Y)! }\n"
     "  { (held X) }\n}\n", "variable Y of the decision rule 'g' appears in no positive precondition", 7, 1),
    ("unknown komo symbol", MINIMAL_DOMAIN + "komo, effFre\nDecisionRule g {\n  X, Y\n  { (gripper X) (object Y) }\n"
     "  { komo(effFre X Y) }\n}\n", "unknown komo symbol 'effFre'", 11, 5),
    ("variables then a named graph", MINIMAL_DOMAIN + "Rule { X { (held X) } { (QUIT) } }\n",
     "end the variable list with a comma", 7, 8),
    ("fact outside START_STATE", MINIMAL_DOMAIN + "(held redBall)\n", "a fact outside START_STATE", 7, 1),
    ("two symbols on one line", "QUIT ANY\n", "one node with 2 names", 1, 1),
    ("unknown FOL_World parameter", "FOL_World { hasWiat=false }\n", "unknown FOL_World parameter 'hasWiat'", 1, 13),
    ("duration of no action", MINIMAL_DOMAIN + "Durations { thorw=1.2 }\n", "'thorw' is no decision rule", 7, 13),
    ("duration not positive", MINIMAL_DOMAIN + "Durations { throw=0 }\n", "throw must be a positive number", 7, 13),
    ("unknown weight", MINIMAL_DOMAIN + "Weights { overlp=10 }\n", "unknown weight 'overlp'", 7, 11),
]


def _run(tmp_path: Path, kind: str, text: str):
    bad = tmp_path / ("bad.g")
    bad.write_text(text)
    if kind == "scene":
        args = ["check", str(bad), str(DOMAINS / "tool_use.g")]
    else:
        scene = tmp_path / "scene.g"
        scene.write_text(TOY_SCENE)
        args = ["check", str(scene), str(bad)]
    return bad, CliRunner().invoke(main, args)


@pytest.mark.parametrize("case", [("scene", *c) for c in SCENE_CASES] + [("domain", *c) for c in DOMAIN_CASES],
                         ids=lambda c: c[1])
def test_bad_input_is_reported_with_position_and_exit_status_2(tmp_path: Path, case):
    kind, _, text, fragment, line, col = case
    bad, result = _run(tmp_path, kind, text)
    assert result.exit_code == 2, result.output
    assert isinstance(result.exception, SystemExit)  # reported, not crashed
    assert "Traceback" not in result.output
    first = result.output.splitlines()[0]
    assert first.startswith(f"{bad}:{line}:{col}: "), result.output
    assert fragment in first, result.output
    source_line, caret = result.output.splitlines()[1:3]
    assert caret.strip() == "^" and len(caret) - 4 == col, result.output
    assert source_line.strip() in text


def test_missing_file_is_a_usage_error(tmp_path: Path):
    result = CliRunner().invoke(main, ["check", str(tmp_path / "nope.g"), str(DOMAINS / "tool_use.g")])
    assert result.exit_code == 2 and "does not exist" in result.output


def test_include_cycle_is_reported(tmp_path: Path):
    (tmp_path / "a.g").write_text("Include='b.g'\n")
    (tmp_path / "b.g").write_text("Include='a.g'\n")
    result = CliRunner().invoke(main, ["check", str(tmp_path / "a.g"), str(DOMAINS / "tool_use.g")])
    assert result.exit_code == 2 and "includes itself" in result.output
