"""Shared helpers of the scenario / writer / CLI tests (no tests here).

- `synthetic_trajectory`: a consistent motion built by hand (IK of a smooth pose path), so
  the writers and the CLI can be tested without the planner.
- `FakePlan` / `fake_planner`: stand-ins for `planner.plan` returning that motion.
- `verify_csv`: re-verifies a written CSV from the file alone against its scenario.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from kinematics import Mode, Robot, manifold
from planner.problem import PlanRequest
from planner.scenario import Scenario
from planner.trajectory import Trajectory
from planner.writers import read_csv

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"

VALID_YAML = """\
name: helper
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
goal:  {mode: 1, pose: {x: 0.1, y: 0.1, z: 0.05}}
"""


def _blend(tau: np.ndarray) -> tuple[np.ndarray, ...]:
    """Septic rest-to-rest blend s(tau) 0 -> 1 and its 1st to 3rd derivatives (zero at both
    ends up to the 3rd)."""
    tau = np.clip(tau, 0.0, 1.0)
    s = tau**4 * (35 - 84 * tau + 70 * tau**2 - 20 * tau**3)
    d1 = 140 * tau**3 * (1 - tau) ** 3
    d2 = 420 * tau**2 * (1 - tau) ** 2 * (1 - 2 * tau)
    d3 = 840 * tau * (1 - tau) * (5 * tau**2 - 5 * tau + 1)
    return s, d1, d2, d3


SYNTHETIC_DWELL = 0.5
"""Rest at the switch of `synthetic_trajectory`, s (the scenarios' default dwell)."""


def synthetic_trajectory(robot: Robot | None = None, dt: float = 0.01, *, switch: bool = True,
                         wm=(1, 1, 1), dwell: float = SYNTHETIC_DWELL, waypoint: bool = False) -> Trajectory:
    """A valid motion of VALID_YAML's request built by hand: mode 2 from (0.1, 0, 0.2) to the
    home pose (through a waypoint stop at (0.05, 0, 0.1) if `waypoint`), `dwell` s at rest
    there, then (if `switch`) mode 1 from home to (0.1, 0.1, 0.05); each leg 1 s. The
    actuators follow a septic blend between the legs' IK (rho, v, a, j exact), the pose is the
    DK solution followed from the start; shapes as `Trajectory`."""
    robot = robot or Robot()
    start, mid, home = np.array([0.1, 0.0, 0.2]), np.array([0.05, 0.0, 0.1]), np.zeros(3)
    legs = ([(Mode.PLANAR_XY, start, mid), (Mode.PLANAR_XY, mid, home)] if waypoint
            else [(Mode.PLANAR_XY, start, home)])
    if switch:
        legs.append((Mode.TRANSLATION, home, np.array([0.1, 0.1, 0.05])))
    cols: dict[str, list] = {k: [] for k in ("t", "segment", "mode", "rho", "v", "a", "j",
                                             "pose", "det_a", "det_b")}
    n = int(round(1.0 / dt))
    t0 = 0.0
    for s, (mode, p0, p1) in enumerate(legs):
        last = s == len(legs) - 1
        # rows: the motion, then the end at rest and the dwell before a mode switch (a
        # waypoint's rest is the next segment's first row)
        rest_rows = 1 if last else (int(round(dwell / dt)) if legs[s + 1][0] != mode else 0)
        k = np.arange(n + rest_rows)
        tau = np.minimum(k * dt, 1.0)
        b, d1, d2, d3 = _blend(tau)
        r0, r1 = robot.ik(mode, p0, wm), robot.ik(mode, p1, wm)
        rho = r0 + np.outer(b, r1 - r0)
        ref = p0 + np.outer(b, p1 - p0)
        cands = robot.dk(mode, rho)                           # (m, 4, 3), NaN rows if fewer
        dist = np.nan_to_num(np.abs(cands - ref[:, None, :]).max(axis=-1), nan=np.inf)
        pose = cands[np.arange(len(k)), np.argmin(dist, axis=1)]
        cols["t"].append(t0 + k * dt)
        cols["segment"].append(np.full(len(k), s))
        cols["mode"].append(np.full(len(k), int(mode)))
        cols["rho"].append(rho)
        cols["v"].append(np.outer(d1, r1 - r0))
        cols["a"].append(np.outer(d2, r1 - r0))
        cols["j"].append(np.outer(d3, r1 - r0))
        cols["pose"].append(Robot.to_full(mode, pose))
        cols["det_a"].append(robot.det_a(mode, pose, rho))
        cols["det_b"].append(robot.det_b(mode, pose, rho))
        t0 += len(k) * dt
    return Trajectory(**{k: np.concatenate(v) for k, v in cols.items()})


@dataclass
class FakePlan:
    """What `plan` returns, reduced to what the CLI uses: the request, the trajectory, its
    verification (by the real verifier), the route and the status."""

    traj: Trajectory
    calls: list
    robot: Robot | None = None
    request: PlanRequest | None = None

    def trajectory(self, dt: float) -> Trajectory:
        self.calls.append(("trajectory", dt))
        return self.traj

    @property
    def verification(self):
        from planner.verification import verify_trajectory
        return verify_trajectory(self.robot, self.request, self.traj)

    @property
    def stats(self):
        from types import SimpleNamespace
        modes = [int(m) for k, m in enumerate(self.traj.mode) if k == 0 or m != self.traj.mode[k - 1]]
        return SimpleNamespace(route=modes)

    @property
    def status(self):
        from planner import PlanStatus
        return PlanStatus.SOLVED


def fake_planner(traj: Trajectory | None = None, error: Exception | None = None,
                 calls: list | None = None):
    """A `plan(robot, request)` stand-in: returns a FakePlan of `traj` or raises `error`."""
    calls = [] if calls is None else calls
    traj = traj if traj is not None else synthetic_trajectory()

    def plan(robot: Robot, request: PlanRequest) -> FakePlan:
        calls.append(("plan", robot, request))
        if error is not None:
            raise error
        return FakePlan(traj, calls, robot, request)

    plan.calls = calls  # type: ignore[attr-defined]
    return plan


# -- re-verification of a CSV from the file alone ------------------------------------------------
F_TOL = 1e-6          # |F_i| on the configuration manifold
POSE_TOL = 1e-6       # start / goal / waypoint / switch poses
REST_TOL = 1e-6       # |v|, |a| at rest
LIMIT_REL = 1e-6      # relative slack on the actuator limits
WAYPOINT_TOL = 1e-5   # a waypoint passed between two samples
POSITION_TOL = 1e-8   # x l: how far rho may pass its stroke (the verifier's position tolerance)


def verify_csv(csv: Path, scenario: Scenario) -> Trajectory:
    """Check a CSV against its scenario using only the file's numbers and the kinematics:
    header; time grid; F = 0, det A, det B recomputed from (pose, rho) and above the margins;
    limits and stroke; rho, v, a consistent by finite differences with j bounded; start and
    goal (and waypoints in order) at rest; mode changes only at rest on a transition manifold
    (the home pose with the home policy) after the dwell; working mode constant."""
    header = csv.read_text().split("\n", 1)[0]
    assert header == ",".join(Trajectory.CSV_COLUMNS), header
    tr = read_csv(csv)
    robot, req = scenario.to_request()
    dt = scenario.output.dt
    t, mode = tr.t, tr.mode
    n = len(t)
    assert n >= 2
    assert np.all(np.isfinite(tr.table()))

    # time grid
    assert t[0] == 0.0
    h = np.diff(t)
    assert np.all(h > 0), "time must increase strictly"
    assert np.all(h <= dt * (1 + 1e-9)), f"sample period above dt = {dt}"
    assert np.all(np.diff(tr.segment) >= 0) and tr.segment[0] == 0
    assert set(np.unique(mode)) <= {1, 2, 3, 4}

    # kinematics, recomputed per mode from the full pose and rho
    for m in np.unique(mode):
        sel = mode == m
        mp = Robot.from_full(int(m), tr.pose[sel], tol=1e-9)  # locked coordinates are 0
        rho = tr.rho[sel]
        F = robot.constraints(int(m), mp, rho)
        assert np.max(np.abs(F)) <= F_TOL, f"mode {m}: max |F| = {np.max(np.abs(F)):.3g}"
        det_a = robot.det_a(int(m), mp, rho)
        det_b = robot.det_b(int(m), mp, rho)
        np.testing.assert_allclose(tr.det_a[sel], det_a, rtol=1e-6, atol=1e-9)
        np.testing.assert_allclose(tr.det_b[sel], det_b, rtol=1e-6, atol=1e-9)
        ma, mb = req.margins.det_a[Mode(int(m))], req.margins.det_b[Mode(int(m))]
        assert np.min(np.abs(det_a)) >= ma * (1 - 1e-9), \
            f"mode {m}: |det A| = {np.min(np.abs(det_a)):.4g} below its margin {ma}"
        assert np.min(np.abs(det_b)) >= mb * (1 - 1e-9), \
            f"mode {m}: |det B| = {np.min(np.abs(det_b)):.4g} below its margin {mb}"
        wm = robot.working_mode(int(m), mp, rho)
        assert np.all(wm == np.asarray(req.working_mode)), f"mode {m}: working mode changes"

    # limits
    lim = req.limits
    for name, values, bound in (("v", tr.v, lim.max_velocity), ("a", tr.a, lim.max_acceleration),
                                ("j", tr.j, lim.max_jerk)):
        peak = np.max(np.abs(values), axis=0)
        assert np.all(peak <= bound * (1 + LIMIT_REL)), f"|{name}| peaks {peak} above {bound}"
    if lim.stroke is not None:
        lo, hi = lim.stroke_bounds()  # (3,) each
        tol = POSITION_TOL * robot.geometry.l
        assert np.all(tr.rho.min(axis=0) >= lo - tol) and np.all(tr.rho.max(axis=0) <= hi + tol), \
            f"stroke exceeded: rho in {tr.rho.min(axis=0)} .. {tr.rho.max(axis=0)}, stroke {lo} .. {hi}"

    # finite differences (trapezoid rule over each step, error bounds from |j| <= j_max)
    jmax = float(np.max(lim.max_jerk))
    hh = h[:, None]
    d_rho = np.diff(tr.rho, axis=0) - hh * (tr.v[1:] + tr.v[:-1]) / 2
    d_v = np.diff(tr.v, axis=0) - hh * (tr.a[1:] + tr.a[:-1]) / 2
    d_a = np.diff(tr.a, axis=0) - hh * (tr.j[1:] + tr.j[:-1]) / 2
    assert np.all(np.abs(d_rho) <= 2 * hh**3 * jmax / 12 + 1e-12), \
        f"rho and v disagree: {np.max(np.abs(d_rho)):.3g}"
    assert np.all(np.abs(d_v) <= 2 * hh**2 * jmax / 4 + 1e-12), \
        f"v and a disagree: {np.max(np.abs(d_v)):.3g}"
    assert np.all(np.abs(d_a) <= 2 * hh * jmax + 1e-12), f"a and j disagree: {np.max(np.abs(d_a)):.3g}"

    # start and goal, at rest
    start_full = Robot.to_full(req.start.mode, req.start.pose)
    goal_full = Robot.to_full(req.goal.mode, req.goal.pose)
    assert mode[0] == int(req.start.mode) and mode[-1] == int(req.goal.mode)
    assert _pose_dist(tr.pose[0], start_full) <= POSE_TOL, f"start pose {tr.pose[0]}"
    assert _pose_dist(tr.pose[-1], goal_full) <= POSE_TOL, f"goal pose {tr.pose[-1]}"
    for k in (0, n - 1):
        assert np.max(np.abs(tr.v[k])) <= REST_TOL and np.max(np.abs(tr.a[k])) <= REST_TOL, \
            f"not at rest at t = {t[k]}"
    np.testing.assert_allclose(tr.rho[0], robot.ik(req.start.mode, req.start.pose, req.working_mode),
                               atol=1e-6)
    np.testing.assert_allclose(tr.rho[-1], robot.ik(req.goal.mode, req.goal.pose, req.working_mode),
                               atol=1e-6)

    # "At rest" on the sample grid: exactly (a dwell), or within one sample of an instant of
    # rest (a waypoint or the end of a dwell falls between samples): with |j| <= j_max,
    # |v| <= j_max h^2 / 2 and |a| <= j_max h there.
    vmag, amag = np.max(np.abs(tr.v), axis=1), np.max(np.abs(tr.a), axis=1)
    at_rest = (vmag <= REST_TOL) & (amag <= REST_TOL)
    near_rest = (vmag <= jmax * dt**2 / 2 * (1 + 1e-6) + REST_TOL) & (amag <= jmax * dt * (1 + 1e-6) + REST_TOL)

    # waypoints, visited in order, at rest
    k0 = 0
    for i, wp in enumerate(req.waypoints):
        full = Robot.to_full(wp.mode, wp.pose)
        dist = np.where(mode[k0:] == int(wp.mode), _pose_dist(tr.pose[k0:], full), np.inf)
        k = k0 + int(np.argmin(dist))
        assert dist[k - k0] <= WAYPOINT_TOL, \
            f"waypoint {i} ({wp.mode!r}, {wp.pose}) not visited: nearest {tr.pose[k]}"
        assert near_rest[k], f"waypoint {i} passed at speed {vmag[k]:.3g}, |a| {amag[k]:.3g}"
        k0 = k

    # mode changes only at rest, on the manifold, with the dwell
    for k in np.flatnonzero(np.diff(mode)):
        a, b = int(mode[k]), int(mode[k + 1])
        assert near_rest[k] and near_rest[k + 1] and (at_rest[k] or at_rest[k + 1]), \
            f"mode change {a}->{b} at t = {t[k]} not at rest (|v| {vmag[k]:.3g}, {vmag[k + 1]:.3g})"
        q = k if at_rest[k] else k + 1  # the sample of the switch configuration
        man = manifold(a, b)
        assert man.contains(tr.pose[q], tol=POSE_TOL), f"switch {a}->{b} off the manifold: {tr.pose[q]}"
        assert _pose_dist(tr.pose[k], tr.pose[k + 1]) <= WAYPOINT_TOL
        if req.transitions.policy == "home":
            assert np.max(np.abs(tr.pose[q][[0, 2, 3]])) <= POSE_TOL, \
                f"home policy: switch {a}->{b} at {tr.pose[q]}, not at the home pose"
        # the rest around the switch lasts at least the dwell (two samples of slack)
        lo = q
        while lo > 0 and at_rest[lo - 1]:
            lo -= 1
        hi = q
        while hi < n - 1 and at_rest[hi + 1]:
            hi += 1
        assert t[hi] - t[lo] >= req.transitions.dwell - 2 * dt, \
            f"switch {a}->{b}: at rest {t[hi] - t[lo]:.3f} s < dwell {req.transitions.dwell}"
    return tr


def _pose_dist(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Largest coordinate difference of full poses (..., 4), alpha compared modulo 2 pi."""
    d = np.abs(np.asarray(p, float) - np.asarray(q, float))
    d[..., 3] = np.abs((np.asarray(p, float)[..., 3] - np.asarray(q, float)[..., 3] + np.pi)
                       % (2 * np.pi) - np.pi)
    return d.max(axis=-1)
