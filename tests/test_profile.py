"""The Ruckig stage (planner.actuator_profile): every sample of the profile, checked independently.

The checks here use the kinematics API and the samples (and Ruckig itself, to cross-check
the numpy evaluation of its phases); the plans are cached per module.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from ruckig import InputParameter, Result, Ruckig, RuckigError, Synchronization
from ruckig import Trajectory as RuckigTrajectory

from kinematics import Robot, manifold, wrap
from planner import Limits, Margins, PlannerOptions, PlanningError, PlanRequest, ProfileError, Waypoint, plan
from planner.actuator_profile import JERK_FLOOR, JERK_SLACK, DEFAULT_DT, profile, profile_once, ruckig_segment, sample_and_verify
from planner.timing import lower_bound

RTOL = 1e-9
LIMITS = Limits(1, 5, 50)


def _stroke_at_the_ends(mode, a, b):
    """(min, max) of rho at two poses (+-1e-12): the stroke is reached at the stops."""
    rho = Robot().ik(mode, np.array([a, b], float), (1, 1, 1))
    return float(rho.min()) - 1e-12, float(rho.max()) + 1e-12


STROKE_A, STROKE_B = [0.0, 0.1, 0.1], [0.2, 0.2, -0.2]

REQUESTS = {
    "mode1": PlanRequest(Waypoint(1, [0.1, 0, 0.2]), Waypoint(1, [-0.2, 0.3, -0.1]), LIMITS),
    "mode2": PlanRequest(Waypoint(2, [0.1, 0, 0.2]), Waypoint(2, [-0.1, 0.3, -0.3]), LIMITS),
    "mode3": PlanRequest(Waypoint(3, [0.1, 0, 0.2]), Waypoint(3, [-0.1, 0.3, -0.3]), LIMITS),
    "mode4": PlanRequest(Waypoint(4, [0.1, 0.2, 0.2]), Waypoint(4, [0.3, -0.1, -0.1]), LIMITS),
    "cross2to4": PlanRequest(Waypoint(2, [0.1, 0, 0.2]), Waypoint(4, [0.3, 0.2, -0.1]), LIMITS),
    # Low jerk limit: the jerk limit binds, velocity and acceleration stay well inside theirs.
    "jerk_bound": PlanRequest(Waypoint(1, [0.1, 0, 0.2]), Waypoint(1, [-0.2, 0.3, -0.1]), Limits(1, 5, 5)),
    # The straight line dips below 1.1 x this det A margin: the path bends to keep it.
    # Per-actuator limits; the stroke is reached at the start and at the goal.
    "stroke_bound": PlanRequest(Waypoint(4, STROKE_A), Waypoint(4, STROKE_B),
                                Limits([1, 1, 0.8], [5, 5, 4], 50, _stroke_at_the_ends(4, STROKE_A, STROKE_B))),
    "margin_bound": PlanRequest(Waypoint(1, [0.297, -0.131, 0.241]), Waypoint(1, [-0.29, -0.167, 0.243]),
                                LIMITS, margins=Margins(det_a={1: 1.68})),
}
# The Ruckig stage proper: the optimiser's knots handed to Ruckig one interval at a time.
# "+shortcut" names plan with the defaults, where a segment may be replaced by the
# time-optimal rest-to-rest motion (planner.shortcut), which Ruckig reproduces end to end.
KNOT_CHAIN = PlannerOptions(shortcut=False)
SHORTCUT_NAMES = ["mode1+shortcut", "cross2to4+shortcut"]
NAMES = list(REQUESTS) + SHORTCUT_NAMES


@pytest.fixture(scope="module")
def robot():
    return Robot()


@pytest.fixture(scope="module")
def plans(robot):
    return {}


@pytest.fixture(scope="module")
def profiles():
    return {}


def get(robot, plans, profiles, name):
    if name not in plans:
        base, _, variant = name.partition("+")
        p = plan(robot, REQUESTS[base], PlannerOptions() if variant else KNOT_CHAIN)
        profiles[name] = profile(p, DEFAULT_DT)
        plans[name] = profiles[name].plan  # the plan profiled (a re-plan if it was refined)
    return plans[name], profiles[name]


# --------------------------------------------------------------------------------------------
# Independent checks of the samples


def check_samples(robot: Robot, request, traj) -> None:
    lim = request.limits
    sigma = np.asarray(request.working_mode)
    assert np.all(np.diff(traj.t) > 0)
    for name, arr, bound in (("velocity", traj.v, lim.max_velocity),
                             ("acceleration", traj.a, lim.max_acceleration),
                             ("jerk", traj.j, lim.max_jerk)):
        ratio = (np.abs(arr) / bound).max()
        assert ratio <= 1 + RTOL, f"{name}: {ratio:.12f}"
    if lim.stroke is not None:
        lo, hi = lim.stroke
        assert traj.rho.min() >= lo - RTOL * max(1, abs(lo)) and traj.rho.max() <= hi + RTOL * max(1, abs(hi))
    for mode in np.unique(traj.mode):
        sel = traj.mode == mode
        m = int(mode)
        pose, rho = robot.from_full(m, traj.pose[sel]), traj.rho[sel]
        assert np.abs(robot.constraints(m, pose, rho)).max() <= 1e-9
        det_a, det_b = robot.det_a(m, pose, rho), robot.det_b(m, pose, rho)
        np.testing.assert_allclose(traj.det_a[sel], det_a, rtol=0, atol=1e-12)
        np.testing.assert_allclose(traj.det_b[sel], det_b, rtol=0, atol=1e-12)
        assert np.abs(det_a).min() >= request.margins.det_a[m] * (1 - RTOL)
        assert np.abs(det_b).min() >= request.margins.det_b[m] * (1 - RTOL)
        assert np.all(robot.working_mode(m, pose, rho) == sigma)
    for s in np.unique(traj.segment):
        sel = traj.segment == s
        m = int(traj.mode[sel][0])
        assert np.all(traj.mode[sel] == m)
        signs = robot.aspect_signs(m, robot.from_full(m, traj.pose[sel]), traj.rho[sel])
        assert np.all(signs == signs[0]), f"segment {s} leaves its aspect"
    for wp, k in ((request.start, 0), (request.goal, -1)):
        d = robot.from_full(wp.mode, traj.pose[k]) - wp.pose
        ai = robot.model(wp.mode).spec.angle_index
        if ai is not None:
            d[ai] = wrap(d[ai])
        assert np.abs(d).max() <= 1e-8
        assert np.abs(traj.v[k]).max() <= 1e-12 and np.abs(traj.a[k]).max() <= 1e-12


@pytest.mark.parametrize("name", NAMES)
def test_every_sample_keeps_limits_and_margins(robot, plans, profiles, name):
    p, prof = get(robot, plans, profiles, name)
    traj = p.trajectory(DEFAULT_DT)  # the library's / CLI's entry point
    np.testing.assert_array_equal(traj.rho, prof.trajectory.rho)
    check_samples(robot, p.request, traj)
    # One sample per period over the plan's duration: Ruckig took exactly each knot interval.
    assert traj.t[-1] == pytest.approx(p.duration, rel=1e-9, abs=0)
    assert np.allclose(np.diff(traj.t)[:-1], DEFAULT_DT, rtol=0, atol=1e-12)
    assert prof.refinements == 0 and not prof.failures


@pytest.mark.parametrize("name", NAMES)
def test_derivatives_agree_with_finite_differences(robot, plans, profiles, name):
    p, prof = get(robot, plans, profiles, name)
    tr, dt = prof.trajectory, DEFAULT_DT
    J = p.request.limits.max_jerk
    rho = tr.rho[:-1]  # the last sample closes the motion off the grid
    fd_v = (rho[2:] - rho[:-2]) / (2 * dt)
    fd_a = (rho[2:] - 2 * rho[1:-1] + rho[:-2]) / dt**2
    # |jerk| <= J bounds the remainders: J dt^2 / 6 for rho', J dt / 3 for rho''.
    err_v = np.abs(fd_v - tr.v[1:-2])
    err_a = np.abs(fd_a - tr.a[1:-2])
    assert np.all(err_v <= J * dt**2 / 6 * (1 + 1e-6) + 1e-12), err_v.max()
    assert np.all(err_a <= J * dt / 3 * (1 + 1e-6) + 1e-9), err_a.max()
    # The bounds are tight: the first difference is off by about J dt^2 / 6 where the jerk
    # is at its limit, so a rho' wrong by more than ~1e-5 of vmax fails.
    assert err_v.max() >= 0.1 * (J * dt**2 / 6).min()


@pytest.mark.parametrize("name", ["mode2", "cross2to4"])
def test_phases_match_ruckig_and_are_continuous_at_knots(robot, plans, profiles, name):
    """The numpy evaluation of the phases is Ruckig's own at_time; rho, rho', rho'' are
    continuous at every knot and start and end at rest."""
    p, prof = get(robot, plans, profiles, name)
    lim = p.request.limits
    otg = Ruckig(3)
    rng = np.random.default_rng(0)
    for seg, ph in zip(p.segments, prof.segments):
        assert np.allclose(ph.t_knots, seg.t, rtol=1e-9, atol=1e-12)
        for k in range(seg.N):
            r0, v0, a0, _ = ph.evaluate(ph.t_knots[k:k + 1])
            inp = InputParameter(3)
            inp.current_position, inp.current_velocity, inp.current_acceleration = r0[0], v0[0], a0[0]
            last = k + 1 == seg.N
            inp.target_position = seg.rho[k + 1]
            inp.target_velocity = np.zeros(3) if last else seg.v[k + 1]
            inp.target_acceleration = np.zeros(3) if last else seg.a[k + 1]
            inp.max_velocity, inp.max_acceleration = lim.max_velocity, lim.max_acceleration
            inp.minimum_duration = seg.t[k + 1] - seg.t[k]
            inp.synchronization = Synchronization.Time
            rt = RuckigTrajectory(3)
            # As the stage does: the jerk capped near the optimiser's, else the actuators' limit.
            cap = np.minimum(np.abs(seg.j[k]) * (1 + JERK_SLACK) + JERK_FLOOR * lim.max_jerk, lim.max_jerk)
            for inp.max_jerk in (cap, lim.max_jerk):
                try:
                    if (otg.calculate(inp, rt) == Result.Working
                            and rt.duration <= inp.minimum_duration * (1 + 1e-9) + 1e-15):
                        break
                except RuckigError:
                    continue
            assert rt.duration == pytest.approx(inp.minimum_duration, rel=1e-9, abs=1e-15)
            taus = np.sort(rng.uniform(0, rt.duration, 5))
            ours = ph.evaluate(ph.t_knots[k] + taus)
            for q, tau in enumerate(taus):
                pos, vel, acc = rt.at_time(tau)
                np.testing.assert_allclose(ours[0][q], pos, rtol=0, atol=1e-12)
                np.testing.assert_allclose(ours[1][q], vel, rtol=0, atol=1e-10)
                np.testing.assert_allclose(ours[2][q], acc, rtol=0, atol=1e-8)
        d = 1e-9
        tk = ph.t_knots[1:-1]
        left, right = ph.evaluate(tk - d), ph.evaluate(tk + d)
        assert np.all(np.abs(right[0] - left[0]) <= lim.max_velocity * 2 * d + 1e-12)
        assert np.all(np.abs(right[1] - left[1]) <= lim.max_acceleration * 2 * d + 1e-12)
        assert np.all(np.abs(right[2] - left[2]) <= lim.max_jerk * 2 * d + 1e-12)
        # Ruckig passes through the optimiser's knots (to the NLP's constraint tolerance,
        # 1e-10 per interval, and Ruckig's own precision).
        kr, kv, ka, _ = ph.evaluate(ph.t_knots)
        assert np.abs(kr - seg.rho).max() <= 2e-9
        assert np.abs(kv[1:-1] - seg.v[1:-1]).max() <= 1e-9
        r_end, v_end, a_end = ph.end_state()
        assert np.abs(v_end).max() <= 1e-12 and np.abs(a_end).max() <= 1e-12


def test_mode_switch_at_rest_with_dwell(robot, plans, profiles):
    p, prof = get(robot, plans, profiles, "cross2to4")
    tr = prof.trajectory
    assert list(np.unique(tr.mode)) == [2, 4] and len(p.segments) == 2
    end0 = p.segment_starts()[1] - p.request.transitions.dwell
    dwell = (tr.t >= end0 + 1e-9) & (tr.segment == 0)
    assert dwell.sum() >= int(0.5 / DEFAULT_DT) - 2
    assert np.all(tr.v[dwell] == 0) and np.all(tr.a[dwell] == 0) and np.all(tr.j[dwell] == 0)
    assert np.ptp(tr.rho[dwell], axis=0).max() == 0
    k = int(np.nonzero(np.diff(tr.mode))[0][0])
    assert manifold(2, 4).contains(tr.pose[k], 1e-8) and manifold(2, 4).contains(tr.pose[k + 1], 1e-8)
    assert np.abs(tr.pose[k + 1] - tr.pose[k]).max() <= 1e-6  # one period after rest
    assert np.abs(tr.rho[k + 1] - tr.rho[k]).max() <= 1e-6
    dt = tr.t[k + 1] - tr.t[k]
    assert np.all(np.abs(tr.v[k + 1]) <= p.request.limits.max_jerk * dt**2 / 2 * (1 + 1e-6))


@pytest.mark.parametrize("name", NAMES)
def test_deviation_from_the_optimiser(robot, plans, profiles, name):
    """Ruckig's profile is not the optimiser's cubic, but close; the reported maximum is the
    maximum over the samples."""
    p, prof = get(robot, plans, profiles, name)
    ref = p.sample(DEFAULT_DT)
    assert len(ref) == len(prof.trajectory)
    dev = np.abs(prof.trajectory.rho - ref.rho).max()
    assert 0 < dev <= 1e-4
    assert prof.max_deviation == pytest.approx(dev, rel=1e-6, abs=1e-12)
    pose_dev = np.abs(prof.trajectory.pose - ref.pose)
    pose_dev[:, 3] = wrap(pose_dev[:, 3])
    assert prof.max_pose_deviation == pytest.approx(np.abs(pose_dev).max(), rel=1e-6, abs=1e-12)


def test_jerk_limit_binds(robot, plans, profiles):
    p, prof = get(robot, plans, profiles, "jerk_bound")
    tr, lim = prof.trajectory, p.request.limits
    rv = (np.abs(tr.v) / lim.max_velocity).max()
    ra = (np.abs(tr.a) / lim.max_acceleration).max()
    rj = (np.abs(tr.j) / lim.max_jerk).max()
    assert rj == pytest.approx(1.0, abs=1e-9)
    assert rv < 0.7 and ra < 0.5, (rv, ra)
    assert prof.max_ratio["jerk"] == pytest.approx(1.0, abs=1e-9)
    # The same profile against a 1 % lower jerk limit fails the check.
    tighter = Limits(lim.max_velocity, lim.max_acceleration, lim.max_jerk * 0.99)
    _, reports = sample_and_verify(p, prof.segments, DEFAULT_DT, tighter)
    assert any("jerk limit exceeded" in f for r in reports for f in r.failures)


def test_det_a_margin_binds(robot, plans, profiles):
    p, prof = get(robot, plans, profiles, "margin_bound")
    eps = p.request.margins.det_a[1]
    low = np.abs(prof.trajectory.det_a).min()
    ends = np.abs(prof.trajectory.det_a[[0, -1]]).min()
    # The path bends to keep the optimiser's inflated margin (1.1 eps) inside the motion.
    assert eps <= low <= 1.1 * eps * (1 + 1e-3) and low < 0.999 * ends


def test_stroke_reached_not_crossed(robot, plans, profiles):
    p, prof = get(robot, plans, profiles, "stroke_bound")
    lo, hi = p.request.limits.stroke
    rho = prof.trajectory.rho
    assert lo <= rho.min() <= lo + 1e-11 and hi - 1e-11 <= rho.max() <= hi
    assert not np.allclose(p.request.limits.max_velocity, p.request.limits.max_velocity[0])


def test_verifier_catches_violations(robot, plans, profiles):
    p, prof = get(robot, plans, profiles, "mode1")
    lim = p.request.limits
    ratio = prof.max_ratio
    for scaled, word in ((Limits(lim.max_velocity * ratio["velocity"] * 0.999, lim.max_acceleration, lim.max_jerk), "velocity"),
                         (Limits(lim.max_velocity, lim.max_acceleration * ratio["acceleration"] * 0.999, lim.max_jerk), "acceleration")):
        _, reports = sample_and_verify(p, prof.segments, DEFAULT_DT, scaled)
        assert any(f"{word} limit exceeded" in f for r in reports for f in r.failures)
    rho = prof.trajectory.rho
    stroke = Limits(lim.max_velocity, lim.max_acceleration, lim.max_jerk, (rho.min() + 1e-4, 10.0))
    _, reports = sample_and_verify(p, prof.segments, DEFAULT_DT, stroke)
    assert any("stroke" in f for r in reports for f in r.failures)
    low_a, low_b = np.abs(prof.trajectory.det_a).min(), np.abs(prof.trajectory.det_b).min()
    for margins, word in ((Margins(det_a={1: low_a * 1.001}), "det A margin"),
                          (Margins(det_b={1: low_b * 1.001}), "det B margin")):
        q = dataclasses.replace(p, request=dataclasses.replace(p.request, margins=margins))
        _, reports = sample_and_verify(q, prof.segments, DEFAULT_DT)
        assert any(word in f for r in reports for f in r.failures)
        with pytest.raises(ProfileError, match=word):
            profile_once(q)
    _, reports = sample_and_verify(p, prof.segments, DEFAULT_DT)
    assert all(r.ok for r in reports)


# --------------------------------------------------------------------------------------------
# Failures


def _with_limits(p, limits):
    return dataclasses.replace(p, request=dataclasses.replace(p.request, limits=limits))


def test_limits_ruckig_cannot_meet(robot, plans, profiles):
    """A plan timed for other limits: Ruckig rejects a knot (velocity beyond the limit) or
    cannot reach it in its interval (jerk); without refinement this is a ProfileError that
    names the segment and knot."""
    p, _ = get(robot, plans, profiles, "mode1")
    slow = _with_limits(p, Limits(1, 4.8, 50))  # the plan has knots at 0.97 x 5
    with pytest.raises(ProfileError, match=r"segment 0 \(mode 1\), knot \d+ -> \d+: Ruckig rejected "
                                           r"the input: .*target acceleration") as e:
        profile(slow, refinements=0)
    assert isinstance(e.value, PlanningError)
    soft = _with_limits(p, Limits(1, 5, 40))
    with pytest.raises(ProfileError, match=r"segment 0 \(mode 1\), knot \d+ -> \d+: Ruckig needs .* > the knot interval"):
        profile(soft, refinements=0)


def test_refinement_replans_within_the_limits(robot, plans, profiles):
    p, _ = get(robot, plans, profiles, "mode1")
    soft = _with_limits(p, Limits(1, 5, 40))
    prof = profile(soft, refinements=1)
    assert prof.refinements == 1 and len(prof.failures) == 1 and "knot interval" in prof.failures[0]
    assert prof.plan is not soft and prof.plan.segments[0].N == 2 * p.segments[0].N
    check_samples(robot, soft.request, prof.trajectory)
    assert prof.max_ratio["jerk"] <= 1 + RTOL


def test_ruckig_input_errors_name_segment_and_knot(robot, plans, profiles):
    p, _ = get(robot, plans, profiles, "mode2")
    seg = p.segments[0]
    rho = seg.rho.copy()
    rho[7, 1] = np.nan
    bad = dataclasses.replace(seg, rho=rho)
    with pytest.raises(ProfileError, match=r"segment 3 \(mode 2\), knot 6 -> 7: Ruckig rejected"):
        ruckig_segment(bad, p.request.limits, 3)


def test_dt_must_be_positive(robot, plans, profiles):
    p, _ = get(robot, plans, profiles, "mode1")
    with pytest.raises(ValueError, match="dt"):
        profile(p, 0.0)


@pytest.mark.parametrize("name", SHORTCUT_NAMES)
def test_time_optimal_segments_are_reproduced_end_to_end(robot, plans, profiles, name):
    """A shortcut segment is Ruckig's own rest-to-rest motion at the lower bound: its profile
    ends at the segment's duration and switches jerk only a few times."""
    p, prof = get(robot, plans, profiles, name)
    assert p.stats["shortcuts"], "the plan should take at least one shortcut"
    for s in p.stats["shortcuts"]:
        seg, ph = p.segments[s], prof.segments[s]
        assert seg.time_optimal
        bound = lower_bound(seg.rho[0], seg.rho[-1], p.request.limits)
        assert seg.T == pytest.approx(bound, rel=1e-9)
        assert ph.T == pytest.approx(seg.T, rel=1e-9)
        tl = np.linspace(0.0, seg.T, 400)
        jerk = ph.evaluate(tl)[3]
        assert (np.diff(np.sign(np.round(jerk, 9)), axis=0) != 0).sum() <= 3 * 8
