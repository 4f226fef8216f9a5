"""The motion on the output grid (planner/profile/grid.py): what a controller plays is an exact chain of
cubics on the grid, keeps every limit exactly, starts and ends where the plan does, and stays
close to the plan. Seeded random segments; a failure prints the seed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kinematics import Mode
from planner.model import jerk_profile
from planner.model.segment import SegmentResult
from planner.errors import GridError
from planner.profile.grid import GridLimits, segment_on_grid
from planner.checks.verification import piece_extrema


def random_segment(rng: np.random.Generator) -> tuple[SegmentResult, GridLimits]:
    """Per actuator a rest-to-rest move with jerk +J, -J, -J, +J on four quarters of random
    length (then at rest), on the union of the actuators' knots; the limits are the motion's
    own peaks, so every bound the motion reaches is active."""
    J = rng.uniform(5.0, 80.0, 3) * rng.choice([1.0, -1.0], 3)
    d = rng.uniform(0.01, 0.2, 3)
    knots = np.unique(np.concatenate([[0.0], (d[:, None] * np.arange(1, 5)[None, :]).ravel()]))
    h = np.diff(knots)
    mid = knots[:-1] + h / 2
    pattern = np.array([1.0, -1.0, -1.0, 1.0])
    quarter = np.floor(mid[:, None] / d[None, :]).astype(int)  # (N, 3) which quarter, 4+: at rest
    jerk = np.where(quarter < 4, pattern[np.minimum(quarter, 3)] * J[None, :], 0.0)
    p0 = rng.uniform(-0.5, 0.5, 3)
    p, v, a = jerk_profile.integrate(p0, np.zeros(3), np.zeros(3), jerk, h)
    v[-1], a[-1] = 0.0, 0.0  # rest, to rounding
    seg = SegmentResult(Mode(2), knots, np.zeros((knots.size, 3)), p, v, a, jerk)
    vmax, amax, jmax, _, _, _ = piece_extrema(seg)
    lim = GridLimits(vmax.copy(), amax.copy(), jmax.copy(), np.full(3, -np.inf), np.full(3, np.inf))
    return seg, lim


@pytest.mark.parametrize("dt", [1e-3, 4e-3, 1e-2])
def test_the_grid_motion_is_an_exact_chain_that_keeps_every_limit(dt):
    for seed in range(40):
        rng = np.random.default_rng(seed)
        seg, lim = random_segment(rng)
        msg = f"seed {seed}, dt {dt}"
        g = segment_on_grid(seg, dt, lim, 0)
        n = g.N
        assert n >= math.ceil(seg.T / dt - 1e-9), msg
        np.testing.assert_allclose(g.t, np.arange(n + 1) * dt, rtol=0, atol=1e-12, err_msg=msg)
        # the rows chain exactly: each knot is where the previous knot's cubic leads
        p, v, a = jerk_profile.step(g.rho[:-1], g.v[:-1], g.a[:-1], g.j, dt)
        assert np.abs(p - g.rho[1:]).max() <= 1e-12, msg
        assert np.abs(v - g.v[1:]).max() <= 1e-11 * lim.v.max(), msg
        assert np.abs(a - g.a[1:]).max() <= 1e-11 * lim.a.max(), msg
        # the plan's start and end states
        assert np.array_equal(g.rho[0], seg.rho[0]) and np.array_equal(g.rho[-1], seg.rho[-1]), msg
        assert np.all(g.v[-1] == 0.0) and np.all(g.a[-1] == 0.0), msg
        # limits on every piece's exact extrema (between the knots too), where the plan is at them
        vmax, amax, jmax, _, _, _ = piece_extrema(g)
        for name, top, bound in (("v", vmax, lim.v), ("a", amax, lim.a), ("j", jmax, lim.j)):
            assert np.all(top <= bound * (1 + 1e-12)), f"{msg}: |{name}| {top} > {bound}"
        # close to the plan (the corrections are local): within a few j_max dt^3 per switch
        ref = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, np.minimum(g.t, seg.T))[0]
        assert np.abs(g.rho - ref).max() <= 50 * lim.j.max() * dt**3 + 1e-12, msg


def test_the_stroke_is_kept_at_the_grid_points():
    seg, lim = random_segment(np.random.default_rng(7))
    lo, hi = seg.rho.min(axis=0), seg.rho.max(axis=0)  # the plan touches both ends of its range
    tight = GridLimits(lim.v, lim.a, lim.j, lo, hi)
    g = segment_on_grid(seg, 4e-3, tight, 0)
    assert np.all(g.rho >= lo - 1e-12) and np.all(g.rho <= hi + 1e-12)


def test_no_grid_motion_within_the_limits_is_a_grid_error():
    seg, lim = random_segment(np.random.default_rng(3))
    slower = GridLimits(lim.v, lim.a, 0.5 * lim.j, lim.lo, lim.hi)  # the plan breaks this jerk limit
    with pytest.raises(GridError) as err:
        segment_on_grid(seg, 1e-3, slower, 4)
    assert err.value.segment == 4 and err.value.dt == 1e-3 and err.value.check == "grid"
    assert "segment 4" in str(err.value) and "dt = 0.001" in str(err.value)


def test_a_grid_motion_out_of_reach_is_a_grid_error_of_the_plan(monkeypatch):
    from kinematics import Robot
    from planner import plan
    from planner.edge.scenario import Scenario
    from cli_helpers import SCENARIOS

    robot, req = Scenario.from_yaml(SCENARIOS / "aspect-change-mode2.yaml").to_request()
    p = plan(robot, req)
    assert len(p.trajectory(0.01)) > 0
    # the grid motion's rho where the working mode has no pose (as a coarse grid far from the
    # plan near the workspace's edge would give): the knot poses are NaN
    monkeypatch.setattr(Robot, "dk_nearest", lambda self, mode, rho, sigma, ref: np.full(np.shape(ref), np.nan))
    with pytest.raises(GridError, match="leaves the working mode's workspace") as err:
        p.trajectory(0.004)
    assert err.value.segment == 0 and err.value.dt == 0.004


def test_a_dt_finer_than_max_rows_allows_is_refused_before_any_work():
    from planner import plan
    from planner.edge.scenario import MIN_DT, Scenario
    from planner.model.trajectory import MAX_ROWS
    from cli_helpers import SCENARIOS

    robot, req = Scenario.from_yaml(SCENARIOS / "tour-all-modes.yaml").to_request()
    p = plan(robot, req)
    assert p.duration / MIN_DT + 1 > MAX_ROWS  # the premise: MIN_DT is too fine for this motion
    with pytest.raises(ValueError, match=r"dt: .* more than MAX_ROWS"):
        p.trajectory(MIN_DT)
    assert MIN_DT not in p.__dict__.get("_outputs", {})


# --- the lean LP build and the reused HiGHS instance give the dense formulation's answer -------------


def _dense_solve_actuator(a_ref, *, p0, v0, a0, p1, free, h, V, A, J, lo, hi, extra=None, v1=0.0, a1=0.0):
    """grid._solve_actuator as it was written first (every row of every kind built, stacked and
    scaled; the states integrated on three copied columns): the reference the lean build must
    equal bit for bit."""
    from planner.profile.grid import _l1_lp

    n = a_ref.size - 1
    base = np.clip(np.diff(a_ref) / h, -J, J)
    f = np.flatnonzero(free)
    p, v, a = (x[:, 0] for x in jerk_profile.integrate(np.array([p0, 0, 0]), np.array([v0, 0, 0]),
                                                     np.array([a0, 0, 0]), np.repeat(base[:, None], 3, 1),
                                                     np.full(n, h)))
    if f.size == 0:
        return base if (abs(p[-1] - p1) <= 1e-12 * max(1.0, abs(p1)) and abs(v[-1] - v1) <= 1e-12 * V
                        and abs(a[-1] - a1) <= 1e-12 * A) else None
    k = np.arange(n + 1)[:, None]
    m = (k - f[None, :] - 1) * h
    after = m >= 0
    Ra = np.where(after, h, 0.0)
    Rv = np.where(after, h * h / 2 + h * m, 0.0)
    Rp = np.where(after, h ** 3 / 6 + h * h / 2 * m + h * m * m / 2, 0.0)
    q = np.arange(n)
    tau = np.full(n, h / 2)
    turns = []
    if extra is not None:
        eq, et, es = extra
        inner = (et > h / 4) & (et < 3 * h / 4)
        q, tau = np.concatenate([q, eq[inner]]), np.concatenate([tau, et[inner]])
        for k, side in ((eq[et >= 3 * h / 4] + 1, -es[et >= 3 * h / 4]), (eq[et <= h / 4], es[et <= h / 4])):
            turns.append((side[:, None] * Ra[k], -side * a[k]))
    Rm = Rv[q] + Ra[q] * tau[:, None] + np.where(q[:, None] == f[None, :], tau[:, None] ** 2 / 2, 0.0)
    vm = v[q] + a[q] * tau + base[q] * tau * tau / 2
    blocks_ub, rhs_ub = [], []
    for R, val, cap in ((Ra, a, A), (Rv, v, V), (Rm, vm, V)):
        blocks_ub += [R * J, -R * J]
        rhs_ub += [cap - val, cap + val]
    for R, rhs in turns:
        blocks_ub.append(R * J)
        rhs_ub.append(rhs)
    F = f.size
    if np.isfinite(lo) or np.isfinite(hi):
        blocks_ub += [Rp * J, -Rp * J]
        rhs_ub += [hi - p, p - lo]
    G = np.vstack(blocks_ub)
    g = np.concatenate(rhs_ub)
    keep = np.isfinite(g) & np.any(G != 0, axis=1)
    G, g = G[keep], g[keep]
    s = np.abs(G).max(axis=1)
    G, g = G / s[:, None], g / s
    E = np.vstack([Rp[-1], Rv[-1], Ra[-1]]) * J
    e = np.array([p1 - p[-1], -v[-1] if v1 == 0 else v1 - v[-1], -a[-1] if a1 == 0 else a1 - a[-1]])
    se = np.abs(E).max(axis=1)
    E, e = E / se[:, None], e / se
    near = g <= np.quantile(g, min(1.0, 64 / max(g.size, 1))) if g.size else np.zeros(0, bool)
    for _ in range(8):
        x = _l1_lp(E, e, G[near], g[near], -(1 + base[f] / J), 1 - base[f] / J)
        if x is None:
            return None
        worse = (G @ x > g + 1e-10) & ~near
        if not worse.any():
            break
        near |= worse
    else:
        return None
    out = base.copy()
    out[f] = np.clip(base[f] + J * x, -J, J)
    room = np.abs(out[f]) < J * (1 - 1e-6)
    E0 = np.vstack([Rp[-1], Rv[-1], Ra[-1]])[:, room]
    for _ in range(2 if room.any() else 0):
        pe, ve, ae = (x_[-1, 0] for x_ in jerk_profile.integrate(np.array([p0, 0, 0]), np.array([v0, 0, 0]),
                                                               np.array([a0, 0, 0]), np.repeat(out[:, None], 3, 1),
                                                               np.full(n, h)))
        miss = np.array([p1 - pe, -ve if v1 == 0 else v1 - ve, -ae if a1 == 0 else a1 - ae])
        out[f[room]] += np.linalg.lstsq(E0, miss, rcond=None)[0]
    return out


def _actuator_cases(seed: int):
    """Keyword arguments of `_solve_actuator` from a random segment: every actuator, a few free
    widths, limits loosened or not, a stroke or none, peaks between the grid points (inside an
    interval and near either end), a moving end."""
    from planner.profile import grid

    rng = np.random.default_rng(seed)
    seg, lim = random_segment(rng)
    dt = float(rng.choice([1e-3, 4e-3]))
    n = max(1, math.ceil(seg.T / dt - 1e-9)) + int(rng.integers(0, 2))
    tg = np.arange(n + 1) * dt
    a_r = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, np.minimum(tg, seg.T))[2]
    a_r[tg >= seg.T] = 0.0
    for i in range(3):
        for w in (0, 2, 20):
            loose = float(rng.choice([1.0, 1.0 + 1e-3, 1.05]))
            stroke = rng.random() < 0.5
            lo = seg.rho[:, i].min() - (0.0 if rng.random() < 0.5 else 1e-4) if stroke else -np.inf
            hi = seg.rho[:, i].max() + (0.0 if rng.random() < 0.5 else 1e-4) if stroke else np.inf
            extra = None
            if rng.random() < 0.5:
                m = int(rng.integers(1, 6))
                eq = rng.integers(0, n, m)
                et = rng.choice([0.1, 0.5, 0.9], m) * dt * rng.uniform(0.9, 1.1, m)
                extra = (eq, et, rng.choice([-1.0, 1.0], m))
            yield dict(a_ref=a_r[:, i], p0=seg.rho[0, i], v0=0.0, a0=0.0, p1=seg.rho[-1, i],
                       free=grid._dilate(grid._switch_intervals(seg, i, dt, n), w), h=dt,
                       V=lim.v[i] * loose, A=lim.a[i] * loose, J=lim.j[i] * loose, lo=lo, hi=hi, extra=extra)


@pytest.mark.parametrize("band", ["as is", "every row within it"])
def test_the_lean_lp_build_gives_the_dense_formulations_jerks_bit_for_bit(band, monkeypatch):
    from planner.profile import grid

    if band != "as is":  # every violation check then takes the dense product
        monkeypatch.setattr(grid, "_BAND", 1e300)
    solved = 0
    for seed in range(12):
        for case in _actuator_cases(seed):
            want = _dense_solve_actuator(**case)
            got = grid._solve_actuator(**case)
            msg = f"seed {seed}, free {int(case['free'].sum())}, extra {case['extra'] is not None}"
            assert (want is None) == (got is None), msg
            if want is not None:
                solved += 1
                assert np.array_equal(want.view(np.int64), got.view(np.int64)), msg
    assert solved >= 50  # the comparison is not vacuous


def test_the_reused_highs_instance_answers_as_a_fresh_one_in_any_order():
    import highspy

    from planner.profile import grid

    lps = []
    orig = grid._lp

    def keep(*args):
        lps.append(args)
        return orig(*args)

    for seed in range(40):  # (most LPs are answered by their vertex, without HiGHS: `_l1_vertex`)
        if len(lps) >= 60:
            break
        for case in _actuator_cases(seed):
            grid._lp = keep
            try:
                grid._solve_actuator(**case)
            finally:
                grid._lp = orig

    def fresh(c, A_ub, b_ub, A_eq, b_eq):
        from scipy.sparse import csc_matrix

        h = highspy.Highs()
        for name, value in (("output_flag", False), ("primal_feasibility_tolerance", 1e-10),
                            ("dual_feasibility_tolerance", 1e-10)):
            h.setOptionValue(name, value)
        A = csc_matrix(np.vstack([A_ub, A_eq]))
        lp = highspy.HighsLp()
        lp.num_col_, lp.num_row_ = c.size, A.shape[0]
        lp.col_cost_ = c
        lp.col_lower_, lp.col_upper_ = np.zeros(c.size), np.full(c.size, np.inf)
        lp.row_lower_ = np.concatenate([np.full(b_ub.size, -np.inf), b_eq])
        lp.row_upper_ = np.concatenate([b_ub, b_eq])
        lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
        lp.a_matrix_.start_, lp.a_matrix_.index_, lp.a_matrix_.value_ = A.indptr, A.indices, A.data
        lp.a_matrix_.num_col_, lp.a_matrix_.num_row_ = c.size, A.shape[0]
        h.passModel(lp)
        h.run()
        ok = h.getModelStatus() == highspy.HighsModelStatus.kOptimal
        return np.array(h.getSolution().col_value) if ok else None

    assert len(lps) >= 50
    order = np.random.default_rng(0).permutation(len(lps))
    for k in order:  # another order than the one they were made in: no state carries over
        want, got = fresh(*lps[k]), grid._lp(*lps[k])
        assert (want is None) == (got is None), k
        if want is not None:
            assert np.array_equal(want, got), k


def test_the_one_column_integration_is_jerk_profiles_bit_for_bit():
    from planner.profile.grid import _integrate1

    rng = np.random.default_rng(3)
    for _ in range(200):
        n = int(rng.integers(1, 3000))
        h = float(rng.choice([1e-3, 4e-3, 1e-2, rng.uniform(1e-4, 2e-2)]))
        jerk = rng.normal(0, 50, n) * (rng.random(n) < 0.7)
        x0 = rng.normal(0, 1, 3) * (rng.random(3) < 0.8)
        want = jerk_profile.integrate(x0[[0]], x0[[1]], x0[[2]], np.repeat(jerk[:, None], 3, 1), np.full(n, h))
        got = _integrate1(x0[0], x0[1], x0[2], jerk, h)
        for w, g in zip(want, got):
            assert np.array_equal(w[:, 0].view(np.int64), g.view(np.int64))


def test_the_quantile_is_numpys():
    from planner.profile.grid import _quantile

    rng = np.random.default_rng(4)
    for _ in range(2000):
        n = int(rng.integers(1, 5000))
        g = rng.normal(0, 1, n) * 10.0 ** rng.integers(-12, 3)
        if rng.random() < 0.3:  # ties
            g = np.round(g, 1)
        q = min(1.0, 64 / n) if rng.random() < 0.7 else float(rng.random())
        want, got = np.quantile(g, q), _quantile(g.copy(), q)
        assert got == want  # the same number (a zero's sign aside: the order statistics of -0 and 0 tie)
        assert np.array_equal(g <= got, g <= want)  # so the same rows are near their bound


def test_a_rows_scale_is_its_largest_coefficient_exactly(monkeypatch):
    from planner.profile import grid

    seen = []
    real = grid._row_scale

    def checked(R, J):
        got = real(R, J)
        want = np.abs(R * J).max(axis=1)
        assert np.array_equal(got, want)
        seen.append(R.shape[0])
        return got

    monkeypatch.setattr(grid, "_row_scale", checked)
    for seed in range(12):
        for case in _actuator_cases(seed):
            grid._solve_actuator(**case)
    assert len(seen) >= 200 and sum(seen) >= 10_000  # every kind, many rows


# --- the exact vertex of the L1 LP is HiGHS' optimum ---------------------------------------------------


def _highs_l1(E, e, G, g, lo, hi):
    """x of `_l1_lp`'s LP by HiGHS alone (the split x = xp - xm), or None."""
    from planner.profile.grid import _lp

    F = E.shape[1]
    Gj = np.vstack([np.hstack([np.eye(F), -np.eye(F)]), np.hstack([-np.eye(F), np.eye(F)])])
    sol = _lp(np.ones(2 * F), np.vstack([np.hstack([G, -G]), Gj]), np.concatenate([g, hi, -lo]),
              np.hstack([E, -E]), e)
    return None if sol is None else sol[:F] - sol[F:]


def _l1_cases():
    """`_l1_lp`'s arguments: those the grid's actuators pose (random segments, every width) and
    random ones (Gaussian E of 3 to 120 columns, boxes and inequalities active or not)."""
    from planner.profile import grid

    cases = []
    orig = grid._l1_lp

    def keep(*args):
        cases.append(args)
        return orig(*args)

    grid._l1_lp = keep
    try:
        for seed in range(8):
            for case in _actuator_cases(seed):
                grid._solve_actuator(**case)
    finally:
        grid._l1_lp = orig
    rng = np.random.default_rng(1)
    for _ in range(300):
        F = int(rng.choice([3, 4, 5, 8, 16, 17, 40, 120]))
        E = rng.normal(size=(3, F))
        e = rng.normal(size=3) * rng.choice([1e-6, 1.0])
        box = rng.choice([0.05, 1.0, 100.0])
        lo, hi = -box * rng.uniform(0.5, 1.5, F), box * rng.uniform(0.5, 1.5, F)
        m = int(rng.integers(0, 10))
        G = rng.normal(size=(m, F))
        g = rng.uniform(-0.1, 1.0, m) * rng.choice([1e-3, 1.0, 100.0])
        cases.append((E, e, G, g, lo, hi))
    return cases


def test_the_exact_vertex_is_highs_optimum_and_is_exactly_feasible():
    from planner.profile.grid import _l1_vertex

    hits, misses = 0, 0
    for k, (E, e, G, g, lo, hi) in enumerate(_l1_cases()):
        x = _l1_vertex(E, e, G, g, lo, hi)
        want = _highs_l1(E, e, G, g, lo, hi)
        if x is None:
            misses += 1
            continue
        hits += 1
        assert want is not None, k  # HiGHS finds an optimum where the vertex is one
        # exactly feasible: the box, the inequalities, the equalities to rounding
        assert np.all(x >= lo) and np.all(x <= hi) and np.all(G @ x <= g), k
        scale = np.abs(E).sum(axis=1) * max(np.abs(x).max(), 1e-300)
        assert np.all(np.abs(E @ x - e) <= 1e-13 * scale + 1e-300), k
        # HiGHS' optimum is no cheaper but by what its tolerance on E x = e (1e-10 a row) buys
        # (y: the vertex's dual), and it is the same point (the optimum is unique)
        basis = np.flatnonzero(x)
        y = np.linalg.solve(E[:, basis].T, np.sign(x[basis]))
        cost, theirs = np.abs(x).sum(), np.abs(want).sum()
        assert cost <= theirs * (1 + 1e-9) + 2e-10 * np.abs(y).sum(), k
        assert np.abs(x - want).max() <= 1e-6 * cost + 1e-8, k
    assert hits >= 150 and misses >= 20, (hits, misses)  # both ways taken, not vacuous


def test_a_tie_between_optima_is_left_to_highs():
    """With every sign alike and a row of ones (the end acceleration's row) every basis costs
    the same: the optimum is not unique, so no vertex is claimed for it."""
    from planner.profile.grid import _l1_vertex

    rng = np.random.default_rng(3)
    for F in (4, 9, 30):
        m = np.sort(rng.uniform(0, 1, F))[::-1]
        E = np.vstack([m ** 2, m, np.ones(F)])
        e = E[:, [0, F // 2, F - 1]] @ np.array([0.2, 0.3, 0.5])  # a convex mix: all signs alike
        assert _l1_vertex(E, e, np.zeros((0, F)), np.zeros(0), np.full(F, -10.0), np.full(F, 10.0)) is None
    # while a unique optimum is taken: signs alternate
    E = np.vstack([m ** 2, m, np.ones(m.size)])
    e = E[:, [0, m.size // 2, m.size - 1]] @ np.array([-1.0, 2.0, -1.0])
    assert _l1_vertex(E, e, np.zeros((0, m.size)), np.zeros(0), np.full(m.size, -10.0), np.full(m.size, 10.0)) is not None


# --- the exact optimum with active rows (`_l1_active`) and x = 0 for a negligible end are HiGHS' -----


def _active_cases():
    """`_l1_cases` and random LPs whose relaxation's vertex breaks some rows or bounds: Gaussian E
    of 4 to 60 columns, rows that cut the vertex off by a little or much (some of them repeated
    or combined with E's rows, as the grid's rows are), boxes tight on the vertex's entries."""
    from planner.profile import grid

    cases = list(_l1_cases())
    rng = np.random.default_rng(5)
    while len(cases) < 1200:
        F = int(rng.choice([4, 5, 6, 8, 12, 16, 30, 60]))
        E = rng.normal(size=(3, F))
        e = rng.normal(size=3)
        rel = grid._relaxed(E, e)
        if rel is None:
            continue
        x0 = np.zeros(F)
        x0[rel[0]] = rel[1]
        m = int(rng.integers(1, 12))
        G = rng.normal(size=(m, F))
        G /= np.abs(G).max(axis=1)[:, None]
        g = G @ x0 - rng.choice([1e-6, 1e-3, 0.1, 1.0], m) * np.abs(x0).sum() * rng.uniform(-0.5, 1.0, m)
        if rng.random() < 0.3:  # a row that is a combination of another and E's: active with it
            lam = rng.normal(size=3)
            extra = G[:1] + lam @ E
            s = np.abs(extra).max()
            G, g = np.vstack([G, extra / s]), np.concatenate([g, (g[:1] + lam @ e) / s])
        box = np.abs(x0).max() * rng.choice([0.5, 0.9, 2.0, 100.0])
        lo, hi = -box * rng.uniform(0.5, 1.5, F), box * rng.uniform(0.5, 1.5, F)
        cases.append((E, e, G, g, lo, hi))
    return cases


def _dual_of(E, G, g, lo, hi, x):
    """|z|_1 of a dual that proves x (its support and every row or bound within 1e-12 of active):
    what HiGHS' tolerance on a row (1e-10) can buy in cost, per unit of it."""
    return 1.0 + np.abs(np.linalg.lstsq(E[:, np.flatnonzero(x)].T, np.sign(x[x != 0]), rcond=None)[0]).sum()


def test_the_exact_optimum_with_active_rows_is_highs_and_exactly_feasible():
    from planner.profile import grid

    hits, refused = 0, 0
    for k, (E, e, G, g, lo, hi) in enumerate(_active_cases()):
        if E.shape[1] < 3 or np.abs(e).max() <= grid.NEGLIGIBLE_END:
            continue
        rel = grid._relaxed(E, e)
        if rel is None or grid._l1_vertex(E, e, G, g, lo, hi, rel) is not None:
            continue
        x = grid._l1_active(E, e, G, g, lo, hi, rel)
        want = _highs_l1(E, e, G, g, lo, hi)
        if x is None:
            refused += 1
            continue
        hits += 1
        assert want is not None, k  # HiGHS finds an optimum where one is proved
        # exactly feasible: the box and every row with no tolerance, E x = e to rounding
        assert np.all(x >= lo) and np.all(x <= hi) and np.all(G @ x <= g), k
        scale = np.abs(E).sum(axis=1) * max(np.abs(x).max(), 1e-300)
        assert np.all(np.abs(E @ x - e) <= 1e-13 * scale + 1e-300), k
        # some row or bound is active (else it is the vertex's case)
        tol = 1e-11 * np.abs(x).sum()
        assert np.any(np.abs(G @ x - g) <= tol * np.abs(G).max(axis=1, initial=0)) \
            or np.any(np.abs(np.concatenate([x - lo, hi - x])) <= tol), k
        # HiGHS' optimum is no cheaper but by what its tolerances buy, and it is the same point
        cost, theirs = np.abs(x).sum(), np.abs(want).sum()
        assert cost <= theirs * (1 + 1e-9) + 1e-8 * max(cost, 1e-3), (k, cost, theirs)
        assert np.abs(x - want).max() <= 1e-6 * cost + 1e-8, (k, np.abs(x - want).max(), cost)
    assert hits >= 300 and refused >= 20, (hits, refused)  # both ways taken, not vacuous


def _an_active_case():
    """An LP (E, e, G, g, lo, hi) of `_active_cases` that `_l1_active` answers, and its answer."""
    from planner.profile import grid

    for E, e, G, g, lo, hi in _active_cases()[372:]:
        rel = grid._relaxed(E, e)
        if rel is not None and grid._l1_vertex(E, e, G, g, lo, hi, rel) is None:
            x = grid._l1_active(E, e, G, g, lo, hi, rel)
            if x is not None and np.count_nonzero(x) >= 4:
                return (E, e, G, g, lo, hi), x
    raise AssertionError("no case")


def test_a_tie_at_the_active_rows_is_left_to_highs():
    """A column of the proved optimum's support given twice (the same coefficients in E, every
    row and the box): the optimum may split its entry between the copies at the same cost, so it
    is not unique and no answer is claimed; without the copy the answer stands."""
    from planner.profile import grid

    (E, e, G, g, lo, hi), x = _an_active_case()
    for j in np.flatnonzero(x):
        twice = (np.hstack([E, E[:, [j]]]), e, np.hstack([G, G[:, [j]]]), g, np.append(lo, lo[j]), np.append(hi, hi[j]))
        rel = grid._relaxed(twice[0], e)
        assert rel is None or grid._l1_active(*twice, rel) is None, j
        # (HiGHS picks one of the optima: as cheap as the proved one)
        assert np.abs(_highs_l1(*twice)).sum() <= np.abs(x).sum() * (1 + 1e-9)


def test_an_infeasible_or_unproved_candidate_is_refused():
    from planner.profile import grid

    (E, e, G, g, lo, hi), x = _an_active_case()
    rel = grid._relaxed(E, e)
    # rows that no x meets (a G_0 x <= g_0 and -G_0 x <= -g_0 - 1): no answer, and HiGHS finds none
    bad = (E, e, np.vstack([G, -G[:1]]), np.append(g, -g[0] - 1.0), lo, hi)
    assert grid._l1_active(*bad, rel) is None and _highs_l1(*bad) is None
    assert grid._l1_lp(*bad) is None
    # a box that excludes the answer's entries (all of it but a sliver at 0): none claimed
    narrow = (E, e, G, g, np.full_like(lo, -1e-9 * np.abs(x).max()), np.full_like(hi, 1e-9 * np.abs(x).max()))
    got = grid._l1_active(*narrow, rel)
    want = _highs_l1(*narrow)
    assert got is None or (want is not None and np.abs(got - want).max() <= 1e-6 * np.abs(got).sum() + 1e-8)
    # too few steps to reach it: refused, not the last iterate
    saved = grid.ACTIVE_STEPS
    try:
        grid.ACTIVE_STEPS = 0
        assert grid._l1_active(E, e, G, g, lo, hi, rel) is None
    finally:
        grid.ACTIVE_STEPS = saved
    assert np.array_equal(grid._l1_active(E, e, G, g, lo, hi, rel), x)
    # the relaxation's own vertex, feasible: not this path's (a tie there stays with HiGHS)
    assert grid._l1_active(E, e, np.zeros((0, E.shape[1])), np.zeros(0), np.full(E.shape[1], -1e9),
                           np.full(E.shape[1], 1e9), rel) is None


def test_the_certificate_refuses_what_it_does_not_prove(monkeypatch):
    """With the multipliers' and the gap's checks off, the path claims answers on the tied and
    degenerate LPs that HiGHS answers otherwise: the checks are what keeps it HiGHS' answer."""
    from planner.profile import grid

    loose = 0
    monkeypatch.setattr(grid, "UNIQUE_GAP", -1.0)
    monkeypatch.setattr(grid, "MIN_MULTIPLIER", -np.inf)
    for E, e, G, g, lo, hi in _active_cases():
        if E.shape[1] < 3 or np.abs(e).max() <= grid.NEGLIGIBLE_END:
            continue
        rel = grid._relaxed(E, e)
        if rel is None:
            continue
        x = grid._l1_active(E, e, G, g, lo, hi, rel)
        want = _highs_l1(E, e, G, g, lo, hi)
        if x is not None and want is not None and np.abs(x - want).max() > 1e-6 * np.abs(x).sum() + 1e-8:
            loose += 1
    assert loose >= 1  # (with the checks on, none: the test above)


def test_a_negligible_end_is_x_0_where_highs_answers_it_to_its_tolerance():
    from planner.profile import grid

    rng = np.random.default_rng(8)
    zeros = 0
    for _ in range(300):
        F = int(rng.choice([3, 5, 20, 80]))
        E = rng.normal(size=(3, F))
        E /= np.abs(E).max(axis=1)[:, None]
        e = rng.normal(size=3) * 10.0 ** rng.uniform(-16, -9.5)
        m = int(rng.integers(0, 6))
        G = rng.normal(size=(m, F))
        g = rng.uniform(-1e-3, 1.0, m) if rng.random() < 0.3 else rng.uniform(0, 1.0, m)
        lo, hi = -rng.uniform(0.1, 2, F), rng.uniform(0.1, 2, F)
        got = grid._l1_lp(E, e, G, g, lo, hi)
        want = _highs_l1(E, e, G, g, lo, hi)
        if np.abs(e).max() <= grid.ZERO_END and np.all(g >= 0):
            zeros += 1
            assert got is not None and not got.any()
            # HiGHS' answer is 0 or within its tolerance of it: the end state met to 1e-10 either way
            assert want is not None and np.abs(want).sum() <= 1e-9
        elif (g < 0).any():  # 0 breaks a row: not answered by x = 0
            assert got is None or np.all(G @ got <= g + 1e-10)
    assert zeros >= 100


def test_on_the_benchmark_problems_lps_every_exact_answer_is_highs():
    """The LPs the plans of benchmarks/problems/ pose at 1 ms (every 8th problem): wherever x = 0,
    the vertex or the active rows' optimum is taken, HiGHS' answer is the same to its
    tolerances, and each exact path is taken on many of them (HiGHS keeps the rest: 3 of 93)."""
    from pathlib import Path

    from planner import plan
    from planner.edge.scenario import Scenario
    from planner.profile import grid

    lps = []
    orig = grid._l1_lp

    def keep(*args):
        lps.append(args)
        return orig(*args)

    root = Path(__file__).resolve().parents[3] / "benchmarks" / "problems"
    grid._l1_lp = keep
    try:
        for path in sorted(root.glob("*.yaml"))[::8]:
            plan(*Scenario.from_yaml(path).to_request()).output(1e-3)
    finally:
        grid._l1_lp = orig
    taken = {"zero": 0, "vertex": 0, "active": 0, "highs": 0}
    for k, (E, e, G, g, lo, hi) in enumerate(lps):
        rel = grid._relaxed(E, e) if E.shape[1] >= 3 and np.abs(e).max() > grid.NEGLIGIBLE_END else None
        got = grid._l1_lp(E, e, G, g, lo, hi)
        if got is not None and not got.any():
            path = "zero"
        elif rel is not None and grid._l1_vertex(E, e, G, g, lo, hi, rel) is not None:
            path = "vertex"
        elif rel is not None and grid._l1_active(E, e, G, g, lo, hi, rel) is not None:
            path = "active"
        else:
            taken["highs"] += 1
            continue
        taken[path] += 1
        want = _highs_l1(E, e, G, g, lo, hi)
        assert want is not None, (k, path)
        cost = np.abs(got).sum()
        assert np.abs(got - want).max() <= 1e-6 * cost + 1e-9, (k, path, np.abs(got - want).max(), cost)
        assert np.all(G @ got <= g) and np.all(got >= lo) and np.all(got <= hi), (k, path)
    assert taken["zero"] >= 5 and taken["vertex"] >= 20 and taken["active"] >= 10, taken  # not vacuous
