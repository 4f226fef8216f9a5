"""Shared helpers of the scenario / writer / CLI tests (no tests here).

- `synthetic_trajectory`: a valid motion built by hand (piecewise-constant-jerk legs between
  IK poses, written by `Motion.rows`), so the writers and the CLI can be tested without the
  planner.
- `FakePlan` / `fake_planner`: stand-ins for `planner.plan` returning that motion.
- `verify_csv`: re-verifies a written CSV from the file alone against its scenario.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from kinematics import Mode, Robot
from planner.model.problem import PlanRequest
from planner.edge.scenario import Scenario
from planner.model.trajectory import Trajectory
from planner.edge.writers import read_csv
from synthetic_trajectory import build_trajectory
from trajectory_checks import check_trajectory

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"

VALID_YAML = """\
name: helper
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
goal:  {mode: 1, pose: {x: 0.1, y: 0.1, z: 0.05}}
"""

SYNTHETIC_DWELL = 0.5
"""Rest at the switch of `synthetic_trajectory`, s (the scenarios' default dwell)."""


def synthetic_trajectory(robot: Robot | None = None, dt: float = 0.01, *, switch: bool = True,
                         wm=(1, 1, 1), dwell: float = SYNTHETIC_DWELL, waypoint: bool = False) -> Trajectory:
    """A valid motion of VALID_YAML's request built by hand: mode 2 from (0.1, 0, 0.2) to the
    home pose (through a waypoint stop at (0.05, 0, 0.1) if `waypoint`), then (if `switch`) a
    switch resting `dwell` s there and mode 1 from home to (0.1, 0.1, 0.05); each leg 1 s (T/4
    rounded up to the grid of dt). Each leg is a rest-to-rest piecewise-constant-jerk move in
    joint space between the IK of its ends, the pose the DK on the branch, and the rows those
    `Motion.rows` writes (`synthetic_trajectory.build_trajectory`): exactly what mmpr writes."""
    robot = robot or Robot()
    start, mid, home = np.array([0.1, 0.0, 0.2]), np.array([0.05, 0.0, 0.1]), np.zeros(3)
    legs = ([(Mode.PLANAR_XY, start, mid, 1.0), (Mode.PLANAR_XY, mid, home, 1.0)] if waypoint
            else [(Mode.PLANAR_XY, start, home, 1.0)])
    if switch:
        legs.append((Mode.TRANSLATION, home, np.array([0.1, 0.1, 0.05]), 1.0))
    return build_trajectory(robot, legs, dt=dt, dwell=dwell, wm=wm)


@dataclass
class FakePlan:
    """What `plan` returns, reduced to what the CLI uses: the request, the trajectory, its
    verification (by the real verifier), the route and the status. `traj` None: the plan is
    `synthetic_trajectory`, and `trajectory(dt)` its rows on the grid of dt (as a real plan's
    are); else `traj` is returned whatever the dt."""

    traj: Trajectory | None
    calls: list
    robot: Robot | None = None
    request: PlanRequest | None = None

    def trajectory(self, dt: float) -> Trajectory:
        self.calls.append(("trajectory", dt))
        return self.traj if self.traj is not None else synthetic_trajectory(dt=dt)

    @property
    def duration(self) -> float:
        """Total time, s (what the CLI's row limit reads before sampling)."""
        return float(self._own.t[-1])

    @property
    def _own(self) -> Trajectory:
        return self.traj if self.traj is not None else synthetic_trajectory()

    @property
    def verification(self):
        from planner.checks.verification import verify_trajectory
        return verify_trajectory(self.robot, self.request, self._own)

    @property
    def stats(self):
        from types import SimpleNamespace
        mode = self._own.mode
        modes = [int(m) for k, m in enumerate(mode) if k == 0 or m != mode[k - 1]]
        return SimpleNamespace(route=modes)

    @property
    def status(self):
        from planner import PlanStatus
        return PlanStatus.SOLVED


def fake_planner(traj: Trajectory | None = None, error: Exception | None = None,
                 calls: list | None = None):
    """A `plan(robot, request)` stand-in: returns a FakePlan of `traj` (None: of
    `synthetic_trajectory`, on the grid the CLI asks for) or raises `error`."""
    calls = [] if calls is None else calls

    def plan(robot: Robot, request: PlanRequest) -> FakePlan:
        calls.append(("plan", robot, request))
        if error is not None:
            raise error
        return FakePlan(traj, calls, robot, request)

    plan.calls = calls  # type: ignore[attr-defined]
    return plan


# -- re-verification of a CSV from the file alone ------------------------------------------------
POSE_TOL = 1e-8       # x l: start / goal / waypoint poses, the home pose of a switch


def verify_csv(csv: Path, scenario: Scenario) -> Trajectory:
    """Check a CSV against its scenario using only the file's numbers and the kinematics: the
    header; the rows on the grid of the scenario's output.dt; then every item of the controller
    contract (`trajectory_checks.check_trajectory`: the rows chained by their jerk, limits
    between the rows too, the lock_change runs of the switches at rest on their manifold for
    the dwell, segments, det columns, closure, margins, working mode, aspect, start, waypoints
    and goal); rho at the start and the goal the IK of their poses; with the home policy, every
    switch at the home pose."""
    header = csv.read_text().split("\n", 1)[0]
    assert header == ",".join(Trajectory.CSV_COLUMNS), header
    tr = read_csv(csv)
    robot, req = scenario.to_request()
    dt = scenario.output.dt
    n = len(tr)
    assert n >= 2
    off = np.abs(tr.t - np.arange(n) * dt)
    assert off.max() <= 1e-9 * dt, f"row {int(np.argmax(off))} is off the grid of output.dt = {dt}"
    tol = POSE_TOL * robot.geometry.l
    check_trajectory(robot, req, tr, goal_tol=tol)
    np.testing.assert_allclose(tr.rho[0], robot.ik(req.start.mode, req.start.pose, req.working_mode), atol=tol)
    np.testing.assert_allclose(tr.rho[-1], robot.ik(req.goal.mode, req.goal.pose, req.working_mode), atol=tol)
    if req.transitions.policy == "home":
        for k in np.flatnonzero(np.diff(tr.mode)) + 1:  # the arrival at the switch
            assert np.max(np.abs(tr.pose[k][[0, 2, 3]])) <= tol, \
                f"home policy: switch {tr.mode[k - 1]}->{tr.mode[k]} at {tr.pose[k]}, not at the home pose"
    return tr


@pytest.fixture
def work(tmp_path: Path, monkeypatch) -> Path:
    """A temporary working directory holding VALID_YAML as s.yaml."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.yaml").write_text(VALID_YAML)
    return tmp_path


@pytest.fixture
def fake(monkeypatch):
    """`planner.plan` replaced by `fake_planner()` (returned: its calls are recorded)."""
    import planner
    plan = fake_planner()
    monkeypatch.setattr(planner, "plan", plan, raising=False)
    return plan
