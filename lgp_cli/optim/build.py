"""A skeleton on a level's time grid, turned into terms: `build_problem` is pure and needs no solver.

Weights (sum-of-squares costs enter as scale = sqrt(weight)): homing 1e-2 on robot joints, control
cost 1 on joint velocities (pose: none; sequence: between keyframes) or 1e-1 on accelerations (path),
attach quality (overlap) 1e2, collision penalty 1e2 below a 2 cm margin (sequence; 9e2 in a retry),
collisions as hard inequalities d >= 2 mm (path, unless `collisions` says otherwise). Physics
(flight, sliding, impulses) exists at the path level only.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..kin.distance import DistanceQuery, bounding_box, bounding_sphere, box_gaps
from ..kin.pairs import robot_of
from ..kin.shapes import core_box
from ..kin.world import World
from ..lang.scene import DEFAULT_MASS
from ..lang.vocabulary import GeoKind
from .evaluation import PathKinematics
from .features import (
    GRAVITY,
    Above,
    Clearance,
    Collisions,
    ControlCost,
    Distance,
    DropFromRest,
    Flight,
    HitDirection,
    Homing,
    Impulse,
    ImpulseEnergy,
    ImpulseSign,
    Inside,
    MidpointCollisions,
    NoJump,
    OnSurface,
    Overlap,
    QuatNorm,
    StrikerApproach,
    Term,
)
from .layout import Layout, build_layout
from .modes import DYNAMIC_KINDS, ModePlan, entry_slices, plan_modes
from .nlp import NLP
from .skeleton import OPEN, SkeletonEntry
from .timing import TimeGrid, make_grid

INSIDE_MARGIN = 0.002  # [m] the gripper point stays this far inside the object's box
ABOVE_MARGIN = 0.01  # [m]
PENALTY_MARGIN = 0.02  # [m]
PENALTY_WEIGHT = 100.0  # the sequence level's collision penalty
STIFF_PENALTY_WEIGHT = 900.0  # the same in the last retry of a path that failed (`optim.solve._retried`)
HARD_MARGIN = 0.002  # [m]
BROAD_PHASE = 0.01  # [m] hard collision rows farther apart are this far, without a gradient (inactive: above the
# margin), and skip coal when a lower bound shows it (bounding spheres, boxes, the last query less the motion since)
OVERLAP_WEIGHT = 100.0  # attach quality: 4 cm off centre costs 0.16, against homing's 1e-2 per rad²
PRUNE_DISTANCE = 0.15  # [m] pairs farther apart than this at every slice of the start guess are left out


@dataclass(frozen=True)
class Settings:
    steps: int = 10  # path slices per phase
    collisions: str = "auto"  # auto (sequence: penalty, path: hard) | off | penalty | hard
    friction: float = 0.0  # Coulomb coefficient of sliding (dynamicOn)
    gravity: float = 9.81  # [m/s²]
    durations: dict = field(default_factory=dict)  # action name -> phase duration [s]
    overlap: float = OVERLAP_WEIGHT  # weight of the attach quality cost (a domain's Weights { overlap=… })
    penalty: float = PENALTY_WEIGHT  # weight of the collision penalty (`optim.solve` stiffens it in a retry)

    def as_dict(self) -> dict:
        return {"steps": self.steps, "collisions": self.collisions, "friction": self.friction,
                "gravity": self.gravity, "durations": dict(self.durations), "overlap": self.overlap,
                "penalty": self.penalty}


@dataclass
class Problem:
    """One level's NLP with what is needed to read its solution."""

    grid: TimeGrid
    modes: ModePlan
    layout: Layout
    terms: list[Term]
    nlp: NLP
    watched: dict = field(default_factory=dict)  # collision pair -> the slices where the NLP constrains it
    entries: list = field(default_factory=list)
    world: World | None = field(default=None, repr=False)  # keeps the coal geometries the terms query alive
    contacts: tuple | None = field(default=None, repr=False)  # `_intended`'s (intended, spans), once computed

    def intended(self) -> tuple[dict[int, set[frozenset]], dict[int, set[frozenset]]]:
        """Per slice, the pairs that may touch and those of the spans (`_intended`), computed once: the
        collision terms and every re-check after the solve read them."""
        if self.contacts is None:
            self.contacts = _intended(self.world, self.layout, self.modes, self.entries, self.grid)
        return self.contacts

    def __repr__(self) -> str:
        return f"Problem({self.grid!r}, {self.nlp!r})"


def _group_frames(layout: Layout, s: int, frame: str, supports: bool = True) -> set[str]:
    """Frames rigidly attached to `frame` in slice s's tree (the hand with its fingers, a tool's parts).
    On the world link, `frame` up to its rigid body's root and, with `supports`, the frame that body
    rests on: an object lifted off a table may graze that table, but not the other objects resting on
    it, nor what the table itself stands on (a stick laid on problem 04's wall may not cut into the
    table the wall stands on: `lgp verify` rejected such a plan)."""
    model = layout.trees[layout.tree_of[s]].model
    i = model.index[frame]
    link = model.link_of[i]
    if link != model.n_links:
        return {name for k, name in enumerate(model.names) if model.link_of[k] == link}
    root = model.index[model.rigid_root(frame)]
    group = {model.names[i]}
    while i != root:
        i = int(model.parent[i])
        group.add(model.names[i])
    if supports and model.parent[root] >= 0:
        group.add(model.names[int(model.parent[root])])
    return group


def _contact_frames(world: World, layout: Layout, s: int, frame: str, supports: bool = True) -> set[str]:
    """The shapes a contact literal names: a frame with a shape itself (a tool's tip, not the rest of
    the tool) and, while it rests, with `supports` what it rests on (fingers picking an object may
    graze its table); a frame without one its rigid group (a gripper marker stands for its fingers)."""
    if world.scene.frames[frame].shape is None:
        return _group_frames(layout, s, frame, supports)
    model = layout.trees[layout.tree_of[s]].model
    return _group_frames(layout, s, frame, supports) if model.link_of[model.index[frame]] == model.n_links \
        else {frame}


def _intended(world: World, layout: Layout, modes: ModePlan, entries: list[SkeletonEntry],
              grid: TimeGrid, initial: bool = True) -> tuple[dict[int, set[frozenset]], dict[int, set[frozenset]]]:
    """Per slice, the pairs of frame groups that may touch (a mode's two sides, a touch at its
    slice), and the same without lift-off (`spans`, which rule the midpoints between slices). A
    contact also holds at the slice after its span (an object leaving its parent has not moved yet
    at the switch), never at the slice before (what arrives must not cut in); a strike (touch,
    impulse) only at its own slice. `initial` False leaves out the scene's own contacts (`lgp verify`
    has no span for them, only their start pose)."""
    spans: dict[int, list[tuple[set[str], set[str]]]] = {s: [] for s in range(grid.T)}
    lift: dict[int, list[tuple[set[str], set[str]]]] = {s: [] for s in range(grid.T)}

    def add(first: int, last: int, lifts: bool, sides) -> None:
        for s in range(first, min(last + (2 if lifts else 1), grid.T)):
            (spans if s <= last else lift)[s].append(sides(s))

    for seg in modes.segments:
        if seg.parent is not None and (initial or seg.kind != "initial"):
            add(seg.start, seg.end, True,
                lambda s, g=seg: (_contact_frames(world, layout, s, g.parent, supports=False),
                                  _group_frames(layout, s, g.frame)))
    for e in entries:
        if e.symbol in ("touch", "impulse", "onSurface", "touchWhile", "inside") and len(e.frames) == 2:
            # spanned as a mode segment is, the switch slice being the lift-off (05: a ball pushed, then
            # grasped, had its table excused one slice into the grasp, where it cut 4 mm into the table)
            first, last = entry_slices(grid, e)
            add(first, max(last, first), e.symbol not in ("touch", "impulse"),
                lambda s, f=e.frames: tuple(_contact_frames(world, layout, s, x) for x in f))

    def pairs(groups: list) -> set[frozenset]:
        return {frozenset((a, b)) for ga, gb in groups for a in ga for b in gb if a != b}

    span_pairs = {s: pairs(groups) for s, groups in spans.items()}
    return {s: span_pairs[s] | pairs(lift[s]) for s in range(grid.T)}, span_pairs


def _moving_pairs(world: World, model) -> list:
    """The collision pairs of a mode tree of which at least one shape moves."""
    return [(a, b) for a, b in world.pairs_for(model)
            if not (model.link_of[a.index] == model.n_links and model.link_of[b.index] == model.n_links)]


def _box_gaps(pairs: list, R: np.ndarray, P: np.ndarray, boxes: dict) -> np.ndarray:
    """(S, K) lower bounds of the K pairs' distances at the S poses R (S, F, 3, 3), P (S, F, 3): their
    bounding boxes' gaps (`box_gaps`; far tighter than bounding spheres above a wide table). `boxes`
    caches `bounding_box` per shape index."""
    for shape in {sh.index: sh for pair in pairs for sh in pair}.values():
        if shape.index not in boxes:
            boxes[shape.index] = bounding_box(shape.geometry)
    ia, ib = np.array([a.index for a, _ in pairs]), np.array([b.index for _, b in pairs])
    S, K = len(R), len(pairs)
    ba = np.broadcast_to(np.array([boxes[i] for i in ia]), (S, K, 6)).reshape(-1, 6)
    bb = np.broadcast_to(np.array([boxes[i] for i in ib]), (S, K, 6)).reshape(-1, 6)
    return box_gaps(R[:, ia].reshape(-1, 3, 3), P[:, ia].reshape(-1, 3), ba,
                    R[:, ib].reshape(-1, 3, 3), P[:, ib].reshape(-1, 3), bb).reshape(S, K)


def _pairs_for_slices(world: World, layout: Layout, intended: dict[int, set[frozenset]], x: np.ndarray,
                      prune: float | None, keep: frozenset = frozenset()) -> dict[tuple[str, str], list[int]]:
    """Collision pairs to watch and the slices to watch them at: not intended there, and (with `prune`)
    within `prune` metres at that slice of x (bounding boxes first, then coal), or listed in `keep`."""
    pk = PathKinematics(layout, x)
    candidates: dict[tuple[str, str], list[int]] = {}
    close: dict[tuple[str, str], list[int]] = {}  # slices where the pair is within `prune`
    queries: dict[tuple[str, str], DistanceQuery] = {}
    boxes: dict[int, np.ndarray] = {}
    for j, tree in enumerate(layout.trees):
        pairs = _moving_pairs(world, tree.model)
        if not pairs:
            continue  # only shapes that do not move in this tree
        keys = [(a.frame, b.frame) for a, b in pairs]
        column = {frozenset(key): p for p, key in enumerate(keys)}
        slices = np.arange(tree.first, tree.last + 1)
        free = np.ones((len(slices), len(pairs)), dtype=bool)  # not an intended contact at that slice
        for r, s in enumerate(slices):
            for pair in intended[s]:
                p = column.get(pair)
                if p is not None:
                    free[r, p] = False
        seen = free.any(axis=0)
        first = np.argmax(free, axis=0)
        for p in sorted(np.nonzero(seen)[0], key=lambda p: (first[p], p)):  # the order pairs first appear in
            candidates.setdefault(keys[p], []).extend(slices[free[:, p]].tolist())
        if prune is None:
            continue
        kin = pk.kins[j]
        R, P = kin.rot, kin.pos  # (S_j, F, 3, 3), (S_j, F, 3)
        kept = np.array([key in keep for key in keys])
        ask = free & (_box_gaps(pairs, R, P, boxes) <= prune) & ~kept[None]  # coal for these
        near = np.zeros_like(free)
        for r, p in zip(*np.nonzero(ask)):
            a, b = pairs[p]
            q = queries.get(keys[p]) or queries.setdefault(keys[p], DistanceQuery(a.geometry, b.geometry, 1e-6))
            near[r, p] = q(R[r, a.index], P[r, a.index], R[r, b.index], P[r, b.index]).distance <= prune
        for p in np.nonzero(near.any(axis=0))[0]:
            close.setdefault(keys[p], []).extend(slices[near[:, p]].tolist())
    if prune is None:
        return candidates
    return {key: slices if key in keep else close[key]
            for key, slices in candidates.items() if key in keep or key in close}


def build_layout_for(world: World, entries: list[SkeletonEntry], actions: list[str], level: str,
                     settings: Settings, grid: TimeGrid | None = None) -> tuple[TimeGrid, ModePlan, Layout]:
    """The time grid, modes and decision variables of one level (no terms yet)."""
    from .timing import durations_for

    if grid is None:
        landings = {landing.action for _, landing in drops(world, entries)}
        grid = make_grid(level, durations_for(actions, settings.durations, landings), settings.steps)
    modes = plan_modes(world, entries, grid)
    return grid, modes, build_layout(world.model, modes, grid)


def build_problem(world: World, entries: list[SkeletonEntry], actions: list[str], level: str,
                  settings: Settings, x_init: np.ndarray | Callable | None = None,
                  grid: TimeGrid | None = None, keep_pairs: frozenset = frozenset(),
                  clear_strikers: bool = False) -> Problem:
    """The NLP of one level. `actions` are the action names (for durations); `x_init` a start guess,
    or a function (layout, modes, grid) -> start guess. Collision pairs are chosen near the start guess.
    `clear_strikers`: with the keyframe levels' `striker_clearances`, which a solve adds only once its
    solution violates them (`optim.solve`)."""
    grid, modes, layout = build_layout_for(world, entries, actions, level, settings, grid)
    if callable(x_init):
        x_init = x_init(layout, modes, grid)
    if x_init is not None:
        layout.x0 = np.clip(x_init, layout.lb, layout.ub)
    T, nr = grid.T, layout.n_robot
    home = world.model.q0[:nr]
    terms: list[Term] = [Homing("homing", "sos", (), tuple(s for s in range(T) for _ in range(nr)), scale=0.1,
                                n_robot=nr, home=home)]
    if level != "pose":
        scale = 1.0 if grid.order == 1 else np.sqrt(0.1)
        terms.append(ControlCost("control", "sos", (), tuple(s for s in range(T) for _ in range(nr)), scale=scale,
                                 n_robot=nr, times=grid.times, order=grid.order, q_start=home))
    if layout.quat_blocks:
        terms.append(QuatNorm("quaternion norm", "sos", (), tuple(0 for _ in layout.quat_blocks), scale=1.0,
                              blocks_x=layout.quat_blocks))
    no_jumps = _no_jumps(modes, grid)
    pinned = {(t.frames[0], t.s) for t in no_jumps}  # object poses a NoJump already fixes
    for e in entries:
        s = grid.slice_of(e.start)
        if s < 0:
            continue
        if e.symbol == "inside":
            g, b = e.frames
            size = np.asarray(world.scene.frames[b].shape.size[:3]) if world.scene.frames[b].shape else np.zeros(3)
            half = np.maximum(size / 2 - INSIDE_MARGIN, 0.005)
            terms.append(Inside("inside", "ineq", e.frames, (s,) * 6, scale=1.0, half=half, s=s))
        elif e.symbol == "above":
            b, t = e.frames
            size = np.asarray(world.scene.frames[t].shape.size[:2])
            terms.append(Above("above", "ineq", e.frames, (s,) * 4, half=np.maximum(size / 2 - ABOVE_MARGIN, 0.005),
                               s=s))
        elif e.symbol == "touch":
            terms.append(_distance(world, e.frames, (s,), "touch"))
        elif e.symbol == "overlap":
            shape = world.scene.frames[e.frames[0]].shape
            half = np.asarray(shape.size[:3]) / 2 if shape is not None and len(shape.size) >= 3 else np.ones(3)
            terms.append(Overlap("overlap", "sos", e.frames, (s,) * 3, scale=float(np.sqrt(settings.overlap)), s=s,
                                 half=np.maximum(half, 1e-3)))
        elif e.symbol == "touchWhile":
            last = T - 1 if e.end == OPEN else grid.slice_of(e.end)
            terms.append(_distance(world, e.frames, tuple(range(s, last + 1)), "touchWhile"))
        elif e.symbol == "onSurface":
            t, b = e.frames
            last = T - 1 if e.end == OPEN else grid.slice_of(e.end)
            first = s + 1 if (b, s) in pinned else s  # rows there would repeat the NoJump's
            slices = tuple(k for k in range(first, last + 1) for _ in range(3))
            terms.append(OnSurface("onSurface", "eq", e.frames, slices, height=world.resting_height(t, b)))
    if grid.order == 2:
        terms.extend(_physics(world, entries, grid, modes, settings))
    else:
        terms.extend(_hit_directions(world, entries, grid, modes, settings))
        if clear_strikers:
            terms.extend(striker_clearances(world, entries, grid, modes))
        terms.extend(_slides_on_tables(world, grid, modes, pinned))
    terms.extend(no_jumps)
    contacts = _intended(world, layout, modes, entries, grid) if _collision_mode(settings, level) != "off" else None
    collision_terms = _collisions(world, layout, contacts, grid, settings, level, keep_pairs)
    terms.extend(collision_terms)
    problem = Problem(grid, modes, layout, terms, NLP(layout, terms), entries=entries, world=world, contacts=contacts)
    problem.watched = {pair: frozenset(slices) for t in collision_terms if isinstance(t, Collisions)
                       for pair, slices in zip(t.pairs, t.pair_slices)}
    return problem


def hard_collisions(settings: Settings, level: str) -> bool:
    """Whether collisions are hard inequalities at this level."""
    return _collision_mode(settings, level) == "hard"


def penalty_overlap(problem: Problem, x: np.ndarray) -> float:
    """The deepest overlap [m] (0 if none) of the pairs whose collision rows are only a penalty (the
    sequence level's, the pairs it watches): how far the solution still has one shape inside another.
    Read from the NLP's evaluation at x, which the solve that ended there has cached."""
    group = problem.nlp.groups["sos"]
    values = problem.nlp.evaluate(x)["sos"][0]
    depths = [float(np.max(values[off:off + t.rows])) / t.scale - t.margin
              for t, off in zip(group.terms, group.offsets) if isinstance(t, Collisions) and t.rows]
    return max([0.0, *depths])


def collisions_missed(world: World, problem: Problem, x: np.ndarray, settings: Settings,
                      level: str) -> dict[tuple[str, str], int]:
    """Pairs closer than half the hard margin at a slice of solution x where the problem did not
    watch them (or penetrating between slices), with the first slice where that happens."""
    if not hard_collisions(settings, level):
        return {}
    intended, spans = problem.intended()
    near = _pairs_for_slices(world, problem.layout, intended, x, HARD_MARGIN * 0.5)
    missed = {}
    for pair, slices in near.items():
        unwatched = [s for s in slices if s not in problem.watched.get(pair, ())]
        if unwatched:
            missed[pair] = unwatched[0]
    for pair, s in _midpoints_in_collision(world, problem.layout, spans, x).items():
        missed.setdefault(pair, s)
    return missed


def hits_off_normal(world: World, problem: Problem, x: np.ndarray, tolerance: float) -> list[tuple]:
    """Hits of solution x whose struck body B does not leave along the contact normal that the two
    shapes' signed distance gives (as `lgp verify` measures it): `Impulse` takes the direction from
    A's core box to B's origin, which is that normal for a round B but not for a box struck near an
    edge. Returns (frames, slice, off, vertical) of each hit where either is above the tolerance: the
    part of Δv_B off the normal [m/s] (its horizontal part for a slide) and, for a slide, A's vertical
    momentum change against the blow's vertical part J n_z [kg·m/s] (0 otherwise)."""
    pk = PathKinematics(problem.layout, x)
    out = []
    for term in problem.terms:
        if not isinstance(term, Impulse):
            continue
        a, b = term.frames
        s = term.s
        coef, dvb, _, _ = term.hit(pk)
        dva = sum(c * pk.pos(a, k) for k, c in coef.items())
        query = DistanceQuery(world.shape(a).geometry, world.shape(b).geometry)
        n = np.asarray(query(pk.rot(a, s), pk.pos(a, s), pk.rot(b, s), pk.pos(b, s)).normal, dtype=float)
        n = n / max(float(np.linalg.norm(n)), 1e-12)
        vertical = 0.0  # a slide: A's vertical change against the blow's vertical part J n_z
        if term.planar:
            flat = max(float(n[:2] @ n[:2]), 1e-12)
            ma, mb = term.masses
            vertical = abs(ma * dva[2] + mb * float(n[:2] @ dvb[:2]) / flat * n[2])
            n, dvb = np.array([n[0], n[1], 0.0]) / np.sqrt(flat), np.array([dvb[0], dvb[1], 0.0])
        off = float(np.linalg.norm(np.cross(dvb, n))) if dvb @ n >= 0 else float(np.linalg.norm(dvb))
        if max(off, vertical) > tolerance:
            out.append(((a, b), s, off, vertical))
    return out


def _midpoints_in_collision(world: World, layout: Layout, spans: dict[int, set[frozenset]],
                            x: np.ndarray) -> dict[tuple[str, str], int]:
    """Pairs that penetrate (d < 0) halfway between two slices, with the first such slice s (the
    midpoint of s and s + 1; s = −1 is the start configuration). The midpoint is the configuration
    `MidpointCollisions` constrains (`Layout.midpoint_columns`): robot joints averaged, held objects
    riding on the hand, free-flying ones halfway. A pair is left out where either slice is in the span
    of one of its intended contacts (`spans` of `_intended`; as `lgp verify` has it) or
    where both of its shapes are fixed to the world in that tree."""
    from ..kin.fk import forward

    T = layout.grid.T
    mids: dict[int, list[tuple[int, np.ndarray]]] = {}
    for s in range(-1, T - 1):
        j, start, end = layout.midpoint_columns(s)
        q0 = layout.trees[j].model.q0
        mids.setdefault(j, []).append((s, 0.5 * ((q0 if start is None else x[start]) + x[end])))
    boxes: dict[int, np.ndarray] = {}
    queries: dict[tuple[str, str], DistanceQuery] = {}
    out: dict[tuple[str, str], int] = {}
    for j, items in mids.items():
        model = layout.trees[j].model
        kin = forward(model, np.array([q for _, q in items]))
        R, P = kin.rot, kin.pos
        pairs = _moving_pairs(world, model)
        if not pairs:
            continue
        gap = _box_gaps(pairs, R, P, boxes)
        for r, (s, _) in enumerate(items):
            either = spans[max(s, 0)] | spans[s + 1]
            for p, (a, b) in enumerate(pairs):
                key = (a.frame, b.frame)
                if key in out or frozenset(key) in either or gap[r, p] > 0.01:
                    continue
                Ra, pa, Rb, pb = R[r, a.index], P[r, a.index], R[r, b.index], P[r, b.index]
                query = queries.get(key) or queries.setdefault(key, DistanceQuery(a.geometry, b.geometry, 1e-6))
                if query(Ra, pa, Rb, pb).distance < 0.0:
                    out[key] = max(s, 0)
    return out


def chords_in_collision(world: World, problem: Problem, x: np.ndarray, tolerance: float
                        ) -> dict[tuple[str, str], tuple[int, float]]:
    """Pairs that penetrate deeper than `tolerance` halfway across a switch where a frame changes its
    mode (a tool thrown or let go, an object grasped or placed), with that slice s (the switch at
    s + 1) and the depth [m], as `lgp verify` measures them: it moves the frame's rigid group along the
    chord of its world poses there (it rides on no parent across two modes), where `MidpointCollisions`
    holds it in slice s's tree, riding on the hand. For a fast throw the two differ by centimetres,
    which the NLP cannot see (the chord is no average of configurations). Other frames are where
    `MidpointCollisions` puts them. A contact the scene starts with is no excuse across its switch:
    a piece broken off must not cut into the one it leaves (what does not move keeps its start's
    distance, which is no penetration)."""
    from ..kin.fk import forward

    layout, T = problem.layout, problem.grid.T
    _, spans = _intended(world, layout, problem.modes, problem.entries, problem.grid, initial=False)
    pk = PathKinematics(layout, x)
    out: dict[tuple[str, str], tuple[int, float]] = {}
    for seg in problem.modes.segments:
        s = seg.start - 1
        if seg.kind == "initial" or s < 0 or s + 1 >= T or layout.tree_of[s] == layout.tree_of[s + 1]:
            continue
        group = _group_frames(layout, s + 1, seg.frame)
        j, start, end = layout.midpoint_columns(s)
        kin = forward(layout.trees[j].model, 0.5 * (x[start] + x[end]))
        either = spans[s] | spans[s + 1]
        for a, b in _moving_pairs(world, layout.trees[layout.tree_of[s + 1]].model):
            key = (a.frame, b.frame)
            if (a.frame in group) == (b.frame in group) or key in out or frozenset(key) in either:
                continue
            (Ra, pa), (Rb, pb) = (_chord_pose(pk, s, sh.frame) if sh.frame in group else
                                  (kin.rotation(sh.index)[0], kin.position(sh.index)[0]) for sh in (a, b))
            d = DistanceQuery(a.geometry, b.geometry, 1e-6)(Ra, pa, Rb, pb).distance
            if -d > tolerance:
                out[key] = (s, -float(d))
    return out


def _chord_pose(pk: PathKinematics, s: int, frame: str) -> tuple[np.ndarray, np.ndarray]:
    """A frame's world pose halfway between slices s and s + 1 along the chord (lerp, slerp)."""
    from ..kin.so3 import matrix_to_quat, quat_to_matrix

    q0, q1 = matrix_to_quat(pk.rot(frame, s)), matrix_to_quat(pk.rot(frame, s + 1))
    q = q0 + (q1 if q0 @ q1 >= 0 else -q1)  # slerp halfway
    return quat_to_matrix(q / np.linalg.norm(q)), 0.5 * (pk.pos(frame, s) + pk.pos(frame, s + 1))


def _distance(world: World, frames: tuple[str, ...], slices: tuple[int, ...], name: str) -> Distance:
    a, b = (world.shape(f) for f in frames)
    return Distance(name, "eq", frames, slices, query=DistanceQuery(a.geometry, b.geometry, 1e-8))


def _no_jumps(modes: ModePlan, grid: TimeGrid) -> list[Term]:
    """Objects keep their pose across a switch, except when released into flight or landing from it."""
    out: list[Term] = []
    for seg in modes.segments:
        if seg.kind == "initial":
            continue
        before = modes.segment_at(seg.frame, seg.start - 1)
        prev = before.kind if before is not None else "initial"
        if prev in DYNAMIC_KINDS or (seg.kind in DYNAMIC_KINDS and prev == "stable"):
            continue
        out.append(NoJump("no jump", "eq", (seg.frame,), (seg.start,) * 6, s=seg.start))
    return out


def _core(world: World, frame: str) -> tuple[np.ndarray, np.ndarray]:
    shape = world.shape(frame)
    return core_box(shape.shape, shape.geometry)


def _mass(world: World, frame: str) -> float:
    f = world.scene.frames[world.model.rigid_root(frame)]
    return f.mass or world.scene.frames[frame].mass or DEFAULT_MASS


def _gravity(settings: Settings) -> np.ndarray:
    return np.array([0.0, 0.0, -settings.gravity]) if settings.gravity != 9.81 else GRAVITY


def _physics(world: World, entries: list[SkeletonEntry], grid: TimeGrid, modes: ModePlan,
             settings: Settings) -> list[Term]:
    out: list[Term] = []
    hits = {}
    for e in entries:
        if e.symbol == "impulse":
            s = grid.slice_of(e.start)
            if 0 <= s < grid.T - 1:
                hits[(e.frames[1], s)] = e
                masses = (_mass(world, e.frames[0]), _mass(world, e.frames[1]))
                after = modes.segment_at(e.frames[1], s)
                planar = after is not None and after.kind == "dynamicOn"
                impulse = Impulse("impulse", "eq", e.frames, (s,) * (4 if planar else 6), times=grid.times,
                                  masses=masses, s=s, core=_core(world, e.frames[0]), planar=planar)
                out.extend((impulse, ImpulseSign("impulse sign", "ineq", e.frames, (s,), impulse=impulse),
                            ImpulseEnergy("impulse energy", "ineq", e.frames, (s,), impulse=impulse)))
    gravity = _gravity(settings)
    for seg in modes.segments:
        if seg.kind not in DYNAMIC_KINDS:
            continue
        first = seg.start + 1 if (seg.frame, seg.start) in hits else seg.start
        slices = [t for t in range(max(first, 1), seg.end + 1) if t + 1 <= grid.T - 1]
        if not slices:
            continue
        rows = tuple(t for t in slices for _ in range(6))
        out.append(Flight("flight" if seg.kind == "dynamic" else "sliding", "eq", (seg.frame,), rows,
                          times=grid.times, planar=seg.kind == "dynamicOn", friction=settings.friction,
                          gravity=gravity))
    return out


def _hit_directions(world: World, entries: list[SkeletonEntry], grid: TimeGrid, modes: ModePlan,
                    settings: Settings) -> list[Term]:
    """At levels without velocities, a struck object's next keyframe lies in the direction it was hit,
    so that the path level's impulse finds a contact it can push through."""
    out: list[Term] = []
    gravity = _gravity(settings)
    for e in entries:
        s = grid.slice_of(e.start)
        if e.symbol != "impulse" or s < 0:
            continue
        seg = modes.segment_at(e.frames[1], s)
        if seg is None or seg.kind not in DYNAMIC_KINDS:
            continue
        end = min(seg.end + 1, grid.T - 1)
        if end > s:
            core = _core(world, e.frames[0])
            flight = float(grid.times[end] - grid.times[s]) if seg.kind == "dynamic" else 0.0
            rows = {"eq": 3 if flight else 1, "ineq": 1}
            out.extend(HitDirection(f"hit direction{suffix}", kind, e.frames, (s,) * rows[kind], s=s, e=end,
                                    core=core, flight_time=flight, gravity=gravity)
                       for kind, suffix in (("eq", ""), ("ineq", " sign")))
            approach = _striker_approach(modes, grid, e.frames, s, core, gravity)
            if approach is not None:
                out.append(approach)
    for flight, landing in drops(world, entries):
        s, end = grid.slice_of(flight.start), grid.slice_of(landing.start)
        if 0 <= s < end:
            out.append(DropFromRest("drop from rest", "eq", flight.frames, (s,) * 3, s=s, e=end,
                                    flight_time=float(grid.times[end] - grid.times[s]), gravity=gravity))
    return out


def striker_clearances(world: World, entries: list[SkeletonEntry], grid: TimeGrid, modes: ModePlan
                       ) -> list[Clearance]:
    """At levels without velocities, every striker clear of the table its target rests or slides on
    at the blow (`Clearance`)."""
    if grid.order == 2:
        return []
    out = []
    for e in entries:
        s = grid.slice_of(e.start)
        support = _support(world, modes, e.frames[1], s - 1) if e.symbol == "impulse" and s >= 1 else None
        if support is not None:
            a, b = world.shape(e.frames[0]), world.shape(support)
            out.append(Clearance("striker clear of the support", "ineq", (e.frames[0], support), (s,),
                                 query=DistanceQuery(a.geometry, b.geometry, 1e-8), as_margin=True))
    return out


def _support(world: World, modes: ModePlan, frame: str, s: int) -> str | None:
    """The shape an object rests or slides on at slice s (its table), or None if it is held or flies."""
    seg = modes.segment_at(frame, s) if s >= 0 else None
    if seg is None or seg.kind not in ("stableOn", "dynamicOn", "initial") or seg.parent is None:
        return None
    return seg.parent if seg.parent in world.scene.frames and world.scene.frames[seg.parent].shape else None


def _striker_approach(modes: ModePlan, grid: TimeGrid, frames: tuple[str, ...], s: int, core: tuple,
                      gravity: np.ndarray) -> StrikerApproach | None:
    """The keyframe levels' approach row of a blow at slice s whose striker flies or slides into a
    resting object: then its velocity follows from its keyframes."""
    a, b = frames
    striker, struck = modes.segment_at(a, s - 1), modes.segment_at(b, s - 1)
    if striker is None or striker.kind not in DYNAMIC_KINDS or not 0 <= striker.start < s:
        return None
    if struck is not None and struck.kind in DYNAMIC_KINDS:
        return None
    flight = float(grid.times[s] - grid.times[striker.start]) if striker.kind == "dynamic" else 0.0
    return StrikerApproach("striker approach", "ineq", frames, (s,), s=s, s0=striker.start, core=core,
                           flight_time=flight, gravity=gravity)


def drops(world: World, entries: list[SkeletonEntry]) -> list[tuple[SkeletonEntry, SkeletonEntry]]:
    """(flight, landing) of every object let go without a blow by what no gripper holds (a piece
    broken off: no throw, no hit) and caught by a next mode: it falls from rest."""
    model = world.model
    struck = {(e.frames[1], e.start) for e in entries if e.symbol == "impulse"}
    modes = [e for e in entries if e.kind is GeoKind.MODE]
    out = []
    for k, e in enumerate(modes):
        if e.symbol != "dynamic" or (e.subject, e.start) in struck:
            continue
        before = [m for m in modes[:k] if m.subject == e.subject]
        if before and (before[-1].symbol != "stable" or robot_of(model, model.index[before[-1].frames[0]])):
            continue  # thrown, or let go from a slide or a rest
        landing = next((m for m in modes[k + 1:] if m.subject == e.subject), None)
        if landing is not None:
            out.append((e, landing))
    return out


def _slides_on_tables(world: World, grid: TimeGrid, modes: ModePlan, pinned: set) -> list[Term]:
    """At levels without velocities, an object sliding on a table stays on it, up to the keyframe
    after its slide, where the next mode (a grasp) takes it over: the path level's sliding rows
    reach that slice too, so a keyframe that lifts the object off the table has no path."""
    out: list[Term] = []
    for seg in modes.segments:
        if seg.kind != "dynamicOn":
            continue
        slices = [k for k in range(seg.start, min(seg.end + 1, grid.T - 1) + 1) if (seg.frame, k) not in pinned]
        if slices:
            out.append(OnSurface("onSurface", "eq", (seg.parent, seg.frame), tuple(k for k in slices for _ in range(3)),
                                 height=world.resting_height(seg.parent, seg.frame)))
    return out


def _collision_mode(settings: Settings, level: str) -> str:
    """off | penalty | hard: `auto` is a penalty at the sequence level and hard on the path."""
    if settings.collisions != "auto":
        return settings.collisions
    return "hard" if level == "path" else "penalty" if level == "sequence" else "off"


def _collisions(world: World, layout: Layout, contacts: tuple | None, grid: TimeGrid, settings: Settings,
                level: str, keep: frozenset = frozenset()) -> list[Term]:
    mode = _collision_mode(settings, level)
    if mode == "off":
        return []
    intended, spans = contacts
    watch = _pairs_for_slices(world, layout, intended, layout.x0, PRUNE_DISTANCE, keep)
    if not watch:
        return []
    pairs = list(watch)
    queries, spheres, boxes = [], np.empty((len(pairs), 2, 4)), np.empty((len(pairs), 2, 6))
    for p, (a, b) in enumerate(pairs):
        qa, qb = world.shape(a), world.shape(b)
        queries.append(DistanceQuery(qa.geometry, qb.geometry, 1e-6))
        for side, shape in enumerate((qa, qb)):
            centre, radius = bounding_sphere(shape.geometry)
            spheres[p, side] = (*centre, radius)
            boxes[p, side] = bounding_box(shape.geometry)
    pair_slices = [tuple(watch[pair]) for pair in pairs]
    slices = tuple(s for ss in pair_slices for s in ss)
    if mode == "hard":
        terms: list[Term] = [Collisions("collision", "ineq", (), slices, pairs=pairs, pair_slices=pair_slices,
                                        queries=queries, spheres=spheres, boxes=boxes, margin=HARD_MARGIN,
                                        broad=BROAD_PHASE)]
        # between slices: a pair watched at slice s is watched halfway to s − 1 and to s + 1, unless
        # either end is in the span of one of its intended contacts (as `lgp verify` has it)
        def between(pair: tuple[str, str], m: int) -> bool:
            return m <= grid.T - 2 and not any(frozenset(pair) in spans[k] for k in (max(m, 0), m + 1))

        intervals = [sorted({m for s in ss for m in (s - 1, s) if between(pair, m)})
                     for pair, ss in zip(pairs, pair_slices)]
        keep_p = [p for p, iv in enumerate(intervals) if iv]
        if keep_p and grid.T > 1:
            mid_slices = tuple(max(m, 0) for p in keep_p for m in intervals[p])
            terms.append(MidpointCollisions("collision between slices", "ineq", (), mid_slices,
                                            pairs=[pairs[p] for p in keep_p], queries=[queries[p] for p in keep_p],
                                            spheres=spheres[keep_p], boxes=boxes[keep_p], margin=HARD_MARGIN,
                                            broad=BROAD_PHASE,
                                            intervals=[intervals[p] for p in keep_p]))
        return terms
    return [Collisions("collision", "sos", (), slices, scale=float(np.sqrt(settings.penalty)), pairs=pairs,
                       pair_slices=pair_slices, queries=queries, spheres=spheres, boxes=boxes, margin=PENALTY_MARGIN,
                       broad=PENALTY_MARGIN)]
