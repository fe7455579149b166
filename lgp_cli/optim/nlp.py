"""Terms assembled into one NLP with a fixed sparsity structure, and its solve.

min Σ_cost r(x)²  s.t.  h(x) = 0,  g(x) <= 0,  lb <= x <= ub.
`solve_nlp` runs the augmented-Lagrangian Gauss–Newton solver (`aula.py`) and, when asked, an IPOPT
polish (cyipopt) whose Hessian is Gauss–Newton, 2·J_rᵀJ_r + damping·I plus a multiplier-weighted
constraint proxy: exact enough near a solution of a sum of squares and far cheaper than a
quasi-Newton approximation on path problems.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp

from .evaluation import PathKinematics
from .features import Term
from .layout import Layout
from .result import LevelResult, Violation

FIXED_PROBE = 0.05  # [rad, m] spread of the random point `NLP.fixed_violations` checks a row at
FIXED_ZERO = 1e-9  # a Jacobian row's absolute sum, and a value's change, at most this: zero


def _excess(kind: str, values: np.ndarray) -> np.ndarray:
    """How far constraint rows of one kind are violated: |h| for equalities, max(g, 0) for inequalities."""
    return np.abs(values) if kind == "eq" else np.maximum(values, 0.0)


@dataclass
class _Group:
    """Terms of one kind stacked: row offsets, and how raw Jacobian entries fold into unique ones."""

    terms: list[Term]
    offsets: np.ndarray  # first row of each term
    m: int
    rows: np.ndarray = None  # (nnz,) unique entries
    cols: np.ndarray = None
    fold: np.ndarray = None  # raw entry -> unique entry


def _block_structure(group: _Group, blocks_per_term: list[list]) -> tuple[np.ndarray, np.ndarray]:
    """Row and column of every raw Jacobian entry, in the order `_block_data` lays out their values."""
    rows, cols = [], []
    for off, blocks in zip(group.offsets, blocks_per_term):
        for row0, c, J in blocks:
            if np.ndim(row0):  # rows with columns of their own: (k,), (k, c), (k, c)
                rows.append(np.repeat(off + np.asarray(row0), c.shape[1]))
                cols.append(np.asarray(c).ravel())
                continue
            r = J.shape[0]
            rows.append(np.repeat(off + row0 + np.arange(r), len(c)))
            cols.append(np.tile(c, r))
    if not rows:
        return np.zeros(0, int), np.zeros(0, int)
    return np.concatenate(rows), np.concatenate(cols)


def _block_data(blocks_per_term: list[list]) -> np.ndarray:
    """The raw Jacobian entries of every block, row-major per block (the structure is fixed)."""
    data = [J.ravel() for blocks in blocks_per_term for _, _, J in blocks]
    return np.concatenate(data) if data else np.zeros(0)


class NLP:
    """The assembled problem; evaluations at one x are cached, since IPOPT asks for f, g and their
    derivatives at the same point in separate calls."""

    def __init__(self, layout: Layout, terms: list[Term], damping: float = 0.01) -> None:
        self.layout = layout
        # Levenberg–Marquardt damping added to the Gauss–Newton Hessian: directions only constraints
        # see (a redundant arm's null space, a grasp's relative pose) would otherwise have no curvature
        self.damping = damping
        self.n = layout.n
        self.groups = {}
        for kind in ("sos", "eq", "ineq"):
            ts = [t for t in terms if t.kind == kind and t.rows > 0]
            offsets = np.cumsum([0] + [t.rows for t in ts])
            self.groups[kind] = _Group(ts, offsets[:-1], int(offsets[-1]))
        self.m_eq, self.m_ineq = self.groups["eq"].m, self.groups["ineq"].m
        self.iterations = 0
        self._cached_x: np.ndarray | None = None
        self._cached: dict = {}
        self._structure(layout.x0)

    # -- structure ------------------------------------------------------------------------
    def _structure(self, x: np.ndarray) -> None:
        pk = PathKinematics(self.layout, x)
        for group in self.groups.values():
            rows, cols = _block_structure(group, [term.evaluate(pk)[1] for term in group.terms])
            keys = rows.astype(np.int64) * self.n + cols
            unique, fold = np.unique(keys, return_inverse=True)
            group.rows, group.cols, group.fold = unique // self.n, unique % self.n, fold
        cons_rows = np.concatenate((self.groups["eq"].rows, self.groups["ineq"].rows + self.groups["eq"].m))
        self.j_rows = cons_rows
        self.j_cols = np.concatenate((self.groups["eq"].cols, self.groups["ineq"].cols))
        cost = self.groups["sos"]
        Jc = sp.csr_matrix((np.ones(len(cost.rows)), (cost.rows, cost.cols)), shape=(cost.m, self.n))
        m = self.m_eq + self.m_ineq
        Jg = sp.csr_matrix((np.ones(len(self.j_rows_all(True))), self.j_rows_all(False)), shape=(m, self.n))
        H = (sp.tril(Jc.T @ Jc) + sp.tril(Jg.T @ Jg) + sp.identity(self.n)).tocoo()  # diagonal: damping
        keys = H.row.astype(np.int64) * self.n + H.col
        order = np.argsort(keys)
        self._h_keys = keys[order]
        self.h_rows, self.h_cols = H.row[order], H.col[order]
        self._h_diag = np.searchsorted(self._h_keys, np.arange(self.n, dtype=np.int64) * (self.n + 1))

    def j_rows_all(self, values: bool):
        return self.j_rows if values else (self.j_rows, self.j_cols)

    def _evaluate_raw(self, x: np.ndarray) -> dict:
        pk = PathKinematics(self.layout, x)
        out = {}
        for kind, group in self.groups.items():
            values, blocks = [], []
            for term in group.terms:
                v, b = term.evaluate(pk)
                if len(v) != term.rows:
                    raise AssertionError(f"{term!r} returned {len(v)} rows")  # pragma: no cover
                values.append(v)
                blocks.append(b)
            out[kind] = (np.concatenate(values) if values else np.zeros(0), _block_data(blocks))
        return out

    def forget(self) -> None:
        """Drop the cached evaluation: a term's parameters changed."""
        self._cached_x = None

    def evaluate(self, x: np.ndarray) -> dict:
        """{kind: (values (m,), Jacobian data (nnz,) on (group.rows, group.cols))} at x."""
        if self._cached_x is not None and np.array_equal(x, self._cached_x):
            return self._cached
        raw = self._evaluate_raw(x)
        out = {}
        for kind, group in self.groups.items():
            values, data = raw[kind]
            out[kind] = (values, np.bincount(group.fold, weights=data, minlength=len(group.rows)))
        self._cached_x, self._cached = x.copy(), out
        return out

    def cost_jacobian(self, x: np.ndarray) -> sp.csr_matrix:
        g = self.groups["sos"]
        return sp.csr_matrix((self.evaluate(x)["sos"][1], (g.rows, g.cols)), shape=(g.m, self.n))

    # -- the IPOPT callbacks -----------------------------------------------------------
    def objective(self, x: np.ndarray) -> float:
        r = self.evaluate(x)["sos"][0]
        return float(r @ r)

    def gradient(self, x: np.ndarray) -> np.ndarray:
        r = self.evaluate(x)["sos"][0]
        return 2.0 * (self.cost_jacobian(x).T @ r)

    def constraints(self, x: np.ndarray) -> np.ndarray:
        ev = self.evaluate(x)
        return np.concatenate((ev["eq"][0], ev["ineq"][0]))

    def jacobianstructure(self) -> tuple[np.ndarray, np.ndarray]:
        return self.j_rows, self.j_cols

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        ev = self.evaluate(x)
        return np.concatenate((ev["eq"][1], ev["ineq"][1]))

    def hessianstructure(self) -> tuple[np.ndarray, np.ndarray]:
        return self.h_rows, self.h_cols

    def hessian(self, x: np.ndarray, lagrange: np.ndarray, obj_factor: float) -> np.ndarray:
        """obj_factor · (2 J_rᵀJ_r + damping·I) + Σ |λ_i| J_iᵀJ_i: Gauss–Newton for the costs, and for
        the constraints a positive curvature proxy weighted by their multipliers."""
        Jc = self.cost_jacobian(x)
        Jg = sp.csr_matrix((self.jacobian(x), (self.j_rows, self.j_cols)), shape=(self.m_eq + self.m_ineq, self.n))
        Jg = sp.diags(np.sqrt(np.abs(lagrange))) @ Jg
        H = (obj_factor * 2.0 * sp.tril(Jc.T @ Jc) + sp.tril(Jg.T @ Jg)).tocoo()
        keys = H.row.astype(np.int64) * self.n + H.col
        out = np.zeros(len(self._h_keys))
        np.add.at(out, np.searchsorted(self._h_keys, keys), H.data)
        out[self._h_diag] += obj_factor * self.damping
        return out

    def intermediate(self, alg_mod, iter_count, *args) -> bool:
        self.iterations = int(iter_count)
        return True

    def row_keys(self, kind: str) -> list[tuple]:
        """A name for every row of one kind that stays the same when the problem is rebuilt with other
        collision pairs: (term, frames, slice, k-th such row), so that multipliers can move over."""
        keys: list[tuple] = []
        group = self.groups[kind]
        for term in group.terms:
            seen: dict[tuple, int] = {}
            for frames, first, end in term.row_groups():
                for r in range(first, end):
                    base = (term.name, frames, int(term.slices[r]))
                    seen[base] = seen.get(base, -1) + 1
                    keys.append((*base, seen[base]))
        return keys

    # -- reporting -----------------------------------------------------------------------
    def violations(self, x: np.ndarray, top: int = 5) -> tuple[float, float, list[Violation]]:
        ev = self.evaluate(x)
        return self._report({kind: ev[kind][0] for kind in ("eq", "ineq")}, top)

    def _report(self, values: dict, top: int, rows: dict | None = None) -> tuple[float, float, list[Violation]]:
        """The largest violation of each kind and the worst `top` violated row groups, from the constraint
        values of each kind; `rows`: per kind, a mask of the rows to consider (all by default)."""
        found: list[Violation] = []
        worst = {}
        for kind in ("eq", "ineq"):
            group = self.groups[kind]
            amount = _excess(kind, values[kind])
            if rows is not None:
                amount = np.where(rows[kind], amount, 0.0)
            worst[kind] = float(amount.max(initial=0.0))
            for term, off in zip(group.terms, group.offsets):
                for frames, first, end in term.row_groups():
                    part = amount[off + first: off + end] / max(term.scale, 1e-12)
                    if part.size and part.max() > 0:
                        i = int(np.argmax(part))
                        found.append(Violation(term.name, frames, int(term.slices[first + i]), float(part[i])))
        found.sort(key=lambda v: -v.amount)
        return worst["eq"], worst["ineq"], found[:top]

    def fixed_violations(self, x: np.ndarray, limit: float, top: int = 5
                         ) -> tuple[float, float, list[Violation]] | None:
        """The violations (as `violations` reports them) of the constraint rows violated by more than
        `limit` at x that no variable moves (a zero Jacobian row there and at a random nearby point,
        where the value is the same), or None if there is none. No solve can meet them (06: a ball
        struck into a slide on the table, then put on the bucket 4 cm higher: the slide's height row
        at the landing is 4 cm off whatever the arms do). The evaluation cached is x's again after."""
        suspects, at_x = self._still_rows(x, limit)
        if not any(mask.any() for mask in suspects.values()):
            return None
        rng = np.random.default_rng(0)  # a fixed probe: the verdict is deterministic
        probe = np.clip(x + FIXED_PROBE * rng.standard_normal(self.n), self.layout.lb, self.layout.ub)
        still, at_probe = self._still_rows(probe, limit)
        self.evaluate(x)  # the solve that follows starts here
        fixed = {kind: suspects[kind] & still[kind] & (np.abs(at_probe[kind] - at_x[kind]) <= FIXED_ZERO)
                 for kind in suspects}
        if not any(mask.any() for mask in fixed.values()):
            return None
        return self._report(at_x, top, rows=fixed)

    def _still_rows(self, x: np.ndarray, limit: float) -> tuple[dict, dict]:
        """Per constraint kind, the rows violated by more than `limit` at x whose Jacobian row is zero,
        and the constraint values there."""
        ev = self.evaluate(x)
        still, values = {}, {}
        for kind in ("eq", "ineq"):
            group = self.groups[kind]
            values[kind], data = ev[kind]
            slope = np.bincount(group.rows, weights=np.abs(data), minlength=group.m)
            still[kind] = (_excess(kind, values[kind]) > limit) & (slope <= FIXED_ZERO)
        return still, values

    def __repr__(self) -> str:
        return f"NLP({self.n} variables, {self.groups['sos'].m} cost rows, {self.m_eq} eq, {self.m_ineq} ineq)"


@dataclass(frozen=True)
class Multipliers:
    """Augmented-Lagrangian state by row name (`NLP.row_keys`): what a re-solve continues from."""

    eq: dict
    ineq: dict
    mu: float

    def arrays(self, nlp: NLP) -> tuple[np.ndarray, np.ndarray]:
        return (np.array([self.eq.get(k, 0.0) for k in nlp.row_keys("eq")]),
                np.array([self.ineq.get(k, 0.0) for k in nlp.row_keys("ineq")]))

    def __repr__(self) -> str:
        return f"Multipliers({len(self.eq)} eq, {len(self.ineq)} ineq, mu={self.mu:g})"


BOUND_SLACK = 10  # the pose and sequence levels hold up to this many times the tolerance: they only prune
# (the search's bounds) and seed the path level, and a local solve that stalls a millimetre short is no proof


@dataclass(frozen=True)
class SolverOptions:
    tolerance: float = 1e-3  # feasibility tolerance on |h| and max(g, 0) [m, rad, ...]
    max_iterations: int = 60  # of the IPOPT polish
    max_seconds: float = 60.0
    verbose: bool = False
    dampings: tuple[float, ...] = (1.0,)  # Levenberg–Marquardt damping of the IPOPT polish's Hessian
    polish: bool = False  # refine a feasible augmented-Lagrangian solution with IPOPT (costs ~1 % less, takes longer)
    bound_tolerance: float | None = None  # if set, the pose and sequence levels solve to this tolerance and
    # are feasible up to it (`lgp solve` floors it at the default: those levels only prune and seed the
    # path level); the path keeps `tolerance`
    bound_accept: float | None = None  # if larger, the pose and sequence levels are feasible up to this violation
    # while they still solve to `bound_tolerance` (or `tolerance`): a keyframe solve that stalls just short
    # still seeds the path (`lgp solve` and the search: ten times the tolerance)

    @classmethod
    def as_lgp_solve(cls, tolerance: float = 1e-3, **kwargs) -> SolverOptions:
        """The options `lgp solve` runs with: the keyframe levels only seed the path, so a tolerance
        tighter than the default is the path's alone, and they hold up to ten times the tolerance,
        as the search's bounds do."""
        return cls(tolerance=tolerance, bound_tolerance=max(tolerance, cls.tolerance),
                   bound_accept=BOUND_SLACK * tolerance, **kwargs)


# Keyframe problems are small and often infeasible (the search's bounds): there the augmented
# Lagrangian damps zigzags, starts each round lightly damped and gives up sooner: a failing bound
# takes a quarter of the steps (README). The path level ends an inner loop at steps below 3 mm
# (or mrad): its rounds otherwise crawl on in millimetre steps against the curvature of its contact
# constraints, which Gauss–Newton leaves out, before λ moves; as many of `benchmarks/skeletons.py`
# stay feasible as at 1 mm, and the golden paths take half the steps (README). A path still violated
# by a unit (1 m, 1 m/s², ...) after its first round is a wreck and ends there, with no further start
# guess: the feasible paths of `benchmarks/skeletons.py` are below 0.5 by then, while a thrown tool
# that must slide into a hit starts at 20 and stays there through every round and start guess.
# A path whose violation stops shrinking (by 30 % a round, once μ >= 10⁴) ends after four such rounds
# instead of six, leaving its time to the next start guess: on `benchmarks/skeletons.py` the same 12
# of 14 paths hold, in fewer steps where a first guess stalls (07's push 105 instead of 147, 03's
# 158 instead of 199, two-sticks' 339 instead of 383) and the same elsewhere; after three, 07's fails.
KEYFRAME_AULA = {"reversal_damping": 10.0, "damping_cap": 1.0, "stall_rounds": 3}
PATH_AULA = {"step_tolerance": 3e-3, "hopeless_mu": 100.0,  # the first round's penalty (AulaOptions.mu)
             "stall_rounds": 4}


def solve_nlp(nlp: NLP, level: str, x0: np.ndarray, options: SolverOptions,
              warm: Multipliers | None = None) -> tuple[np.ndarray, LevelResult, Multipliers]:
    """Augmented-Lagrangian Gauss–Newton from x0 (robust; `warm` continues from an earlier solve's
    multipliers), then an IPOPT polish kept only when it stays feasible and lowers the cost.
    Infeasibility is a result (LevelResult.feasible False), decided without a solve when a violated row
    is one no variable moves (`NLP.fixed_violations`). Returns the AuLa multipliers as well."""
    from .aula import AulaOptions, solve_aula

    keyframe = level != "path"
    aim = options.bound_tolerance if options.bound_tolerance and keyframe else options.tolerance
    accept = max(aim, options.bound_accept or 0.0) if keyframe else aim
    tuned = KEYFRAME_AULA if keyframe else PATH_AULA
    x0 = np.clip(x0, nlp.layout.lb, nlp.layout.ub)
    fixed = nlp.fixed_violations(x0, accept)
    if fixed is not None:  # decided without a solve, by these rows alone
        max_eq, max_ineq, worst = fixed
        return x0, LevelResult(level, False, "a constraint no variable moves (no solve)", nlp.objective(x0), max_eq,
                               max_ineq, 0, 0.0, accept, nlp.n, tuple(worst), hopeless=True), None
    first = solve_aula(nlp, x0, AulaOptions(tolerance=aim * 0.1, max_seconds=options.max_seconds, **tuned), warm)
    max_eq, max_ineq, worst = nlp.violations(first.x)
    feasible = max_eq <= accept and max_ineq <= accept
    timed_out = first.timed_out and not feasible
    status = "augmented Lagrangian: " + ("converged" if feasible else
                                         f"time limit ({options.max_seconds:.3g} s)" if timed_out else
                                         "a wreck (violated by a unit or more)" if first.hopeless else
                                         "constraints remain violated")
    best = (first.x, LevelResult(level, feasible, status, nlp.objective(first.x), max_eq, max_ineq,
                                 first.iterations, first.seconds, accept, nlp.n, tuple(worst), timed_out,
                                 hopeless=first.hopeless and not feasible))
    if feasible and options.polish:
        nlp.damping = options.dampings[0]
        x, polished = _solve_once(nlp, level, first.x, options)
        if polished.feasible and polished.cost <= best[1].cost:
            best = (x, replace(polished, status="augmented Lagrangian, then IPOPT: " + polished.status))
        spent, iterations = first.seconds + polished.seconds, first.iterations + polished.iterations
    else:
        spent, iterations = first.seconds, first.iterations
    x, result = best
    return x, replace(result, seconds=spent, iterations=iterations), first.multipliers


def _solve_once(nlp: NLP, level: str, x0: np.ndarray, options: SolverOptions) -> tuple[np.ndarray, LevelResult]:
    import cyipopt

    m = nlp.m_eq + nlp.m_ineq
    cl = np.concatenate((np.zeros(nlp.m_eq), np.full(nlp.m_ineq, -np.inf)))
    cu = np.zeros(m)
    lb = np.where(np.isfinite(nlp.layout.lb), nlp.layout.lb, -2e19)
    ub = np.where(np.isfinite(nlp.layout.ub), nlp.layout.ub, 2e19)
    problem = cyipopt.Problem(n=nlp.n, m=m, problem_obj=nlp, lb=lb, ub=ub, cl=cl, cu=cu)
    problem.add_option("print_level", 5 if options.verbose else 0)
    problem.add_option("sb", "yes")
    problem.add_option("tol", 1e-6)
    problem.add_option("constr_viol_tol", options.tolerance * 0.1)
    problem.add_option("acceptable_tol", 1e-3)
    problem.add_option("acceptable_constr_viol_tol", options.tolerance * 0.5)
    problem.add_option("acceptable_iter", 5)
    problem.add_option("max_iter", options.max_iterations)
    problem.add_option("max_cpu_time", options.max_seconds)
    problem.add_option("mu_strategy", "adaptive")
    problem.add_option("nlp_scaling_method", "none")
    nlp.iterations = 0
    start = time.perf_counter()
    x0 = np.clip(x0, nlp.layout.lb, nlp.layout.ub)
    x, info = problem.solve(x0)
    seconds = time.perf_counter() - start
    max_eq, max_ineq, worst = nlp.violations(x)
    feasible = max_eq <= options.tolerance and max_ineq <= options.tolerance
    status = info["status_msg"].decode() if isinstance(info["status_msg"], bytes) else str(info["status_msg"])
    iterations = nlp.iterations
    result = LevelResult(level, feasible, status.strip(), nlp.objective(x), max_eq, max_ineq, iterations,
                         seconds, options.tolerance, nlp.n, tuple(worst))
    return x, result
