"""Task-space paths (`Waypoint.path`: a line or an arc): every CSV row within path_tolerance of
the path (measured here in closed form, not by the planner's own distance), certified; a path
across det A = 0 refused naming the path parameter; the verifier's path check fails when it
should; the scenario schema's errors name the field."""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from kinematics import Robot, wrap
from planner import Limits, PlanRequest, Waypoint, plan
from planner.model.problem import Margins
from planner.checks.verification import verify_motion, verify_trajectory
from planner.edge.csv_file import read_csv_file
from planner.edge.scenario import Scenario, ScenarioError
from planner.errors import PathError
from planner.model.path import Path as TaskPath, PathSpec, PathTolerance
from planner.model.properties import Check
from planner.profile import path_timing
from planner.search.timing import lower_bound

ROOT = Path(__file__).resolve().parents[3]
SCENARIOS = ROOT / "scenarios"


def _planned(name: str):
    scenario = Scenario.from_yaml(SCENARIOS / f"{name}.yaml")
    robot, req = scenario.to_request()
    from planner.pipeline import PlannerOptions
    result = plan(robot, req, PlannerOptions(output_dt=scenario.output.dt))
    return scenario, robot, result.request, result, result.trajectory(scenario.output.dt)


@pytest.fixture(scope="module")
def line4():
    return _planned("mode4-line")


@pytest.fixture(scope="module")
def arc2():
    return _planned("mode2-arc")


def _line_distance(p0: np.ndarray, p1: np.ndarray, poses: np.ndarray, tol: np.ndarray) -> np.ndarray:
    """Distance (in tolerances) of poses (m, 3) from the segment p0 -> p1 (mode coordinates,
    alpha the short way), in closed form: the projection in the tolerance-scaled metric."""
    d = p1 - p0
    d[2] = wrap(d[2])
    rel = poses - p0
    rel[:, 2] = wrap(rel[:, 2])
    a, b = d / tol, rel / tol
    s = np.clip(b @ a / (a @ a), 0.0, 1.0)
    off = b - s[:, None] * a
    return np.linalg.norm(off, axis=1)


def test_mode4_line_rows_stay_on_each_line_and_are_certified(line4):
    scenario, robot, req, result, rows = line4
    assert [wp.path.kind for wp in req.stops[1:]] == ["line", "line"]
    assert result.verification.ok and result.verification.certified
    tol = req.path_tolerance.per_coordinate(4, robot.geometry.l)
    assert tol.tolist() == [1e-5, 1e-5, 1e-5]
    poses = robot.from_full(4, rows.pose)
    for leg, (a, b) in enumerate(zip(req.stops[:-1], req.stops[1:])):
        sel = rows.segment == leg
        assert sel.sum() > 100
        dist = _line_distance(a.pose, b.pose, poses[sel], tol)
        assert dist.max() <= 1.0, dist.max()
        # it moves along the line, from one stop to the other (not only near it)
        assert np.abs(poses[sel][0] - a.pose).max() < 1e-9 and np.abs(poses[sel][-1] - b.pose).max() < 1e-7
    found = verify_trajectory(robot, req, rows, certify=True, dt=scenario.output.dt)
    assert found.ok and found.certified, found.lines()
    assert [f.stop for f in found.paths] == [1, 2]
    report = result.report()["paths"]
    assert [(p["stop"], p["kind"], p["segment"]) for p in report] == [("waypoints[0]", "line", 0), ("goal", "line", 1)]
    assert all(0 <= p["max_distance"] <= 1 and p["duration"] > 0.4 for p in report)
    # the distance is measured between rows too: several instants per row
    assert all(f.distance <= 1.0 and f.samples >= 3 * (rows.segment == f.segment).sum() for f in found.paths)


def test_mode2_arc_rows_stay_on_the_circle_with_alpha_linear_in_arc_length(arc2):
    scenario, robot, req, result, rows = arc2
    assert result.verification.ok and result.verification.certified
    start, goal = req.start.pose, req.goal.pose
    via = np.array(req.goal.path.via)
    assert np.allclose(via, [0.0, 0.1])
    poses = robot.from_full(2, rows.pose)
    # this arc is the upper half circle of radius 0.1 about the origin (x, y), alpha from 0.2 to -0.1
    r = np.hypot(poses[:, 0], poses[:, 1])
    theta = np.unwrap(np.arctan2(poses[:, 1], poses[:, 0]))  # 0 at the start, pi at the goal
    assert np.abs(r - 0.1).max() <= 1e-5
    assert abs(theta[0]) < 1e-9 and abs(theta[-1] - math.pi) < 1e-6
    assert (np.diff(theta) >= -1e-9).all()  # one way round, through the via point (y > 0)
    alpha_on_arc = start[2] + theta / math.pi * wrap(goal[2] - start[2])
    assert np.abs(wrap(poses[:, 2] - alpha_on_arc)).max() <= 1e-5
    assert abs(theta[len(theta) // 2] - math.pi / 2) < 0.5  # it passes the via point, half-way
    found = verify_trajectory(robot, req, rows, certify=True, dt=scenario.output.dt)
    assert found.ok and found.certified, found.lines()
    assert len(found.paths) == 1 and found.paths[0].distance <= 1.0


def test_the_time_law_is_faster_than_the_baseline_and_no_faster_than_the_actuator_bound(line4, arc2):
    for _, robot, req, result, _ in (line4, arc2):
        for q, path in req.paths():
            fn = path_timing.path_functions(robot, path, req.working_mode)
            base = path_timing.baseline_law(fn, req.limits)
            law = result.path_laws[q]
            assert law.solver == "ipopt"
            assert law.T < 0.95 * base  # 0.645 s against 0.781 s on mode4-line's first leg
            rho = robot.ik(path.mode, np.stack([path.start, path.end]), req.working_mode)
            assert law.T >= lower_bound(rho[0], rho[1], req.limits) * (1 - 1e-9)
            # no faster than the time-optimal law without a jerk limit (0.557 s, 0.396 s, 0.601 s)
            va = path_timing.va_bound(fn, req.limits)
            assert va <= law.T and va > 0.5 * law.T


def test_the_commands_write_rows_that_mmpr_verify_certifies(tmp_path):
    for name in ("mode4-line", "mode2-arc"):
        out = tmp_path / f"{name}.csv"
        done = subprocess.run([sys.executable, "-m", "mmpr.plan", str(SCENARIOS / f"{name}.yaml"), "-o", str(out),
                               "-q"], capture_output=True, text=True, cwd=ROOT)
        assert done.returncode == 0, done.stderr + done.stdout
        assert read_csv_file(out).problems == ()
        done = subprocess.run([sys.executable, "-m", "mmpr.verify", "--certify", str(SCENARIOS / f"{name}.yaml"),
                               str(out)], capture_output=True, text=True, cwd=ROOT)
        assert done.returncode == 0, done.stdout + done.stderr
        assert "paths followed" in done.stdout


def test_a_line_across_det_a_zero_is_refused_naming_the_path_parameter(tmp_path):
    path = SCENARIOS / "infeasible" / "line-across-singularity.yaml"
    robot, req = Scenario.from_yaml(path).to_request()
    with pytest.raises(PathError) as info:
        plan(robot, req)
    err = info.value
    assert err.stop == "goal" and err.check is Check.DET_A_MARGIN
    # the det A margin is crossed where |det A| falls to it, before the factor's zero at x = 0
    assert 0.05 < err.parameter < 0.5
    pose = TaskPath.between(3, req.start.pose, req.goal.path, req.goal.pose).pose(np.array([err.parameter]))[0]
    assert np.allclose(err.pose, pose)
    rho = robot.ik(3, pose, req.working_mode)
    assert float(robot.margins(3, pose, rho)[0]) == pytest.approx(req.margins.resolve(robot).det_a[3], rel=1e-6)
    assert f"s = {err.parameter:.6f}" in str(err) and "det A margin" in str(err)
    # with no det A margin the crossing of det A = 0 itself is refused, further along the line
    bare = replace(req, margins=Margins({3: 0.0}, robot=robot))
    with pytest.raises(PathError) as info:
        plan(robot, bare)
    crossing = info.value
    assert crossing.check in (Check.ASPECT, Check.DET_A_MARGIN) and err.parameter < crossing.parameter < 0.5
    rho = robot.ik(3, crossing.pose, req.working_mode)
    assert abs(float(robot.det_a(3, crossing.pose, rho))) < 1e-6
    # the command: exit 3, the parameter named, nothing written
    out = tmp_path / "x.csv"
    done = subprocess.run([sys.executable, "-m", "mmpr.plan", str(path), "-o", str(out)], capture_output=True,
                          text=True, cwd=ROOT)
    assert done.returncode == 3, done.stdout + done.stderr
    assert "path parameter s = 0.1" in done.stdout + done.stderr and not out.exists()


@pytest.mark.bites
def test_the_path_check_fails_rows_that_leave_the_path(arc2):
    scenario, robot, req, _, rows = arc2
    # the same stops, but a straight line asked for: the arc's rows are up to 0.1 l off it
    as_line = replace(req, goal=replace(req.goal, path=PathSpec.line()))
    found = verify_trajectory(robot, as_line, rows, dt=scenario.output.dt)
    bad = [v for v in found.violations if v.check is Check.PATH]
    assert len(bad) == 1 and "goal.path (line)" in bad[0].detail and "s = " in bad[0].detail
    assert bad[0].value > 1e3
    # the arc itself, with a tolerance below what the rows reach (a few 1e-10 l)
    tight = replace(req, path_tolerance=PathTolerance(1e-13, 1e-13))
    found = verify_trajectory(robot, tight, rows, dt=scenario.output.dt)
    assert [v.check for v in found.violations] == [Check.PATH]


@pytest.mark.bites
def test_the_path_check_fails_a_planned_motion_off_the_path(line4):
    _, robot, req, _, _ = line4
    # the same stops planned without their paths: Ruckig's straight lines in rho, not in the pose
    free = plan(robot, req.without_paths())
    found = verify_motion(robot, req, free.motion)
    bad = [v for v in found.violations if v.check is Check.PATH]
    assert len(bad) == 2 and {v.segment for v in bad} == {0, 1}
    assert found.paths and all(f.distance > 10 for f in found.paths)
    # a motion with a segment more between the stops is no path either
    assert verify_motion(robot, req, free.motion).ok is False


def test_the_library_rules_name_the_field():
    lim = Limits(1.0, 5.0, 50.0)
    a, b = Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(2, [-0.1, 0.0, -0.1])
    with pytest.raises(ValueError, match=r"^start\.path: the start has no stop"):
        PlanRequest(replace(a, path=PathSpec.line()), b, lim)
    with pytest.raises(ValueError, match=r"^goal\.path: a path stays in one mode"):
        PlanRequest(a, Waypoint(4, [0.0, 0.1, 0.0], path=PathSpec.line()), lim)
    with pytest.raises(ValueError, match=r"^goal\.path\.arc\.via: the via point is collinear"):
        PlanRequest(a, replace(b, path=PathSpec.arc([0.0, 0.0])), lim)
    with pytest.raises(ValueError, match=r"^goal\.path\.arc\.via: mode 2 arcs lie in x, y"):
        PlanRequest(a, replace(b, path=PathSpec.arc([0.0, 0.1, 0.0])), lim)
    with pytest.raises(ValueError, match=r"^waypoints\[1\]\.path: the waypoint before it is passed at speed"):
        PlanRequest(a, b, lim, waypoints=(Waypoint(2, [0.0, 0.05, 0.0], stop=False),
                                          Waypoint(2, [0.0, 0.1, 0.0], path=PathSpec.line())))
    with pytest.raises(ValueError, match=r"^waypoints\[0\]\.path: a pass-through waypoint \(stop: false\) cannot"):
        PlanRequest(a, b, lim, waypoints=(Waypoint(2, [0.0, 0.05, 0.0], stop=False, path=PathSpec.line()),))
    with pytest.raises(ValueError, match=r"^goal\.path: the stop is the stop before it"):
        PlanRequest(a, replace(a, path=PathSpec.line()), lim)
    turn = PlanRequest(a, Waypoint(2, [0.1, 0.0, -0.2], path=PathSpec.line()), lim)  # a turn on the spot is a path
    assert turn.paths()[0][1].length == 0.0 and turn.paths()[0][1].turn == pytest.approx(-0.4)
    with pytest.raises(ValueError, match=r"^path: must be 'line' or 'arc'"):
        PathSpec("circle")
    with pytest.raises(ValueError, match=r"^path\.arc\.via: an arc needs"):
        PathSpec("arc")
    with pytest.raises(ValueError, match=r"^path_tolerance\.angle: must be a finite number > 0"):
        PathTolerance(angle=0.0)


@pytest.mark.parametrize("goal, field, words", [
    ("{mode: 2, pose: {x: -0.1, y: 0.0, alpha: -0.1}, path: circle}", "goal.path", "must be 'line' or"),
    ("{mode: 2, pose: {x: -0.1, y: 0.0, alpha: -0.1}, path: {arc: {via: {x: 0.0, y: 0.1, alpha: 0.0}}}}",
     "goal.path.arc.via.alpha", "unknown key"),
    ("{mode: 2, pose: {x: -0.1, y: 0.0, alpha: -0.1}, path: {arc: {via: {x: 0.0}}}}", "goal.path.arc.via.y",
     "field required"),
    ("{mode: 2, pose: {x: -0.1, y: 0.0, alpha: -0.1}, path: {arc: {via: {x: 0.0, y: 0.0}}}}",
     "goal.path.arc.via", "collinear"),
    ("{mode: 2, pose: {x: -0.1, y: 0.0, alpha: -0.1}, path: {arc: {through: {x: 0.0, y: 0.1}}}}",
     "goal.path.arc.through", "unknown key"),
    ("{mode: 4, pose: {y: 0.1, z: 0.1, alpha: 0.0}, path: line}", "goal.path", "stays in one mode"),
])
def test_schema_errors_name_the_path_field(goal, field, words):
    text = ("limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}\n"
            "start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}\n" f"goal: {goal}\n")
    with pytest.raises(ScenarioError) as info:
        Scenario.from_text(text)
    issues = info.value.issues if hasattr(info.value, "issues") else []
    assert any(f == field and words in msg for f, msg in issues), issues


def test_schema_reads_path_tolerance_and_refuses_a_bad_one(tmp_path):
    base = ("limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}\n"
            "start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}\n"
            "goal: {mode: 2, pose: {x: -0.1, y: 0.0, alpha: -0.1}, path: line}\n")
    _, req = Scenario.from_text(base + "path_tolerance: {position: 2e-5}\n").to_request()
    assert req.path_tolerance == PathTolerance(2e-5, 1e-5)
    bad = tmp_path / "bad.yaml"
    bad.write_text(base + "path_tolerance: {position: -1}\n")
    done = subprocess.run([sys.executable, "-m", "mmpr.plan", str(bad), "-o", str(tmp_path / "x.csv")],
                          capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 2 and "path_tolerance.position" in done.stdout + done.stderr
    start_path = tmp_path / "start.yaml"
    start_path.write_text(base.replace("alpha: 0.2}}", "alpha: 0.2}, path: line}"))
    done = subprocess.run([sys.executable, "-m", "mmpr.plan", str(start_path), "-o", str(tmp_path / "y.csv")],
                          capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 2 and "start.path" in done.stdout + done.stderr
    assert not (tmp_path / "x.csv").exists() and not (tmp_path / "y.csv").exists()


def test_the_plot_and_the_viewer_draw_the_path(arc2):
    scenario, robot, req, _, rows = arc2
    from planner.edge.writers import plot_figure
    from viewer.html import build_figure
    from viewer.scene import Scene

    paths = [p for _, p in req.paths()]
    fig = plot_figure(rows, req.limits, req.margins, paths=paths)
    drawn = [line for ax in fig.axes for line in ax.get_lines() if line.get_gid() == "path"]
    assert len(drawn) == 1
    x, y = drawn[0].get_data()
    assert np.allclose(np.hypot(x, y), 0.1) and y.min() > -1e-12 and abs(y.max() - 0.1) < 1e-6  # the half circle
    assert len(plot_figure(rows, req.limits, req.margins).axes) == len(fig.axes) - 1  # the map only with a path
    scene = Scene.from_trajectory(rows, robot, paths=paths)
    (pts,) = scene.paths
    # the path runs through the platform point P of the first and the last row
    assert np.abs(pts[0] - scene.C[0, 1]).max() < 1e-9 and np.abs(pts[-1] - scene.C[-1, 1]).max() < 1e-6
    figure, _ = build_figure(scene, req.margins)
    traces = [tr for tr in figure.data if tr.name == "task-space path"]
    assert len(traces) == 1 and np.allclose(np.asarray(traces[0].x), pts[:, 0])


def test_a_path_out_of_the_pose_bounds_or_the_workspace_is_refused_where_it_leaves():
    lim = Limits(1.0, 5.0, 50.0)
    start, goal = Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(2, [-0.1, 0.0, -0.1], path=PathSpec.arc([0.0, 0.1]))
    robot = Robot()
    # the half circle of radius 0.1 reaches y = 0.05 at 30 degrees: s = 1/6
    bounded = PlanRequest(start, goal, lim, pose_bounds={"y": (-1.0, 0.05)})
    with pytest.raises(PathError) as info:
        plan(robot, bounded)
    assert info.value.check is Check.POSE_BOUND and info.value.parameter == pytest.approx(1 / 6, abs=1e-6)
    assert "pose_bounds.y" in str(info.value)
    # an arc through a via point far up: out of the legs' reach on the way
    far = PlanRequest(start, replace(goal, path=PathSpec.arc([0.0, 1.8])), lim)
    with pytest.raises(PathError) as info:
        plan(robot, far)
    err = info.value
    assert 0 < err.parameter < 0.5 and "reach" in str(err)
    path = TaskPath.between(2, start.pose, far.goal.path, goal.pose)
    before, after = path.pose(np.array([err.parameter - 1e-6, err.parameter + 1e-6]))
    assert np.isfinite(robot.ik(2, before)).all() and not np.isfinite(robot.ik(2, after)).all()


def test_a_path_plan_is_written_along_the_path_on_another_output_grid(arc2):
    scenario, robot, req, result, _ = arc2
    for dt in (0.004, 0.01):
        rows = result.trajectory(dt)
        assert np.allclose(np.diff(rows.t), dt)
        found = verify_trajectory(robot, req, rows, certify=True, dt=dt)
        assert found.ok and found.certified, found.lines()
        assert found.paths[0].distance <= 1.0


def _arc_distance(start, goal, poses, tol) -> np.ndarray:
    """Distance (in tolerances) of mode-2 poses (m, 3) from mode2-arc's half circle (radius 0.1
    about the origin, alpha linear in the angle from the start's to the goal's), in closed form
    (the radial and the alpha deviation at the pose's own angle: within 1e-3 of the nearest)."""
    theta = np.clip(np.unwrap(np.arctan2(poses[:, 1], poses[:, 0])), 0.0, math.pi)
    radial = np.hypot(poses[:, 0], poses[:, 1]) - 0.1
    alpha = wrap(poses[:, 2] - (start[2] + theta / math.pi * wrap(goal[2] - start[2])))
    return np.hypot(radial / tol[0], alpha / tol[2])


@pytest.mark.bites
def test_the_path_check_reads_the_cubics_between_the_rows(arc2):
    _, robot, req, result, _ = arc2
    # at 50 ms every row is on the arc (the spline through the path passes the rows), but the
    # cubics between them leave it by several tolerances
    rows = result.trajectory(0.05)
    tol = req.path_tolerance.per_coordinate(2, robot.geometry.l)
    assert _arc_distance(req.start.pose, req.goal.pose, robot.from_full(2, rows.pose), tol).max() <= 1.0
    found = verify_trajectory(robot, req, rows, dt=0.05)
    assert [v.check for v in found.violations] == [Check.PATH], found.lines()
    v = found.violations[0]
    assert v.value > 2.0 and np.abs(rows.t - v.t).min() > 5e-3  # off the path between two rows


def test_paths_join_the_legs_planned_without_one_across_a_mode_switch():
    text = """
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
waypoints:
  - {mode: 2, pose: {x: 0.05, y: 0.1, alpha: 0.0}}
  - {mode: 2, pose: {x: -0.05, y: 0.15, alpha: -0.1}, path: line}
  - {mode: 4, pose: {y: 0.1, z: 0.1, alpha: 0.0}}
goal: {mode: 4, pose: {y: 0.2, z: 0.2, alpha: -0.1}, path: {arc: {via: {y: 0.12, z: 0.17}}}}
"""
    scenario = Scenario.from_text(text)
    robot, req = scenario.to_request()
    result = plan(robot, req)
    # start -> wp0 (planned), wp0 -> wp1 (line), wp1 -> switch -> wp2 (planned), wp2 -> goal (arc)
    assert [int(m) for m in result.modes] == [2, 2, 2, 4, 4]
    assert result.verification.ok and result.verification.certified, result.verification.lines()
    assert [(f.stop, f.segment) for f in result.verification.paths] == [(2, 1), (4, 4)]
    rows = result.trajectory()
    found = verify_trajectory(robot, result.request, rows, certify=True, dt=scenario.output.dt)
    assert found.ok and found.certified, found.lines()
    assert all(f.distance <= 1.0 for f in found.paths)
    # the leg without a path is the pipeline's own plan of it: the same as planning it alone
    alone = plan(robot, PlanRequest(req.stops[0], replace(req.stops[1]), req.limits))
    assert result.segments[0].T == pytest.approx(alone.segments[0].T, rel=1e-12)


def test_a_path_after_legs_through_pass_through_waypoints():
    lim = Limits(1.0, 5.0, 50.0)
    robot = Robot()
    req = PlanRequest(Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(2, [-0.1, 0.15, -0.1], path=PathSpec.line()), lim,
                      waypoints=(Waypoint(2, [0.06, 0.05, 0.1], stop=False), Waypoint(2, [0.0, 0.08, 0.0])))
    result = plan(robot, req)
    assert result.verification.ok and result.verification.certified, result.verification.lines()
    (found,) = result.verification.paths
    assert found.stop == 3 and found.distance <= 1.0
    passes = result.verification.passes
    assert len(passes) == 1 and passes[0].index == 0 and passes[0].speed > 0.05  # passed at speed
    rows = result.trajectory()
    checked = verify_trajectory(robot, result.request, rows, certify=True, dt=result.dt)
    assert checked.ok and checked.certified, checked.lines()
    assert [p.index for p in checked.passes] == [0] and checked.paths[0].distance <= 1.0


def test_a_path_segment_changed_since_is_put_on_the_grid_as_any_other(arc2):
    _, _, _, result, _ = arc2
    seg = result.segments[0]
    assert seg.on_grid is not None and seg.on_grid.follows(seg)
    assert seg.on_grid(result.dt) is not None and seg.on_grid(result.dt).T == seg.T
    # a segment cut short (as online replanning does with its own SegmentResult, or by replace)
    # keeps the attribute but is another motion: the grid must not put the whole path back
    cut = replace(seg, t=seg.t[:100], X=seg.X[:100], rho=seg.rho[:100], v=seg.v[:100], a=seg.a[:100], j=seg.j[:99])
    assert not seg.on_grid.follows(cut)
    moved = replace(seg, rho=seg.rho + 1e-9)
    assert not seg.on_grid.follows(moved)
