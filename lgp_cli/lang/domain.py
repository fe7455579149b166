"""Domain files as logic: symbols, FOL_World parameters, START_STATE, world Rules and DecisionRules.

A rule's graph lists its variables (bare names), then the precondition graph, and last the effect
graph. A literal is a node with parents: `(gripper X)`, negated `(busy X)!`, tagged `komo(inside X Y)`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..errors import LangError, SourcePos
from .graph import Graph, Node
from .parse import read_graph
from .vocabulary import GEO_SYMBOLS, KOMO_SYMBOLS, is_geometric_tag, known_geo_names, known_komo_names

KEYWORDS = ("QUIT", "WAIT", "ANY", "INFEASIBLE", "Terminate")


@dataclass(frozen=True)
class Literal:
    """`tag(t0 t1 ...)=value`: terms are names (constants or the rule's variables)."""

    terms: tuple[str, ...]
    value: bool | float | str = True
    tag: str = ""
    pos: SourcePos | None = field(default=None, compare=False, repr=False)

    @property
    def negated(self) -> bool:
        return self.value is False

    def __str__(self) -> str:
        text = f"{self.tag}({' '.join(self.terms)})"
        if self.value is False:
            return text + "!"
        if self.value is True:
            return text
        return f"{text}={self.value}"


@dataclass(frozen=True)
class Rule:
    name: str | None  # None for world rules
    variables: tuple[str, ...]
    pre: tuple[Literal, ...]
    eff: tuple[Literal, ...]
    pos: SourcePos | None = field(default=None, compare=False, repr=False)

    @property
    def is_decision(self) -> bool:
        return self.name is not None

    def __repr__(self) -> str:
        kind = f"DecisionRule {self.name}" if self.name else "Rule"
        return f"{kind}({' '.join(self.variables)}: {len(self.pre)} pre, {len(self.eff)} eff)"


@dataclass(frozen=True)
class FolParams:
    has_wait: bool = False
    gamma: float = 1.0
    step_cost: float = 1.0
    time_cost: float = 0.0
    dead_end_cost: float = 100.0
    max_horizon: int = 100


@dataclass
class Domain:
    path: str
    symbols: tuple[str, ...]
    params: FolParams
    start: tuple[Literal, ...]
    rules: tuple[Rule, ...]
    decisions: tuple[Rule, ...]
    warnings: list[str] = field(default_factory=list)
    durations: dict[str, float] = field(default_factory=dict)  # action name -> phase duration [s]
    weights: dict[str, float] = field(default_factory=dict)  # optimizer weights, e.g. overlap (attach quality)

    @property
    def quit_rules(self) -> tuple[Rule, ...]:
        return tuple(r for r in self.rules if any(l.terms == ("QUIT",) and not l.negated for l in r.eff))

    def decision(self, name: str) -> Rule | None:
        return next((d for d in self.decisions if d.name == name), None)

    def __repr__(self) -> str:
        return (f"Domain({self.path}: {len(self.symbols)} symbols, {len(self.decisions)} decisions, "
                f"{len(self.rules)} rules)")


WEIGHT_KEYS = ("overlap",)  # what a domain's Weights { } may set

_PARAM_KEYS = {"hasWait": "has_wait", "gamma": "gamma", "stepCost": "step_cost", "timeCost": "time_cost",
               "deadEndCost": "dead_end_cost", "maxHorizon": "max_horizon"}


class _DomainBuilder:
    def __init__(self, graph: Graph, path: str) -> None:
        self.graph = graph
        self.path = path
        self.warnings = list(graph.warnings)

    def build(self) -> Domain:
        symbols: list[str] = []
        params = FolParams()
        start: tuple[Literal, ...] = ()
        rules: list[Rule] = []
        decisions: list[Rule] = []
        tables: dict[str, dict[str, tuple[float, object]]] = {}
        for node in self.graph:
            head = node.keys[0] if node.keys else ""
            if head == "DecisionRule":
                if len(node.keys) != 2:
                    raise LangError("a decision rule reads: DecisionRule NAME { VARS { PRE } { EFF } }", node.pos)
                decisions.append(self._rule(node, node.keys[1]))
            elif head == "Rule":
                rules.append(self._rule(node, None))
            elif head == "FOL_World":
                params = self._params(node)
            elif head in ("Durations", "Weights"):
                tables[head] = self._numbers(node, head)
            elif head == "START_STATE":
                start = self._literals(self._graph_of(node, "START_STATE"), set(), allow_vars=False)
            elif head in ("REWARD", "Quit"):
                continue
            elif node.parents:
                raise LangError("a fact outside START_STATE { } or a rule; put initial facts into START_STATE",
                                node.pos)
            elif node.value is True and node.keys:
                if len(node.keys) > 1:
                    raise LangError(f"'{' '.join(node.keys)}' is one node with {len(node.keys)} names; declare "
                                    "one symbol per line or separate them with commas", node.pos)
                if node.key not in symbols:
                    symbols.append(node.key)
            else:
                raise LangError(f"unexpected node '{' '.join(node.keys)}' in a domain; expected a symbol, "
                                "FOL_World, Durations, Weights, START_STATE, Rule or DecisionRule", node.pos)
        names = [d.name for d in decisions]
        for i, name in enumerate(names):
            if name in names[:i]:
                raise LangError(f"decision rule '{name}' is defined twice", decisions[i].pos)
        for name, (_, pos) in tables.get("Durations", {}).items():
            if name not in names:
                raise LangError(f"Durations: '{name}' is no decision rule of this domain; known: {', '.join(names)}",
                                pos)
        for name, (_, pos) in tables.get("Weights", {}).items():
            if name not in WEIGHT_KEYS:
                raise LangError(f"Weights: unknown weight '{name}'; known: {', '.join(WEIGHT_KEYS)}", pos)
        domain = Domain(self.path, tuple(symbols), params, start, tuple(rules), tuple(decisions), self.warnings,
                        {k: v for k, (v, _) in tables.get("Durations", {}).items()},
                        {k: v for k, (v, _) in tables.get("Weights", {}).items()})
        if not domain.quit_rules:
            self.warnings.append(f"{self.path}: no rule has (QUIT) as an effect, so no plan can ever end")
        return domain

    def _numbers(self, node: Node, what: str) -> dict[str, tuple[float, object]]:
        """`Durations { throw=1.2 }`, `Weights { overlap=100 }`: positive numbers by name (with positions)."""
        out = {}
        for entry in self._graph_of(node, what):
            value = entry.value
            if not isinstance(value, float) or isinstance(value, bool) or value <= 0:
                raise LangError(f"{what}: {entry.key} must be a positive number", entry.pos)
            out[entry.key] = (value, entry.pos)
        return out

    def _graph_of(self, node: Node, what: str) -> Graph:
        if not isinstance(node.value, Graph):
            raise LangError(f"{what} needs {{ ... }}", node.pos)
        return node.value

    def _params(self, node: Node) -> FolParams:
        values = {}
        for entry in self._graph_of(node, "FOL_World"):
            if entry.key not in _PARAM_KEYS:
                raise LangError(f"unknown FOL_World parameter '{entry.key}'; known: {', '.join(_PARAM_KEYS)}",
                                entry.pos)
            field_name = _PARAM_KEYS[entry.key]
            value = entry.value
            if field_name == "has_wait":
                if not isinstance(value, bool):
                    raise LangError("hasWait must be true or false", entry.pos)
                if value:
                    self.warnings.append(f"{entry.pos}: hasWait=true: durative actions are not supported; "
                                         "WAIT is never offered")
            elif not isinstance(value, float) or isinstance(value, bool):
                raise LangError(f"{entry.key} must be a number", entry.pos)
            values[field_name] = int(value) if field_name == "max_horizon" else value
        return FolParams(**values)

    def _rule(self, node: Node, name: str | None) -> Rule:
        kind = f"decision rule '{name}'" if name else "rule"
        body = self._graph_of(node, kind)
        variables: list[str] = []
        graphs: list[Node] = []
        for entry in body:
            if isinstance(entry.value, Graph) and not entry.keys and not entry.parents:
                graphs.append(entry)
            elif entry.value is True and not entry.parents and entry.keys and not graphs:
                if len(entry.keys) > 1:
                    raise LangError(f"'{' '.join(entry.keys)}' is one node; separate variables with commas: "
                                    f"{', '.join(entry.keys)}", entry.pos)
                variables.append(entry.key)
            elif isinstance(entry.value, Graph) and entry.keys:
                raise LangError(f"'{entry.key} {{' names a graph '{entry.key}'; end the variable list with a "
                                f"comma ('{entry.key}, {{ ... }}') or a new line", entry.pos)
            elif isinstance(entry.value, tuple):
                raise LangError("probabilistic rules (a list of effect probabilities) are not supported",
                                entry.pos)
            else:
                raise LangError(f"unexpected entry in a {kind}; expected variables, then {{ preconditions }} "
                                "and { effects }", entry.pos)
        if len(graphs) != 2:
            raise LangError(f"a {kind} needs a precondition {{ }} and an effect {{ }}; found {len(graphs)} "
                            "graph(s)", node.pos)
        var_set = set(variables)
        pre = self._literals(graphs[0].value, var_set, allow_vars=True)
        eff = self._literals(graphs[1].value, var_set, allow_vars=True)
        for var in variables:
            if not any(var in l.terms and not l.negated for l in pre):
                raise LangError(f"variable {var} of the {kind} appears in no positive precondition, so it "
                                f"ranges over nothing; add e.g. (object {var})", node.pos)
        for lit in eff:
            if "ANY" in lit.terms and not lit.negated and (not lit.tag or is_geometric_tag(lit.tag)):
                raise LangError("ANY may only appear in deletions such as (on X ANY)! and in markers such as "
                                "block(INFEASIBLE grasp ANY X)", lit.pos)
            if is_geometric_tag(lit.tag) and not lit.negated:
                self._check_geometric(lit)
        for lit in pre:
            if is_geometric_tag(lit.tag):
                self.warnings.append(f"{lit.pos}: geometric literal {lit} in a precondition never matches")
        return Rule(name, tuple(variables), pre, eff, node.pos)

    def _literals(self, graph: Graph, variables: set[str], allow_vars: bool) -> tuple[Literal, ...]:
        out = []
        for entry in graph:
            if not entry.parents:
                raise LangError(f"expected a literal such as (predicate arg ...), got '{' '.join(entry.keys)}'",
                                entry.pos)
            if isinstance(entry.value, Graph) or isinstance(entry.value, tuple):
                raise LangError("a literal's value must be true, ! (false) or a number", entry.pos)
            if len(entry.keys) > 1:
                raise LangError(f"a literal takes at most one tag, got {' '.join(entry.keys)}", entry.pos)
            terms = tuple(p.key for p in entry.parents)
            if not allow_vars and any(t in variables for t in terms):
                raise LangError("facts of START_STATE must be ground", entry.pos)
            out.append(Literal(terms, entry.value, entry.keys[0] if entry.keys else "", entry.pos))
        return tuple(out)

    def _check_geometric(self, lit: Literal) -> None:
        if lit.tag == "geo":
            sym = GEO_SYMBOLS.get(lit.terms[0])
            if sym is None:
                raise LangError(f"unknown geometric symbol '{lit.terms[0]}'; known: {known_geo_names()}", lit.pos)
            if len(lit.terms) - 1 != sym.arity:
                raise LangError(f"geo({sym.name} ...) takes {sym.arity} frame(s), got {len(lit.terms) - 1}", lit.pos)
            if not isinstance(lit.value, (bool, float)):
                raise LangError("the value of a geo literal is a phase offset (a number)", lit.pos)
            return
        name, args = (lit.terms[0], lit.terms[1:]) if lit.tag == "komo" else (lit.tag[4:], lit.terms)
        if name not in KOMO_SYMBOLS:
            raise LangError(f"unknown komo symbol '{name}'; known: {known_komo_names()}", lit.pos)
        arities = KOMO_SYMBOLS[name][0]
        if len(args) not in arities:
            raise LangError(f"komo symbol '{name}' takes {' or '.join(map(str, arities))} arguments, "
                            f"got {len(args)}", lit.pos)


def build_domain(graph: Graph, path: str = "<domain>") -> Domain:
    return _DomainBuilder(graph, path).build()


def load_domain(path: str | Path) -> Domain:
    """Read a domain file into a Domain; raises LangError with the position of the problem."""
    return build_domain(read_graph(path), str(path))
