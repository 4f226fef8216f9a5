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
