"""The verifier (planner.checks.verification), as a specification: every failure it can report is
provoked here on a motion built for it, and the same builder's clean motion passes.

If the verifier accepted everything, every test marked `bites` would fail, and if the
certificate proved everything, every test marked `bites_certificate`: tests/house/test_meta.py runs
them that way (the swaps: tests/conftest.py).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from kinematics import Mode, Robot
from planner import Limits, Margins, PlanRequest, Waypoint, plan
from planner.model.segment import SegmentResult
from planner.search.guess import smooth_step
from planner.model.motion import Motion, Node
from planner.search.route import label
from planner.profile import ruckig_stage
from planner.checks.verification import Context, verify_motion, verify_segment, verify_trajectory

ROBOT = Robot()
SIGMA = (1, 1, 1)
LIMITS = Limits(1.0, 5.0, 50.0)
ROOM = Limits(20.0, 500.0, 1e5)  # for building test motions: never the binding limit
bites = pytest.mark.bites


def path_segment(mode: int, X_of_s, T: float = 1.0, N: int = 60) -> SegmentResult:
    """A rest-to-rest motion whose knots follow a pose path X(s(t)) (s a smooth step), the
    actuator motion between knots by Ruckig (exact piecewise-constant jerk)."""
    t = np.linspace(0.0, T, N + 1)
    X = X_of_s(smooth_step(t / T))
    rho = ROBOT.ik(mode, X, SIGMA)
    v = np.gradient(rho, t, axis=0)
    a = np.gradient(v, t, axis=0)
    v[[0, -1]] = a[[0, -1]] = 0.0
    seg = SegmentResult(Mode(mode), t, X, rho, v, a, np.diff(a, axis=0) / np.diff(t)[:, None])
    return ruckig_stage.follow(seg, ROOM).as_segment(X, t)


def line(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return lambda s: a + np.asarray(s)[:, None] * (b - a)


def request(mode: int, seg: SegmentResult, **kw) -> PlanRequest:
    return PlanRequest(Waypoint(mode, seg.X[0]), Waypoint(mode, seg.X[-1]), kw.pop("limits", ROOM), **kw)


def check(mode: int, seg: SegmentResult, certify: bool = False, **kw):
    req = request(mode, seg, **kw)
    return verify_segment(Context.of(ROBOT, req), seg, seg.X[0], certify=certify)


def checks_of(found) -> set[str]:
    return {v.check for v in found.violations}


SAFE = {2: ([0.05, 0.0, 0.1], [0.12, 0.1, 0.35]), 1: ([0.0, 0.0, 0.05], [0.1, 0.1, 0.15]),
        3: ([0.05, 0.0, -0.1], [0.0, 0.08, -0.3]), 4: ([0.05, 0.05, -0.2], [0.1, 0.12, -0.4])}


@pytest.mark.parametrize("mode", [1, 2, 3, 4])
def test_a_clean_motion_passes_and_is_certified(mode):
    seg = path_segment(mode, line(*SAFE[mode]))
    found = check(mode, seg, certify=True)
    verdict = found.verdict
    assert found.violations == [] and found.ok
    assert verdict.certificate.certified
    assert 0 < verdict.certificate.min_det_a <= verdict.min_det_a
    assert 0 < verdict.certificate.min_det_b <= verdict.min_det_b


# Two poses of mode 2 in different aspects, joined by a straight line inside the workspace.
CROSS = ([-0.298, 0.091, 1.033], [-0.206, -0.083, 0.148])


@bites
def test_crossing_det_a_zero_is_an_aspect_change():
    a, b = (np.array(p) for p in CROSS)
    assert label(ROBOT, Mode(2), a, SIGMA) != label(ROBOT, Mode(2), b, SIGMA)  # the premise
    found = check(2, path_segment(2, line(a, b)), margins=Margins.uniform(0.0, 0.0))
    assert "aspect" in checks_of(found)


@bites
@pytest.mark.bites_certificate
def test_a_margin_missed_only_between_samples_is_not_certified():
    seg = path_segment(2, line(*SAFE[2]))
    verdict = check(2, seg).verdict
    eps = verdict.min_det_a  # the samples keep it; nothing proves the motion between them does
    found = check(2, seg, certify=True, margins=Margins(det_a={2: eps}))
    assert checks_of(found) == {"certificate"}


@bites
def test_the_det_a_and_det_b_margins():
    seg = path_segment(2, line(*SAFE[2]))
    verdict = check(2, seg).verdict
    assert "det_a_margin" in checks_of(check(2, seg, margins=Margins(det_a={2: verdict.min_det_a * 1.01})))
    assert "det_b_margin" in checks_of(check(2, seg, margins=Margins(det_b={2: verdict.min_det_b * 1.01})))


@bites
def test_a_b_ii_sign_flip_leaves_the_working_mode():
    # Leg 1 stretched to its serial singularity (IK discriminant 0) and back on the other sign.
    model = ROBOT.model(1)
    base = np.array([0.0, 0.0, 0.3])
    lo, hi = 0.0, 1.0
    for _ in range(60):  # x where leg 1's discriminant vanishes (legs 2, 3 still reach)
        mid = 0.5 * (lo + hi)
        disc = model.numpy["ik_discriminant"](base + [mid, 0, 0])[0][0]
        lo, hi = (mid, hi) if disc > 0 else (lo, mid)
    far = base + [lo, 0, 0]
    assert np.all(model.numpy["ik_discriminant"](far)[0][1:] > 0)
    t = np.linspace(0.0, 1.0, 81)
    s = smooth_step(t)
    X = base + (far - base) * (1 - (2 * s - 1) ** 2)[:, None]
    rho = ROBOT.ik(1, X, SIGMA)
    other = ROBOT.ik(1, X, (-1, 1, 1))
    rho[t > 0.5, 0] = other[t > 0.5, 0]
    assert np.isfinite(rho).all()
    v = np.gradient(rho, t, axis=0)
    a = np.gradient(v, t, axis=0)
    v[[0, -1]] = a[[0, -1]] = 0.0
    seg = SegmentResult(Mode(1), t, X, rho, v, a, np.diff(a, axis=0) / np.diff(t)[:, None])
    seg = ruckig_stage.follow(seg, ROOM).as_segment(X, t)
    found = check(1, seg, margins=Margins.uniform(0.0, 0.0))
    assert "working_mode" in checks_of(found)


@bites
def test_a_pose_bound_left():
    seg = path_segment(2, line(*SAFE[2]))
    assert "pose_bound" in checks_of(check(2, seg, pose_bounds={"x": (-1.0, 0.1)}))
    assert "pose_bound" in checks_of(check(2, seg, pose_bounds={"alpha": (-0.2, 0.3)}))
    assert check(2, seg, pose_bounds={"x": (-1.0, 0.2), "alpha": (-0.2, 0.4)}).violations == []


def _y_translation(v0: float, a0: float, j: float, T: float = 1.0) -> SegmentResult:
    """One piece, all three actuators alike: the platform translates along y (valid anywhere)."""
    pose = np.array(SAFE[2][0])
    rho0 = ROBOT.ik(2, pose, SIGMA)
    t = np.array([0.0, T])
    d = v0 * T + a0 * T**2 / 2 + j * T**3 / 6
    rho = np.stack([rho0, rho0 + d])
    v = np.array([[v0] * 3, [v0 + a0 * T + j * T**2 / 2] * 3])
    a = np.array([[a0] * 3, [a0 + j * T] * 3])
    X = np.stack([pose, pose + [0.0, d, 0.0]])
    return SegmentResult(Mode(2), t, X, rho, v, a, np.full((1, 3), j))


@bites
def test_a_velocity_limit_broken_between_samples():
    seg = _y_translation(0.5, 1.0, -2.0)  # v = 0.5 at both knots, 0.75 at t = 0.5
    assert check(2, seg, limits=Limits(0.76, 5, 50)).violations == []
    found = check(2, seg, limits=Limits(0.7, 5, 50))
    assert checks_of(found) == {"velocity"}
    v = found.violations[0]
    assert v.t == pytest.approx(0.5) and v.value == pytest.approx(0.75) and v.bound == 0.7


@bites
def test_the_stroke_is_exact_between_samples():
    seg = _y_translation(0.5, -1.0, 0.0)  # rho peaks (+0.125) at t = 0.5, back to +0.0 at t = 1
    top = float(seg.rho[0].max()) + 0.125
    assert check(2, seg, limits=Limits(1, 5, 50, stroke=(-3.0, top + 1e-6))).violations == []
    found = check(2, seg, limits=Limits(1, 5, 50, stroke=(-3.0, top - 1e-4)))
    assert checks_of(found) == {"stroke"}


@bites
def test_acceleration_and_jerk_limits():
    seg = _y_translation(0.0, 1.0, -2.0)
    assert checks_of(check(2, seg, limits=Limits(5, 0.9, 50))) == {"acceleration"}
    assert checks_of(check(2, seg, limits=Limits(5, 5, 1.9))) == {"jerk"}


@bites
def test_a_knot_state_the_jerk_does_not_lead_to():
    seg = _y_translation(0.0, 1.0, -2.0)
    rho = seg.rho.copy()
    rho[1, 0] += 1e-5
    bad = dataclasses.replace(seg, rho=rho)
    assert "continuity" in checks_of(check(2, bad, limits=Limits(5, 5, 50)))


@bites
def test_non_finite_values_fail():
    seg = path_segment(2, line(*SAFE[2]))
    rho = seg.rho.copy()
    rho[5, 1] = np.nan
    assert checks_of(check(2, dataclasses.replace(seg, rho=rho))) == {"non_finite"}
    j = seg.j.copy()
    j[3, 0] = np.inf
    assert checks_of(check(2, dataclasses.replace(seg, j=j))) == {"non_finite"}


@bites
def test_a_jump_to_the_other_dk_branch_is_caught():
    seg = path_segment(2, line(*SAFE[2]))
    # In mode 2 this rho has a second solution in the same working mode (alpha near -2.6):
    # references that jump there mid-way must not be followed.
    X = seg.X.copy()
    k = len(X) // 2
    from planner.checks.verification import dk_candidates
    sols = dk_candidates(ROBOT, Mode(2), seg.rho[k:k + 1], SIGMA)[0]
    sols = sols[np.isfinite(sols).all(axis=1)]
    assert len(sols) == 2  # the premise: two branches in the working mode
    other = sols[np.argmax(np.abs(sols[:, 2] - X[k, 2]))]
    X[k - 2:k + 3] = other
    found = check(2, dataclasses.replace(seg, X=X))
    assert "dk_branch" in checks_of(found)
    assert check(2, seg).violations == []


def _motion(segs, kinds=()):
    nodes = [Node("stop", ROBOT.to_full(segs[0].mode, segs[0].X[0]), (None, segs[0].mode))]
    for k, seg in enumerate(segs):
        kind = kinds[k] if k < len(kinds) else "stop"
        nodes.append(Node(kind, ROBOT.to_full(seg.mode, seg.X[-1]), (seg.mode, None)))
    starts = np.cumsum([0.0] + [s.T for s in segs[:-1]])
    return Motion(tuple(segs), tuple(nodes), starts)


@bites
def test_a_missed_goal_and_start():
    seg = path_segment(2, line(*SAFE[2]))
    good = request(2, seg)
    assert verify_motion(ROBOT, good, _motion([seg])).ok
    off = dataclasses.replace(good, goal=Waypoint(2, seg.X[-1] + [1e-5, 0, 0]))
    assert verify_motion(ROBOT, off, _motion([seg])).checks == {"goal"}
    off = dataclasses.replace(good, start=Waypoint(2, seg.X[0] + [0, 0, 1e-5]))
    assert "start" in verify_motion(ROBOT, off, _motion([seg])).checks


@bites
def test_a_segment_not_at_rest_at_its_ends():
    seg = _y_translation(0.3, 0.0, 0.0, T=0.2)
    req = request(2, seg, limits=LIMITS)
    assert "rest" in verify_motion(ROBOT, req, _motion([seg])).checks


@bites
def test_a_switch_off_its_manifold():
    # mode 2 -> mode 4 must switch at the home pose: stopping at x = 0.05 is not a switch pose.
    s2 = path_segment(2, line([0.1, 0.0, 0.1], [0.05, 0.0, 0.0]))
    full = ROBOT.to_full(2, s2.X[-1])
    s4 = path_segment(4, line(ROBOT.from_full(4, full, tol=np.inf), [0.05, 0.05, -0.1]))
    req = PlanRequest(Waypoint(2, s2.X[0]), Waypoint(4, s4.X[-1]), ROOM)
    ver = verify_motion(ROBOT, req, _motion([s2, s4], kinds=("switch",)))
    assert "switch" in ver.checks


# -- tolerances scale with the robot -----------------------------------------------------------------
def _scaled(scale: float):
    robot = Robot(0.5 * scale, 1.0 * scale, 0.1 * scale, 0.1 * scale, 1.0 * scale)
    lim = Limits(1.0 * scale, 5.0 * scale, 50.0 * scale)
    start = Waypoint(2, [0.1 * scale, 0.0, 0.2])
    goal = Waypoint(4, [0.3 * scale, 0.2 * scale, -0.1])
    return robot, PlanRequest(start, goal, lim)


@pytest.mark.parametrize("nlp", [False, True])
def test_the_robot_in_millimetres_plans_as_the_robot_in_metres(nlp):
    from planner import PlannerOptions
    opts = PlannerOptions(shortcut=not nlp)
    plans = [plan(*_scaled(s), opts) for s in (1.0, 1000.0)]
    m, mm = plans
    assert m.modes == mm.modes and m.status == mm.status
    assert mm.duration == pytest.approx(m.duration, rel=1e-6)
    assert m.verification.certified and mm.verification.certified
    tm, tmm = m.trajectory(), mm.trajectory()
    assert len(tm) == len(tmm)
    tol = 1e-5 if nlp else 1e-7  # the NLP converges to its tolerance, the shortcut is exact
    np.testing.assert_allclose(tmm.rho / 1000.0, tm.rho, atol=tol)
    np.testing.assert_allclose(tmm.pose[:, :3] / 1000.0, tm.pose[:, :3], atol=tol)
    np.testing.assert_allclose(tmm.pose[:, 3], tm.pose[:, 3], atol=tol)
    # the default margins scale with the robot (det A in mode 2 ~ length^4)
    assert mm.request.margins.det_a[Mode(2)] == pytest.approx(m.request.margins.det_a[Mode(2)] * 1e12)


def test_a_stop_accepted_at_its_margin_gets_a_motion():
    start, goal = np.array([0.05, 0.0, 0.1]), np.array([-0.15, 0.1, 0.9])
    rho = ROBOT.ik(2, goal, SIGMA)
    da = float(np.abs(ROBOT.det_a(2, goal, rho)))
    from planner import PlannerOptions, SingularPoseError
    req = PlanRequest(Waypoint(2, start), Waypoint(2, goal), LIMITS, margins=Margins(det_a={2: da / 1.05}))
    for opts in (PlannerOptions(), PlannerOptions(shortcut=False)):
        try:
            p = plan(ROBOT, req, opts)
        except SingularPoseError as exc:  # allowed, with both values, but never a solver failure
            assert exc.value is not None and exc.margin is not None
            continue
        assert p.verification.ok
