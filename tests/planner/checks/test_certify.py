"""The certificate (planner.checks.certify): it proves planned motions and CSVs whose margins hold
between samples, and refuses, with the property that fails, every failure it can report: a
crossing of det A = 0 between knots (a det A factor's sign), a dip below eps_a or eps_b only
between samples, a flipped B_ii (the working mode), a pose box Krawczyk's test cannot prove, a
proof that runs out of boxes, a junction of two boxes on different DK branches, a knot pose
off the certified branch, and samples that the jerk bound cannot connect. Every mode.

The certified minima are checked against dense point samples of the same motion: a lower
bound must lie below every sample (a bug in the interval arithmetic would put it above).

The refusals are marked `bites_certificate`: tests/house/test_meta.py runs them with the
certificate's proofs swapped for ones that prove everything (MMPR_CERTIFY_EVERYTHING=1,
tests/conftest.py), and each must then fail.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import certify_motions as cm
from kinematics import Mode, Robot
from kinematics.krawczyk import newton
from planner import Limits, SegmentProblem
from planner.checks import certify
from planner.model import jerk_profile
from planner.checks.certify import certify_result, certify_samples, certify_segment, rho_range
from planner.checks.verification import dk_candidates

ROBOT = Robot()
MODES = (1, 2, 3, 4)
modes = pytest.mark.parametrize("mode", MODES)
refusal = pytest.mark.bites_certificate  # fails when the certificate proves everything
LIMITS = Limits(max_velocity=1.0, max_acceleration=5.0, max_jerk=50.0)
ENDS = {1: ([0.1, 0.0, 0.3], [-0.1, 0.2, 0.4]), 2: ([0.1, 0.0, 0.2], [-0.1, 0.3, -0.3]),
        3: ([0.1, 0.0, 0.2], [-0.1, 0.2, -0.1]), 4: ([0.1, 0.2, 0.2], [0.3, 0.35, -0.1])}


def _sampled_minima(mode, t, rho, X0, guess, sigma, sign_f):
    """Dense point minima (sign_a det A, |det B|, sign_f * factors) along rho (n, 3)."""
    x = newton(ROBOT, mode, guess, rho, 10)
    assert np.abs(ROBOT.constraints(mode, x, rho)).max() < 1e-10
    assert np.abs(x - guess).max() < 0.05 and np.abs(x[0] - X0).max() < 1e-4
    assert np.abs(np.diff(x, axis=0)).max() < 0.01  # one continuous branch
    fac = sign_f * ROBOT.det_a_factors(mode, x, rho)
    assert np.all(sigma * ROBOT.det_b_factors(mode, x, rho) > 0)
    return (np.prod(sign_f) * ROBOT.det_a(mode, x, rho)).min(), np.abs(ROBOT.det_b(mode, x, rho)).min(), \
        fac.min(axis=0)


# -- accepted -----------------------------------------------------------------------------------
@modes
def test_certify_accepts_a_planned_segment_and_its_minima_are_lower_bounds(mode):
    sol = SegmentProblem(ROBOT, mode, knots=40).solve(start=ENDS[mode][0], goal=ENDS[mode][1],
                                                      limits=LIMITS)
    sign_f = np.sign(ROBOT.det_a_factors(mode, sol.X[0], sol.rho[0]))
    tt = np.linspace(0.0, sol.T, 2001)
    rho = jerk_profile.evaluate(sol.t, sol.rho, sol.v, sol.a, sol.j, tt)[0]
    guess = np.stack([np.interp(tt, sol.t, sol.X[:, k]) for k in range(3)], axis=1)
    da, db, fac = _sampled_minima(mode, tt, rho, sol.X[0], guess, np.ones(3), sign_f)
    eps_a, eps_b = 0.5 * da, 0.5 * db
    cert = certify_result(ROBOT, sol, sigma=(1, 1, 1), sign_f=sign_f, eps_a=eps_a, eps_b=eps_b)
    assert cert.certified, cert.reason
    assert cert.failed_piece is None and cert.failed_time is None and cert.reason == "certified"
    assert eps_a <= cert.min_det_a <= da and eps_b <= cert.min_det_b <= db
    assert np.all(cert.min_factor <= fac) and np.all(cert.min_factor > 0)
    assert cert.min_det_a >= 0.5 * da  # and the bound is not loose
    assert cert.boxes >= len(sol.j)


def _line_csv(mode, dt=1e-3):
    """A rest-to-rest pose line (smooth law), as the exact spline through its IK every 20 ms,
    sampled every dt: (motion, t, rho, v, a, X, j_max)."""
    p0, p1 = (np.asarray(p) for p in ENDS[mode])

    def path(tt):
        s = tt / 1.0
        law = 35 * s**4 - 84 * s**5 + 70 * s**6 - 20 * s**7
        return p0 + law[:, None] * (p1 - p0)

    m = cm.spline_motion(ROBOT, mode, (1, 1, 1), path, np.linspace(0.0, 1.0, 51))
    t = np.linspace(0.0, 1.0, int(round(1.0 / dt)) + 1)
    S = m.spline
    X = newton(ROBOT, mode, path(t), S(t), 6)
    j_max = np.abs(m.j).max(axis=0) * (1 + 1e-9)
    return m, t, S(t), S(t, 1), S(t, 2), X, j_max


@modes
def test_certify_accepts_a_csv_with_its_jerk_bound(mode):
    m, t, rho, v, a, X, j_max = _line_csv(mode)
    sign_f = m.sign_f(ROBOT)
    da, db, fac = _sampled_minima(mode, t, rho, X[0], X, np.ones(3), sign_f)
    cert = certify_samples(ROBOT, mode, (1, 1, 1), sign_f=sign_f, t=t, rho=rho, v=v, a=a, j_max=j_max,
                           poses=X, eps_a=0.5 * da, eps_b=0.5 * db)
    assert cert.certified, cert.reason
    assert 0.9 * da <= cert.min_det_a <= da and 0.9 * db <= cert.min_det_b <= db
    assert np.all(cert.min_factor <= fac)


@refusal
@modes
def test_certify_refuses_a_csv_whose_rows_its_jerk_bound_cannot_connect(mode):
    m, t, rho, v, a, X, j_max = _line_csv(mode)
    # the samples are not reachable from each other with a quarter of the true jerk
    bad = certify_samples(ROBOT, mode, (1, 1, 1), sign_f=m.sign_f(ROBOT), t=t, rho=rho, v=v, a=a,
                          j_max=0.25 * j_max, poses=X, eps_a=0.0, eps_b=0.0)
    assert not bad.certified and "motion is not continuous at knot" in bad.reason
    k = bad.failed_piece
    assert bad.failed_time == (pytest.approx(t[k]), pytest.approx(t[k + 1]))


@refusal
@modes
def test_certify_anchors_the_branch_at_the_given_poses(mode):
    m, *_ = _line_csv(mode)
    sign_f = m.sign_f(ROBOT)

    def run(X, anchor="ends"):
        return certify_segment(ROBOT, mode, m.sigma, sign_f=sign_f, t=m.t, rho=m.rho, v=m.v, a=m.a, j_lo=m.j,
                               j_hi=m.j, x_knots=X, eps_a=1e-4, eps_b=1e-4, anchor=anchor)

    assert run(m.X).certified and run(m.X, "knots").certified
    inner = m.X.copy()
    inner[20] += 0.01  # a reference pose, not the pose: only "knots" holds the data to it
    assert run(inner).certified
    bad = run(inner, "knots")
    assert not bad.certified and "DK branch: the knot pose" in bad.reason
    assert bad.failed_time[0] == pytest.approx(m.t[20])
    start = m.X.copy()
    start[0] += 0.01
    bad = run(start)
    assert not bad.certified and "the knot pose 0 s into the segment" in bad.reason
    with pytest.raises(ValueError, match="anchor"):
        run(m.X, "middle")


@pytest.mark.parametrize("mode", (1, 2))
def test_certify_scales_with_the_robot(mode):
    """The same motion of the robot in millimetres certifies with the same relative bounds."""
    m, *_ = _line_csv(mode)
    sign_f = m.sign_f(ROBOT)
    g = ROBOT.geometry
    mm = Robot(d1=1000 * g.d1, d2=1000 * g.d2, d3=1000 * g.d3, d4=1000 * g.d4, l=1000 * g.l)
    lengths = np.array([c != "alpha" for c in mm.model(mode).spec.coords], float)
    scale = np.where(lengths > 0, 1000.0, 1.0)
    ratio_a = mm.det_a(mode, m.X[0] * scale, 1000 * m.rho[0]) / ROBOT.det_a(mode, m.X[0], m.rho[0])
    ratio_b = mm.det_b(mode, m.X[0] * scale, 1000 * m.rho[0]) / ROBOT.det_b(mode, m.X[0], m.rho[0])
    one = certify_segment(ROBOT, mode, m.sigma, sign_f=sign_f, t=m.t, rho=m.rho, v=m.v, a=m.a, j_lo=m.j,
                          j_hi=m.j, x_knots=m.X, eps_a=1e-3, eps_b=1e-3)
    big = certify_segment(mm, mode, m.sigma, sign_f=sign_f, t=m.t, rho=1000 * m.rho, v=1000 * m.v,
                          a=1000 * m.a, j_lo=1000 * m.j, j_hi=1000 * m.j, x_knots=m.X * scale,
                          eps_a=1e-3 * ratio_a, eps_b=1e-3 * ratio_b)
    assert one.certified and big.certified, (one.reason, big.reason)
    assert big.min_det_a / ratio_a == pytest.approx(one.min_det_a, rel=0.05)
    assert big.min_det_b / ratio_b == pytest.approx(one.min_det_b, rel=0.05)


# -- refused ------------------------------------------------------------------------------------
@refusal
@modes
def test_certify_refuses_a_crossing_of_det_a_zero_between_knots(mode):
    m = cm.crossing(ROBOT, mode)
    assert np.abs(m.t - 0.5).min() >= 0.049  # no knot near the crossing
    cert = certify_segment(ROBOT, mode, m.sigma, sign_f=m.sign_f(ROBOT), t=m.t, rho=m.rho, v=m.v, a=m.a,
                           j_lo=m.j, j_hi=m.j, x_knots=m.X, eps_a=0.0, eps_b=0.0, max_depth=8)
    assert not cert.certified
    assert "det A factor" in cert.reason and "wrong sign" in cert.reason
    t0, t1 = cert.failed_time
    assert t0 <= 0.51 and t1 >= 0.49 and t1 - t0 < 0.05
    assert cert.failed_piece == int(np.searchsorted(m.t, 0.5)) - 1


@refusal
@modes
def test_certify_refuses_a_dip_below_eps_a_between_samples(mode):
    m = cm.dip(ROBOT, mode)  # 5 ms spline pieces; every 10th knot is a 50 ms sample
    sign_f = m.sign_f(ROBOT)
    tt, rr, x = m.dense(ROBOT)
    sa = np.prod(sign_f)
    dense = sa * ROBOT.det_a(mode, x, rr)
    at_samples = sa * ROBOT.det_a(mode, m.X[::10], m.rho[::10])
    eps_a = 0.5 * (dense.min() + at_samples.min())
    assert at_samples.min() > eps_a > dense.min()  # only between samples
    # the CSV of the 50 ms samples, with the motion's jerk bound
    j_max = np.abs(m.j).max(axis=0) * (1 + 1e-9)
    csv = certify_samples(ROBOT, mode, m.sigma, sign_f=sign_f, t=m.t[::10], rho=m.rho[::10], v=m.v[::10],
                          a=m.a[::10], j_max=j_max, poses=m.X[::10], eps_a=eps_a, eps_b=0.0, max_depth=6)
    assert not csv.certified and "sign_a*det A" in csv.reason and "< eps_a" in csv.reason
    # seen on an admissible motion (the zero-jerk one from a sample) near the dip
    assert 0.45 <= csv.failed_time[1] <= 0.6
    # the exact polynomial: refused at the dip, certified with a margin below the dip
    exact = certify_segment(ROBOT, mode, m.sigma, sign_f=sign_f, t=m.t, rho=m.rho, v=m.v, a=m.a, j_lo=m.j,
                            j_hi=m.j, x_knots=m.X, eps_a=eps_a, eps_b=0.0)
    assert not exact.certified and "< eps_a" in exact.reason
    assert 0.45 <= exact.failed_time[0] <= exact.failed_time[1] <= 0.6
    ok = certify_segment(ROBOT, mode, m.sigma, sign_f=sign_f, t=m.t, rho=m.rho, v=m.v, a=m.a, j_lo=m.j,
                         j_hi=m.j, x_knots=m.X, eps_a=0.5 * dense.min(), eps_b=0.0)
    assert ok.certified, ok.reason
    assert 0.5 * dense.min() <= ok.min_det_a <= dense.min()


@refusal
@modes
def test_certify_refuses_a_working_mode_flip(mode):
    m = cm.working_mode_flip(ROBOT, mode)
    tt, rr, x = m.dense(ROBOT)
    b33 = ROBOT.det_b_factors(mode, x, rr)[:, 2]
    assert b33[0] > 0 > b33[-1] and np.abs(m.t - 0.5).min() > 0.04
    assert np.all(m.sign_f(ROBOT) * ROBOT.det_a_factors(mode, x, rr) > 0)  # aspect kept
    cert = certify_segment(ROBOT, mode, m.sigma, sign_f=m.sign_f(ROBOT), t=m.t, rho=m.rho, v=m.v, a=m.a,
                           j_lo=m.j, j_hi=m.j, x_knots=m.X, eps_a=0.0, eps_b=0.0, max_depth=8)
    assert not cert.certified
    assert "working mode" in cert.reason and "B_33" in cert.reason
    t0, t1 = cert.failed_time
    assert t0 <= 0.5 <= t1 and t1 - t0 <= np.diff(m.t).max() + 1e-12
    assert cert.failed_piece == int(np.searchsorted(m.t, 0.5)) - 1


@refusal
@modes
def test_certify_refuses_a_dip_below_eps_b(mode):
    m, t, rho, v, a, X, _ = _line_csv(mode)
    x = newton(ROBOT, mode, X, rho, 6)
    det_b = np.abs(ROBOT.det_b(mode, x, rho))
    eps_b = 1.001 * det_b.min()

    def run(eps_b):
        return certify_segment(ROBOT, mode, m.sigma, sign_f=m.sign_f(ROBOT), t=m.t, rho=m.rho, v=m.v, a=m.a,
                               j_lo=m.j, j_hi=m.j, x_knots=m.X, eps_a=0.0, eps_b=eps_b)

    bad = run(eps_b)
    assert not bad.certified and "det B" in bad.reason and "< eps_b" in bad.reason
    t0, t1 = bad.failed_time
    near = (t >= t0 - 2e-3) & (t <= t1 + 2e-3)
    assert near.any() and det_b[near].min() < eps_b  # where the motion is below eps_b
    ok = run(0.5 * det_b.min())
    assert ok.certified, ok.reason
    assert 0.5 * det_b.min() <= ok.min_det_b <= det_b.min()


@refusal
@modes
def test_certify_refuses_a_pose_box_krawczyk_cannot_prove(mode):
    """Rows 0.1 s apart with 200 x the motion's jerk as the bound: the motions between the
    rows spread so far that no box around the pose holds a unique DK solution."""
    m, t, rho, v, a, X, j_max = _line_csv(mode)
    rows = slice(0, 301, 100)

    def run(j):
        return certify_samples(ROBOT, mode, m.sigma, sign_f=m.sign_f(ROBOT), t=t[rows], rho=rho[rows],
                               v=v[rows], a=a[rows], j_max=j, poses=X[rows], eps_a=0.0, eps_b=0.0, max_depth=2)

    bad = run(200.0 * j_max)
    assert not bad.certified
    assert bad.reason.startswith("not proved after 2 bisections: pose: Krawczyk's test could not prove")
    assert bad.failed_piece is not None and t[0] <= bad.failed_time[0] < bad.failed_time[1] <= t[300]


@refusal
@modes
def test_certify_refuses_when_it_runs_out_of_boxes(mode):
    m = cm.dip(ROBOT, mode)
    sign_f = m.sign_f(ROBOT)
    _, rr, x = m.dense(ROBOT)
    eps_a = 0.999 * (np.prod(sign_f) * ROBOT.det_a(mode, x, rr)).min()  # holds, but barely
    cert = certify_segment(ROBOT, mode, m.sigma, sign_f=sign_f, t=m.t, rho=m.rho, v=m.v, a=m.a, j_lo=m.j,
                           j_hi=m.j, x_knots=m.X, eps_a=eps_a, eps_b=0.0, max_boxes=400)
    assert not cert.certified
    assert cert.reason.startswith("not proved after ") and "boxes (limit 400)" in cert.reason
    assert cert.boxes <= 400 + len(m.t)


@refusal
@pytest.mark.parametrize("mode", (2, 3, 4))
def test_the_junction_of_two_boxes_on_different_dk_branches_is_refused(mode):
    """The chain of boxes (certify._junctions) on a motion whose boxes hold the pose of one DK branch,
    but one piece's box the other solution of the same rho: the junctions around it are
    refused. (This robot is not cuspidal, the two branches are in different aspects, so a whole
    certify_segment refuses such a motion on a det A factor's sign first; the junction
    proof is what makes the boxes one branch in any case.)"""
    m, *_ = _line_csv(mode)
    M, h = len(m.t) - 1, np.diff(m.t)
    rho_mid = m.rho[:-1] + m.v[:-1] * (h / 2)[:, None] + m.a[:-1] * (h**2 / 8)[:, None] \
        + m.j * (h**3 / 48)[:, None]
    centres = newton(ROBOT, mode, 0.5 * (m.X[:-1] + m.X[1:]), rho_mid, 10)
    q = M // 2
    sols = dk_candidates(ROBOT, Mode(mode), rho_mid[q:q + 1], m.sigma)[0]
    sols = sols[np.isfinite(sols).all(axis=1)]
    other = sols[np.argmax(np.abs(sols - centres[q]).max(axis=1))]
    assert np.abs(other - centres[q]).max() > 0.5  # the premise: another DK solution, far away
    l = ROBOT.geometry.l
    ai = ROBOT.model(mode).spec.angle_index
    abs_tol, pose_tol = np.full(3, certify.POSE_ABS * l), np.full(3, certify.POSE_TOL * l)
    abs_tol[ai], pose_tol[ai] = certify.POSE_ABS, certify.POSE_TOL

    def chain(centres):
        # one box per piece, 0.05 around its centre, its poses within 0.03 (a piece moves < 0.01)
        leaves = [(np.arange(M), np.zeros(M), h, centres, np.full((M, 3), 0.05), centres - 0.03,
                   centres + 0.03)]
        return certify._junctions(ROBOT, Mode(mode), t=m.t, rho=m.rho, v=m.v, a=m.a, jl=m.j, jh=m.j, xk=m.X,
                              leaves=leaves, abs_tol=abs_tol, pose_tol=pose_tol, l=l, every_knot=False)

    assert chain(centres)[0] == ""  # the premise: one branch, every junction proved
    jumped = centres.copy()
    jumped[q] = other
    reason, where, _, split = chain(jumped)
    assert reason.startswith(f"DK branch: not proved that the boxes before and after {m.t[q]:.6g} s into the "
                             "segment hold the same solution")
    assert where == (q, (pytest.approx(m.t[q]), pytest.approx(m.t[q])))
    assert {q - 1, q} <= set(split[0].tolist())  # the boxes on both sides are to be halved


# -- pieces and inputs ---------------------------------------------------------------------------
def _exact_range(r, v, a, j, s0, s1):
    """The exact range of r + v t + a t^2/2 + j t^3/6 over [s0, s1] (mpmath, 60 digits; the
    inputs are floats, converted exactly): the endpoints and the real stationary points inside,
    in closed form. Also the stationary points (all real ones, inside or not)."""
    with mpmath.workdps(60):
        r, v, a, j, s0, s1 = (mpmath.mpf(float(c)) for c in (r, v, a, j, s0, s1))
        if j != 0:
            disc = a * a - 2 * j * v
            roots = [] if disc < 0 else [(-a - mpmath.sqrt(disc)) / j, (-a + mpmath.sqrt(disc)) / j]
        else:
            roots = [] if a == 0 else [-v / a]
        inside = [x for x in roots if s0 <= x <= s1]
        values = [r + t * (v + t * (a / 2 + t * j / 6)) for t in [s0, s1] + inside]
        return min(values), max(values), roots


# Coefficients of magnitude below 1e-100 are 0: at underflow the outward rounding is absolute
# (v^2 = 0 rounds up to the smallest subnormal, which the vertex term v^2 / 2a divides by a).
_COEF = st.floats(-5, 5).map(lambda c: 0.0 if abs(c) < 1e-100 else c)


@settings(max_examples=60, deadline=None)
@given(st.lists(_COEF, min_size=4, max_size=4), st.floats(0.0, 0.05), st.floats(1e-4, 0.05),
       st.floats(0.0, 5.0), st.integers(0, 2**31 - 1))
def test_rho_range_encloses_every_motion_of_the_piece(coef, s0, width, jerk_spread, seed):
    """rho_range holds the exact range of every constant jerk in [j_lo, j_hi] (a jerk varying in
    time stays inside too: module doc), and for j_lo == j_hi it is the exact cubic's range
    up to what its construction allows: a few ulps of rounding, and the cubic's variation
    within delta = 1e-9 (s1 - s0) + 16 eps (|t1| + |t2| + s1) of a stationary point t1, t2 (where
    it encloses the value; a double stationary point, unproved by a sign change, is exempt)."""
    r, v, a, j = coef
    s1 = s0 + width
    eps = np.finfo(float).eps
    for jl, jh in ((j, j), (j - jerk_spread, j + jerk_spread)):
        lo, hi = rho_range(*(np.full((1, 3), c) for c in (r, v, a, jl, jh)), np.array([s0]), np.array([s1]))
        lo, hi = float(lo[0, 0]), float(hi[0, 0])
        jerks = np.concatenate([[jl, jh], np.random.default_rng(seed).uniform(jl, jh, 8)])
        for J in jerks:
            emin, emax, _ = _exact_range(r, v, a, J, s0, s1)
            assert lo <= emin and emax <= hi, (J, lo, emin, emax, hi)
        if jl == jh:
            emin, emax, roots = _exact_range(r, v, a, j, s0, s1)
            delta = 1e-9 * (s1 - s0) + 16 * eps * (sum(abs(float(x)) for x in roots) + s1)
            if len(roots) == 2 and abs(float(roots[1] - roots[0])) <= 4 * delta:
                continue  # a double stationary point: only the enclosure is promised
            size = abs(r) + abs(v) * s1 + abs(a) * s1**2 / 2 + abs(j) * s1**3 / 6
            slope = abs(v) + abs(a) * s1 + abs(j) * s1**2 / 2  # bounds |rho'| on [0, s1]
            tol = 16 * np.spacing(size) + 2 * min(delta, s1 - s0) * slope
            assert float(emin - lo) <= tol and float(hi - emax) <= tol, (lo - emin, hi - emax, tol)


def test_certify_segment_validates_its_inputs():
    m = cm.crossing(ROBOT, 2)
    args = dict(t=m.t, rho=m.rho, v=m.v, a=m.a, j_lo=m.j, j_hi=m.j, x_knots=m.X)
    sf = m.sign_f(ROBOT)

    def call(**change):
        kw = {**args, **change}
        return certify_segment(ROBOT, 2, m.sigma, sign_f=change.pop("sign_f", sf), t=kw["t"], rho=kw["rho"],
                               v=kw["v"], a=kw["a"], j_lo=kw["j_lo"], j_hi=kw["j_hi"], x_knots=kw["x_knots"],
                               eps_a=1e-3, eps_b=1e-3)

    with pytest.raises(ValueError, match="rho: expected shape"):
        call(rho=m.rho[:-1])
    with pytest.raises(ValueError, match="v: contains NaN"):
        call(v=np.where(np.eye(len(m.v), 3, dtype=bool), np.nan, m.v))
    with pytest.raises(ValueError, match="t: must be finite and strictly increasing"):
        call(t=m.t[::-1])
    with pytest.raises(ValueError, match="j_lo: must be <= j_hi"):
        call(j_lo=m.j + 1.0)
    with pytest.raises(ValueError, match="sign_f: must be 2 entries"):
        certify_segment(ROBOT, 2, m.sigma, sign_f=[1.0], t=m.t, rho=m.rho, v=m.v, a=m.a, j_lo=m.j, j_hi=m.j,
                        x_knots=m.X, eps_a=1e-3, eps_b=1e-3)
    with pytest.raises(ValueError, match="eps_a"):
        certify_segment(ROBOT, 2, m.sigma, sign_f=sf, t=m.t, rho=m.rho, v=m.v, a=m.a, j_lo=m.j, j_hi=m.j,
                        x_knots=m.X, eps_a=-1.0, eps_b=1e-3)
    with pytest.raises(ValueError, match="j_max"):
        certify_samples(ROBOT, 2, m.sigma, sign_f=sf, t=m.t, rho=m.rho, v=m.v, a=m.a, j_max=[1.0, -1.0, 1.0],
                        poses=m.X, eps_a=0, eps_b=0)


# -- pose bounds ----------------------------------------------------------------------------------
def _pose_range(mode):
    """A planned segment and the range of each pose coordinate over 4001 dense samples."""
    sol = SegmentProblem(ROBOT, mode, knots=20).solve(start=ENDS[mode][0], goal=ENDS[mode][1], limits=LIMITS)
    tt = np.linspace(0.0, sol.T, 4001)
    rho = jerk_profile.evaluate(sol.t, sol.rho, sol.v, sol.a, sol.j, tt)[0]
    guess = np.stack([np.interp(tt, sol.t, sol.X[:, k]) for k in range(3)], axis=1)
    x = newton(ROBOT, mode, guess, rho, 12)
    return sol, x.min(axis=0), x.max(axis=0)


@modes
def test_certify_proves_pose_bounds_that_hold_with_room(mode):
    sol, lo, hi = _pose_range(mode)
    sign_f = np.sign(ROBOT.det_a_factors(mode, sol.X[0], sol.rho[0]))
    pad = 1e-3 + 0.01 * (hi - lo)
    bounds = {q: (lo[q] - pad[q], hi[q] + pad[q]) for q in range(3)}
    cert = certify_result(ROBOT, sol, sigma=(1, 1, 1), sign_f=sign_f, eps_a=1e-6, eps_b=1e-6,
                          pose_bounds=bounds)
    assert cert.certified, cert.reason


@refusal
@modes
def test_certify_refuses_a_pose_bound_the_motion_crosses_between_knots(mode):
    sol, lo, hi = _pose_range(mode)
    sign_f = np.sign(ROBOT.det_a_factors(mode, sol.X[0], sol.rho[0]))
    q = int(np.argmax(hi - lo))
    inner = np.abs(sol.X[1:-1, q] - hi[q]).min()  # the knots stay clear of the bound below
    bound = hi[q] - 0.25 * min(inner, 0.1 * (hi[q] - lo[q]))
    assert sol.X[:, q].max() < bound or np.isclose(sol.X[:, q].max(), hi[q])
    cert = certify_result(ROBOT, sol, sigma=(1, 1, 1), sign_f=sign_f, eps_a=1e-6, eps_b=1e-6,
                          pose_bounds={q: (lo[q] - 1.0, bound)})
    assert not cert.certified and "pose bounds" in cert.reason
