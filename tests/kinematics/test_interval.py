"""Interval arithmetic (kinematics.interval) and Krawczyk's test (kinematics.krawczyk).

Enclosures are checked against the point evaluation on random boxes of every mode, against
exact rational arithmetic (fractions) and high-precision sin/cos (mpmath) at points, and
against the exact range of sin/cos on intervals holding their extrema. Krawczyk's test must
prove a box around an IK solution and refuse boxes with two DK solutions or a singular pose.
"""

from __future__ import annotations

import math
from fractions import Fraction

import casadi as ca
import mpmath
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import certify_motions
from kinematics import Robot, enclose_pose, interval_function
from kinematics import interval as iv
from kinematics.krawczyk import inv3

ROBOT = Robot()
MODES = (1, 2, 3, 4)
NAMES = ("F", "jacobians", "det_a", "det_b", "det_a_factors", "det_b_factors")
POSES = {1: [0.1, 0.05, 0.3], 2: [0.1, 0.05, 0.2], 3: [0.1, 0.05, 0.2], 4: [0.05, 0.3, 0.2]}
SETTINGS = settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _sensitivity(robot: Robot, mode: int, pose, rho) -> np.ndarray:
    A, B = robot.jacobians(mode, pose, rho)
    return np.abs(inv3(A) @ B).sum(axis=-1)


# -- the evaluator on the mode models ------------------------------------------------------------
@pytest.mark.parametrize("mode", MODES)
@SETTINGS
@given(seed=st.integers(0, 2**31 - 1), log_width=st.floats(-6.0, -1.0))
def test_interval_evaluation_encloses_point_evaluation_on_random_boxes(mode, seed, log_width):
    rng = np.random.default_rng(seed)
    pose = np.asarray(POSES[mode]) + rng.uniform(-0.05, 0.05, 3)
    rho = ROBOT.ik(mode, pose, (1, 1, 1))
    assert np.isfinite(rho).all()
    w = 10.0**log_width
    Xl, Xh = pose - w * rng.random(3), pose + w * rng.random(3)
    Rl, Rh = rho - w * rng.random(3), rho + w * rng.random(3)
    # corners and random interior points
    u = np.concatenate([rng.random((300, 6)), rng.integers(0, 2, (64, 6)).astype(float)])
    # clipped: Xl + 1 * (Xh - Xl) can round to just above Xh
    P = np.clip(Xl + u[:, :3] * (Xh - Xl), Xl, Xh)
    R = np.clip(Rl + u[:, 3:] * (Rh - Rl), Rl, Rh)
    for name in NAMES:
        bounds = ROBOT.interval(mode, name)(Xl, Xh, Rl, Rh)
        values = ROBOT.model(mode).numpy[name](P, R)
        for (lo, hi), val in zip(bounds, values):
            if name == "det_a_factors":
                val = val.reshape(len(P), -1)
            assert np.all(lo <= val) and np.all(val <= hi), (mode, name)


@pytest.mark.parametrize("mode", MODES)
def test_interval_width_shrinks_linearly_to_zero_with_the_box(mode):
    pose = np.asarray(POSES[mode])
    rho = ROBOT.ik(mode, pose, (1, 1, 1))
    widths = []
    for w in (1e-2, 1e-4, 1e-6, 0.0):
        lo, hi = ROBOT.interval(mode, "det_a")(pose - w, pose + w, rho - w, rho + w)[0]
        widths.append(float(hi - lo))
    assert widths[1] < 0.03 * widths[0] and widths[2] < 0.03 * widths[1]
    # a point box: only the outward rounding is left
    assert 0.0 < widths[3] < 1e-13


@pytest.mark.parametrize("mode", MODES)
def test_robot_interval_shapes_follow_the_point_functions(mode):
    pose = np.broadcast_to(np.asarray(POSES[mode]), (2, 5, 3))
    rho = ROBOT.ik(mode, pose, (1, 1, 1))
    (Al, Ah), (Bl, Bh) = ROBOT.interval(mode, "jacobians")(pose, pose, rho, rho)
    assert Al.shape == Bh.shape == (2, 5, 3, 3)
    A, B = ROBOT.jacobians(mode, pose, rho)
    assert np.all((Al <= A) & (A <= Ah)) and np.all((Bl <= B) & (B <= Bh))
    fl, fh = ROBOT.interval_at(mode, "det_a_factors", pose, rho)[0]
    assert fl.shape == ROBOT.det_a_factors(mode, pose, rho).shape
    dl, dh = ROBOT.interval_at(mode, "det_a", pose, rho)[0]
    assert dl.shape == (2, 5)


def test_robot_interval_rejects_bad_boxes():
    f = ROBOT.interval(2, "F")
    with pytest.raises(ValueError, match="lo > hi"):
        f([0.1, 0, 0], [0.0, 0, 0], [0.9, 0.9, 0.9], [1, 1, 1])
    with pytest.raises(ValueError, match="X_lo"):
        f([0.1, 0], [0.2, 0], [0.9, 0.9, 0.9], [1, 1, 1])
    with pytest.raises(ValueError, match="rho_hi"):
        f([0, 0, 0], [0, 0, 0], [0.9, 0.9, 0.9], [1, 1, np.nan])
    with pytest.raises(KeyError, match="no function"):
        ROBOT.interval(2, "nope")


# -- outward rounding against exact arithmetic --------------------------------------------------
_x, _y = ca.SX.sym("x"), ca.SX.sym("y")
_EXPR = ca.Function("expr", [ca.vertcat(_x, _y)],
                    [ca.vertcat(_x + _y, _x - _y, _x * _y, _x / _y, (_x + 0.1) * (_y - 0.3) - 2 * _x * _x,
                                -_x * _y + 1.7)])
_EXPR_IV = interval_function(_EXPR)


def _exact(x: Fraction, y: Fraction) -> list[Fraction]:
    c1, c3, c17 = Fraction(0.1), Fraction(0.3), Fraction(1.7)  # the doubles CasADi holds
    return [x + y, x - y, x * y, x / y, (x + c1) * (y - c3) - 2 * x * x, -x * y + c17]


finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False).filter(lambda v: abs(v) > 1e-3)


@settings(max_examples=200, deadline=None)
@given(x=finite, y=finite)
def test_outward_rounding_encloses_the_exact_rational_value(x, y):
    lo, hi = _EXPR_IV([x, y], [x, y])[0]
    for k, exact in enumerate(_exact(Fraction(x), Fraction(y))):
        assert Fraction(float(lo[k])) <= exact <= Fraction(float(hi[k])), k
        # tight: a few ulps of the operands' scale (cancellation keeps their rounding)
        assert hi[k] - lo[k] <= 1e-14 * (1.0 + abs(x) + abs(y) + abs(x / y)) ** 2


def test_rounding_is_outward_where_round_to_nearest_is_wrong():
    # 0.1 + 0.2 rounds up to 0.30000000000000004 > the exact sum of the doubles
    lo, hi = _EXPR_IV([0.1, 0.2], [0.1, 0.2])[0]
    exact = Fraction(0.1) + Fraction(0.2)
    assert Fraction(float(lo[0])) < exact < Fraction(float(hi[0]))
    assert lo[0] < 0.1 + 0.2


@settings(max_examples=200, deadline=None)
@given(x=st.floats(-50.0, 50.0, allow_nan=False))
def test_sin_cos_of_a_point_enclose_the_high_precision_value(x):
    mpmath.mp.prec = 200
    for f, ref in ((iv.sin, mpmath.sin), (iv.cos, mpmath.cos)):
        lo, hi = f(np.float64(x), np.float64(x))
        exact = ref(mpmath.mpf(x))
        assert mpmath.mpf(float(lo)) <= exact <= mpmath.mpf(float(hi))


@pytest.mark.parametrize("lo, hi, sin_range, cos_range", [
    (1.0, 2.0, (math.sin(1.0), 1.0), (math.cos(2.0), math.cos(1.0))),          # pi/2 inside
    (3.0, 3.3, (math.sin(3.3), math.sin(3.0)), (-1.0, max(math.cos(3.0), math.cos(3.3)))),  # pi
    (4.0, 5.0, (-1.0, math.sin(4.0)), (math.cos(4.0), math.cos(5.0))),          # 3pi/2
    (-0.5, 0.5, (math.sin(-0.5), math.sin(0.5)), (math.cos(0.5), 1.0)),          # 0
    (0.2, 0.3, (math.sin(0.2), math.sin(0.3)), (math.cos(0.3), math.cos(0.2))),  # monotone
    (1.0, 8.0, (-1.0, 1.0), (-1.0, 1.0)),                                         # > 2 pi
    (-1e6, 1e6, (-1.0, 1.0), (-1.0, 1.0)),
    (2 * math.pi + 1.0, 2 * math.pi + 2.0, (math.sin(1.0), 1.0), (math.cos(2.0), math.cos(1.0))),
])
def test_sin_cos_enclosures_are_exact_ranges_up_to_rounding(lo, hi, sin_range, cos_range):
    xs = np.linspace(lo, hi, 20001)
    for f, g, (rl, rh) in ((iv.sin, np.sin, sin_range), (iv.cos, np.cos, cos_range)):
        el, eh = f(np.float64(lo), np.float64(hi))
        assert el <= g(xs).min() and g(xs).max() <= eh
        assert el == pytest.approx(rl, abs=1e-9) and eh == pytest.approx(rh, abs=1e-9)
        assert -1.0 <= el <= eh <= 1.0


def test_square_rule_and_division_by_an_interval_with_zero():
    x = ca.SX.sym("x")
    f = interval_function(ca.Function("f", [x], [x * x, 1 / x, x * (x + 1)]))
    (sl, sh), (dl, dh), (ml, mh) = f(np.array([-1.0]), np.array([2.0]))
    assert sl == 0.0 and sh == pytest.approx(4.0)  # not [-2, 4]
    assert dl == -np.inf and dh == np.inf
    # natural extension (x in [-1, 2], x + 1 in [0, 3]): [-3, 6] encloses the range [-1/4, 6]
    assert ml == pytest.approx(-3.0) and mh == pytest.approx(6.0)


def test_unsupported_operation_is_named():
    x = ca.SX.sym("x")
    with pytest.raises(NotImplementedError, match="OP_EXP"):
        interval_function(ca.Function("g", [x], [ca.exp(x)]))


# -- Krawczyk --------------------------------------------------------------------------------------
@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("sigma", [(1, 1, 1), (1, -1, 1), (-1, 1, -1)])
def test_krawczyk_proves_a_box_around_an_ik_solution(mode, sigma):
    rng = np.random.default_rng(mode)
    poses = np.asarray(POSES[mode]) + rng.uniform(-0.05, 0.05, (20, 3))
    rho = ROBOT.ik(mode, poses, sigma)
    A = ROBOT.det_a(mode, poses, rho)
    keep = np.isfinite(rho).all(axis=1) & (np.abs(A) > 1e-2)
    poses, rho = poses[keep], rho[keep]
    assert len(poses) >= 5
    S = _sensitivity(ROBOT, mode, poses, rho)
    w = (1e-4 / S.max(axis=1))[:, None]  # the pose moves by up to 1e-4 over the box of rho
    radius = 2.0 * S * w + 1e-9
    guess = poses + 0.3 * radius * rng.uniform(-1, 1, poses.shape)  # off-centre
    proved, lo, hi = enclose_pose(ROBOT, mode, rho - w, rho + w, guess, radius)
    assert proved.all()
    assert np.all((lo <= poses) & (poses <= hi))
    assert np.all(hi - lo <= 2.0 * radius)
    # the solution for a rho at a corner of the box is enclosed too
    corner = rho + w * np.sign(rng.uniform(-1, 1, rho.shape))
    sols = ROBOT.dk(mode, corner)
    near = np.nanargmin(np.abs(sols - poses[:, None, :]).max(axis=-1), axis=1)
    x = sols[np.arange(len(sols)), near]
    assert np.all((lo <= x) & (x <= hi))


def _singular_pose(mode: int):
    """A pose on det A = 0 and its working mode (tests/support/certify_motions.py)."""
    return certify_motions.singular_pose(ROBOT, mode)


@pytest.mark.parametrize("mode", MODES)
def test_krawczyk_refuses_a_singular_pose_and_a_box_with_two_dk_solutions(mode):
    sigma, xs = _singular_pose(mode)
    rho = ROBOT.ik(mode, xs, sigma)
    assert abs(float(ROBOT.det_a(mode, xs, rho))) < 1e-9
    for r in (1e-6, 1e-3):
        proved, _, _ = enclose_pose(ROBOT, mode, rho[None], rho[None], xs[None], np.full((1, 3), r))
        assert not proved[0]
    # move rho off the fold to where two solutions are close to the singular pose
    found = False
    for step in (1e-5, -1e-5, 1e-4, -1e-4):
        for i in range(3):
            rr = rho.copy()
            rr[i] += step
            sols = ROBOT.dk(mode, rr)
            d = np.abs(sols - xs).max(axis=-1)
            close = sols[np.isfinite(d) & (d < 0.05)]
            if len(close) < 2 or np.abs(close[0] - close[1]).max() < 1e-6:
                continue
            found = True
            c = 0.5 * (close[0] + close[1])
            radius = np.abs(close[0] - close[1]) + 1e-6
            proved, lo, hi = enclose_pose(ROBOT, mode, rr[None], rr[None], c[None], radius[None])
            assert not proved[0]
            # the enclosure property still holds: both solutions stay in K n X
            assert np.all((lo[0] <= close[:2]) & (close[:2] <= hi[0]))
            # each solution alone is isolated and proved
            for x in close[:2]:
                rad = 0.01 * np.abs(close[0] - close[1]).max() * np.ones(3)
                assert enclose_pose(ROBOT, mode, rr[None], rr[None], x[None], rad[None])[0][0]
    assert found


def test_enclose_pose_validates_its_inputs():
    x = np.zeros((2, 3))
    with pytest.raises(ValueError, match="x_guess"):
        enclose_pose(ROBOT, 2, x, x, np.zeros((3, 3)), 1e-3)
    with pytest.raises(ValueError, match="radius"):
        enclose_pose(ROBOT, 2, x, x, x, 0.0)
