"""Multi-bound tree search (Toussaint & Lopes 2017; RSS'18): symbolic expansion breadth first,
pose bounds along the prefixes of goal skeletons, then the sequence and path levels for the most
promising goal nodes. An infeasible bound rules out the node's subtree and, through a learned
(INFEASIBLE decision) fact, the same decision elsewhere below the point where its object last moved.

Bounds are cached per skeleton prefix and computed in parallel worker processes (`workers`). Pose and
sequence results are applied in submission order and queues are ordered by cost, then creation order;
path results are applied as they finish, or with `ordered` in submission order too, which makes the
search deterministic for a given worker count (as long as no bound reaches its time limit).
"""

from __future__ import annotations

import bisect
import heapq
import itertools
import time
from collections import Counter, deque
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import cache, partial

from ..kin.pairs import robot_of
from ..kin.world import World
from ..logic.engine import NO_TAG, Decision, Logic, State, Successor
from ..optim.build import Settings
from ..optim.nlp import BOUND_SLACK, SolverOptions
from ..optim.result import LevelResult, Plan, Violation
from ..optim.solve import RETRIES, optimize_skeleton
from .tree import Node

EXPANSIONS_PER_ROUND = 25  # symbolic expansions between two applied bounds (a fixed count: deterministic)
TASKS_PER_WORKER = 2  # bounds submitted ahead per worker process
PREFIX_WORTH = 3  # a failed goal's prefix gets its own pose bound if it has this many undecided goals below
PATH_AGING = 3  # path bounds applied while a candidate waits that offset one unit of evidence against it (`_aged`)
PATIENCE = 4  # pose bounds a suspect path candidate waits for, per unit of evidence against it (`_pop_path`)
LOOP_RANK = 2  # a step back to a logic state met earlier on the path (not the one it starts from: a push
# changes no fact; nor one in which something moves, `_loops`) ranks its node this much deeper: such a
# skeleton does symbolically what a shorter one does (place the box, grasp it again), and on 06 two of
# three six-action goals have one
LAUNCH_RANK = 2  # a decision that sets an object the goal does not name moving by force (a tool thrown, a
# piece struck) ranks its node this much deeper: no plan found on our scenes has one (awkward-folded-sticks:
# two thirds of the goals of depth 5 threw a stick or struck a piece broken off, each a wreck on the path,
# and its break-then-attach plan of six actions waited behind them); a ranking, not a pruning (README)
GOAL_CHAIN_RANK = 2  # a goal skeleton whose decisions on the goal's objects are those of goals whose pose
# bounds all failed ranks this much deeper for each of those failures: on 06 the ball struck from rest
# straight at the bucket fails at the pose level whatever the box does before the blow (grasped by
# either arm, handed over, placed and grasped again), and those variants took 46 of its 64 goal pose
# bounds (26.6 of 37.1 s of worker time) before the plan; no goal pose bound that holds came after
# such failures on the shipped scenes' search trees but the thrown pieces' on awkward-folded-sticks.
# On the creation scenes it trades (README: hook-in-line's attach plan then starves in the path
# queue). A ranking, not a pruning; one feasible goal pose bound of the same chain ends it
LAUNCHES = {"throw": 1, "hit": 1, "hitSlide": 1, "hitSlideAndSit": 1}  # rules and their launched object's argument
TAKE_HOLD = {"grasp": 2, "graspSlide": 2, "handover": 3}  # rules that only change who holds what, with the
# number of their leading arguments (grippers, object) that a later decision must name for it to serve
CLOSE_CALL = 10.0  # a path bound that ran out of time with every violation within this many tolerances was
# converging: its time-out is no evidence against it, and its retry, resuming where it stopped, comes
# first (06's six-action path takes 4.7 s of its first 5 s; on a slower host it ran out at 0.0017 and
# its retry, with one time-out against it, waited behind other candidates for the rest of the 60 s)
BARELY_TRIED = 0.5  # a path bound's second start guess that ran out of time after less than this part of the
# bound's limit (the first guess failed in the rest) was barely tried: no evidence either (two-sticks' attach:
# its first guess fails after 2 s of the 5, the second needs 9 s)
POSE_BACKLOG = 200  # goal nodes awaiting pose bounds above which symbolic expansion pauses while bounds
# are being computed: expanding further only adds goals that wait behind these, and the expanding
# process takes a core from the workers (07: 112 491 nodes made in 11 s, most never bounded)


@dataclass(frozen=True)
class SearchOptions:
    max_depth: int = 6
    time_limit: float = 60.0  # [s] wall time of the whole search
    solutions: int = 1  # stop after this many path-feasible plans
    settings: Settings = field(default_factory=Settings)
    solver: SolverOptions = field(default_factory=SolverOptions)
    workers: int = 1  # bound computations in parallel processes (1: in this process)
    path_budget: float = 5.0  # [s] a path bound's first time limit; one that runs out is tried again
    # later with three times as long, up to solver.max_seconds (`_pop_path`): a failing hit no longer
    # holds up the push
    ordered: bool = False  # apply path bounds in submission order too (workers then wait for them)


@dataclass(frozen=True)
class _Before:
    """What one expansion knows of the expanded node's parent, for every child's `Search._reordered`:
    its state with the facts learned there, those facts, what its decision set in flight, and the
    shapes, with their pieces, that the node's own decision names."""

    state: State
    learned: list
    flying: set
    a_parts: set


@dataclass
class SearchStats:
    expanded: int = 0
    nodes: int = 1
    computed: Counter = field(default_factory=Counter)  # level -> bounds computed
    feasible: Counter = field(default_factory=Counter)
    infeasible: Counter = field(default_factory=Counter)
    learned: int = 0  # INFEASIBLE facts added
    retried: int = 0  # path bounds that ran out of time and were queued again with a longer limit
    reordered: int = 0  # decisions left out as another order of independent decisions (`Search._reordered`)
    mid_flight: int = 0  # decisions left out because they leave a free flight unfinished (`Search._flight_of`)
    seconds: float = 0.0

    def line(self, solutions: int, best: float | None) -> str:
        levels = " ".join(f"{lv} {self.feasible[lv]}/{self.computed[lv]}" for lv in ("pose", "sequence", "path"))
        cost = f"{best:.3g}" if best is not None else "-"
        return (f"{self.seconds:6.1f} s  expanded {self.expanded}  nodes {self.nodes}  feasible/computed: {levels}"
                f"  solutions {solutions}  best {cost}")


@dataclass
class Solution:
    plan: Plan
    found_after: float  # [s] since the search started
    node: Node


@dataclass
class SearchResult:
    root: Node
    solutions: list[Solution]
    stats: SearchStats
    exhausted: bool  # every skeleton up to max_depth was decided


class Search:
    def __init__(self, logic: Logic, start: State, world: World, scene_path: str, domain_path: str,
                 options: SearchOptions, progress: Callable[[str], None] | None = None) -> None:
        self.logic, self.world = logic, world
        self.scene_path, self.domain_path = scene_path, domain_path
        self.options = options
        self.progress = progress
        self.counter = itertools.count()
        self.root = Node(next(self.counter), None, None, start, 0)
        self.stats = SearchStats()
        self.cache: dict[tuple[tuple[str, ...], str], Plan] = {}
        self.learned: list[tuple[Node, tuple[str, ...]]] = []  # (branch node, INFEASIBLE fact terms)
        self.solutions: list[Solution] = []
        self._expand: list[tuple[int, int, Node]] = [(0, 0, self.root)]  # heap by (rank, creation)
        self._pose: list[Node] = []  # goal nodes whose skeleton awaits its pose bounds, by (rank, creation)
        self._goal_failed: dict[int, LevelResult] = {}  # goal id -> its own failed pose bound
        self._chain_failed: Counter = Counter()  # goal chain (`Node.goal_chain`) -> its goals' failed pose bounds
        self._chain_held: set[tuple[str, ...]] = set()  # goal chains with a feasible goal pose bound
        self._busy: set[int] = set()  # nodes whose bound is being computed
        self._seq: list = []
        self._path: list[tuple[float, Node]] = []  # (sequence cost, node): path candidates (`_pop_path`)
        # Path bounds that failed (a wreck twice: still violated by a unit after the first round, such a
        # chain of blows is far off) and that ran out of time, per kind of skeleton: its rules (`_pattern`;
        # with the arms that act, when the worst violation names the robot: hook-left's right elbow hit
        # the torso, and the left arm's attach, the plan, waited behind every untried pattern), and an
        # object with the decisions on it, for the objects the worst violation names (`_chains`: on 06 a
        # ball struck straight at the bucket fails whatever the box does between blow and landing; and
        # with their rules and arms alone: a thrown stick cannot slide into a hit, whatever it strikes)
        self._failures: Counter = Counter()
        self._timeouts: Counter = Counter()
        self._attempts: dict[int, int] = {}  # node id -> path bounds that ran out of time
        self._far: dict[int, int] = {}  # node id -> of those, the ones that ended far from feasible (CLOSE_CALL)
        self._timed_out: dict[int, Plan] = {}  # node id -> its last path bound, which ran out of time
        self._poses_since_path = 0  # pose bounds applied since the last path bound ended (`_pop_path`)
        self._paths_applied = 0  # path bounds applied so far, and when each waiting candidate was queued (`_aged`)
        self._queued_at: dict[int, int] = {}
        self._retry_last = False  # whether the last path candidate popped was a retry (`_pop_path`)
        model = world.model
        self._robot = frozenset(name for i, name in enumerate(model.names) if robot_of(model, i) is not None)
        self._start = 0.0
        self._goal_objects = frozenset(t for rule in logic.domain.quit_rules for lit in rule.pre
                                       for t in lit.terms[1:] if t not in rule.variables)  # (held redBall): redBall

    # -- bounds --------------------------------------------------------------------------
    def _bound(self, node: Node, levels: tuple[str, ...], solver: SolverOptions | None = None) -> Plan:
        """The levels of node's skeleton, optimized in this process (cached)."""
        solver = solver or self._solver_for(node, levels)
        plan = self.cache.get((node.skeleton(), levels[-1]))
        if plan is None:
            steps = [n.step for n in node.path()]
            plan = optimize_skeleton(self.world, self.scene_path, self.domain_path, [str(s.decision) for s in steps],
                                     [s.geometry for s in steps], levels=levels, settings=self.options.settings,
                                     options=solver, earlier=self._earlier(node, levels),
                                     prefix=self._prefix(node, levels))
        return plan

    def _solver_for(self, node: Node, levels: tuple[str, ...]) -> SolverOptions:
        solver = self.options.solver
        # feasible up to ten times the tolerance (BOUND_SLACK), but solved as far as the caller asks: a path
        # grows worse from a keyframe solution stopped at 1e-3 than from one at 1e-4 (07's push: README)
        solver = replace(solver, bound_accept=max(solver.bound_accept or 0.0, BOUND_SLACK * solver.tolerance))
        if levels[-1] != "path":
            return solver
        budget = min(self.options.path_budget * 3 ** self._attempts.get(node.id, 0), solver.max_seconds)
        return replace(solver, max_seconds=budget)

    def _earlier(self, node: Node, levels: tuple[str, ...]) -> Plan | None:
        """The cached plan of the highest level below, whose solutions the new bound continues from
        (a path task without a sequence bound before it: the pose level's); for a path bound tried
        again, the attempt that ran out of time, which it resumes (`PathResume`)."""
        if levels[-1] == "path" and node.id in self._timed_out:
            return self._timed_out[node.id]
        return next((plan for level in reversed(levels[:-1])
                     if (plan := self.cache.get((node.skeleton(), level))) is not None), None)

    def _prefix(self, node: Node, levels: tuple[str, ...]) -> Plan | None:
        """For a pose bound, the parent's feasible pose plan: the new keyframe starts where the
        earlier ones ended (a tool attached at the last keyframe stays attached in the start guess)."""
        if levels != ("pose",) or node.parent is None or node.parent.parent is None:
            return None
        plan = self.cache.get((node.parent.skeleton(), "pose"))
        return plan if plan is not None and plan.feasible else None

    def _label_infeasible(self, node: Node, result: LevelResult) -> None:
        """Rule out node's subtree; after a pose failure of a decision the domain lets the search
        learn from (`Logic.learns`) also learn (INFEASIBLE decision) where its object last moved. A
        sequence or path failure belongs to the whole skeleton (and may be the optimizer's), and a
        rule the domain says nothing about (place3 after a throw or a hit: no precondition reads the
        fact, no marker ends it) teaches nothing about the decision elsewhere."""
        reason = _reason(result)
        for n in node.subtree():
            if not n.infeasible:
                n.infeasible, n.why = True, reason
        decision = node.step.decision
        if result.level != "pose" or not self.logic.learns(decision.rule):
            return
        fact = ("INFEASIBLE", decision.rule, *decision.args)
        branch = node.parent
        while branch is not None and branch.parent is not None and not self._blocks(branch.state, fact):
            branch = branch.parent
        branch = branch or self.root
        self.learned.append((branch, fact))
        self.stats.learned += 1
        for n in branch.subtree():  # the same decision elsewhere below the branch point, while it holds,
            # unless a pose bound showed it feasible there: the geometry outranks the lesson
            if n.step is not None and n.step.decision == decision and not n.infeasible \
                    and not _pose_feasible(n) and n.parent is not None and self._still_holds(branch, n.parent, fact):
                for m in n.subtree():
                    m.infeasible, m.why = True, f"learned: {' '.join(fact)}"

    def _still_holds(self, branch: Node, node: Node, fact: tuple[str, ...]) -> bool:
        """Whether a fact learned at `branch` still holds in `node`'s state: no decision between them
        moved the object (its block(...) marker would reset the knowledge)."""
        path = node.path()
        ids = [n.id for n in path]
        after = path[ids.index(branch.id) + 1:] if branch.id in ids else path
        return not any(self._blocks(m.state, fact) for m in after)

    def _blocks(self, state: State, fact: tuple[str, ...]) -> bool:
        """Whether `state` carries block(INFEASIBLE R ...) matching fact (ANY as wildcard)."""
        block_tag = self.logic.ids.get("block")
        any_id = self.logic.any_id
        target = tuple(self.logic.ids.get(t, -1) for t in fact)
        for atom in state.facts:
            if atom[0] == block_tag and len(atom) == len(target) + 1 and \
                    all(a == any_id or a == t for a, t in zip(atom[1:], target)):
                return True
        return False

    # -- expansion -----------------------------------------------------------------------
    def _learned_at(self, node: Node) -> list:
        """The learned facts that hold in node's state: learned at it or an ancestor, and not reset since."""
        ancestors = {id(n) for n in node.path()} | {id(self.root)}
        return [self.logic.atom(f) for b, f in self.learned if id(b) in ancestors and self._still_holds(b, node, f)]

    def _with_learned(self, state: State, learned: list) -> State:
        return self.logic.with_facts(state, learned) if learned else state

    def _reordered(self, node: Node, succ: Successor, before: Callable[[], _Before]) -> bool:
        """Whether decision b (succ's) after a (node's) only reorders b-then-a, which the tree holds as
        well: a and b name no object in common (nor shapes of one piece or tool), b comes first as
        text, from node's parent b then a are both applicable, b-then-a is not left out mid-flight
        (`_flight_of`), and both orders reach the same logic state. Every sequence of decisions
        turns, by swapping such neighbours, into one where none are out of order, which reaches the
        same state, so the search keeps one order of independent decisions (06: a third fewer nodes
        at depth 5). Decisions on a shared object (a push, then a grasp of the pushed ball) are never
        swapped: a push changes no fact, but the geometry follows the order. `before`: what the
        expansion knows of node's parent, the same for all of node's children (`_Before`)."""
        a, b = node.step.decision, succ.decision
        if succ.quit or str(b) >= str(a):
            return False
        parent = before()
        if not _ends_flight(parent.flying, b) or parent.a_parts & self._with_parts(node.parent.state, b.args):
            return False
        found = self.logic.find_decision(parent.state, b)
        if found is None:
            return False
        first = self.logic.apply(parent.state, *found)
        if first.quit or not _ends_flight(self._flight_of(first), a):  # b-then-a would be left out mid-flight
            return False
        middle = self._with_learned(first.state, parent.learned)
        found = self.logic.find_decision(middle, a)
        return found is not None and self.logic.apply(middle, *found).state.untagged() == succ.state.untagged()

    def _flight_of(self, step: Successor | None) -> set[str]:
        """The shapes of the pieces a decision sets in free flight (a throw, a hit, a break): the
        next decision must end that flight, naming one of them (a landing, a catch, a blow). No action
        fits inside a flight: the shortest lasts 0.8 s (`optim.timing`), in which a piece let go at rest
        falls 3 m, and one thrown up needs 4 m/s to be back at the height it left the hand at; the
        geometry would only show it at the path level (awkward-folded-sticks: two thirds of the nodes at
        depth 5 decided something else mid-flight)."""
        if step is None:
            return set()
        flying = {f for lit in step.geometry if lit.symbol == "dynamic" for f in lit.frames}
        return self._with_parts(step.state, flying) if flying else flying

    def _with_parts(self, state: State, names) -> set[str]:
        """The names and every shape of the same pieces (`partOf`, the shapes of one body and the
        regions attached to it, followed on: a whole tool)."""
        name = self.logic.names
        links = [(name[atom[2]], name[atom[3]]) for atom in self._facts(state, "partOf", 2)]
        out, grown = set(names), True
        while grown:
            more = {b for a, b in links if a in out} - out
            out |= more
            grown = bool(more)
        return out

    def _facts(self, state: State, predicate: str, arity: int) -> list:
        """The state's untagged atoms of a predicate with that many arguments (from its index)."""
        return state.index().get((NO_TAG, self.logic.ids.get(predicate), arity + 2), [])

    def _expand_node(self, node: Node) -> None:
        node.expanded = True
        self.stats.expanded += 1
        path = node.path()
        # states met before on the path, but not this one: an action that leaves the logic state as it
        # was (a push) acts only on the geometry, and is no loop
        visited = {n.state.untagged() for n in (self.root, *path)} - {node.state.untagged()}
        state = self._with_learned(node.state, self._learned_at(node))
        flying = self._flight_of(node.step)

        @cache
        def before() -> _Before:
            parent, learned = node.parent, self._learned_at(node.parent)
            return _Before(self._with_learned(parent.state, learned), learned, self._flight_of(parent.step),
                           self._with_parts(parent.state, node.step.decision.args))

        for succ in self.logic.successors(state):
            if not _ends_flight(flying, succ.decision):
                self.stats.mid_flight += 1
                continue
            if node.step is not None and self._reordered(node, succ, before):
                self.stats.reordered += 1
                continue
            child = Node(next(self.counter), node, succ, succ.state, node.depth + 1,
                         node.revisits + self._loops(succ, visited),
                         node.launches + self._launches(succ.decision),
                         node.goal_chain + self._on_goal_objects(succ.decision))
            node.children.append(child)
            self.stats.nodes += 1
            idle = self._idle_hold(child) if child.terminal else None
            if idle is not None:
                child.infeasible, child.why = True, f"dominated: no later decision names what {idle} holds"
            elif child.terminal:
                bisect.insort(self._pose, child, key=self.rank)
            elif child.depth < self.options.max_depth:
                heapq.heappush(self._expand, (*self.rank(child), child))

    def _loops(self, succ: Successor, visited: set) -> bool:
        """Whether the decision steps back to a logic state met before on the path (`LOOP_RANK`). Not
        while something moves (`animate`: it has to land, and the logic says nowhere where it is): a
        ball struck into a slide, caught and thrown on is in motion twice with the same facts, but not
        from the same place (06's plan: rank 8 as a loop, bounded after 16 s of the search's 22)."""
        return not succ.quit and succ.state.untagged() in visited and not self._facts(succ.state, "animate", 1)

    def _idle_hold(self, goal: Node) -> str | None:
        """A decision on the goal's path that only changes who holds what (TAKE_HOLD) and whose
        grippers and object, with what those grippers then hold (the domain's `holds`: the pieces
        attached to it), no later decision names: the goal skeleton without it does the same with one
        action less, so it is not tried (05: grasp the stick, then throw the ball). A held object that
        only comes along is no plan's use: an obstacle to move out of the way is placed."""
        path = goal.path()
        for i, node in enumerate(path[:-1]):
            decision = node.step.decision
            if decision.rule not in TAKE_HOLD:
                continue
            mine = {self.logic.ids.get(a) for a in decision.args[:TAKE_HOLD[decision.rule]]}
            mine |= {atom[3] for atom in self._facts(node.state, "holds", 2) if atom[2] in mine}
            if not any(self.logic.ids.get(a) in mine for later in path[i + 1:] for a in later.step.decision.args):
                return str(decision)
        return None

    def _on_goal_objects(self, decision: Decision) -> tuple[str, ...]:
        """The decision, if it names an object of the goal (`Node.goal_chain`)."""
        return () if self._goal_objects.isdisjoint(decision.args) else (str(decision),)

    def _launches(self, decision: Decision) -> bool:
        """Whether the decision sets an object the goal does not name moving by force (`LAUNCH_RANK`)."""
        k = LAUNCHES.get(decision.rule)
        return k is not None and decision.args[k] not in self._goal_objects

    @staticmethod
    def rank(node: Node) -> tuple[int, int]:
        """Breadth first, a loop counting LOOP_RANK steps deeper and a launch LAUNCH_RANK; then creation
        order."""
        return node.depth + LOOP_RANK * node.revisits + LAUNCH_RANK * node.launches, node.id

    def _expand_some(self, busy: bool) -> bool:
        """Up to EXPANSIONS_PER_ROUND symbolic expansions by `rank`; none while bounds are being
        computed (`busy`) and POSE_BACKLOG goals already wait for theirs. Returns whether it expanded."""
        if busy and len(self._pose) >= POSE_BACKLOG:
            return False
        expanded = 0
        while self._expand and expanded < EXPANSIONS_PER_ROUND:
            node = heapq.heappop(self._expand)[-1]
            if not node.infeasible:
                self._expand_node(node)
                expanded += 1
        return expanded > 0

    # -- the loop ------------------------------------------------------------------------
    def _next_task(self, allow_path: bool = True) -> tuple[Node, tuple[str, ...]] | None:
        """The next bound to compute: the cheapest sequence candidate (cheap, and its cost ranks the
        path candidates), then the best path candidate (`_pop_path`) unless the evidence against it
        says it should wait for pose bounds (`PATIENCE`), then pose bounds of goal skeletons
        (`_pose_target`), then path candidates that were waiting. Nodes already being computed wait.
        Path bounds only when `allow_path` (they take longest: half the workers at most, so the others
        keep exploring)."""
        task = self._pop(self._seq, ("pose", "sequence"))
        if task is None and allow_path:
            task = self._pop_path(patient=True)
        return task or self._next_pose() or (self._pop_path() if allow_path else None)

    def _next_pose(self) -> tuple[Node, tuple[str, ...]] | None:
        """The next pose bound of the goal queue; goals decided meanwhile leave it."""
        best, best_rank = None, 0
        for node in list(self._pose):
            rank = self.rank(node)[0]
            if best is not None and rank >= best_rank:
                break  # the queue is sorted by rank, and the goal chain's evidence only adds to it
            if node.infeasible or ("pose" in node.results and node.id not in self._goal_failed):
                self._pose.remove(node)
                continue
            target = self._pose_target(node)
            if target is None:  # decided: if its prefixes all hold, the failure is its last decision's
                self._pose.remove(node)
                result = self._goal_failed.pop(node.id)
                if all("pose" in n.results for n in node.path()):
                    self._label_infeasible(node, result)
                else:
                    node.infeasible, node.why = True, _reason(result)
            elif target.id not in self._busy:
                if target is node:  # the goal's own bound (its prefixes' bounds find where it fails)
                    rank += GOAL_CHAIN_RANK * self._chain_evidence(node)
                if best is None or rank < best_rank:
                    best, best_rank = target, rank
        return None if best is None else (best, ("pose",))

    def _chain_evidence(self, node: Node) -> int:
        """Failed goal pose bounds of node's goal chain, none once one of them held (`GOAL_CHAIN_RANK`)."""
        chain = node.goal_chain
        return 0 if chain in self._chain_held else self._chain_failed[chain]

    def _pose_target(self, goal: Node) -> Node | None:
        """The next pose bound for a goal skeleton: the whole skeleton first (its solution shows every
        prefix feasible, and a prefix alone can end in a local minimum that the later keyframes steer
        clear of); after it failed, its prefixes root-first, to find the decision that fails, as long
        as a prefix's failure would rule out enough other goals to pay for its bound."""
        if "pose" not in goal.results:
            return goal
        return next((n for n in goal.path()[:-1] if "pose" not in n.results
                     and _open_goals(n, PREFIX_WORTH) >= PREFIX_WORTH), None)

    def _pop(self, queue: list, levels: tuple[str, ...]) -> tuple[Node, tuple[str, ...]] | None:
        """The best entry of a heap whose node is free and not ruled out."""
        waiting = []
        try:
            while queue:
                entry = heapq.heappop(queue)
                node = entry[-1]
                if node.infeasible:
                    continue
                if node.id in self._busy:
                    waiting.append(entry)
                    continue
                return node, levels
        finally:
            for entry in waiting:
                heapq.heappush(queue, entry)
        return None

    def _pop_path(self, patient: bool = False) -> tuple[Node, tuple[str, ...]] | None:
        """The next path candidate: least evidence against it first, then the fewest actions, then the cheapest
        sequence bound (those queued without one, whose path task solves that level, after those with one, by
        pose cost), then the oldest. Fewest actions before cost: the sequence level's velocity cost between
        keyframes falls with every keyframe more that a motion passes (a motion Δ in one phase costs Δ²/h, in
        two phases half of it), so costs of skeletons of different lengths do not compare (hook-left: grasp,
        attach, push, grasp bounds at 10.4 and waited behind eight other variants, six of them of five actions
        — a handover, a break, a second push or strike — that bound at 3.1–9.8, whose paths all failed; it was
        found after 65 s, and after 28 s behind the two of four actions). Evidence: its own time-outs that
        ended far from feasible (CLOSE_CALL), the failed path bounds among skeletons of the same rules (a wreck
        counts twice), and their time-outs after the first. So a pattern whose paths fail, such as a throw that
        must hit, waits behind patterns not yet tried; a candidate that ran out of its short first limit comes
        back, with three times as long, before a pattern that keeps failing gets one more try (first, if it was
        a close call); and one time-out says little of the rules (a hit's path that needs longer), but a
        pattern whose candidates keep running out of time yields the path slot (two-sticks: ten 5 s time-outs
        of struck sticks sliding into the ball held up its attach). The evidence ages while the candidate waits
        (`_aged`), so that it does not wait for ever. Retries and fresh candidates take turns: every other time
        the best retry with no more evidence and no more actions than the best candidate goes first, or cheaper
        fresh candidates, arriving all the time, would keep a retry waiting however little was against it
        (hook-in-line's attach, its first 5 s spent on the start guesses and the sequence level solved afresh,
        waited 110 s behind untried variants).

        `patient`: the best waits while fewer than PATIENCE times its evidence squared pose bounds were
        applied since the last path bound ended (06: a ball struck straight at the bucket, tried
        with every box move between blow and landing, held one of two workers for 70 of 110 s)."""
        self._path = [entry for entry in self._path if not entry[1].infeasible]
        free = [entry for entry in self._path if entry[1].id not in self._busy]
        if not free:
            return None

        aged = {e[1].id: self._aged(e[1]) for e in free}

        def order(e):
            return aged[e[1].id], e[1].depth, "sequence" not in e[1].results, e[0], e[1].id

        best = min(free, key=order)
        retry = min((e for e in free if e[1].id in self._attempts), key=order, default=None)
        if retry is not None and not self._retry_last and order(retry)[:2] <= order(best)[:2]:
            best = retry
        if patient and self._poses_since_path < PATIENCE * aged[best[1].id] ** 2:
            return None
        self._path.remove(best)
        node = best[1]
        self._retry_last = node.id in self._attempts
        return node, ("pose", "sequence", "path")

    def _clean_waiting(self) -> bool:
        """Whether a path candidate with no evidence against it waits: it may take a worker beside the
        path bound already running (`_submit`)."""
        return any(e[1].id not in self._busy and not e[1].infeasible and self._aged(e[1]) == 0 for e in self._path)

    def _aged(self, node: Node) -> int:
        """The evidence against a waiting path candidate less one for every PATH_AGING path bounds
        applied since it was queued: untried patterns keep arriving (each new chain of throws and hits),
        and ahead of them all a candidate with anything against it would never come (hook-in-line's
        attach, one failed attach touch against it, waited 95 s behind 13 of them)."""
        waited = self._paths_applied - self._queued_at.get(node.id, self._paths_applied)
        return max(self._evidence(node) - waited // PATH_AGING, 0)

    def _queue_path(self, cost: float, node: Node) -> None:
        self._path.append((cost, node))
        self._queued_at[node.id] = self._paths_applied

    def _evidence(self, node: Node) -> int:
        """Evidence against a path candidate (`_pop_path`)."""
        return self._far.get(node.id, 0) + max(self._failures[kind] + max(self._timeouts[kind] - 1, 0)
                                               for kind in (_pattern(node), _pattern(node, self._robot),
                                                            *_chains(node), *_chains(node, self._robot)))

    def _apply(self, node: Node, levels: tuple[str, ...], plan: Plan) -> None:
        self.cache[(node.skeleton(), levels[-1])] = plan
        now = time.perf_counter() - self._start
        for result in plan.levels:
            if result.level == "sequence" and levels[-1] == "path" and result.level not in node.results:
                self.stats.computed[result.level] += 1  # solved in the path task, with no bound of its own
                (self.stats.feasible if result.feasible else self.stats.infeasible)[result.level] += 1
            if result.level == "path":  # a retry, after one that ran out of time, replaces it
                node.results[result.level], node.known_after[result.level] = result, now
            else:
                node.results.setdefault(result.level, result)
                node.known_after.setdefault(result.level, now)
        level = levels[-1]
        result = plan.levels[-1]
        ok = result.feasible and result.level == level
        undecided = (not ok and result.level == "path" and result.timed_out
                     and self._solver_for(node, levels).max_seconds < self.options.solver.max_seconds)
        self.stats.computed[level] += 1
        self._poses_since_path = 0 if level == "path" else self._poses_since_path + (level == "pose")
        if level == "pose" and node.terminal:
            if ok:
                self._chain_held.add(node.goal_chain)
            else:
                self._chain_failed[node.goal_chain] += 1
        self._paths_applied += level == "path"
        if undecided:
            self.stats.retried += 1
        else:
            (self.stats.feasible if ok else self.stats.infeasible)[level] += 1
        if level == "path" and not ok:
            worst = result.violations[0] if result.violations else None
            blamed = set(worst.frames) if worst else set()
            # the robot's own failure (an elbow into the torso, a grasp out of reach) is the arms':
            # it says nothing of the same rules done with the other arm; an object's (a thrown stick
            # that cannot slide into its hit) holds for the same rules on it whatever else they name,
            # if one of them acts on it there: a joined hook that grazes the table in the hit after
            # its attach says nothing of the attach, which is all the joint's chain holds
            mine = bool(blamed & self._robot)
            rules = _pattern(node, self._robot) if mine else _pattern(node)
            acting = _acting(node, plan, worst)
            chains = _chains(node) + ([] if mine else _chains(node, self._robot))
            for kind in (rules, *(c for c in chains if c[0] in blamed and (acting is None or c[0] in acting))):
                if undecided:
                    self._timeouts[kind] += 1
                else:
                    self._failures[kind] += 2 if result.hopeless else 1
        if level == "path":
            self._timed_out.pop(node.id, None)  # replaced below if this one ran out of time too
        if node.infeasible:
            return  # ruled out meanwhile by a learned fact
        if undecided:
            if not _said_nothing(plan, self._solver_for(node, levels).max_seconds):
                self._far[node.id] = self._far.get(node.id, 0) + 1
            self._attempts[node.id] = self._attempts.get(node.id, 0) + 1  # again, later, longer
            del self.cache[(node.skeleton(), level)]
            if plan.resume is not None:  # where it stopped: the next attempt continues from there
                self._timed_out[node.id] = plan
            self._queue_path(plan.levels[-2].cost, node)
        elif not ok and level == "pose" and node.terminal and self._pose_target(node) is not None:
            self._goal_failed[node.id] = result  # ruled out once its prefixes are decided (_next_task)
        elif not ok:
            self._label_infeasible(node, result)
        elif level == "pose":
            if node.terminal:
                for n in node.path()[:-1]:  # the goal's solution restricted to a prefix solves it
                    n.results.setdefault(level, replace(result, status=f"implied by goal node {node.id}"))
                    n.known_after.setdefault(level, now)
                # a goal with evidence against its path waits for it anyway (`_pop_path`), and its sequence
                # bound would only rank it: its path task solves the sequence level (awkward-folded-sticks:
                # 86 sequence bounds, none infeasible, took 50 of the workers' 240 s; 18 paths were tried)
                if self._evidence(node) > 0:
                    self._queue_path(result.cost, node)
                else:
                    heapq.heappush(self._seq, (result.cost, node.id, node))
        elif level == "sequence":
            self._queue_path(result.cost, node)
        else:
            self.solutions.append(Solution(plan, time.perf_counter() - self._start, node))

    def run(self) -> SearchResult:
        self._start = time.perf_counter()
        pool = None
        if self.options.workers > 1:
            from concurrent.futures import ProcessPoolExecutor

            pool = ProcessPoolExecutor(self.options.workers, initializer=_worker_start,
                                       initargs=(self.scene_path, self.domain_path, self.options))
        inflight: deque = deque()  # pose and sequence bounds (and, `ordered`, path bounds): applied in order
        paths: list = []  # path bounds in their own slots, applied as they finish
        last_report, exhausted = 0.0, False
        try:
            while len(self.solutions) < self.options.solutions:
                now = time.perf_counter() - self._start
                self.stats.seconds = now
                if now > self.options.time_limit:
                    break
                worked = self._expand_some(busy=bool(inflight or paths))
                self._submit(pool, inflight, paths)
                for entry in [e for e in paths if not isinstance(e[2], Plan) and e[2].done()] if pool else []:
                    paths.remove(entry)
                    self._finish(*entry)
                    worked = True
                if inflight and (pool is None or isinstance(inflight[0][2], Plan) or inflight[0][2].done()
                                 or not paths):
                    self._finish(*inflight.popleft())  # in submission order: deterministic per worker count
                    worked = True
                elif paths and not worked:  # wait for whichever bound finishes first
                    from concurrent.futures import FIRST_COMPLETED, wait

                    wait([e[2] for e in (*list(inflight)[:1], *paths) if not isinstance(e[2], Plan)], timeout=1.0,
                         return_when=FIRST_COMPLETED)
                    worked = True
                if self.progress is not None and (now - last_report > 1.0 or not worked):
                    self.progress(self.stats.line(len(self.solutions), self.best_cost()))
                    last_report = now
                if not worked:
                    exhausted = True
                    break
        finally:
            if pool is not None:
                _stop(pool)
        self.stats.seconds = time.perf_counter() - self._start
        return SearchResult(self.root, sorted(self.solutions, key=lambda s: s.plan.cost), self.stats, exhausted)

    def _submit(self, pool, inflight: deque, paths: list) -> None:
        """Keep the workers busy: several bounds per worker in flight, path bounds on half of the
        workers at most while other bounds wait (they take longest, and the others keep exploring),
        on all of them when nothing else is left or a candidate with no evidence against it waits: a
        failing path with its retries holds its worker for 5-12 s, and the plan's path, its sequence
        bound done, waited behind it (06: from 5.4 to 10.2 s of 12.2, 06's plan then found in
        7.4-7.6 s; the creation scenes' attach variants, a dozen failing before hook-in-line's and
        hook-long-tip's held, README). A path bound waits
        while a sequence bound is being computed: that one may rank cheaper, and takes a second where
        a path takes several (07's first sequence bound, a hit, came 1.2 s before its push's; the
        hit's path took the slot for 5.8 s and failed). Unless `ordered`, a path bound does not hold
        up the results behind it: it runs in its own slot."""
        workers = max(self.options.workers, 1)
        ordered = self.options.ordered or pool is None
        while len(inflight) < workers * (TASKS_PER_WORKER if pool else 1):
            running = len(paths) + sum(1 for _, levels, _ in inflight if levels[-1] == "path")
            ranking = any(levels[-1] == "sequence" for _, levels, _ in inflight)
            half = max(workers // 2, 1)
            slots = workers if half <= running < workers and self._clean_waiting() else half  # asked when it decides
            task = self._next_task(allow_path=running < slots and not ranking)
            if task is None and running < workers and not inflight:
                task = self._next_task(allow_path=True)
            if task is None:
                break
            node, levels = task
            self._busy.add(node.id)
            cached = self.cache.get((node.skeleton(), levels[-1]))
            solver = self._solver_for(node, levels)
            if cached is not None or pool is None:
                outcome = cached or self._bound(node, levels, solver)
            else:
                outcome = pool.submit(_worker_bound, node.skeleton(), levels, self._earlier(node, levels), solver,
                                      self._prefix(node, levels))
            (inflight if ordered or levels[-1] != "path" else paths).append((node, levels, outcome))
            if pool is None:
                return  # computed already: apply it before choosing the next one

    def _finish(self, node: Node, levels: tuple[str, ...], outcome) -> None:
        plan = outcome if isinstance(outcome, Plan) else outcome.result()
        self._busy.discard(node.id)
        self._apply(node, levels, plan)

    def best_cost(self) -> float | None:
        return min((s.plan.cost for s in self.solutions), default=None)


def _pose_feasible(node: Node) -> bool:
    """Whether a pose bound, the node's own or a goal's below it, showed the node feasible."""
    result = node.results.get("pose")
    return result is not None and result.feasible


def _ends_flight(flying: set[str], decision: Decision) -> bool:
    """Whether a decision may follow one that set these shapes in free flight: it names one of them."""
    return not flying or bool(flying & set(decision.args))


def _reason(result: LevelResult) -> str:
    """Why a bound ruled a node out: its level and worst violation, e.g. 'pose: touch(...) at slice 2: 0.05'."""
    return f"{result.level}: " + (str(result.violations[0]) if result.violations else result.status)


def _said_nothing(plan: Plan, limit: float) -> bool:
    """Whether a path bound that ran out of its `limit` seconds is no evidence against its candidate:
    the start guess it was on was converging (every violation within CLOSE_CALL tolerances) or barely
    tried (it ran less than BARELY_TRIED of the limit, the first guess having failed in the rest), or
    both start guesses failed and the time ran out before (`resume` in RETRIES: the retry goes straight
    on there) or during (no `resume`) the path from the sequence level solved again, an attempt its
    violations say nothing of (06: only the path from the sequence level solved afresh holds)."""
    resume, result = plan.resume, plan.levels[-1]
    if resume is None or resume.guess in RETRIES:
        return True
    return resume.violation <= CLOSE_CALL * result.tolerance or resume.seconds < BARELY_TRIED * limit


def _abstract(decision: Decision, robot: frozenset[str]) -> str:
    """A decision as its rule and those of its arguments in `robot` (the arms that act)."""
    return " ".join((decision.rule, *(a for a in decision.args if a in robot)))


def _pattern(node: Node, robot: frozenset[str] = frozenset()) -> tuple[str, ...]:
    """The rules of node's skeleton, without their arguments but those in `robot`."""
    return tuple(_abstract(n.step.decision, robot) for n in node.path())


def _acting(node: Node, plan: Plan, violation: Violation | None) -> frozenset[str] | None:
    """The arguments of the decision of node's skeleton in whose phase the violation lies on plan's
    last level (the first decision whose keyframe is not before its slice; the trajectory counts the
    start configuration as its slice 0), or None if the plan does not say."""
    keyframes = plan.trajectory.keyframes if plan.trajectory is not None else ()
    if violation is None or not keyframes:
        return None
    decisions = [n.step.decision for n in node.path()]
    before = bisect.bisect_right(keyframes, violation.slice)  # keyframes at trajectory slices up to the violation's
    return frozenset(decisions[min(before, len(decisions) - 1)].args)


def _chains(node: Node, robot: frozenset[str] | None = None) -> list[tuple[str, tuple[str, ...]]]:
    """Per object named in node's skeleton: (object, the decisions that name it, in order); with
    `robot`, each decision as its rule and the arguments in `robot` (`_pattern`)."""
    decisions = [n.step.decision for n in node.path()]
    names = dict.fromkeys(a for d in decisions for a in d.args)
    # a decision reads "(rule ...)", its abstraction "rule ...": the two kinds of chain share no key
    word = str if robot is None else partial(_abstract, robot=robot)
    return [(name, tuple(word(d) for d in decisions if name in d.args)) for name in names]


def _open_goals(node: Node, enough: int) -> int:
    """Goal nodes below `node` not yet ruled out or bounded, counted up to `enough`."""
    count, stack = 0, [node]
    while stack and count < enough:
        n = stack.pop()
        if n.infeasible:
            continue
        count += n.terminal and "pose" not in n.results
        stack.extend(n.children)
    return count


def _stop(pool) -> None:
    """Shut the pool down without waiting for the bounds still running: their results are no
    longer wanted, and a path bound can take a minute (the executor has no public call that ends
    running workers before Python 3.14; its process table reaches them)."""
    running = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in running:
        process.terminate()


# -- worker processes: each loads the problem once (a per-process context set by the initializer) ----
_WORKER: dict = {}


def _worker_start(scene_path: str, domain_path: str, options: SearchOptions) -> None:
    from ..lang.domain import load_domain
    from ..lang.scene import load_scene
    from ..logic.problem import make_problem
    from ..optim.process import prepare_process

    prepare_process()
    scene = load_scene(scene_path)
    problem = make_problem(scene, load_domain(domain_path))
    _WORKER.update(problem=problem, world=World(scene), scene=scene_path, domain=domain_path, options=options)


def _worker_bound(skeleton: tuple[str, ...], levels: tuple[str, ...], earlier: Plan | None,
                  solver: SolverOptions, prefix: Plan | None = None) -> Plan:
    from ..logic.walk import follow, parse_decisions

    problem, options = _WORKER["problem"], _WORKER["options"]
    steps = follow(problem.logic, problem.start, parse_decisions(" ".join(skeleton)))
    return optimize_skeleton(_WORKER["world"], _WORKER["scene"], _WORKER["domain"], [str(s.decision) for s in steps],
                             [s.geometry for s in steps], levels=levels, settings=options.settings,
                             options=solver, earlier=earlier, prefix=prefix)
