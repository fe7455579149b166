"""The `.g` reader: every value type, keys and parents, Include/Edit/Delete, both dialects, round trips."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import shipped_g_files

from lgp_cli.lang.graph import Angle, FileToken, Graph, format_graph, graphs_equal
from lgp_cli.lang.parse import Expansion, parse_graph, read_graph
from lgp_cli.lang.urdf import expand_robot


def test_values_of_every_type_are_typed_as_rai_stores_them():
    g = parse_graph("""
flag
neg!
num=3.5 neg2=-1 dot=.5 exp=1e-3
word=ST_box yes=true no=false
quoted="two words"
file='mesh.stl'
tf=<T t(0 0 .02) d(90 0 0 1)>
arr=[1, 2 3]
strings=[a b]
nested=[[1 2] [3 4]]
sub={ a=1 b }
""")
    v = {n.key: n.value for n in g}
    assert v["flag"] is True and v["neg"] is False
    assert v["num"] == 3.5 and v["neg2"] == -1.0 and v["dot"] == 0.5 and v["exp"] == 1e-3
    assert v["word"] == "ST_box" and v["yes"] is True and v["no"] is False
    assert v["quoted"] == "two words"
    assert isinstance(v["file"], FileToken) and v["file"].path == "mesh.stl"
    assert v["tf"] == Angle("T t(0 0 .02) d(90 0 0 1)")
    assert v["arr"] == (1.0, 2.0, 3.0)
    assert v["strings"] == ("a", "b")
    assert v["nested"] == ((1.0, 2.0), (3.0, 4.0))
    assert isinstance(v["sub"], Graph) and v["sub"].get("a") == 1.0 and v["sub"].get("b") is True


def test_words_on_one_line_are_the_keys_of_one_node_and_newlines_separate_nodes():
    g = parse_graph("base\nshape visual (base) { }\na\nb\n")
    assert [n.keys for n in g] == [["base"], ["shape", "visual"], ["a"], ["b"]]
    assert g.nodes[1].parents == [g.nodes[0]]


def test_literals_resolve_parents_to_earlier_nodes_and_enclosing_graphs():
    g = parse_graph("""
gripper, INFEASIBLE, inside
DecisionRule grasp {
  X, Y
  { (gripper X) (INFEASIBLE grasp X Y)! }
  { komo(inside X Y) }
}
""")
    gripper, infeasible, inside, rule = g.nodes
    x, y, pre, eff = rule.value.nodes
    lit, neg = pre.value.nodes
    assert lit.keys == [] and lit.parents == [gripper, x] and lit.value is True
    assert neg.value is False and neg.parents == [infeasible, rule, x, y]  # `grasp` is the rule itself
    (tagged,) = eff.value.nodes
    assert tagged.keys == ["komo"] and tagged.parents == [inside, x, y]


def test_negative_integers_refer_to_the_last_nodes():
    g = parse_graph("x\ny\n(x y)\n(-1 -2)\n")
    assert g.nodes[3].parents == [g.nodes[2], g.nodes[1]]


def test_new_dialect_colon_values_and_tilde():
    g = parse_graph("base { }\nego(base): { shape: ssBox, Q: [1 2 3], contact: ~ }\n")
    ego = g.nodes[1]
    assert ego.keys == ["ego"] and ego.parents == [g.nodes[0]]
    assert ego.value.get("shape") == "ssBox" and ego.value.get("Q") == (1.0, 2.0, 3.0)
    assert ego.value.get("contact") is True


def test_include_splices_the_file_relative_to_the_including_file(tmp_path: Path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "inner.g").write_text("a\nb=2\n")
    (tmp_path / "main.g").write_text("Include='sub/inner.g'\nc (a)\n")
    g = read_graph(tmp_path / "main.g")
    assert [n.key for n in g] == ["a", "b", "c"]
    assert g.nodes[2].parents == [g.nodes[0]]


def test_new_dialect_include_with_angle_brackets(tmp_path: Path):
    (tmp_path / "base.g").write_text("floor { }\n")
    (tmp_path / "main.g").write_text("Include: <base.g>\nwall (floor): { }\n")
    assert [n.key for n in read_graph(tmp_path / "main.g")] == ["floor", "wall"]


def test_edit_merges_subgraphs_after_reading_and_overwrites_values():
    g = parse_graph("""
shape baxterL { type=marker logical={ gripper } }
Edit baxterL { logical={ free } color=[1 0 0] }
Edit joint { q=1 }
joint j1 { type=hingeX }
joint j2 { }
""")
    shape = g.nodes[0].value
    assert [n.key for n in shape.get("logical")] == ["gripper", "free"]
    assert shape.get("color") == (1.0, 0.0, 0.0)
    assert all(n.value.get("q") == 1.0 for n in g if n.keys[0] == "joint")
    assert not any(n.keys[0] == "Edit" for n in g)


def test_edit_of_nothing_warns():
    g = parse_graph("a { }\nEdit nothing { x }\n")
    assert len(g.warnings) == 1 and "nothing" in g.warnings[0]


def test_delete_removes_nodes_read_so_far_with_all_keys():
    g = parse_graph("shape visual a { }\nshape collision b { }\nDelete shape visual\nshape visual c { }\n")
    assert [n.keys for n in g] == [["shape", "collision", "b"], ["shape", "visual", "c"]]
    assert [n.key for n in parse_graph("a\nb\nDelete: a\n")] == ["b"]


def test_comments_and_separators():
    g = parse_graph("a=1, b=2; c # a comment, with (parens) and { braces\nd # trailing\n")
    assert [n.key for n in g] == ["a", "b", "c", "d"]


def test_expander_text_is_read_in_place_of_the_statement():
    g = parse_graph("robot r { }\nshape s (link0) { }\n",
                    expanders={"robot": lambda node: Expansion("body link0 { }\n", "generated")})
    assert [n.keys for n in g] == [["robot", "r"], ["body", "link0"], ["shape", "s"]]


@pytest.mark.parametrize("path", shipped_g_files(), ids=lambda p: str(p.relative_to(p.parents[1])))
def test_every_shipped_file_round_trips(path: Path):
    """parse -> print -> parse gives the same Graph (robots expanded once, on the first read)."""
    graph = read_graph(path, expanders={"robot": expand_robot})
    text = format_graph(graph)
    again = parse_graph(text, path=str(path))
    assert graphs_equal(graph, again), text


def test_round_trip_of_a_tricky_graph():
    text = """
gripper, busy, INFEASIBLE, inside
DecisionRule grasp {
  X, Y
  { (gripper X) (busy X)! (INFEASIBLE grasp X Y)! }
  { komo(inside X Y) komoSlideAlong(X Y)=1. }
}
m=[[1 2] [3 4]] s=[a b] q="two words" f='x.g' t=<T t(1 2 3)>
(-1 -2)
()
"""
    g = parse_graph(text)
    assert graphs_equal(g, parse_graph(format_graph(g)))
