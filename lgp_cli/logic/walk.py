"""Following a given decision sequence through the logic, with reasons when a step does not apply."""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..errors import LogicError
from .engine import Decision, Logic, State, Successor

_ACTION = re.compile(r"\(\s*([^()\s]+)((?:\s+[^()\s]+)*)\s*\)")


def parse_decisions(text: str) -> list[Decision]:
    """`(grasp baxterR stick) (push stickTip redBall table1)` -> decisions; raises LogicError."""
    out: list[Decision] = []
    pos = 0
    for m in _ACTION.finditer(text):
        if text[pos:m.start()].strip():
            raise LogicError(f"cannot read '{text[pos:m.start()].strip()}' in the skeleton; write actions as "
                             "(name arg ...)")
        out.append(Decision(m.group(1), tuple(m.group(2).split())))
        pos = m.end()
    if text[pos:].strip():
        raise LogicError(f"cannot read '{text[pos:].strip()}' in the skeleton; write actions as (name arg ...)")
    if not out:
        raise LogicError("the skeleton is empty; write actions as (name arg ...)")
    return out


@dataclass(frozen=True)
class StepError:
    index: int  # 1-based position of the action in the sequence
    decision: Decision
    reason: str

    def __str__(self) -> str:
        return f"action {self.index} {self.decision} does not apply: {self.reason}"


def why_not(logic: Logic, state: State, decision: Decision) -> str:
    """A short reason why `decision` is not available in `state`."""
    rule = logic.domain.decision(decision.rule)
    if rule is None:
        known = ", ".join(r.name or "" for r in logic.domain.decisions)
        return f"no decision rule '{decision.rule}' (known: {known})"
    if len(decision.args) != len(rule.variables):
        return f"'{rule.name}' takes {len(rule.variables)} arguments ({' '.join(rule.variables)}), " \
               f"got {len(decision.args)}"
    unknown = [a for a in decision.args if a not in logic.ids]
    if unknown:
        return f"unknown name {', '.join(repr(u) for u in unknown)}"
    if len(set(decision.args)) < len(decision.args):
        return "the arguments must be different"
    binding = dict(zip(rule.variables, decision.args))
    facts = set(logic.facts_text(state))
    for lit in rule.pre:
        terms = [binding.get(t, t) for t in lit.terms]
        ground = f"{lit.tag}({' '.join(terms)})"
        if "ANY" in terms:
            pattern = re.compile("^" + re.escape(ground).replace("ANY", r"[^\s()]+") + r"(=.*)?$")
            present = any(pattern.match(f) for f in facts)
        else:
            present = ground in facts or any(f.startswith(ground + "=") for f in facts)
        if lit.negated and present:
            return f"{ground} holds"
        if not lit.negated and not present:
            return f"{ground} does not hold"
    return "its precondition does not hold"  # pragma: no cover - e.g. a valued literal with another value


def follow(logic: Logic, start: State, decisions: list[Decision]) -> list[Successor] | StepError:
    """The successors along `decisions`, or the first step that does not apply and why."""
    state = start
    steps: list[Successor] = []
    for i, decision in enumerate(decisions, start=1):
        found = logic.find_decision(state, decision)
        if found is None:
            return StepError(i, decision, why_not(logic, state, decision))
        succ = logic.apply(state, *found)
        steps.append(succ)
        state = succ.state
    return steps
