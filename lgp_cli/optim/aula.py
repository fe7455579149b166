"""An augmented-Lagrangian Gauss–Newton solver for the same NLP: the robust first stage.

Keyframe problems couple nonlinear equalities (an object must not jump at a switch, a tool must
touch the ball) whose curvature a Gauss–Newton model ignores; an interior-point method on that model
takes overlong steps and cycles. The reference system's remedy works well here: fold the constraints
into a sum of squares (μ (h + λ/2μ)² for equalities, the same for active inequalities), minimise it by
Levenberg–Marquardt steps no longer than `max_step`, then update λ and grow μ. With `--polish`,
IPOPT refines the result.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .nlp import NLP, Multipliers


@dataclass(frozen=True)
class AulaOptions:
    tolerance: float = 1e-3  # target on max |h| and max(g, 0)
    mu: float = 100.0  # initial penalty (constraints in m and rad against costs of order 1)
    mu_growth: float = 5.0
    mu_max: float = 1e6
    outer: int = 25
    inner: int = 40
    max_step: float = 0.2  # [rad, m] largest step (infinity norm), as the reference uses
    step_tolerance: float = 1e-3  # [rad, m] an inner loop ends below this step; λ is updated then
    max_seconds: float = 30.0
    stall_mu: float = 1e4  # once the penalty is this large, ...
    stall_ratio: float = 0.7  # ... outer steps that leave the violation above this factor of its best,
    stall_rounds: int = 6  # this many in a row, end the solve: the constraints cannot be met
    hopeless: float = 1.0  # a violation still this large [m, rad, m/s, ...] once the penalty is hopeless_mu
    # ends the solve too: a wreck (a thrown tool falling through its table) that no further round mends
    hopeless_mu: float = 1e4
    reversal_damping: float = 1.0  # a step that turns back on the last one multiplies the damping by this:
    # a zigzag across a kink (an inequality that turns active and inactive) then shortens its steps
    damping_cap: float = 1e2  # the damping each outer round starts from, at most


@dataclass
class AulaResult:
    x: np.ndarray
    iterations: int  # inner (Gauss–Newton) steps
    max_eq: float
    max_ineq: float
    seconds: float
    multipliers: Multipliers | None = None
    timed_out: bool = False  # stopped by max_seconds before meeting the tolerance
    hopeless: bool = False  # stopped by the `hopeless` rule


DENSE_LIMIT = 200  # variables: below this (the keyframe levels) dense linear algebra beats scipy.sparse's overhead


def _stacked(nlp: NLP, x: np.ndarray, lam_h: np.ndarray, lam_g: np.ndarray, mu: float, dense: bool
             ) -> tuple[np.ndarray, np.ndarray | sp.csr_matrix, float]:
    """The augmented Lagrangian as one residual vector (r, its Jacobian, a numpy array if `dense`) and
    its value."""
    ev = nlp.evaluate(x)
    r_c, d_c = ev["sos"]
    h, d_h = ev["eq"]
    g, d_g = ev["ineq"]
    gc, gh, gg = nlp.groups["sos"], nlp.groups["eq"], nlp.groups["ineq"]
    sq = np.sqrt(mu)
    active = (g > 0) | (lam_g > 0)
    r_h = sq * (h + lam_h / (2 * mu))
    r_g = np.where(active, sq * (g + lam_g / (2 * mu)), 0.0)
    on = active[gg.rows]  # inactive inequalities add nothing: leave their entries out of JᵀJ
    rows = np.concatenate((gc.rows, gh.rows + gc.m, gg.rows[on] + gc.m + gh.m))
    cols = np.concatenate((gc.cols, gh.cols, gg.cols[on]))
    data = np.concatenate((d_c, sq * d_h, sq * d_g[on]))
    shape = (gc.m + gh.m + gg.m, nlp.n)
    if dense:
        J = np.zeros(shape)
        J[rows, cols] = data  # (row, column) pairs are unique within each group, and groups take their own rows
    else:
        J = sp.csr_matrix((data, (rows, cols)), shape=shape)
    r = np.concatenate((r_c, r_h, r_g))
    constant = -np.sum(lam_h ** 2) / (4 * mu) - np.sum(np.where(active, lam_g ** 2, 0.0)) / (4 * mu)
    return r, J, float(r @ r + constant)


def _value(nlp: NLP, x: np.ndarray, lam_h, lam_g, mu) -> float:
    """The augmented Lagrangian's value at a trial point. Evaluated with Jacobians, which cost little
    more than the values (the distance queries dominate both) and are then at hand, cached, when the
    trial is accepted, as it mostly is."""
    ev = nlp.evaluate(x)
    r_c, h, g = ev["sos"][0], ev["eq"][0], ev["ineq"][0]
    active = (g > 0) | (lam_g > 0)
    r_h = h + lam_h / (2 * mu)
    r_g = np.where(active, g + lam_g / (2 * mu), 0.0)
    constant = -np.sum(lam_h ** 2) / (4 * mu) - np.sum(np.where(active, lam_g ** 2, 0.0)) / (4 * mu)
    return float(r_c @ r_c + mu * (r_h @ r_h + r_g @ r_g) + constant)


def solve_aula(nlp: NLP, x0: np.ndarray, options: AulaOptions = AulaOptions(),
               warm: Multipliers | None = None) -> AulaResult:
    """From x0, or continuing an earlier solve's multipliers and penalty (`warm`) after rows changed."""
    start = time.perf_counter()
    lb, ub = nlp.layout.lb, nlp.layout.ub
    x = np.clip(x0.astype(float).copy(), lb, ub)
    if warm is None:
        lam_h, lam_g = np.zeros(nlp.m_eq), np.zeros(nlp.m_ineq)
        mu = options.mu
    else:
        (lam_h, lam_g), mu = warm.arrays(nlp), warm.mu
    steps = 0
    dense = nlp.n <= DENSE_LIMIT
    damping = 1e-2
    max_eq = max_ineq = np.inf
    stalled, best = 0, np.inf
    hopeless = False
    for _ in range(options.outer):
        damping = min(damping, options.damping_cap)  # a new λ and μ: forget how hard the last problem was
        last = None
        for _ in range(options.inner):
            r, J, f = _stacked(nlp, x, lam_h, lam_g, mu, dense)
            grad = J.T @ r
            JtJ = J.T @ J if dense else (J.T @ J).tocsc()
            accepted, grow = False, 2.0
            for _ in range(12):  # Levenberg–Marquardt, damping by the gain ratio (Nielsen's rule)
                if dense:
                    delta = -np.linalg.solve(JtJ + damping * np.eye(nlp.n), grad)
                else:
                    delta = -spla.spsolve(JtJ + sp.identity(nlp.n, format="csc") * damping, grad)
                big = np.max(np.abs(delta), initial=0.0)
                if big > options.max_step:
                    delta *= options.max_step / big
                x_new = np.clip(x + delta, lb, ub)
                f_new = _value(nlp, x_new, lam_h, lam_g, mu)
                d = x_new - x
                predicted = -(2.0 * float(grad @ d) + float(d @ (JtJ @ d)))  # decrease of the GN model
                gain = (f - f_new) / predicted if predicted > 0 else -1.0
                if gain > 0:
                    accepted = True
                    damping = max(damping * max(1.0 / 3.0, 1.0 - (2.0 * gain - 1.0) ** 3), 1e-6)
                    if last is not None and float(d @ last) < -0.5 * float(np.linalg.norm(d) * np.linalg.norm(last)):
                        damping *= options.reversal_damping
                    last = d
                    break
                damping *= grow
                grow *= 2.0
            steps += 1
            if not accepted:
                break
            moved = np.max(np.abs(x_new - x), initial=0.0)
            x = x_new
            if moved < options.step_tolerance or time.perf_counter() - start > options.max_seconds:
                break
        ev = nlp.evaluate(x)
        h, g = ev["eq"][0], ev["ineq"][0]
        max_eq = float(np.max(np.abs(h), initial=0.0))
        max_ineq = float(np.max(np.maximum(g, 0.0), initial=0.0))
        if max_eq <= options.tolerance and max_ineq <= options.tolerance:
            break
        if time.perf_counter() - start > options.max_seconds:
            break
        violation = max(max_eq, max_ineq)
        stalled = stalled + 1 if mu >= options.stall_mu and violation > options.stall_ratio * best else 0
        hopeless = mu >= options.hopeless_mu and violation >= options.hopeless
        if stalled >= options.stall_rounds or hopeless:
            break
        best = min(best, violation)
        lam_h = lam_h + 2 * mu * h
        lam_g = np.maximum(0.0, lam_g + 2 * mu * g)
        mu = min(mu * options.mu_growth, options.mu_max)
    state = Multipliers(dict(zip(nlp.row_keys("eq"), lam_h)), dict(zip(nlp.row_keys("ineq"), lam_g)), mu)
    seconds = time.perf_counter() - start
    met = max_eq <= options.tolerance and max_ineq <= options.tolerance
    return AulaResult(x, steps, max_eq, max_ineq, seconds, state,
                      timed_out=not met and stalled < options.stall_rounds and not hopeless
                      and seconds > options.max_seconds, hopeless=hopeless)
