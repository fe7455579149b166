"""The logic engine on toy domains: matching, grounding, effects, chaining, tags, QUIT, INFEASIBLE."""

from __future__ import annotations

import itertools
import random
from pathlib import Path

import pytest
from conftest import DOMAINS, FIXTURES

from lgp_cli.lang.domain import build_domain, load_domain
from lgp_cli.lang.parse import parse_graph
from lgp_cli.lang.scene import load_scene
from lgp_cli.logic.engine import Decision, Logic, State
from lgp_cli.logic.problem import make_problem
from lgp_cli.logic.scene_facts import scene_facts

HEADER = """
QUIT, ANY, INFEASIBLE, geo, stable, touch
gripper, object, table, busy, held, on, partOf, grasped, mark, score
a, b, c, g1, g2, t
"""


def logic_of(text: str) -> Logic:
    return Logic(build_domain(parse_graph(HEADER + text)))


def start(logic: Logic, *facts: str) -> State:
    return logic.initial_state((tuple(f.split()), True) for f in facts)


def names(logic: Logic, state: State) -> set[str]:
    return set(logic.facts_text(state))


def decisions(logic: Logic, state: State) -> list[str]:
    return [str(logic.decision_of(cr, b)) for cr, b in logic.decisions(state)]


def test_negated_preconditions_and_all_different_grounding():
    logic = logic_of("DecisionRule pick { G, X, { (gripper G) (object X) (busy G)! } { (busy G) } }")
    state = start(logic, "gripper g1", "gripper g2", "object a", "object g1", "busy g2")
    # g2 is busy; (pick g1 g1) would bind one constant to two variables
    assert decisions(logic, state) == ["(pick g1 a)"]


def test_any_in_negated_preconditions_and_deletions():
    logic = logic_of("""
DecisionRule lift { X, { (object X) (on X ANY) (held X)! } { (on X ANY)! (held X) } }
DecisionRule drop { X, { (object X) (on ANY X)! (held X) } { (held X)! (on X t) } }
""")
    state = start(logic, "object a", "object b", "on a t", "on a b", "on b t")
    assert decisions(logic, state) == ["(lift a)", "(lift b)"]
    after = logic.apply(state, *logic.find_decision(state, Decision("lift", ("a",)))).state
    assert "(on a t)" not in names(logic, after) and "(on a b)" not in names(logic, after)
    assert "(held a)" in names(logic, after)
    # drop b needs no (on ANY b): (on a b) was deleted by lifting a
    lifted_b = logic.apply(after, *logic.find_decision(after, Decision("lift", ("b",)))).state
    assert decisions(logic, lifted_b) == ["(drop a)", "(drop b)"]


def test_positive_effects_add_negative_effects_delete_and_values_overwrite():
    logic = logic_of("DecisionRule go { X, { (object X) } { (score X)=2 (object X)! (mark X) } }")
    state = start(logic, "object a")
    nxt = logic.apply(state, *logic.find_decision(state, Decision("go", ("a",)))).state
    assert names(logic, nxt) == {"(score a)=2.0", "(mark a)", "decision(go a)"}


def test_valued_facts_match_by_value():
    logic = logic_of("""
DecisionRule two { X, { (score X)=2 } { (mark X) } }
DecisionRule any { X, { (score X) } { (mark X) } }
""")
    state = logic.initial_state([(("score", "a"), 2.0), (("score", "b"), 3.0)])
    assert decisions(logic, state) == ["(two a)", "(any a)", "(any b)"]


def test_tagged_facts_live_exactly_one_step():
    logic = logic_of("DecisionRule go { X, { (object X) } { geo(touch X t) (mark X) } }")
    state = start(logic, "object a", "object b")
    first = logic.apply(state, *logic.find_decision(state, Decision("go", ("a",))))
    assert "geo(touch a t)" in names(logic, first.state) and "decision(go a)" in names(logic, first.state)
    assert [str(g) for g in first.geometry] == ["(touch a t)"]
    second = logic.apply(first.state, *logic.find_decision(first.state, Decision("go", ("b",))))
    facts = names(logic, second.state)
    assert "geo(touch a t)" not in facts and "decision(go a)" not in facts
    assert {"geo(touch b t)", "decision(go b)", "(mark a)", "(mark b)"} <= facts


def test_world_rules_chain_to_a_fixpoint_after_every_decision():
    logic = logic_of("""
Rule { X, Y, { (partOf X Y) (held X) } { (held Y) } }
Rule { { (held c) } { (QUIT) } }
DecisionRule grab { X, { (object X) (held X)! } { (held X) } }
""")
    state = start(logic, "object a", "partOf a b", "partOf b c")
    succ = logic.apply(state, *logic.find_decision(state, Decision("grab", ("a",))))
    assert {"(held a)", "(held b)", "(held c)", "(QUIT)"} <= names(logic, succ.state)
    assert succ.quit and logic.is_quit(succ.state)


def test_rules_that_undo_each_other_are_reported():
    logic = logic_of("""
Rule { X, { (mark X) } { (mark X)! (held X) } }
Rule { X, { (held X) } { (held X)! (mark X) } }
""")
    from lgp_cli.errors import LogicError

    with pytest.raises(LogicError, match="fixpoint"):
        start(logic, "mark a")


def test_infeasible_facts_prune_the_decision_they_name():
    logic = logic_of("DecisionRule grasp { G, X, { (gripper G) (object X) (INFEASIBLE grasp G X)! } { (held X) } }")
    state = start(logic, "gripper g1", "object a", "object b")
    assert decisions(logic, state) == ["(grasp g1 a)", "(grasp g1 b)"]
    learned = logic.with_facts(state, [logic.atom(("INFEASIBLE", "grasp", "g1", "a"))])
    assert decisions(logic, learned) == ["(grasp g1 b)"]


def test_decisions_follow_declaration_order_not_insertion_order():
    logic = logic_of("DecisionRule pick { X, { (object X) } { (mark X) } }")
    forward = start(logic, "object a", "object b", "object c")
    backward = start(logic, "object c", "object b", "object a")
    assert decisions(logic, forward) == decisions(logic, backward) == ["(pick a)", "(pick b)", "(pick c)"]


# -- the fast grounder agrees with a naive one written straight from the reference's algorithm ------

def naive_groundings(logic: Logic, rule, state: State) -> list[tuple[int, ...]]:
    facts, values = state.facts, state.values

    def holds(lit, binding) -> bool:
        atom = tuple(binding[-1 - p] if p < 0 else p for p in lit.pattern)
        matches = [f for f in facts if len(f) == len(atom)
                   and all(a == logic.any_id or a == b for a, b in zip(atom, f))]
        if lit.negated:
            return not matches
        return any(lit.value is True or values.get(f, True) == lit.value for f in matches)

    n = rule.n_vars
    lits = [*rule.ground_checks, *rule.positives, *(l for group in rule.negatives_after for l in group)]
    constants = sorted({t for f in facts for t in f[2:]})  # f = (tag, predicate, arguments...)
    out = []
    for combo in itertools.permutations(constants, n):  # all-different
        if all(holds(l, combo) for l in lits):
            out.append(combo)
    return sorted(out)


@pytest.mark.parametrize("seed", range(20))
def test_fast_grounding_agrees_with_naive_grounding_on_random_states(seed: int):
    logic = Logic(load_domain(DOMAINS / "tool_creation.g"))
    rng = random.Random(seed)
    consts = ["a", "b", "c", "g1", "g2", "t"]
    preds = [("gripper", 1), ("object", 1), ("table", 1), ("pusher", 1), ("busy", 1), ("held", 1),
             ("animate", 1), ("attachable", 1), ("grasped", 2), ("holds", 2), ("on", 2), ("partOf", 2),
             ("attached", 2)]
    facts = set()
    for _ in range(rng.randint(5, 25)):
        pred, arity = rng.choice(preds)
        facts.add((pred, *rng.sample(consts, arity)))
    if rng.random() < 0.5:
        facts.add(("INFEASIBLE", "grasp", rng.choice(consts), rng.choice(consts)))
    state = State(frozenset(logic.atom(f) for f in facts))
    for crule in (*logic.decision_rules, *logic.world_rules):
        fast = logic.groundings(crule, state.facts, state.values, state.index())  # generated code
        assert fast == naive_groundings(logic, crule, state), crule.rule
        assert fast == logic.groundings_generic(crule, state.facts, state.values, state.index()), crule.rule
        for binding in fast[:3]:  # generated effects agree with interpreted ones
            from lgp_cli.logic.engine import _Work

            a, b = _Work.from_state(state, True), _Work.from_state(state, True)
            logic._apply(crule, binding, a, [])
            logic._apply_generic(crule, binding, b, [])
            assert a.facts == b.facts and a.values == b.values, crule.rule


# -- scene facts --------------------------------------------------------------------------------------

def test_scene_facts_give_tags_part_of_both_ways_and_on_with_the_object_first(toy_scene: Path):
    facts = scene_facts(load_scene(toy_scene))
    assert ("gripper", "baxterR") in facts and ("pusher", "stickTip") in facts
    assert ("partOf", "stick", "stickTip") in facts and ("partOf", "stickTip", "stick") in facts
    assert ("on", "redBall", "table1") in facts and ("on", "stick", "table1") in facts
    assert not any(f[0] == "on" and f[2] in ("stick", "stickTip") for f in facts)


def test_our_domain_lets_a_placed_object_be_grasped_and_held_again(toy_scene: Path):
    problem = make_problem(load_scene(toy_scene), load_domain(DOMAINS / "tool_use.g"))
    logic, state = problem.logic, problem.start
    for text in ["grasp baxterR stick", "place baxterR stick table1", "grasp baxterL stick"]:
        rule, *args = text.split()
        found = logic.find_decision(state, Decision(rule, tuple(args)))
        assert found is not None, text
        state = logic.apply(state, *found).state
    assert {"(held stick)", "(held stickTip)", "(holds baxterL stickTip)"} <= set(logic.facts_text(state))


def test_the_rss_domain_keeps_its_quirk_a_placed_object_is_never_held_again(toy_scene: Path):
    problem = make_problem(load_scene(toy_scene), load_domain(FIXTURES / "rss" / "fol.g"))
    logic, state = problem.logic, problem.start
    for text in ["grasp baxterR stick", "place baxterR stick table1"]:
        rule, *args = text.split()
        state = logic.apply(state, *logic.find_decision(state, Decision(rule, tuple(args)))).state
    after = logic.apply(state, *logic.find_decision(state, Decision("grasp", ("baxterL", "stick")))).state
    assert "(held stick)" not in logic.facts_text(after) and "(grasped baxterL stick)" in logic.facts_text(after)


def test_rss_komo_literals_map_to_canonical_geometry(toy_scene: Path):
    problem = make_problem(load_scene(toy_scene), load_domain(FIXTURES / "rss" / "fol.g"))
    logic = problem.logic
    by_decision = {str(s.decision): [str(g) for g in s.geometry] for s in logic.successors(problem.start)}
    assert by_decision["(grasp baxterR stick)"] == ["(inside baxterR stick)", "(stable baxterR stick)"]
    grasped = next(s for s in logic.successors(problem.start) if str(s.decision) == "(grasp baxterR stick)")
    push = {str(s.decision): [str(g) for g in s.geometry] for s in logic.successors(grasped.state)}
    assert push["(push stickTip redBall table1)"] == [
        "(touch stickTip redBall)", "(stable stickTip redBall)", "(onSurface table1 redBall)",
        "(stableOn table1 redBall)@+1"]
