"""The symbolic engine: states as sets of integer tuples, compiled rules, grounding and transitions.

Semantics follow RAI's FOL world: matching with ANY and values, all-different grounding, effects
that add or delete by pattern, tagged facts that live one decision step, world rules chained to a
fixpoint after every decision, QUIT on the fact (QUIT). A fact is an atom `(tag, t0, t1, ...)` of
symbol ids (tag 0 = untagged); constants are numbered in declaration order, so sorting ids gives
declaration order, which fixes the order of decisions independent of hashing.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

from ..errors import LogicError
from ..lang.domain import KEYWORDS, Domain, Literal, Rule
from ..lang.vocabulary import GeoLiteral, is_geometric_tag, komo_to_geo

Atom = tuple[int, ...]
NO_TAG = 0


@dataclass(frozen=True)
class Decision:
    """A ground action: rule name and constants, e.g. (grasp baxterR stick)."""

    rule: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return f"({' '.join((self.rule, *self.args))})"


class State:
    """An immutable fact set; `values` holds the non-boolean values of valued facts."""

    __slots__ = ("facts", "values", "_index", "_hash", "_untagged")

    def __init__(self, facts: frozenset[Atom], values: dict[Atom, float | str] | None = None) -> None:
        self.facts = facts
        self.values = values or {}
        self._index: dict | None = None
        self._hash: int | None = None
        self._untagged: frozenset[Atom] | None = None

    def index(self) -> dict:
        """Atoms grouped by (tag, first term, length) and by (tag, length)."""
        if self._index is None:
            self._index = _build_index(self.facts)
        return self._index

    def untagged(self) -> frozenset[Atom]:
        if self._untagged is None:
            self._untagged = frozenset(a for a in self.facts if a[0] == NO_TAG)
        return self._untagged

    def __eq__(self, other: object) -> bool:
        return isinstance(other, State) and self.facts == other.facts and self.values == other.values

    def __hash__(self) -> int:
        if self._hash is None:
            self._hash = hash((self.facts, tuple(sorted(self.values.items()))))
        return self._hash

    def __len__(self) -> int:
        return len(self.facts)

    def __repr__(self) -> str:
        return f"State({len(self.facts)} facts)"


def _build_index(facts: Iterable[Atom]) -> dict:
    index: dict = {}
    for atom in facts:
        n = len(atom)
        key = (atom[0], atom[1], n)
        bucket = index.get(key)
        if bucket is None:
            index[key] = [atom]
        else:
            bucket.append(atom)
        key2 = (atom[0], n)
        bucket = index.get(key2)
        if bucket is None:
            index[key2] = [atom]
        else:
            bucket.append(atom)
    return index


@dataclass(frozen=True)
class _CLit:
    """A compiled literal: a pattern of ids, variables as -1-i, wildcards as the ANY id."""

    pattern: Atom
    value: bool | float | str
    negated: bool
    variables: tuple[int, ...]  # variable indices appearing, in order of first appearance
    has_any: bool
    source: Literal
    key: tuple = ()  # index bucket: (tag, predicate, length), or (tag, length) for a variable predicate
    touch: tuple[int, int] = (0, 0)  # (tag, predicate) for change tracking; predicate -1 = any


@dataclass(frozen=True)
class _CRule:
    rule: Rule
    name_id: int
    n_vars: int
    ground_checks: tuple[_CLit, ...]  # literals without variables
    positives: tuple[_CLit, ...]  # positive literals with variables, in join order
    negatives_after: tuple[tuple[_CLit, ...], ...]  # negated literals checked after positive i
    eff: tuple[_CLit, ...]
    touch_exact: frozenset = frozenset()  # (tag, predicate) pairs its literals read or write
    touch_tags: frozenset = frozenset()  # tags it reads or writes with a variable/ANY predicate

    def concerns(self, changed: set) -> bool:
        """Whether a change to facts with these (tag, predicate) keys can make this rule do anything."""
        if not self.touch_exact.isdisjoint(changed):
            return True
        return bool(self.touch_tags) and any(tag in self.touch_tags for tag, _ in changed)


@dataclass(frozen=True)
class Successor:
    decision: Decision
    state: State
    geometry: tuple[GeoLiteral, ...]
    quit: bool


class _Work:
    """A state under construction: a mutable fact set, its index (buckets copied on first write)
    and the (tag, predicate) keys changed since the last `take_changes`."""

    __slots__ = ("facts", "values", "index", "owned", "changes")

    def __init__(self, facts: set, values: dict, index: dict) -> None:
        self.facts = facts
        self.values = values
        self.index = index
        self.owned: set = set()
        self.changes: set = set()

    @classmethod
    def from_state(cls, state: State, keep_tagged: bool) -> _Work:
        parent = state.index()
        if keep_tagged:
            return cls(set(state.facts), dict(state.values), dict(parent))
        facts = {a for a in state.facts if a[0] == NO_TAG}
        values = {a: v for a, v in state.values.items() if a[0] == NO_TAG}
        return cls(facts, values, {k: v for k, v in parent.items() if k[0] == NO_TAG})

    def _bucket(self, key: tuple) -> list:
        if key not in self.owned:
            self.index[key] = list(self.index.get(key, ()))
            self.owned.add(key)
        return self.index[key]

    def add(self, atom: Atom, value: bool | float | str) -> None:
        if atom in self.facts:
            if value is not True and self.values.get(atom, True) != value:
                self.values[atom] = value
                self.changes.add((atom[0], atom[1]))
            elif value is True and atom in self.values:
                del self.values[atom]
                self.changes.add((atom[0], atom[1]))
            return
        self.facts.add(atom)
        if value is not True:
            self.values[atom] = value
        n = len(atom)
        self._bucket((atom[0], atom[1], n)).append(atom)
        self._bucket((atom[0], n)).append(atom)
        self.changes.add((atom[0], atom[1]))

    def remove(self, atom: Atom) -> None:
        if atom not in self.facts:
            return
        self.facts.discard(atom)
        self.values.pop(atom, None)
        n = len(atom)
        self._bucket((atom[0], atom[1], n)).remove(atom)
        self._bucket((atom[0], n)).remove(atom)
        self.changes.add((atom[0], atom[1]))

    def take_changes(self) -> set:
        changes, self.changes = self.changes, set()
        return changes

    def freeze(self) -> State:
        state = State(frozenset(self.facts), dict(self.values))
        state._index = {k: v for k, v in self.index.items() if v}
        return state


class Logic:
    """A domain compiled against a set of constants (the scene's frames and tags)."""

    def __init__(self, domain: Domain, extra_symbols: Sequence[str] = (), cache_successors: bool = True) -> None:
        self.domain = domain
        self.names: list[str] = [""]
        self.ids: dict[str, int] = {"": NO_TAG}
        for name in (*domain.symbols, *KEYWORDS, "decision", *extra_symbols):
            self.intern(name)
        self._collect_names(domain)
        self.any_id = self.ids["ANY"]
        self.quit_atom: Atom = (NO_TAG, self.ids["QUIT"])
        self.decision_tag = self.ids["decision"]
        self.geo_tags = frozenset(i for n, i in self.ids.items() if n and is_geometric_tag(n))
        self.decision_rules = tuple(self._compile(r) for r in domain.decisions)
        self.world_rules = tuple(self._compile(r) for r in domain.rules)
        self.reads_tags = any(lit.pattern[0] != NO_TAG for r in (*self.decision_rules, *self.world_rules)
                              for lit in (*r.ground_checks, *r.positives, *(l for g in r.negatives_after for l in g)))
        # Successors depend only on the state (and, when no rule reads tagged facts, only on its
        # untagged facts), so states reached by different decision orders share one entry.
        self._successor_cache: dict | None = {} if cache_successors else None
        self._grounders: dict[int, Callable] = {}  # id(rule) -> generated join (see compile_grounder)
        self._appliers: dict[int, Callable] = {}  # id(rule) -> generated effects (see compile_effects)

    # -- symbols -----------------------------------------------------------------------
    def intern(self, name: str) -> int:
        sid = self.ids.get(name)
        if sid is None:
            sid = len(self.names)
            self.ids[name] = sid
            self.names.append(name)
        return sid

    def _collect_names(self, domain: Domain) -> None:
        for lit in domain.start:
            self.intern(lit.tag)
            for t in lit.terms:
                self.intern(t)
        for rule in (*domain.decisions, *domain.rules):
            self.intern(rule.name or "")
            for lit in (*rule.pre, *rule.eff):
                self.intern(lit.tag)
                for t in lit.terms:
                    if t not in rule.variables:
                        self.intern(t)

    def atom(self, terms: Sequence[str], tag: str = "") -> Atom:
        return (self.intern(tag), *(self.intern(t) for t in terms))

    def fact_text(self, atom: Atom, value: bool | float | str = True) -> str:
        tag = self.names[atom[0]]
        text = f"{tag}({' '.join(self.names[i] for i in atom[1:])})"
        return text if value is True else f"{text}={value}"

    def facts_text(self, state: State) -> list[str]:
        return [self.fact_text(a, state.values.get(a, True)) for a in sorted(state.facts)]

    # -- compiling ---------------------------------------------------------------------
    def _compile_literal(self, lit: Literal, variables: tuple[str, ...]) -> _CLit:
        pattern = [self.intern(lit.tag)]
        seen: list[int] = []
        for t in lit.terms:
            if t in variables:
                v = variables.index(t)
                pattern.append(-1 - v)
                if v not in seen:
                    seen.append(v)
            else:
                pattern.append(self.intern(t))
        any_id = self.ids["ANY"]
        key = (pattern[0], pattern[1], len(pattern)) if pattern[1] >= 0 and pattern[1] != any_id \
            else (pattern[0], len(pattern))
        touch = (pattern[0], pattern[1] if pattern[1] >= 0 and pattern[1] != any_id else -1)
        return _CLit(tuple(pattern), lit.value, lit.negated, tuple(seen), any_id in pattern[1:], lit, key, touch)

    def _compile(self, rule: Rule) -> _CRule:
        lits = [self._compile_literal(l, rule.variables) for l in rule.pre]
        ground = tuple(l for l in lits if not l.variables)
        positives = [l for l in lits if l.variables and not l.negated]
        negatives = [l for l in lits if l.variables and l.negated]
        # join order: literals with a constant predicate and few variables first
        order: list[_CLit] = []
        bound: set[int] = set()
        remaining = list(positives)
        while remaining:
            best = min(remaining, key=lambda l: (l.pattern[1] < 0, len(set(l.variables) - bound) == 0 and -1,
                                                 len(set(l.variables) - bound)))
            remaining.remove(best)
            order.append(best)
            bound.update(best.variables)
        after: list[list[_CLit]] = [[] for _ in order]
        for neg in negatives:
            depth = 0
            covered: set[int] = set()
            for i, pos in enumerate(order):
                covered.update(pos.variables)
                if set(neg.variables) <= covered:
                    depth = i
                    break
            else:  # pragma: no cover - the domain loader rejects unconstrained variables
                raise LogicError(f"negated literal {neg.source} uses a variable no positive literal binds")
            after[depth].append(neg)
        eff = tuple(self._compile_literal(l, rule.variables) for l in rule.eff)
        touches = [l.touch for l in (*lits, *eff)]
        return _CRule(rule, self.intern(rule.name or ""), len(rule.variables), ground, tuple(order),
                      tuple(tuple(a) for a in after), eff,
                      frozenset(t for t in touches if t[1] >= 0), frozenset(t[0] for t in touches if t[1] < 0))

    # -- matching ----------------------------------------------------------------------
    def _holds_ground(self, lit: _CLit, facts, values, index) -> bool:
        pattern = lit.pattern
        if lit.has_any:
            bucket = index.get(lit.key if pattern[1] != self.any_id else (pattern[0], len(pattern)), ())
            any_id = self.any_id
            found = any(all(p == any_id or p == a for p, a in zip(pattern, atom)) for atom in bucket)
        else:
            found = pattern in facts
            if found and not lit.negated and lit.value is not True:
                found = values.get(pattern, True) == lit.value
        return not found if lit.negated else found

    def groundings(self, crule: _CRule, facts, values, index) -> list[tuple[int, ...]]:
        """All substitutions (constant ids in variable order) under which the precondition holds."""
        for lit in crule.ground_checks:
            if not self._holds_ground(lit, facts, values, index):
                return []
        if crule.n_vars == 0:
            return [()]
        grounder = self._grounders.get(id(crule))
        if grounder is None:
            grounder = self._grounders[id(crule)] = compile_grounder(crule, self.any_id)
        return grounder(facts, values, index)

    def groundings_generic(self, crule: _CRule, facts, values, index) -> list[tuple[int, ...]]:
        """The same as `groundings`, by interpreting the compiled rule: the reference for tests."""
        for lit in crule.ground_checks:
            if not self._holds_ground(lit, facts, values, index):
                return []
        n = crule.n_vars
        if n == 0:
            return [()]
        positives = crule.positives
        for lit in positives:  # quick reject: an empty bucket
            if not index.get(lit.key):
                return []
        binding = [0] * n
        out: set[tuple[int, ...]] = set()  # a set: literals with ANY can yield one binding twice
        any_id = self.any_id
        negatives_after = crule.negatives_after
        depth_max = len(positives)

        def negatives_ok(depth: int) -> bool:
            for neg in negatives_after[depth]:
                atom = tuple(binding[-1 - p] if p < 0 else p for p in neg.pattern)
                if neg.has_any:
                    bucket = index.get((atom[0], atom[1], len(atom)) if atom[1] != any_id
                                       else (atom[0], len(atom)), ())
                    if any(all(p == any_id or p == a for p, a in zip(atom, f)) for f in bucket):
                        return False
                elif atom in facts:
                    return False
            return True

        def extend(depth: int) -> None:
            if depth == depth_max:
                out.add(tuple(binding))
                return
            lit = positives[depth]
            pattern = lit.pattern
            want_value = lit.value
            if not lit.has_any and all(binding[-1 - p] for p in pattern if p < 0):
                atom = tuple(binding[-1 - p] if p < 0 else p for p in pattern)  # fully bound: look it up
                if atom in facts and (want_value is True or values.get(atom, True) == want_value) \
                        and negatives_ok(depth):
                    extend(depth + 1)
                return
            for atom in index.get(lit.key, ()):
                newly: list[int] = []
                ok = True
                for p, a in zip(pattern, atom):
                    if p >= 0:
                        if p != a and p != any_id:
                            ok = False
                            break
                    else:
                        v = -1 - p
                        b = binding[v]
                        if b:
                            if b != a:
                                ok = False
                                break
                        elif a in binding:  # all-different: a constant binds at most one variable
                            ok = False
                            break
                        else:
                            binding[v] = a
                            newly.append(v)
                if ok and want_value is not True and values.get(atom, True) != want_value:
                    ok = False
                if ok and negatives_ok(depth):
                    extend(depth + 1)
                for v in newly:
                    binding[v] = 0

        extend(0)
        return sorted(out)

    # -- effects and chaining ----------------------------------------------------------
    def _apply(self, crule: _CRule, binding: tuple[int, ...], work: _Work, geometry: list | None) -> None:
        applier = self._appliers.get(id(crule))
        if applier is None:
            applier = self._appliers[id(crule)] = compile_effects(crule, self.any_id, self.geo_tags)
        applier(binding, work, geometry)

    def _apply_generic(self, crule: _CRule, binding: tuple[int, ...], work: _Work, geometry: list | None) -> None:
        """Effects by interpretation: the reference for `compile_effects`."""
        any_id = self.any_id
        for lit in crule.eff:
            atom = tuple(binding[-1 - p] if p < 0 else p for p in lit.pattern)
            if lit.negated:
                if lit.has_any:
                    bucket = work.index.get((atom[0], atom[1], len(atom)) if atom[1] != any_id
                                            else (atom[0], len(atom)), ())
                    for fact in [f for f in bucket if all(p == any_id or p == a for p, a in zip(atom, f))]:
                        work.remove(fact)
                else:
                    work.remove(atom)
            else:
                work.add(atom, lit.value)
                if geometry is not None and atom[0] in self.geo_tags:
                    geometry.append((atom, lit.value))

    def _chain(self, work: _Work, everything: bool = False) -> None:
        """Apply world rules until nothing changes. Starting from a fixpoint, only rules that read or
        write a changed (tag, predicate) can do anything, so each sweep runs just those."""
        changed = work.take_changes()
        for _ in range(10000):
            for crule in self.world_rules:
                if everything or crule.concerns(changed):
                    for binding in self.groundings(crule, work.facts, work.values, work.index):
                        self._apply(crule, binding, work, None)
            everything = False
            changed = work.take_changes()
            if not changed:
                return
        raise LogicError("world rules do not reach a fixpoint (they undo each other's effects)")

    # -- the public engine -------------------------------------------------------------
    def initial_state(self, facts: Iterable[tuple[tuple[str, ...], bool | float | str]] = ()) -> State:
        """START_STATE plus `facts` (terms, value), chained to a fixpoint."""
        work = _Work(set(), {}, {})
        for lit in self.domain.start:
            work.add(self.atom(lit.terms, lit.tag), lit.value)
        for terms, value in facts:
            work.add(self.atom(terms), value)
        self._chain(work, everything=True)
        return work.freeze()

    def with_facts(self, state: State, atoms: Iterable[Atom]) -> State:
        """`state` plus untagged facts (e.g. learned INFEASIBLE facts), chained."""
        work = _Work.from_state(state, keep_tagged=True)
        work.take_changes()
        for atom in atoms:
            work.add(atom, True)
        self._chain(work)
        return work.freeze()

    def is_quit(self, state: State) -> bool:
        return self.quit_atom in state.facts

    def learns(self, rule_name: str) -> bool:
        """Whether the domain lets a failure of one of `rule_name`'s decisions rule it out elsewhere:
        the rule reads (INFEASIBLE rule_name ...)! as a precondition (as grasp does), or some rule
        marks where such a lesson ends with block(INFEASIBLE rule_name ...) (as attach does for
        push). A rule with neither (place3) has no say where its failure stops applying."""
        reads = any(lit.negated and lit.terms[:2] == ("INFEASIBLE", rule_name)
                    for r in self.domain.decisions if r.name == rule_name for lit in r.pre)
        return reads or any(lit.tag == "block" and lit.terms[:2] == ("INFEASIBLE", rule_name)
                            for r in self.domain.decisions for lit in r.eff)

    def decisions(self, state: State) -> list[tuple[_CRule, tuple[int, ...]]]:
        index = state.index()
        return [(cr, b) for cr in self.decision_rules for b in self.groundings(cr, state.facts, state.values, index)]

    def decision_of(self, crule: _CRule, binding: tuple[int, ...]) -> Decision:
        return Decision(crule.rule.name or "", tuple(self.names[i] for i in binding))

    def apply(self, state: State, crule: _CRule, binding: tuple[int, ...]) -> Successor:
        work = _Work.from_state(state, keep_tagged=False)
        # dropping last step's tagged facts can enable rules with negated tagged literals
        work.changes.update((a[0], a[1]) for a in state.facts if a[0] != NO_TAG)
        work.add((self.decision_tag, crule.name_id, *binding), True)
        geometry: list = []
        self._apply(crule, binding, work, geometry)
        self._chain(work)
        new = work.freeze()
        return Successor(self.decision_of(crule, binding), new, self._geo_literals(geometry, new), self.is_quit(new))

    def successors(self, state: State) -> list[Successor]:
        """Every decision applicable in `state` with its next state; cached per state."""
        if self._successor_cache is None:
            return [self.apply(state, cr, b) for cr, b in self.decisions(state)]
        key = state if self.reads_tags else state.untagged()
        hit = self._successor_cache.get(key)
        if hit is None:
            hit = [self.apply(state, cr, b) for cr, b in self.decisions(state)]
            self._successor_cache[key] = hit
        return hit

    def find_decision(self, state: State, decision: Decision) -> tuple[_CRule, tuple[int, ...]] | None:
        for crule in self.decision_rules:
            if crule.rule.name != decision.rule:
                continue
            for binding in self.groundings(crule, state.facts, state.values, state.index()):
                if tuple(self.names[i] for i in binding) == decision.args:
                    return crule, binding
        return None

    def _geo_literals(self, geometry: list, state: State) -> tuple[GeoLiteral, ...]:
        out: list[GeoLiteral] = []
        seen: set = set()
        for atom, value in geometry:
            if atom not in state.facts or atom in seen:
                continue
            seen.add(atom)
            tag = self.names[atom[0]]
            terms = tuple(self.names[i] for i in atom[1:])
            if tag == "geo":
                offset = float(value) if isinstance(value, float) and not isinstance(value, bool) else 0.0
                out.append(GeoLiteral(terms[0], terms[1:], offset))
            elif tag == "komo":
                out.extend(komo_to_geo(terms[0], terms[1:]))
            else:
                out.extend(komo_to_geo(tag[4:], terms))
        return tuple(out)


def _any_match(index: dict, atom: Atom, any_id: int) -> bool:
    """Whether some fact matches `atom`, ANY being a wildcard."""
    key = (atom[0], atom[1], len(atom)) if atom[1] != any_id else (atom[0], len(atom))
    return any(all(p == any_id or p == a for p, a in zip(atom, f)) for f in index.get(key, ()))


def compile_grounder(crule: _CRule, any_id: int) -> Callable:
    """A join specialised to one rule, generated as Python source: one nested loop per positive
    literal (a membership test when its variables are already bound), constants and repeated
    variables compared inline, all-different and negated literals checked as early as possible.
    It returns what the interpreting `Logic.groundings_generic` returns, several times faster."""
    lines = ["def ground(facts, values, index):", "    out = set()"]
    consts: dict[str, object] = {"_any_match": _any_match, "ANY": any_id}
    bound: list[int] = []
    pad = "    "

    def term(p: int) -> str:
        return f"v{-1 - p}" if p < 0 else str(p)

    for depth, lit in enumerate(crule.positives):
        pattern = lit.pattern
        if not lit.has_any and all(-1 - p in bound for p in pattern if p < 0):
            atom = "(" + ", ".join(term(p) for p in pattern) + ",)"
            cond = f"{atom} in facts"
            if lit.value is not True:
                consts[f"val{depth}"] = lit.value
                cond += f" and values.get({atom}, True) == val{depth}"
            lines.append(f"{pad}for a{depth} in (({atom}),) if {cond} else ():")
        else:
            consts[f"key{depth}"] = lit.key
            lines.append(f"{pad}for a{depth} in index.get(key{depth}, ()):")
            inner = pad + "    "
            for i, p in enumerate(pattern):
                if i == 0:
                    continue  # the tag is part of the bucket key
                if p >= 0:
                    if p != any_id and not (i == 1 and len(lit.key) == 3):
                        lines.append(f"{inner}if a{depth}[{i}] != {p}: continue")
                elif -1 - p in bound:
                    lines.append(f"{inner}if a{depth}[{i}] != v{-1 - p}: continue")
                else:
                    v = -1 - p
                    lines.append(f"{inner}v{v} = a{depth}[{i}]")
                    if bound:
                        others = ", ".join(f"v{b}" for b in bound)
                        lines.append(f"{inner}if v{v} in ({others},): continue")
                    bound.append(v)
            if lit.value is not True:
                consts[f"val{depth}"] = lit.value
                lines.append(f"{inner}if values.get(a{depth}, True) != val{depth}: continue")
        pad += "    "
        for neg in crule.negatives_after[depth]:
            atom = "(" + ", ".join(term(p) for p in neg.pattern) + ",)"
            if neg.has_any:
                lines.append(f"{pad}if _any_match(index, {atom}, ANY): continue")
            else:
                lines.append(f"{pad}if {atom} in facts: continue")
    lines.append(f"{pad}out.add((" + ", ".join(f"v{v}" for v in range(crule.n_vars)) + ",))")
    lines.append("    return sorted(out)")
    namespace = dict(consts)
    exec(compile("\n".join(lines), f"<grounder {crule.rule.name or 'rule'}>", "exec"), namespace)
    return namespace["ground"]


def _delete_matching(work: _Work, atom: Atom, any_id: int) -> None:
    key = (atom[0], atom[1], len(atom)) if atom[1] != any_id else (atom[0], len(atom))
    for fact in [f for f in work.index.get(key, ()) if all(p == any_id or p == a for p, a in zip(atom, f))]:
        work.remove(fact)


def compile_effects(crule: _CRule, any_id: int, geo_tags: frozenset) -> Callable:
    """A rule's effects as generated Python: atoms built inline from the binding, in file order."""
    lines = ["def apply(b, work, geometry):"]
    if crule.n_vars:
        lines.append("    " + ", ".join(f"v{i}" for i in range(crule.n_vars)) + ", = b")
    consts: dict[str, object] = {"_delete_matching": _delete_matching, "ANY": any_id}
    for k, lit in enumerate(crule.eff):
        atom = "(" + ", ".join(f"v{-1 - p}" if p < 0 else str(p) for p in lit.pattern) + ",)"
        if lit.negated:
            lines.append(f"    _delete_matching(work, {atom}, ANY)" if lit.has_any else f"    work.remove({atom})")
        else:
            consts[f"val{k}"] = lit.value
            lines.append(f"    work.add({atom}, val{k})")
            if lit.pattern[0] in geo_tags:
                lines.append(f"    if geometry is not None: geometry.append(({atom}, val{k}))")
    if len(lines) == 1 or (len(lines) == 2 and crule.n_vars):
        lines.append("    return None")
    namespace = dict(consts)
    exec(compile("\n".join(lines), f"<effects {crule.rule.name or 'rule'}>", "exec"), namespace)
    return namespace["apply"]
