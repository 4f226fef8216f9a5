"""The actuator profile (planner.profile.ruckig_stage) as a controller plays it: Ruckig follows the
optimiser's jerk, every segment starts on a sample at rest, the report matches the CSV."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import Mode, Robot
from planner import Limits, PlannerOptions, PlanRequest, PlanStatus, Waypoint, plan
from planner.model import jerk_profile
from planner.checks.verification import verify_trajectory

ROBOT = Robot()
LIMITS = Limits(1.0, 5.0, 50.0)
CASES = {
    "mode1": (Waypoint(1, [0.1, 0.0, 0.2]), Waypoint(1, [-0.2, 0.3, -0.1]), {}),
    "mode2-smooth": (Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(2, [-0.1, 0.3, -0.3]), {"objective": "smooth"}),
    "mode3": (Waypoint(3, [0.05, 0.0, -0.1]), Waypoint(3, [0.0, 0.15, -0.4]), {}),
    "mode4-per-actuator": (Waypoint(4, [0.05, 0.05, -0.2]), Waypoint(4, [0.1, 0.25, -0.5]),
                           {"limits": Limits([1.0, 0.7, 1.2], [5.0, 4.0, 6.0], [50.0, 40.0, 60.0])}),
    "cross-2-4": (Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(4, [0.3, 0.2, -0.1]), {}),
}
NLP = PlannerOptions(shortcut=False)


def _plan(name, options=NLP):
    start, goal, kw = CASES[name]
    kw = dict(kw)
    req = PlanRequest(start, goal, kw.pop("limits", LIMITS), **kw)
    return req, plan(ROBOT, req, options)


def _jumps(j: np.ndarray, jmax: np.ndarray) -> np.ndarray:
    """Per actuator, the jerk changes of at least j_max between consecutive rows."""
    return (np.abs(np.diff(j, axis=0)) >= jmax * (1 - 1e-9)).sum(axis=0)


@pytest.mark.parametrize("name", list(CASES))
def test_the_written_jerk_is_the_optimisers(name):
    req, p = _plan(name)
    assert p.status in (PlanStatus.SOLVED, PlanStatus.REFINED)
    lim = req.limits
    traj, motion = p.trajectory(1e-3), p.timeline(1e-3)
    followed = 0
    for s, (prof, opt) in enumerate(zip(p.segments, p.optimised)):
        if prof.time_optimal:
            continue
        followed += 1
        rows = (traj.segment == s) & (traj.t <= motion.starts[s] + prof.T)
        tau = np.clip((traj.t[rows] - motion.starts[s]) * (opt.T / prof.T), 0.0, opt.T)
        _, _, a_opt, j_opt = jerk_profile.evaluate(opt.t, opt.rho, opt.v, opt.a, opt.j, tau)
        # measured 0.01-0.37 % of a_max (issue 11: at most 1 %)
        assert np.abs(traj.a[rows] - a_opt).max() <= 0.01 * lim.max_acceleration.min(), s
        extra = _jumps(traj.j[rows], lim.max_jerk) - _jumps(j_opt, lim.max_jerk)
        assert np.all(extra <= 8), (s, extra)
        assert np.all(np.abs(traj.j[rows]) <= lim.max_jerk * (1 + 1e-9))
    assert followed


@pytest.mark.parametrize("name", ["cross-2-4"])
@pytest.mark.parametrize("dt", [1e-3, 0.05])
def test_every_mode_switch_is_on_a_sample_at_rest_and_the_report_says_when(name, dt):
    req, p = _plan(name, PlannerOptions())
    traj = p.trajectory(dt)
    rep = p.report(dt)
    change = np.nonzero(traj.mode[1:] != traj.mode[:-1])[0] + 1
    assert len(change) == len(rep["switches"]) == 1
    for k, sw in zip(change, rep["switches"]):
        assert traj.t[k] == pytest.approx(sw["t_stop"], abs=1e-12)  # the arrival: the first lock row
        locks = np.flatnonzero(traj.lock_change)
        assert locks[0] == k and np.all(np.diff(locks) == 1)
        assert traj.t[locks[-1]] == pytest.approx(sw["t_resume"], abs=1e-12)
        assert np.all(traj.v[locks] == 0.0) and np.all(traj.a[locks] == 0.0)  # at rest, exactly
        assert np.all(traj.j[locks[:-1]] == 0.0) and np.any(traj.v[locks[-1] + 1] != 0.0)
        assert sw["t_resume"] - sw["t_stop"] >= req.transitions.dwell - 1e-12  # never shorter
        assert sw["t_resume"] - sw["t_stop"] < req.transitions.dwell + dt + 1e-12
        assert abs(sw["t_resume"] / dt - round(sw["t_resume"] / dt)) < 1e-9  # on the grid
        assert (sw["from_mode"], sw["to_mode"]) == (int(traj.mode[k - 1]), int(traj.mode[k]))
        np.testing.assert_allclose([sw["pose"][c] for c in ("x", "y", "z", "alpha")], traj.pose[k], atol=1e-9)
    for seg in rep["segments"]:
        rows = (traj.segment == seg["index"]) & (traj.lock_change == 0)
        assert traj.t[rows][0] == pytest.approx(seg["t_start"] + dt * (seg["index"] > 0), abs=1e-12)
        assert set(traj.mode[traj.segment == seg["index"]]) == {seg["mode"]}
    assert rep["duration"] == pytest.approx(traj.t[-1])
    assert rep["verification"]["ok"] and rep["verification"]["certified"]
    assert verify_trajectory(ROBOT, p.request, traj, certify=True, dt=dt).certified


@pytest.mark.parametrize("start,goal", [
    (Waypoint(1, [0.0, 0.0, 0.0]), Waypoint(2, [0.0, 0.0, 0.0])),   # a pure switch 1 -> 2
    (Waypoint(4, [0.0, 0.0, 0.0]), Waypoint(3, [0.0, 0.0, 0.0])),   # a pure switch 4 -> 3
    (Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(2, [0.1, 0.0, 0.2])),   # a zero move
    (Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(2, [0.1 + 1e-7, 0.0, 0.2])),  # a tiny move
])
def test_edge_cases_plan(start, goal, recwarn):
    req = PlanRequest(start, goal, LIMITS)
    p = plan(ROBOT, req)
    traj = p.trajectory()
    assert len(traj) >= 1 and verify_trajectory(ROBOT, p.request, traj).ok
    np.testing.assert_allclose(traj.pose[-1], ROBOT.to_full(goal.mode, goal.pose), atol=1e-9)
    if start.mode != goal.mode:
        assert traj.duration >= req.transitions.dwell and {int(m) for m in traj.mode} == {int(start.mode), int(goal.mode)}
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


@pytest.mark.parametrize("start,goal", [
    ("{mode: 1, pose: {x: 0, y: 0, z: 0}}", "{mode: 2, pose: {x: 0, y: 0, alpha: 0}}"),
    ("{mode: 4, pose: {y: 0, z: 0, alpha: 0}}", "{mode: 3, pose: {x: 0, y: 0, alpha: 0}}"),
    ("{mode: 2, pose: {x: 0.1, y: 0, alpha: 0.2}}", "{mode: 2, pose: {x: 0.1, y: 0, alpha: 0.2}}"),
    ("{mode: 2, pose: {x: 0.1, y: 0, alpha: 0.2}}", "{mode: 2, pose: {x: 0.1000001, y: 0, alpha: 0.2}}"),
])
def test_edge_cases_exit_0_with_valid_csvs(start, goal, tmp_path, capsys):
    from mmpr import plan as cli
    from mmpr.verify import main as verify
    scn = tmp_path / "s.yaml"
    scn.write_text(f"limits: {{max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}}\n"
                   f"start: {start}\ngoal: {goal}\n")
    csv = tmp_path / "s.csv"
    assert cli.main([str(scn), "-o", str(csv)]) == 0
    err = capsys.readouterr().err
    assert "Warning" not in err and "not certified" not in err
    assert verify([str(scn), str(csv), "--certify"]) == 0
