"""planner.checks.reach: the reach box holds every jerk-limited motion from a state, the least
excursion is reached by every motion (and is shorter than Ruckig's brake), and the interval
exclusion never drops a box that holds a pose keeping the margins."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import Robot
from planner import Limits
from planner.checks import reach
from planner.model.problem import default_margins
from planner.profile import ruckig_stage

ROBOT = Robot()
LIMITS = Limits(1.0, 5.0, 50.0)
SIGMA = np.ones(3)


def _random_motions(rng, state, n: int, T: float = 0.4, steps: int = 400):
    """n random jerk-limited motions (jerk piecewise constant on random pieces, bang-bang
    mostly) from state, sampled exactly at `steps` + 1 times in [0, T]: (t, rho (n, m, 3)),
    only those within the velocity and acceleration limits (the rest are dropped)."""
    V, A, J = LIMITS.max_velocity, LIMITS.max_acceleration, LIMITS.max_jerk
    dt = T / steps
    out = []
    for _ in range(n):
        rho, v, a = (np.array(x, float) for x in state)
        rows, ok = [rho.copy()], True
        j = rng.choice([-1.0, 1.0], 3) * J
        for _k in range(steps):
            if rng.random() < 0.1:
                j = rng.choice([-1.0, 0.0, 1.0, rng.uniform(-1, 1)], 3) * J
            # heading past the velocity limit once a is brought to 0: bring it to 0
            j = np.where(np.abs(v + a * np.abs(a) / (2 * J)) > 0.97 * V, -np.sign(a) * J, j)
            j = np.where(a + j * dt > A, (A - a) / dt, np.where(a + j * dt < -A, (-A - a) / dt, j))
            rho = rho + v * dt + a * dt ** 2 / 2 + j * dt ** 3 / 6
            v = v + a * dt + j * dt ** 2 / 2
            a = a + j * dt
            if np.any(np.abs(v) > V) or np.any(np.abs(j) > J * (1 + 1e-12)):
                ok = False
                break
            rows.append(rho.copy())
        if ok:
            out.append(rows)
    return np.linspace(0.0, T, steps + 1), np.array(out)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_reach_box_and_the_least_excursion_hold_every_motion(seed):
    rng = np.random.default_rng(seed)
    state = (rng.uniform(-0.5, 0.5, 3), rng.uniform(-0.7, 0.7, 3), rng.uniform(-4.0, 4.0, 3))
    t, rho = _random_motions(rng, state, 60)
    assert len(rho) >= 20
    for k in range(0, len(t), 20):
        lo, hi = reach.reach_box(state, LIMITS, t[k])
        assert np.all(rho[:, k] >= lo - 1e-12) and np.all(rho[:, k] <= hi + 1e-12)
    up, t_up, down, t_down = reach.least_excursion(state, LIMITS)
    # every motion gets at least as far as the least excursion, by its time (up to the sampling:
    # near the extremum v is about 0, so a sample misses it by at most A dt^2 / 2 = 2.5e-6)
    tol = LIMITS.max_acceleration[0] * (t[1] - t[0]) ** 2 / 2
    k_up = np.searchsorted(t, t_up)
    for i in range(3):
        if t_up[i] > 0:
            assert rho[:, : k_up[i] + 2, i].max(axis=1).min() >= up[i] - tol
        if t_down[i] > 0:
            assert rho[:, : np.searchsorted(t, t_down[i]) + 2, i].min(axis=1).max() <= down[i] + tol
    # the box is tight: the hardest deceleration and acceleration themselves are motions
    lo, hi = reach.reach_box(state, LIMITS, 0.1)
    assert np.all(hi - lo < LIMITS.max_acceleration * 0.1 ** 2 + 1e-6)


def test_ruckig_s_brake_is_not_the_shortest_stop():
    # v0 = 0.9, a0 = 0, A = 5, J = 50: braking to v = a = 0 covers 0.126; decelerating as hard
    # as possible through v = 0 (and turning back) peaks at 0.1239
    state = (np.zeros(3), np.array([0.9, 0.0, 0.0]), np.zeros(3))
    up, t_up, down, _ = reach.least_excursion(state, LIMITS)
    assert up[0] == pytest.approx(0.09 - 0.025 / 3 + 0.65 * 0.13 - 2.5 * 0.13 ** 2, rel=1e-5)
    assert t_up[0] == pytest.approx(0.23, rel=1e-5) and up[1] == 0.0 and down[0] == 0.0
    ph = ruckig_stage.brake(2, *state, LIMITS)
    brake_end = ph.evaluate(np.array([ph.T]))[0][0]
    assert brake_end[0] == pytest.approx(0.126, abs=1e-4) and brake_end[0] > up[0] + 1e-3


def test_the_exclusion_keeps_a_box_with_a_pose_and_drops_one_out_of_reach():
    eps_a, eps_b = (d[2] for d in default_margins())
    pose = np.array([0.1, 0.0, 0.2])
    rho = ROBOT.ik(2, pose, SIGMA)
    sign_f = np.sign(ROBOT.det_a_factors(2, pose, rho))
    for w in (0.0, 1e-4, 1e-2):
        ex = reach.exclude(ROBOT, 2, SIGMA, sign_f, eps_a, eps_b, rho - w, rho + w, max_boxes=5000)
        assert not ex.proved
        found = reach.witness(ROBOT, 2, SIGMA, sign_f, eps_a, eps_b, rho - w, rho + w)
        assert found is not None and np.all(np.abs(found - rho) <= w)
    # the other aspect: a witness must keep the start's det A factor signs
    assert reach.witness(ROBOT, 2, SIGMA, -sign_f, eps_a, eps_b, rho, rho) is None
    # rho2 - rho3 = 3 l: no circle intersection of legs 2 and 3 (both of length l)
    far = rho + np.array([0.0, 3.0, 0.0])
    ex = reach.exclude(ROBOT, 2, SIGMA, sign_f, eps_a, eps_b, far - 1e-3, far + 1e-3)
    assert ex.proved and ex.dropped[0] > 0 and "no closure" in ex.reasons()
    assert reach.witness(ROBOT, 2, SIGMA, sign_f, eps_a, eps_b, far - 1e-3, far + 1e-3) is None
    # a stroke the box lies outside of is a proof on its own
    ex = reach.exclude(ROBOT, 2, SIGMA, sign_f, eps_a, eps_b, rho - 1e-3, rho + 1e-3,
                       stroke=(rho + 0.1, rho + 1.0))
    assert ex.proved and ex.reasons().startswith("stroke")


def test_the_reach_box_is_the_hardest_deceleration_exactly():
    # the lower side of the box is itself a motion: jerk -J until a = -A, then a = -A
    state = (np.zeros(3), np.array([0.5, -0.2, 0.0]), np.array([1.0, 0.0, -2.0]))
    V, A, J = LIMITS.max_velocity, LIMITS.max_acceleration, LIMITS.max_jerk
    rho, v, a = (np.array(x, float) for x in state)
    dt = 1e-4
    for k in range(1, 2001):  # to 0.2 s: v stays above -V
        j = np.maximum(-J, (-A - a) / dt)
        rho, v, a = rho + v * dt + a * dt ** 2 / 2 + j * dt ** 3 / 6, v + a * dt + j * dt ** 2 / 2, a + j * dt
        if k in (500, 2000):  # in the jerk phase of each actuator, and after it
            lo, _ = reach.reach_box(state, LIMITS, k * dt)
            np.testing.assert_allclose(lo, rho, atol=1e-7)  # the limits' slack: 1e-6 relative
    assert np.all(v > -V)
