"""The motion on the output grid: piecewise-constant jerk whose pieces are the grid's intervals.

A controller plays a CSV row by row: on the interval that starts at row k it holds the row's
jerk j_k, so row k + 1 is exactly where that cubic leads. A planned segment's jerk switches
at Ruckig's or the optimiser's knots, which are not on the grid, so its samples are not such a
chain. `segment_on_grid` builds one that is: per actuator, the jerk of each grid interval is the mean
jerk of the planned motion over it (exact wherever the plan's jerk is constant on the
interval: then the states agree at the grid points), corrected on the intervals around the
plan's jerk switches by the smallest L1 change (a linear programme: `_l1_lp`, its unique optimum
exactly where its dual proves one, else HiGHS through highspy) that

- starts in the segment's start state and ends in its end state at the end of a grid interval;
- keeps |j| <= j_max on every interval, |a| <= a_max and |v| <= v_max at every grid point and
  at each interval's midpoint, and rho in the stroke at the grid points;

and the result is checked on the exact velocity peak of every piece (a peak above v_max
between the checked points becomes a checked point and the LP is solved again). Where no
such correction exists around the switches, more intervals are freed (every one, in a segment
of at most ALL_FREE intervals), then the segment is lengthened by one interval at a time (up
to EXTRA_INTERVALS; from rest it then follows the plan slowed down to its new length, which
gives every limit room). Last, the free jerks are polished by least squares so that the end
state is met to rounding. `motion_on_grid` does this for every segment of a motion. The grid
motion is then what mmpr-plan verifies, certifies and writes: its limits hold exactly, and its
margins are proved on its own pieces.
"""

from __future__ import annotations

import functools
import itertools
import math
import threading
from dataclasses import dataclass, replace

import numpy as np

from kinematics import manifold

from planner.model import jerk_profile
from planner.model.segment import SegmentResult
from planner.model.properties import Check
from planner.errors import GridError

FREE_AROUND = (0, 2, 6, 20)
"""Grid intervals freed on each side of an interval with a jerk switch, tried in turn."""
ALL_FREE = 1500
"""Segments of at most this many intervals may, as a last resort, change every interval's jerk."""
EXTRA_INTERVALS = 3
"""Grid intervals a segment may be lengthened by when no correction exists at its own length."""
_TIGHTEN = 3
"""Re-solves allowed after a velocity peak between the checked points."""


@dataclass(frozen=True)
class GridLimits:
    """Per-actuator bounds (3,) each: |v| <= v, |a| <= a, |j| <= j; stroke lo <= rho <= hi
    (+-inf where unbounded)."""

    v: np.ndarray
    a: np.ndarray
    j: np.ndarray
    lo: np.ndarray
    hi: np.ndarray

    @classmethod
    def of(cls, limits) -> "GridLimits":
        """From a `planner.model.problem.Limits`."""
        if limits.stroke is None:
            lo, hi = np.full(3, -np.inf), np.full(3, np.inf)
        else:
            lo, hi = (np.asarray(b, float) for b in limits.stroke_bounds())
        return cls(np.asarray(limits.max_velocity, float), np.asarray(limits.max_acceleration, float),
                   np.asarray(limits.max_jerk, float), lo, hi)


def _switch_intervals(seg: SegmentResult, i: int, dt: float, n: int) -> np.ndarray:
    """(n,) bool: grid intervals inside which actuator i's planned jerk changes (its end T
    included, where the jerk drops to the rest's 0)."""
    t, j = seg.t, seg.j[:, i]
    jerks = np.concatenate([[j[0]], j, [0.0]])
    change = t[jerks[:-1] != jerks[1:]]  # knot m separates jerks[m] and jerks[m + 1]
    k = change / dt
    on_grid = np.abs(k - np.round(k)) <= 1e-9
    inside = np.floor(k[~on_grid]).astype(int)
    out = np.zeros(n, dtype=bool)
    out[inside[(inside >= 0) & (inside < n)]] = True
    return out


def _dilate(mask: np.ndarray, w: int) -> np.ndarray:
    """mask with every True widened by w entries on each side (same length)."""
    full = np.convolve(mask.astype(float), np.ones(2 * w + 1))
    return full[w:w + mask.size] > 0.5


_highs = threading.local()
"""This thread's HiGHS instance (`_lp`): one per thread, so that threads share nothing."""


def _lp(c: np.ndarray, A_ub: np.ndarray, b_ub: np.ndarray, A_eq: np.ndarray, b_eq: np.ndarray) -> np.ndarray | None:
    """argmin c x subject to A_ub x <= b_ub, A_eq x = b_eq, x >= 0 (dense matrices), by HiGHS'
    simplex, or None when it finds no optimum. One HiGHS instance per thread, reused: passModel
    clears the incumbent model and everything solved for it (solution, basis, factorisation), so
    nothing of an earlier solve can change this one's answer (tests/planner/profile/test_grid.py
    holds the answers equal, bit for bit, to fresh instances'); a fresh instance costs 0.1 ms
    more, and its first run a few tenths of a millisecond."""
    import highspy  # noqa: PLC0415 (only when a motion is put on its grid)

    h = getattr(_highs, "h", None)
    if h is None:
        h = _highs.h = highspy.Highs()
        for name, value in (("output_flag", False), ("primal_feasibility_tolerance", 1e-10),
                            ("dual_feasibility_tolerance", 1e-10)):
            h.setOptionValue(name, value)
    A = np.vstack([A_ub, A_eq])
    lp = highspy.HighsLp()
    lp.num_col_, lp.num_row_ = c.size, A.shape[0]
    lp.col_cost_ = c
    lp.col_lower_, lp.col_upper_ = np.zeros(c.size), np.full(c.size, np.inf)
    lp.row_lower_ = np.concatenate([np.full(b_ub.size, -np.inf), b_eq])
    lp.row_upper_ = np.concatenate([b_ub, b_eq])
    At = A.T  # column-wise storage: row k of A.T is column k
    nz = At != 0
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_ = np.concatenate([[0], np.cumsum(nz.sum(axis=1))]).astype(np.int32)
    lp.a_matrix_.index_ = np.nonzero(nz)[1].astype(np.int32)
    lp.a_matrix_.value_ = At[nz]
    lp.a_matrix_.num_col_, lp.a_matrix_.num_row_ = c.size, A.shape[0]
    h.passModel(lp)
    h.run()
    if h.getModelStatus() != highspy.HighsModelStatus.kOptimal:
        return None
    return np.array(h.getSolution().col_value)


VERTEX_START = 16
"""`_l1_vertex` starts from the cheapest basis of three among at most this many columns (all of
them when there are no more: 560 bases), spread over the free intervals."""
VERTEX_STEPS = 60
"""Exchanges `_l1_vertex` may make from there; beyond, HiGHS alone."""
DUAL_TOL = 1e-10
"""The dual feasibility tolerance of `_l1_vertex`'s simplex steps: HiGHS' own (as `_lp` sets it)."""
MAX_DUAL = 1e5
"""`_l1_vertex` claims no optimum whose dual y has |y|_1 above this: the rounding of E_j y
(below 4 eps |y|_1 with |E_j| <= 1) then stays far below UNIQUE_GAP."""
DUALITY_GAP = 1e-12
"""`_l1_vertex`'s |x|_1 may exceed the bound y e / max_j |E_j y| that the computed dual y sets
on every solution of E x = e by this much (relative): rounding (the grid's vertices: 4e-14)."""
NEGLIGIBLE_END = 1e-8
"""`_l1_vertex` and `_l1_active` leave an LP whose end state is missed by at most this much
(scaled: every row of E has the largest coefficient 1) to `_l1_lp`'s x = 0 (ZERO_END) or HiGHS:
within a hundred of its primal tolerances (1e-10), HiGHS may answer x = 0, or a point nearer it,
where the exact optimum is not (the polish that follows then meets the end state)."""
UNIQUE_GAP = 1e-9
"""`_l1_vertex`'s certificate: |E_j y| <= 1 - UNIQUE_GAP on every column outside the basis, so
that the optimum is unique (far above the rounding of E_j y)."""


@functools.lru_cache(maxsize=None)
def _triples(F: int) -> np.ndarray:
    """(C(F, 3), 3): every set of three of F columns, in lexicographic order (read-only: shared
    by every call and thread)."""
    out = np.array(list(itertools.combinations(range(F), 3)), dtype=np.intp).reshape(-1, 3)
    out.setflags(write=False)
    return out


def _cheapest_basis(E: np.ndarray, e: np.ndarray, cols: np.ndarray) -> np.ndarray | None:
    """The three columns (3,) among `cols` whose basic solution x_B = B^-1 e of E x = e has the
    least |x_B|_1 (Cramer's rule on every basis at once: only a pick), or None when every basis
    is singular."""
    T = cols[_triples(cols.size)]
    c0, c1, c2 = E[:, T[:, 0]], E[:, T[:, 1]], E[:, T[:, 2]]  # (3, K) each: the bases' columns
    roll1, roll2 = [1, 2, 0], [2, 0, 1]
    x12 = c1[roll1] * c2[roll2] - c1[roll2] * c2[roll1]  # cross products, (3, K)
    x20 = c2[roll1] * c0[roll2] - c2[roll2] * c0[roll1]
    x01 = c0[roll1] * c1[roll2] - c0[roll2] * c1[roll1]
    det = (c0 * x12).sum(axis=0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        cost = (np.abs(e @ x12) + np.abs(e @ x20) + np.abs(e @ x01)) / np.abs(det)
    cost[~np.isfinite(cost) | (det == 0)] = np.inf
    k = int(np.argmin(cost))
    return T[k] if np.isfinite(cost[k]) else None


def _relaxed(E: np.ndarray, e: np.ndarray):
    """The simplex method of `_l1_vertex` on min |x|_1 s.t. E x = e alone: (basis (3,), x_B (3,),
    y (3,), r (F,) = |E^T y| with the basis' entries 0) where it ends optimal (r <= 1 + DUAL_TOL;
    unique or not), else None."""
    F = E.shape[1]
    cols = np.arange(F) if F <= VERTEX_START else np.unique(np.linspace(0, F - 1, VERTEX_START).round().astype(np.intp))
    basis = _cheapest_basis(E, e, cols)
    if basis is None:
        return None
    for _ in range(VERTEX_STEPS + 1):
        B = E[:, basis]
        try:
            xb = np.linalg.solve(B, e)
            sign = np.where(xb < 0, -1.0, 1.0)
            y = np.linalg.solve(B.T, sign)
        except np.linalg.LinAlgError:
            return None
        r = np.abs(y @ E)
        r[basis] = 0.0
        j = int(np.argmax(r))
        if r[j] <= 1 + DUAL_TOL:  # optimal (unique or not: the caller's certificate)
            return basis, xb, y, r
        d = np.linalg.solve(B, E[:, j]) * (1.0 if y @ E[:, j] > 0 else -1.0)  # x_B - t d as x_j = +-t grows
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(sign * d > 0, xb / d, np.inf)
        i = int(np.argmin(t))
        if not np.isfinite(t[i]):
            return None
        basis = basis.copy()
        basis[i] = j
    return None


def _l1_vertex(E: np.ndarray, e: np.ndarray, G: np.ndarray, g: np.ndarray, lo: np.ndarray,
               hi: np.ndarray, relaxed=None) -> np.ndarray | None:
    """The optimum x (F,) of `_l1_lp`'s LP when it is the least-|x|_1 solution of E x = e alone
    with three nonzero entries, proved so; None when that is not the case (then `_l1_active`,
    else HiGHS). `relaxed`: `_relaxed(E, e)` when the caller has it.

    Without the inequalities and the box, min |x|_1 s.t. E x = e (3 rows) is an LP whose
    basic solutions are x_B = B^-1 e on three columns B. From the cheapest basis among a few
    columns (`_cheapest_basis`: among all when F <= VERTEX_START), the simplex method on the
    split x = xp - xm (`_relaxed`): with y = B^-T sign(x_B), the column of the largest |E_j y| > 1 enters
    (with the sign of E_j y) and the first basic entry to reach 0 leaves. The result is
    taken (x_B by `np.linalg.solve`, partial pivoting) when it is exactly feasible for the
    full LP (lo <= x <= hi, G x <= g with no tolerance) and proved the one optimum by its dual
    y: no x_B is 0 and |E_j y| <= 1 - UNIQUE_GAP on every other column j, so that every x' with
    E x' = e has |x'|_1 >= y E x' = y e = sign(x_B) x_B = |x|_1, with equality only if x' = x
    (its entries outside the basis cost at least UNIQUE_GAP |x'_j| more than they give); the
    computed y is checked as it is: |y|_1 <= MAX_DUAL (the rounding of E_j y is then far below
    the gap) and |x|_1 <= (y e / max_j |E_j y|) (1 + DUALITY_GAP), y's own bound. A
    relaxation's optimum that is feasible is the LP's optimum, and a unique one is what HiGHS
    finds too, to its tolerances (1e-10; here feasible to none, E x = e to rounding). An end
    state missed by at most NEGLIGIBLE_END is not taken here (`_l1_lp`: x = 0 or HiGHS)."""
    F = E.shape[1]
    if F < 3 or np.abs(e).max() <= NEGLIGIBLE_END:
        return None
    found = _relaxed(E, e) if relaxed is None else relaxed
    if found is None:
        return None
    basis, xb, y, r = found
    x = np.zeros(F)
    x[basis] = xb
    cost, ry = float(np.abs(xb).sum()), np.abs(y @ E)  # (ry: 1 on the basis, to rounding)
    if (not xb.all() or r.max() > 1 - UNIQUE_GAP  # degenerate, or perhaps not the one optimum
            or np.abs(y).sum() > MAX_DUAL  # r's rounding (< 4 eps |y|_1) not far below UNIQUE_GAP
            or cost * ry.max() - float(y @ e) > DUALITY_GAP * cost):  # |x|_1 above the dual's bound
        return None
    if (x >= lo).all() and (x <= hi).all() and (g.size == 0 or (G @ x <= g).all()):
        return x
    return None


ACTIVE_STEPS = 24
"""Dual simplex steps `_l1_active` may take from the relaxation's optimum; beyond, HiGHS."""
MIN_MULTIPLIER = 1e-9
"""`_l1_active`'s certificate: every active row's multiplier is at least this (the row's
coefficients are at most 1 and the cost's 1: far above the multipliers' rounding), so that
every optimum keeps the row active."""


def _l1_active(E: np.ndarray, e: np.ndarray, G: np.ndarray, g: np.ndarray, lo: np.ndarray,
               hi: np.ndarray, relaxed) -> np.ndarray | None:
    """The optimum x (F,) of `_l1_lp`'s LP where inequality rows or bounds are active, proved
    the unique one; None when it is not proved (then HiGHS).

    The LP's constraints a_i x <= b_i are G's rows and the box (x_j <= hi_j, -x_j <= -lo_j).
    A basis is a set W of k of them (active) and a support S of 3 + k columns with signs s_S:
    x_S solves [E_S; A_WS] x_S = [e; b_W], and the dual z = (y, -mu_W) solves
    [E_S; A_WS]^T z = s_S, which gives the reduced costs c = E^T y - A_W^T mu (c_S = s_S).
    It starts at the relaxation's optimum (`_relaxed`: W empty, |c| <= 1 + DUAL_TOL) and takes
    dual simplex steps, each on the most violated primal condition: a row a_r x > b_r
    (its multiplier t grows from 0: z(t) = z + t [E_S; A_WS]^-T a_rS keeps c_S, and c(t) = c +
    t dc) or an entry of x_S against its sign (c_p moves from s_p towards -s_p). The step ends
    at the first t where a column's |c_j(t)| reaches 1 (it enters S with that sign), an active
    row's mu reaches 0 (it leaves W) or, for a sign, c_p reaches -s_p (its sign flips).

    The active rows are solved for a bound `shift` below their own (twice the rounding band
    `_BAND` (F + 2) |x|_1 of a row's product): a row that is a combination of the basis' rows
    (the velocity at every grid point of a cruise at v_max, after the last free interval) is
    then on the feasible side of its bound, not above it by the rounding of the solve. The cost
    this adds, mu shift, is held by the dual bound below to at most DUALITY_GAP |x|_1 (a larger
    mu is refused), far below what HiGHS' tolerances (1e-10 a row) buy.

    The end is taken only under the certificate of `_l1_vertex`, extended by the rows: x exactly
    feasible (G x <= g, lo <= x <= hi with no tolerance), every x_S nonzero with its sign,
    every mu_i >= MIN_MULTIPLIER, |c_j| <= 1 - UNIQUE_GAP off S, |z|_1 <= MAX_DUAL and
    |x|_1 <= (y e - mu b_W) / max_j |c_j| (1 + DUALITY_GAP). Then every feasible x' has
    |x'|_1 >= c x' / max|c| >= (y e - mu A_W x') / max|c| >= (y e - mu b_W) / max|c| (as
    mu >= 0, A_W x' <= b_W), so x is optimal (to DUALITY_GAP); an optimal x' makes each step an
    equality: it is 0 off S (|c_j| < 1 there) and keeps every row of W active (mu > 0), so it
    solves the square system of the basis, whose one solution is the optimum (x, to the shift):
    the optimum is unique, and HiGHS finds it to its tolerances (tests/planner/profile/
    test_grid.py). A tie (an optimum that is not unique) fails the certificate and goes to
    HiGHS, which then picks among the optima as it did."""
    F, m = E.shape[1], g.size
    basis, xb, y, _ = relaxed
    S = [int(j) for j in basis]
    s = [1.0 if v >= 0 else -1.0 for v in xb]
    W: list[int] = []  # active constraints: i < m a row of G, m + j x_j <= hi_j, m + F + j -x_j <= -lo_j

    def row(i: int) -> tuple[np.ndarray, float]:
        if i < m:
            return G[i], float(g[i])
        j, up = (i - m, True) if i < m + F else (i - m - F, False)
        a = np.zeros(F)
        a[j] = 1.0 if up else -1.0
        return a, float(hi[j] if up else -lo[j])

    shift = 2 * _BAND * (F + 2) * float(np.abs(xb).sum())
    for _ in range(ACTIVE_STEPS + 1):
        rows = [row(i) for i in W]
        A_W = np.array([r for r, _ in rows]).reshape(len(W), F)
        b_W = np.array([b for _, b in rows])
        M = np.vstack([E, A_W])  # (3 + k, F)
        MS = M[:, S]
        sv = np.array(s)
        try:
            xS = np.linalg.solve(MS, np.concatenate([e, b_W - shift]))
            z = np.linalg.solve(MS.T, sv)
        except np.linalg.LinAlgError:
            return None
        if not (np.isfinite(xS).all() and np.isfinite(z).all()):  # (a basis singular to rounding)
            return None
        x = np.zeros(F)
        x[S] = xS
        next_shift = 2 * _BAND * (F + 2) * float(np.abs(xS).sum())  # (for the next basis: this one's size)
        c = z @ M
        # the most violated primal condition: a row, a bound, or a sign of x_S
        over = np.concatenate([G @ x - g if m else np.zeros(0), x - hi, lo - x])
        over[W] = -np.inf  # (the basis' own rows: met to rounding, as E x = e)
        against = -sv * xS
        i_row, p = int(np.argmax(over)), int(np.argmax(against))
        if over[i_row] <= 0 and against[p] <= 0:
            break
        shift = next_shift
        if over[i_row] >= against[p]:  # a row's multiplier t grows from 0
            a, _ = row(i_row)
            dz = np.linalg.solve(MS.T, a[S])
            dc = dz @ M - a
            flip = math.inf
        else:  # c_p moves from s_p towards -s_p
            unit = np.zeros(len(S))
            unit[p] = -sv[p]
            dz = np.linalg.solve(MS.T, unit)
            dc = dz @ M
            flip = 2.0
        dc[S] = 0.0
        with np.errstate(divide="ignore", invalid="ignore"):
            tj = np.where(dc != 0, (np.sign(dc) - c) / dc, np.inf)
        tj[S] = np.inf
        tj = np.maximum(tj, 0.0)
        dmu = -dz[3:]
        mu = -z[3:]
        with np.errstate(divide="ignore", invalid="ignore"):
            tw = np.where(dmu < 0, np.maximum(mu, 0.0) / -dmu, np.inf)
        j = int(np.argmin(tj))
        w = int(np.argmin(tw)) if tw.size else -1
        t_w = tw[w] if tw.size else math.inf
        t = min(tj[j], t_w, flip)
        if not np.isfinite(t):
            return None  # dual unbounded: no feasible x (HiGHS says so)
        if over[i_row] >= against[p]:
            if t == tj[j]:
                S.append(j)
                s.append(float(np.sign(dc[j])))
                W.append(i_row)
            else:
                W[w] = i_row
        elif t == flip and flip <= min(tj[j], t_w):
            s[p] = -s[p]
        elif t == tj[j]:
            S[p], s[p] = j, float(np.sign(dc[j]))
        else:
            del S[p], s[p], W[w]
    else:
        return None
    k = len(W)
    y, mu = z[:3], -z[3:]
    cost = float(np.abs(xS).sum())
    off = np.abs(c)
    off[S] = 0.0
    bound = float(y @ e - mu @ b_W)
    if (k == 0 or not (sv * xS > 0).all() or (mu < MIN_MULTIPLIER).any() or off.max() > 1 - UNIQUE_GAP
            or np.abs(z).sum() > MAX_DUAL or cost * np.abs(c).max() - bound > DUALITY_GAP * cost):
        return None
    if (x >= lo).all() and (x <= hi).all() and (m == 0 or (G @ x <= g).all()):
        return x
    return None


ZERO_END = 1e-10
"""`_l1_lp` answers x = 0 when every end-state row is missed by at most this (scaled) and 0
meets every row: HiGHS' primal feasibility tolerance (`_lp`)."""


def _l1_lp(E: np.ndarray, e: np.ndarray, G: np.ndarray, g: np.ndarray, lo: np.ndarray,
           hi: np.ndarray) -> np.ndarray | None:
    """argmin |x|_1 (F,) subject to E x = e (3 rows), G x <= g, lo <= x <= hi, or None when
    there is no optimum: the exact vertex (`_l1_vertex`) when it is proved the optimum (most
    LPs of a plan: three columns meet the end state, no bound is active), the exact optimum
    with active rows (`_l1_active`) when it is proved the unique one, x = 0 when the end state
    is met to HiGHS' tolerance (ZERO_END) and 0 meets every row and bound; else HiGHS (`_lp`)
    on the split x = xp - xm >= 0.

    x = 0: with |e| <= ZERO_END (HiGHS' primal tolerance, 1e-10) x = 0 is feasible to HiGHS'
    tolerance and costs 0, the least any x can; HiGHS starts its simplex there (every split
    column at its lower bound 0, the slack basis) and, finding it primal feasible, stops at it.
    On the LPs of benchmarks/problems/ and problems_hard/ at dt = 1 ms it answered exactly 0 in
    127 of the 133 with |e| <= ZERO_END (|e| up to 5.3e-12); in the 6 others (|e| 4e-12 ..
    2e-11) its scaling of the rows (powers of 2, unknown here) made the miss exceed its
    tolerance and it answered one column of about the miss's size instead. The polish that
    follows (`_solve_actuator`) meets the end state to rounding either way, so the jerks then
    differ by a few 1e-11 j_max at most (benchmarks/grid_bench.py reports the largest change)."""
    F = E.shape[1]
    if np.abs(e).max() <= ZERO_END and (g.size == 0 or (g >= 0).all()) and (lo <= 0).all() and (hi >= 0).all():
        return np.zeros(F)
    relaxed = _relaxed(E, e) if F >= 3 and np.abs(e).max() > NEGLIGIBLE_END else None
    if relaxed is not None:
        x = _l1_vertex(E, e, G, g, lo, hi, relaxed)
        if x is None:
            x = _l1_active(E, e, G, g, lo, hi, relaxed)
        if x is not None:
            return x
    Gj = np.vstack([np.hstack([np.eye(F), -np.eye(F)]), np.hstack([-np.eye(F), np.eye(F)])])
    sol = _lp(np.ones(2 * F), np.vstack([np.hstack([G, -G]), Gj]), np.concatenate([g, hi, -lo]),
              np.hstack([E, -E]), e)
    return None if sol is None else sol[:F] - sol[F:]


@functools.lru_cache(maxsize=64)
def _cube(h: float) -> float:
    """h ** 3 as numpy's power gives it element by element on an array of h (`jerk_profile.
    integrate`'s hh ** 3: libm's pow, which may differ from h * h * h by an ulp)."""
    return float((np.full(1, h) ** 3)[0])


def _integrate1(p0: float, v0: float, a0: float, jerk: np.ndarray, h: float):
    """One actuator's knot states (p, v, a), each (n + 1,), from its start state and jerks (n,)
    held for h s each: `jerk_profile.integrate`'s operations on one column, in its order (so
    bit for bit the column it gives for the same actuator among three; tests/planner/profile/
    test_grid.py), without its per-call overhead: h a scalar (x * h, h * h and `_cube` are
    what the array of h gave element by element), the sums in place."""
    n = jerk.size
    a = np.empty(n + 1)
    v = np.empty(n + 1)
    p = np.empty(n + 1)
    a[0], v[0], p[0] = a0, v0, p0
    h2, h3 = h * h, _cube(h)
    np.cumsum(jerk * h, out=a[1:])
    a[1:] += a0
    np.cumsum(a[:-1] * h + jerk * h2 / 2.0, out=v[1:])
    v[1:] += v0
    np.cumsum(v[:-1] * h + a[:-1] * h2 / 2.0 + jerk * h3 / 6.0, out=p[1:])
    p[1:] += p0
    return p, v, a


def _quantile(g: np.ndarray, q: float) -> float:
    """np.quantile(g, q) (method "linear") of a finite 1-D g, with q in [0, 1]: the same
    order statistics and the same interpolation (numpy's `_lerp`), so the same number (but
    perhaps for a zero's sign: -0 and 0 tie in the order) and the same rows g <= it
    (tests/planner/profile/test_grid.py), without np.quantile's per-call overhead (0.1 ms)."""
    n = g.size
    virtual = (n - 1) * q
    k = math.floor(virtual)
    if virtual >= n - 1:
        return float(np.max(g))
    low, high = np.partition(g, [k, k + 1])[[k, k + 1]]
    gamma = virtual - k
    diff = high - low
    return float(high - diff * (1 - gamma)) if gamma >= 0.5 else float(low + diff * gamma)


def _blocks(Ra: np.ndarray, Rv: np.ndarray, Rp: np.ndarray, *, p, v, a, base, f, q, tau, turns, J, A, V,
            lo, hi, Rm=None) -> list[tuple[np.ndarray, list[tuple[float, np.ndarray]]]]:
    """The inequality rows of `_solve_actuator` by kind, in the LP's order: (R (rows, F), [(sign,
    right-hand side (rows,)), ...]) with the row sign * R J <= rhs for each sign; unscaled.
    In every kind a row's coefficients do not decrease towards its first column (the free
    interval that ends first: the longest time since a change), so that column holds the row's
    largest |R J| (`_row_scale`). Rm: the midpoints' rows when the caller has them (the same values)."""
    if q.size == base.size:  # the midpoints only: q is 0 .. n - 1, tau h / 2 (the same values, no gathers)
        if Rm is None:
            Rm = Rv[:-1] + Ra[:-1] * tau[:1, None] + np.where(q[:, None] == f[None, :], tau[:1, None] ** 2 / 2, 0.0)
        vm = v[:-1] + a[:-1] * tau + base * tau * tau / 2
    else:
        Rm = Rv[q] + Ra[q] * tau[:, None] + np.where(q[:, None] == f[None, :], tau[:, None] ** 2 / 2, 0.0)
        vm = v[q] + a[q] * tau + base[q] * tau * tau / 2
    out = [(R, [(1.0, cap - val), (-1.0, cap + val)]) for R, val, cap in ((Ra, a, A), (Rv, v, V), (Rm, vm, V))]
    out += [(R, [(1.0, rhs)]) for R, rhs in turns]
    if np.isfinite(lo) or np.isfinite(hi):  # (then Rp has every row)
        out.append((Rp, [(1.0, hi - p), (-1.0, p - lo)]))
    return out


def _row_scale(R: np.ndarray, J: float) -> np.ndarray:
    """max |R J| of each row (rows,) of a `_blocks` kind: |R J| of its first column. Every
    coefficient there is a rounded expression that does not decrease with the time since the
    change (Ra: h; Rv: h^2/2 + h m; Rp: h^3/6 + h^2/2 m + h m^2/2; the turns: +-h; Rm: Rv + h tau
    after the change, tau^2/2 < h^2/2 on its own interval, 0 before), and rounding keeps that
    order, so the first column's is the largest, exactly the dense maximum (tests/planner/
    profile/test_grid.py)."""
    return np.abs(R[:, 0] * J)


def _solve_actuator(a_ref: np.ndarray, *, p0: float, v0: float, a0: float, p1: float, free: np.ndarray,
                    h: float, V: float, A: float, J: float, lo: float, hi: float,
                    extra: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
                    v1: float = 0.0, a1: float = 0.0) -> np.ndarray | None:
    """Jerks (n,) of one actuator on the grid (module doc), or None when infeasible. The end
    state is (p1, v1, a1): at rest, or moving at a pass-through waypoint.

    a_ref (n + 1,): the plan's acceleration at the grid points; the jerk is its mean slope
    except on the `free` intervals (n,). The velocity is bounded at the grid points and at each
    interval's midpoint; `extra` (intervals q, times tau into them, signs of the velocity there)
    are peaks found between those points: a peak near an end of its interval moves to that end
    (the acceleration there may not turn the velocity back: sign * a >= 0 at the interval's end,
    <= 0 at its start), one inside is bounded at its time.

    HiGHS is given the LP of the dense formulation (every row of every kind stacked and scaled,
    those near their bound picked), but only the picked rows are built; which other rows the
    solution violates is decided on products per kind, or on the dense product for a row within
    rounding of its bound (tests/planner/profile/test_grid.py holds the result equal, bit for bit,
    to the dense formulation's on random inputs)."""
    n = a_ref.size - 1
    base = np.clip(np.diff(a_ref) / h, -J, J)
    f = np.flatnonzero(free)
    p, v, a = _integrate1(p0, v0, a0, base, h)
    if f.size == 0:
        return base if (abs(p[-1] - p1) <= 1e-12 * max(1.0, abs(p1)) and abs(v[-1] - v1) <= 1e-12 * V
                        and abs(a[-1] - a1) <= 1e-12 * A) else None
    # response of the grid states to a unit jerk change on free interval f (columns)
    # Entry (k, j) is a function of the whole intervals d = k - f_j - 1 since the change (0 for
    # d < 0): each kind is a table over d = 0 .. n - 1 (m = d h, the time since the end of the
    # changed interval), gathered, so every entry is the dense formulation's expression of m
    # for the same m, bit for bit (tests/planner/profile/test_grid.py).
    m = np.arange(n) * h
    at = (n + np.arange(n + 1))[:, None] - f[None, :]  # entry (k, j) is table[n + 1 + d]
    none = np.zeros(n + 1)
    Ra = np.concatenate([none, np.full(n, h)])[at]
    Rv = np.concatenate([none, h * h / 2 + h * m])[at]
    stroke = bool(np.isfinite(lo) or np.isfinite(hi))
    # the position's response: every row for the stroke's rows, else the end's (the same values)
    if stroke:
        Rp = np.concatenate([none, h ** 3 / 6 + h * h / 2 * m + h * m * m / 2])[at]
    else:
        mp = (n - f[None, :] - 1) * h
        Rp = np.where(mp >= 0, h ** 3 / 6 + h * h / 2 * mp + h * mp * mp / 2, 0.0)
    # velocity inside interval q at time tau: v_q + a_q tau + j_q tau^2 / 2
    q = np.arange(n)
    tau = np.full(n, h / 2)
    turns = []
    if extra is not None:
        eq, et, es = extra
        inner = (et > h / 4) & (et < 3 * h / 4)
        q, tau = np.concatenate([q, eq[inner]]), np.concatenate([tau, et[inner]])
        for k, side in ((eq[et >= 3 * h / 4] + 1, -es[et >= 3 * h / 4]), (eq[et <= h / 4], es[et <= h / 4])):
            turns.append((side[:, None] * Ra[k], -side * a[k]))  # side * a_k <= 0
    # variables x = d / J (F), and |d| split as x = xp - xm; LP in (xp, xm) >= 0
    F = f.size
    Rm = None
    if q.size == n:  # the midpoints only (`_blocks`): Rv + Ra h / 2 after the change, (h / 2)^2 / 2 on it
        t2 = h / 2
        Rm = np.concatenate([none[:-1], [t2 * t2 / 2], (h * h / 2 + h * m) + h * t2])[at[:-1]]
    blocks = _blocks(Ra, Rv, Rp, p=p, v=v, a=a, base=base, f=f, q=q, tau=tau, turns=turns, J=J, A=A, V=V,
                     lo=lo, hi=hi, Rm=Rm)
    # Per kind: each row scaled by its largest coefficient (HiGHS' tolerances are then relative),
    # rows without a finite bound or without a coefficient left out; g: the scaled bounds of
    # every row in the LP's order, `where`: (kind, sign, rows of the kind (a slice where they
    # are a run to the kind's end: most are), how many) of each run of g.
    scale, g, where = [], [], []
    for b, (R, sides) in enumerate(blocks):
        s = _row_scale(R, J)
        scale.append(s)
        for sign, rhs in sides:
            keep = np.isfinite(rhs) & (s != 0)
            first = int(keep.argmax()) if keep.size else 0
            if keep[first:].all():  # (most kinds: every row from the first change on, a view)
                rows = slice(first, keep.size)
                size = keep.size - first
            else:
                rows = np.flatnonzero(keep)
                size = rows.size
            g.append(rhs[rows] / s[rows])
            where.append((b, sign, rows, size))
    g = np.concatenate(g)
    E = np.vstack([Rp[-1], Rv[-1], Ra[-1]]) * J
    # (at rest the expressions of before: -x, not 0 - x, whose zero has another sign)
    e = np.array([p1 - p[-1], -v[-1] if v1 == 0 else v1 - v[-1], -a[-1] if a1 == 0 else a1 - a[-1]])
    se = np.abs(E).max(axis=1)
    E, e = E / se[:, None], e / se
    # |base + d| <= J on the free intervals: d / J in [-1 - base/J, 1 - base/J]
    xhi, xlo = 1 - base[f] / J, -(1 + base[f] / J)

    def picked(mask: np.ndarray) -> np.ndarray:
        """The scaled rows of the LP's order where mask (over g) is True, in that order."""
        out, at = [], 0
        for b, sign, rows, size in where:
            part = mask[at:at + size]
            sel = rows.start + np.flatnonzero(part) if isinstance(rows, slice) else rows[part]
            at += size
            if sel.size:
                R = blocks[b][0][sel] * J / scale[b][sel, None]  # (R J)[sel] / s, as the dense stack's
                out.append(R if sign > 0 else -R)
        return np.vstack(out) if out else np.zeros((0, F))

    def response(x: np.ndarray) -> np.ndarray:
        """G x for every row of g (G: the scaled rows): per kind (R x) J / s, within `_BAND` of
        the dense G @ x; None where some row is that close to its bound g + 1e-10 (then only
        the dense product says on which side it is)."""
        Rx = [(R @ x) * J for R, _ in blocks]
        y = np.concatenate([Rx[b][rows] / scale[b][rows] * sign for b, sign, rows, _ in where])
        band = _BAND * (F + 2) * float(np.abs(x).sum())
        return None if np.any(np.abs(y - (g + 1e-10)) <= band) else y

    # Only rows near their bound can become active (the change is small): solve with those,
    # add any other row the solution violates, solve again (a cutting-plane loop).
    near = g <= _quantile(g, min(1.0, 64 / max(g.size, 1))) if g.size else np.zeros(0, bool)
    for _ in range(8):
        x = _l1_lp(E, e, picked(near), g[near], xlo, xhi)
        if x is None:
            return None
        y = response(x)
        if y is None:
            y = picked(np.ones(g.size, bool)) @ x  # the dense product, as the LP's rows are stacked
        worse = (y > g + 1e-10) & ~near
        if not worse.any():
            break
        near |= worse
    else:
        return None
    out = base.copy()
    out[f] = np.clip(base[f] + J * x, -J, J)
    # The LP meets the end state to its tolerance (1e-9 l or so): the smallest further change
    # of the free jerks meets it to rounding, so that the last row follows from the one before.
    room = np.abs(out[f]) < J * (1 - 1e-6)  # saturated jerks stay as they are
    E0 = np.vstack([Rp[-1], Rv[-1], Ra[-1]])[:, room]
    for _ in range(2 if room.any() else 0):
        pe, ve, ae = (x_[-1] for x_ in _integrate1(p0, v0, a0, out, h))
        miss = np.array([p1 - pe, -ve if v1 == 0 else v1 - ve, -ae if a1 == 0 else a1 - ae])
        out[f[room]] += np.linalg.lstsq(E0, miss, rcond=None)[0]
    return out


_BAND = 4 * np.finfo(float).eps
"""Per coefficient of a row: a bound on how far two evaluations of a scaled row's product with
x (entries of size <= 1, in any order of summation, the scaling rounded or not) can differ,
relative to sum |x|. A row farther than (F + 2) _BAND sum |x| from its bound is on the same side
of it in both."""


PEAK_RTOL = 1e-10
"""A velocity peak between grid points may pass v_max by this much (relative): ten times
below the verifier's tolerance, far above the LP's rounding (a peak at the end of an interval
would otherwise chase its own rounding)."""


def _peaks(v, a, j, h, V):
    """Intervals (indices, times into them, signs of v) where |v| peaks above V (1 + PEAK_RTOL)
    between grid points."""
    with np.errstate(divide="ignore", invalid="ignore"):
        tau = np.where(j != 0, -a[:-1] / j, np.nan)
    inside = (tau > 0) & (tau < h)
    tau = np.where(inside, tau, 0.0)
    value = np.where(inside, v[:-1] + a[:-1] * tau + j * tau * tau / 2, 0.0)
    bad = np.flatnonzero(np.abs(value) > V * (1 + PEAK_RTOL))
    return bad, tau[bad], np.sign(value[bad])


def segment_on_grid(seg: SegmentResult, dt: float, limits: GridLimits,
                    index: int | None = None, *, moving_end: bool = False) -> SegmentResult:
    """The segment as grid-aligned piecewise-constant jerk (module doc): knots k dt from the
    segment's start, N = ceil(T / dt) (or a few more) intervals, the same start and end
    states. X: the plan's poses interpolated at the knots (a reference for the DK branch).
    `moving_end`: the segment is a piece that ends at a pass-through waypoint, in its state
    (then on a grid point, at exactly the segment's length); else it ends at rest (an end
    velocity or acceleration of a few ulps, the rounding of the plan, is rest)."""
    if seg.N == 0 or seg.T == 0.0:
        return SegmentResult(seg.mode, np.zeros(1), seg.X[:1].copy(), seg.rho[:1].copy(), seg.v[:1].copy(),
                             seg.a[:1].copy(), np.zeros((0, 3)))
    n0 = max(1, math.ceil(seg.T / dt - 1e-9))
    at_rest = not (np.any(seg.v[0]) or np.any(seg.a[0]))
    if moving_end and abs(n0 * dt - seg.T) > 1e-9 * dt:
        raise GridError(f"segment {index}: a pass-through waypoint at {seg.T:.9g} s is not on the output grid "
                        f"of dt = {dt:g} s", segment=index, check=Check.GRID, dt=dt)
    for n in range(n0, n0 + (0 if moving_end else EXTRA_INTERVALS) + 1):
        tg = np.arange(n + 1) * dt
        # a longer grid motion follows the plan slowed down to its length (from rest: every
        # limit then has room, and a jerk-saturated plan can be corrected), else the plan
        # followed by rest
        s = seg.T / (n * dt) if at_rest and n > n0 else 1.0
        a_r = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, np.minimum(s * tg, seg.T))[2] * s * s
        a_r[s * tg >= seg.T] = 0.0
        jerks = np.empty((n, 3))
        states = np.empty((3, n + 1, 3))  # (p, v, a) of each actuator's grid jerks, as integrated for its peaks
        for i in range(3):
            sw = _switch_intervals(seg, i, dt * s, n)  # the plan's knot t is at t / s on the grid
            sol = None
            widths = FREE_AROUND + ((n,) if n <= ALL_FREE else ())
            for w in widths:
                free = _dilate(sw, w)
                extra = None
                for _ in range(_TIGHTEN + 1):
                    sol = _solve_actuator(a_r[:, i], p0=seg.rho[0, i], v0=seg.v[0, i], a0=seg.a[0, i],
                                          p1=seg.rho[-1, i], free=free, h=dt, V=limits.v[i], A=limits.a[i],
                                          J=limits.j[i], lo=limits.lo[i], hi=limits.hi[i], extra=extra,
                                          v1=seg.v[-1, i] if moving_end else 0.0,
                                          a1=seg.a[-1, i] if moving_end else 0.0)
                    if sol is None:
                        break
                    p, v, a = _integrate1(seg.rho[0, i], seg.v[0, i], seg.a[0, i], sol, dt)
                    bad, at, sign = _peaks(v, a, sol, dt, limits.v[i])
                    if not bad.size:
                        break
                    extra = (bad, at, sign) if extra is None else tuple(
                        np.concatenate([e, b]) for e, b in zip(extra, (bad, at, sign)))
                    sol = None
                if sol is not None:
                    break
            if sol is None:
                break
            jerks[:, i] = sol
            states[:, :, i] = p, v, a
        else:
            return _assemble(seg, tg, jerks, states)
    raise GridError(f"segment {index}: no jerk-limited motion on the output grid of dt = {dt:g} s "
                    f"within {EXTRA_INTERVALS} intervals of the planned duration {seg.T:.6g} s",
                    segment=index, check=Check.GRID, dt=dt)


def _assemble(seg: SegmentResult, tg: np.ndarray, jerks: np.ndarray, states: np.ndarray) -> SegmentResult:
    """Knot states by exact integration of the grid jerks: `states` (3, n + 1, 3), (p, v, a) of
    each actuator by `_integrate1` (bit for bit `jerk_profile.integrate`'s columns); the last knot
    is the segment's end state itself (the integration reaches it to rounding)."""
    p, v, a = states
    p[-1], v[-1], a[-1] = seg.rho[-1], seg.v[-1], seg.a[-1]
    X = np.column_stack([np.interp(np.minimum(tg, seg.T), seg.t, seg.X[:, q]) for q in range(3)])
    return SegmentResult(seg.mode, tg, X, p, v, a, jerks, seg.time_optimal)


def _split(seg: SegmentResult) -> list[SegmentResult]:
    """The segment cut at its pass-through knots (`SegmentResult.passes`): pieces from rest or a
    pass to a pass or rest, each with times from its own start."""
    cuts = [0, *seg.passes, seg.N]
    out = []
    for k0, k1 in zip(cuts[:-1], cuts[1:]):
        out.append(SegmentResult(seg.mode, seg.t[k0:k1 + 1] - seg.t[k0], seg.X[k0:k1 + 1], seg.rho[k0:k1 + 1],
                                 seg.v[k0:k1 + 1], seg.a[k0:k1 + 1], seg.j[k0:k1], seg.time_optimal))
    return out


RECHAIN = ((1.0, 0), (1.0, 1), (0.95, 1), (0.9, 2), (0.8, 3))
"""(factor on the limits and the pass states, grid intervals added per piece) of a pass-through
segment chained again for a grid (`_rechained`), in turn: less than 1 and more intervals leave
the grid's jerk correction room."""


def _rechained(seg: SegmentResult, dt: float, limits: GridLimits, index: int | None,
               factor: float = 1.0, slack: int = 0) -> SegmentResult:
    """The segment's chain through its passes made again with every pass on the grid of dt (it
    was planned on another grid, or its pieces have no grid motion): Ruckig's chain
    (`ruckig_stage.through`) through the same positions with the pass states (v, a) and the
    limits times `factor` (<= 1), each inner duration rounded up to the grid plus `slack`
    intervals. The rows are
    then verified as written (mmpr-plan, mmpr-verify)."""
    from planner.model.problem import Limits  # noqa: PLC0415
    from planner.profile import ruckig_stage  # noqa: PLC0415

    cuts = [0, *seg.passes, seg.N]
    lim = Limits(limits.v * factor, limits.a * factor, limits.j * factor)
    found = ruckig_stage.through(seg.mode, seg.rho[cuts], seg.v[cuts] * factor, lim, dt,
                                 a=seg.a[cuts] * factor, slack=slack)
    if found is None:
        raise GridError(f"segment {index}: no chain through its pass-through waypoints on the output grid of "
                        f"dt = {dt:g} s", segment=index, check=Check.GRID, dt=dt)
    ph, junctions = found
    new = ph.as_segment(seg.X[cuts], np.array([0.0, *junctions, ph.T]), time_optimal=seg.time_optimal)
    knots = tuple(int(np.argmin(np.abs(new.t - tj))) for tj in junctions)
    rho = new.rho.copy()
    rho[list(knots)] = seg.rho[cuts[1:-1]]
    return replace(new, rho=rho, passes=knots)


def _passes_on_grid(seg: SegmentResult, dt: float, limits: GridLimits, index: int | None) -> SegmentResult:
    """A segment through pass-through waypoints on the grid: each piece between passes on its own
    (`segment_on_grid` with a moving end: a pass is on a grid point, `ruckig_stage.through`),
    chained; the passes are grid knots, in the same state as the plan's."""
    k = seg.t[list(seg.passes)] / dt
    on_grid = not np.any(np.abs(k - np.round(k)) > 1e-9)
    # the plan's own chain when its passes are on this grid, else (or when its pieces have no
    # grid motion) chained again, slower in turn: room for the grid's jerk correction
    attempts = ([None] if on_grid else []) + list(RECHAIN[0 if not on_grid else 1:])
    for q, again in enumerate(attempts):
        try:
            chain = seg if again is None else _rechained(seg, dt, limits, index, *again)
            parts = _split(chain)
            pieces = [segment_on_grid(p, dt, limits, index, moving_end=k < len(parts) - 1)
                      for k, p in enumerate(parts)]
            break
        except GridError as exc:
            if q == len(attempts) - 1:
                raise GridError(f"{exc} (a plan through pass-through waypoints is written on the output "
                                f"grid it was planned for: plan with PlannerOptions(output_dt={dt:g}))",
                                segment=index, check=Check.GRID, dt=dt) from None
    seg = chain
    t, X, rho, v, a, j, passes = [np.zeros(1)], [pieces[0].X[:1]], [pieces[0].rho[:1]], [pieces[0].v[:1]], \
        [pieces[0].a[:1]], [], []
    n = 0
    for p in pieces:
        t.append(n * dt + p.t[1:])
        for lst, arr in ((X, p.X), (rho, p.rho), (v, p.v), (a, p.a)):
            lst.append(arr[1:])
        j.append(p.j)
        n += p.N
        passes.append(n)
    return SegmentResult(seg.mode, np.arange(n + 1) * dt, np.vstack(X), np.vstack(rho), np.vstack(v), np.vstack(a),
                         np.vstack(j), seg.time_optimal, tuple(passes[:-1]))


def _node_states(motion, robot, working_mode) -> list[np.ndarray]:
    """The joint positions (3,) of every node of `motion`, one state per node.

    A node's row is both the previous segment's end and the next one's start, so that every row
    follows from the one before; the verified motion's two differ by rounding only. Inside a mode
    the earlier is kept. At a switch the one whose pose is nearer the transition manifold in both
    modes is taken: near a singularity of one mode, a rounding of its joints can move that mode's
    pose far more than the other's."""
    segs = motion.segments
    out = [segs[0].rho[0]]
    for s in range(1, len(segs)):
        before, after = segs[s - 1], segs[s]
        if before.mode == after.mode or np.array_equal(before.rho[-1], after.rho[0]):
            out.append(before.rho[-1])
            continue
        m = manifold(before.mode, after.mode)

        def off(rho, before=before, after=after, m=m) -> float:
            worst = 0.0
            for g, ref in ((before, before.X[-1]), (after, after.X[0])):
                X = robot.dk_nearest(g.mode, rho[None], working_mode, ref[None])
                if not np.isfinite(X).all():  # no pose there: motion_on_grid says so
                    return math.inf
                worst = max(worst, float(m.distance(robot.to_full(g.mode, X)[0])))
            return worst
        out.append(min((before.rho[-1], after.rho[0]), key=off))
    out.append(segs[-1].rho[-1])
    return out


def motion_on_grid(motion, robot, *, working_mode, limits, dwell: float, dt: float):
    """The `Motion` on the output grid of dt (s): every segment as `segment_on_grid` (at least
    one interval: a segment without motion rests for one), each starting on the grid after the
    previous one's end plus the switch's dwell rounded up to whole intervals, the knot poses
    by the DK on each segment's branch (its dense reference)."""
    from planner.model.motion import (Motion, aligned_starts, node_rests)  # noqa: PLC0415 (motion imports this module's users)

    lim = GridLimits.of(limits)
    joints = _node_states(motion, robot, working_mode)
    segs = []
    for s, seg in enumerate(motion.segments):
        rho = seg.rho.copy()
        rho[0] = joints[s]
        rho[-1] = joints[s + 1]
        if seg.on_grid is not None and seg.on_grid.follows(seg):  # a path's leg: along its path on this grid
            g = seg.on_grid(dt)
        else:
            g = (segment_on_grid(replace(seg, rho=rho), dt, lim, s) if not seg.passes else
                 _passes_on_grid(replace(seg, rho=rho), dt, lim, s))
        if g.N == 0:  # hold the state for one interval, so that the segment owns a row
            g = SegmentResult(g.mode, np.array([0.0, dt]), np.repeat(g.X, 2, 0), np.repeat(g.rho, 2, 0),
                              np.zeros((2, 3)), np.zeros((2, 3)), np.zeros((1, 3)), g.time_optimal)
        rt, rp = motion.references[s] if motion.references is not None else (seg.t, seg.X)
        tl = np.minimum(g.t, seg.T)
        ref = np.column_stack([np.interp(tl, rt, rp[:, q]) for q in range(3)])
        X = robot.dk_nearest(seg.mode, g.rho, working_mode, ref)
        if not np.isfinite(X).all():
            k = int(np.argmax(~np.isfinite(X).all(axis=1)))
            raise GridError(f"segment {s}: on the output grid of dt = {dt:g} s the motion leaves the working "
                            f"mode's workspace at {g.t[k]:.6g} s into the segment (a shorter output.dt "
                            f"follows the plan more closely)", segment=s, check=Check.GRID, dt=dt)
        segs.append(SegmentResult(g.mode, g.t, X, g.rho, g.v, g.a, g.j, g.time_optimal, g.passes))
    starts = aligned_starts([g.T for g in segs], node_rests(motion.nodes, dwell), dt)
    return Motion(tuple(segs), motion.nodes, starts, None)
