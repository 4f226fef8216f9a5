"""Pass-through waypoints (`Waypoint.stop` False): passed at speed, never slower than the same
request at rest, verified and certified; the verifier's pass check fails when it should."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from kinematics import Robot
from planner import Limits, PlanRequest, Waypoint, plan
from planner.checks.verification import verify_trajectory
from planner.edge.scenario import Scenario
from planner.model.properties import Check

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"


@pytest.fixture(scope="module")
def mode2():
    """The shipped mode-2 scenario with three pass-through waypoints: (robot, request, the plan,
    the plan of the same request with every waypoint at rest, the rows at output.dt)."""
    scenario = Scenario.from_yaml(SCENARIOS / "mode2-pass-through.yaml")
    robot, req = scenario.to_request()
    fast, slow = plan(robot, req), plan(robot, req.at_rest())
    return robot, req, fast, slow, fast.trajectory(scenario.output.dt)


def test_mode2_pass_through_is_faster_than_at_rest_and_moves_at_every_waypoint(mode2):
    robot, req, fast, slow, rows = mode2
    assert len(req.waypoints) == 3 and not any(w.stop for w in req.waypoints)
    assert fast.duration < 0.9 * slow.duration  # 0.63 s against 1.37 s
    from planner.pipeline import least_duration
    assert 0 < least_duration(robot, req) <= fast.duration  # a bound for the pass-through motion too
    assert fast.verification.ok and fast.verification.certified
    assert len(fast.segments) == 1  # no stop between start and goal
    report = fast.report()
    assert [w["index"] for w in report["waypoints"]] == [0, 1, 2]
    times = [w["t"] for w in report["waypoints"]]
    assert all(w["speed"] > 0.05 for w in report["waypoints"]) and times == sorted(times)
    assert 0 < times[0] and times[-1] < report["duration"]
    # each pass is a row of the CSV, in the waypoint's actuator state
    for w, wp in zip(report["waypoints"], req.waypoints):
        k = int(round(w["t"] / fast.dt))
        assert abs(rows.t[k] - w["t"]) < 1e-9
        assert np.abs(rows.rho[k] - robot.ik(wp.mode, wp.pose, req.working_mode)).max() < 1e-9
        assert np.linalg.norm(rows.v[k]) == pytest.approx(w["speed"], rel=1e-6)


def test_the_rows_are_verified_and_certified_with_each_pass_found_between_rows(mode2):
    robot, req, fast, _, rows = mode2
    found = verify_trajectory(robot, req, rows, certify=True, dt=fast.dt)
    assert found.ok and found.certified, found.lines()
    assert [p.index for p in found.passes] == [0, 1, 2]
    assert all(p.speed > 0 and p.distance <= 1.0 for p in found.passes)
    # the pass check reads the cubics, not the rows: a pose between two rows is passed too
    t = 0.5 * (rows.t[200] + rows.t[201])
    full = fast.output().sample(robot, req.working_mode, np.array([t])).pose
    pose = robot.from_full(2, full)[0]
    assert np.abs(pose - robot.from_full(2, rows.pose[200:202])).min(axis=0).max() > 1e-5  # on no row
    between = replace(req, waypoints=(Waypoint(2, pose, stop=False), *req.waypoints))
    found = verify_trajectory(robot, between, rows, dt=fast.dt)
    assert found.ok, found.lines()
    assert [p.index for p in found.passes] == [0, 1, 2, 3] and abs(found.passes[0].t - t) < 1e-6


def test_a_plan_written_at_another_period_still_passes_every_waypoint(mode2):
    """The optimiser's pass states suit the grid they were planned for; on a 10 ms grid the
    request is planned again for it (`Plan.output`): the rows are verified and certified there,
    pass every waypoint in order, and are never faster than the plan's own."""
    robot, req, fast, slow, _ = mode2
    rows = fast.trajectory(0.01)
    found = verify_trajectory(robot, req, rows, certify=True, dt=0.01)
    assert found.ok and found.certified, found.lines()
    assert [p.index for p in found.passes] == [0, 1, 2]
    assert fast.duration - 1e-9 <= rows.t[-1] <= slow.trajectory(0.01).t[-1] + 1e-9


@pytest.mark.bites
def test_a_csv_that_misses_a_pass_through_waypoint_is_refused(mode2):
    robot, req, fast, _, rows = mode2
    off = req.waypoints[1].pose + np.array([0.0, 0.01, 0.0])  # 1e-2 l beside the path
    missed = replace(req, waypoints=(req.waypoints[0], Waypoint(2, off, stop=False), req.waypoints[2]))
    found = verify_trajectory(robot, missed, rows, dt=fast.dt)
    bad = [v for v in found.violations if v.check is Check.PASS]
    assert len(bad) == 1 and "waypoints[1]" in bad[0].detail and "never passed" in bad[0].detail
    assert bad[0].value > 1e3  # the nearest approach, in tolerances


@pytest.mark.bites
def test_a_csv_that_passes_the_waypoints_out_of_order_is_refused(mode2):
    robot, req, fast, _, rows = mode2
    w = req.waypoints
    swapped = replace(req, waypoints=(w[1], w[0], w[2]))
    found = verify_trajectory(robot, swapped, rows, dt=fast.dt)
    bad = [v for v in found.violations if v.check is Check.PASS]
    assert len(bad) == 1 and "waypoints[1]" in bad[0].detail and "out of order" in bad[0].detail


def test_rows_at_rest_at_a_pass_through_waypoint_pass_it(mode2):
    """The fallback: a pass-through waypoint reached at rest (a stop there) is passed."""
    robot, req, _, slow, _ = mode2
    found = verify_trajectory(robot, req, slow.trajectory(), dt=slow.dt)
    assert found.ok, found.lines()
    assert [p.speed for p in found.passes] == [0.0, 0.0, 0.0]


def test_no_faster_verified_motion_keeps_the_stops(mode2, monkeypatch):
    """When no merged motion exists (here: Ruckig finds no chain, and the optimiser's
    candidates are gone), the plan is the one at rest."""
    from planner.compose import pass_through
    from planner.profile import ruckig_stage

    robot, req, _, slow, _ = mode2
    monkeypatch.setattr(ruckig_stage, "through", lambda *a, **k: None)
    monkeypatch.setattr(pass_through, "_optimised", lambda *a, **k: [])
    got = plan(robot, req)
    assert got.duration == slow.duration and got.verification.ok and got.request.waypoints == req.waypoints
    assert all(w["speed"] == 0.0 and w["t"] is not None for w in got.report()["waypoints"])


def test_a_pass_through_waypoint_in_another_mode_is_a_value_error_naming_it():
    lim = Limits(1.0, 5.0, 50.0)
    start, goal = Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(2, [-0.1, 0.2, -0.1])
    with pytest.raises(ValueError, match=r"^waypoints\[1\]\.stop: .*mode 3, the stop before it in mode 2"):
        PlanRequest(start, goal, lim, waypoints=(Waypoint(2, [0, 0.1, 0]), Waypoint(3, [0, 0.1, 0], stop=False)))
    with pytest.raises(ValueError, match=r"^waypoints\[0\]\.stop: .*the stop after it in mode 4"):
        PlanRequest(start, Waypoint(4, [0.1, 0.1, 0]), lim, waypoints=(Waypoint(2, [0, 0.1, 0], stop=False),))
    with pytest.raises(ValueError, match=r"^goal\.stop"):
        PlanRequest(start, replace(goal, stop=False), lim)
    with pytest.raises(ValueError, match=r"^stop: must be True or False"):
        Waypoint(2, [0, 0.1, 0], stop=0)
    # in the mode of the stops around it (other stops may be elsewhere): accepted
    PlanRequest(start, Waypoint(4, [0.1, 0.1, 0]), lim,
                waypoints=(Waypoint(2, [0, 0.1, 0], stop=False), Waypoint(2, [0, 0.1, 0.1])))


def test_pass_through_in_a_cross_mode_plan():
    """The second shipped scenario: two pass-through waypoints in mode 4, then a stop and a
    switch to mode 1; faster than at rest, every pass at speed."""
    robot, req = Scenario.from_yaml(SCENARIOS / "mode4-pass-through-to-mode1.yaml").to_request()
    fast, slow = plan(robot, req), plan(robot, req.at_rest())
    assert fast.duration < slow.duration and fast.verification.certified
    ways = fast.report()["waypoints"]
    assert [w["stop"] for w in ways] == [False, False, True]
    assert ways[0]["speed"] > 0 and ways[1]["speed"] > 0 and ways[2]["speed"] == 0.0
    assert ways[0]["t"] < ways[1]["t"] < ways[2]["t"]
    rows = fast.trajectory()
    assert verify_trajectory(robot, req, rows, dt=fast.dt).ok


@pytest.mark.bites
def test_mmpr_verify_refuses_a_csv_that_misses_a_pass_through_waypoint(tmp_path, capsys):
    """The command: the written CSV passes against its scenario (--certify) and fails, exit 1
    naming the check and the waypoint, against one whose pass-through waypoint is elsewhere."""
    from mmpr import plan as cli
    from mmpr.verify import main as verify

    src = SCENARIOS / "mode2-pass-through.yaml"
    csv = tmp_path / "m.csv"
    assert cli.main([str(src), "-o", str(csv), "-q"]) == 0
    assert verify([str(src), str(csv), "--certify"]) == 0
    out = capsys.readouterr().out
    assert "pass-through waypoints passed: waypoints[0] at t = " in out
    moved = tmp_path / "moved.yaml"
    moved.write_text(src.read_text().replace("{x: 0.0, y: 0.1, alpha: 0.05}", "{x: 0.0, y: 0.12, alpha: 0.05}"))
    assert verify([str(moved), str(csv)]) == 1
    out = capsys.readouterr().out
    assert out.startswith("pass") and "waypoints[1] (pass-through) is never passed" in out


def test_actuators_that_turn_back_at_the_waypoints_bounce_instead_of_stopping():
    """Every actuator turns back at both waypoints: none stops there (each passes accelerating
    towards its next position, at v = 0 or overshooting a little), faster than stopping
    there; the rows pass both, in order."""
    lim = Limits(1.0, 5.0, 50.0)
    robot = Robot()
    zig = (Waypoint(3, [0.0, 0.08, 0.05], stop=False), Waypoint(3, [-0.05, 0.04, -0.1], stop=False))
    req = PlanRequest(Waypoint(3, [0.05, 0.0, 0.1]), Waypoint(3, [-0.1, 0.15, -0.2]), lim, zig)
    fast, slow = plan(robot, req), plan(robot, req.at_rest())
    assert fast.duration < 0.9 * slow.duration and fast.verification.certified  # 0.92 s against 1.14 s
    ways = fast.report()["waypoints"]
    assert all(w["acceleration"] > 1.0 for w in ways)  # u/s^2: not at rest
    found = verify_trajectory(robot, req, fast.trajectory(), certify=True, dt=fast.dt)
    assert found.ok and found.certified and [p.index for p in found.passes] == [0, 1]


def test_a_motion_stopped_after_its_first_stop_still_passes_the_waypoints_before_it():
    """`stopped` at 1.0 s, after the mode-4 scenario's stop: the rows (ending at rest at or
    after 1.0 s) are verified with the two pass-through waypoints before that stop found."""
    from planner.online import stopped

    robot, req = Scenario.from_yaml(SCENARIOS / "mode4-pass-through-to-mode1.yaml").to_request()
    assert req.waypoints_to_stop(1) == req.waypoints and req.waypoints_to_stop(0) == ()
    cut = stopped(plan(robot, req), 1.0)
    found = verify_trajectory(robot, req, cut.trajectory(), dt=cut.dt, stop_at=1.0)
    assert found.ok, found.lines()
    assert [p.index for p in found.passes] == [0, 1] and all(p.speed > 0 for p in found.passes)


def test_a_merged_motion_without_a_grid_motion_keeps_the_stops(mode2, monkeypatch):
    """The written motion decides: when the merged segment has no motion on the output grid,
    the plan is the one at rest (never a plan that cannot be written)."""
    from planner.errors import GridError
    from planner.model.properties import Check as C
    from planner.profile import grid

    robot, req, _, slow, _ = mode2

    def no_grid(seg, dt, limits, index):
        raise GridError("no grid motion", segment=index, check=C.GRID, dt=dt)

    monkeypatch.setattr(grid, "_passes_on_grid", no_grid)
    got = plan(robot, req)
    assert got.duration == slow.duration and got.verification.ok
    assert any("pass-through: no grid motion" in f for f in got.stats.failures)


def test_mmpr_view_marks_the_passes_of_the_rows_given_their_scenario(mode2, tmp_path):
    from mmpr.view import load_inputs
    from planner.checks.verification import trajectory_passes
    from planner.edge.writers import write_csv

    robot, req, fast, _, rows = mode2
    passes = trajectory_passes(robot, req, rows)
    assert [p.t for p in passes] == pytest.approx([w["t"] for w in fast.report()["waypoints"]], abs=1e-9)
    assert trajectory_passes(robot, req.at_rest(), rows) == []  # no pass-through waypoint: nothing
    csv = write_csv(rows, tmp_path / "m.csv")
    scene, _, _ = load_inputs(csv, SCENARIOS / "mode2-pass-through.yaml")
    assert scene.passes == pytest.approx([p.t for p in passes], abs=1e-12)
    assert load_inputs(csv, None)[0].passes == ()


@pytest.mark.bites
def test_a_junction_whose_state_jumps_is_refused(mode2):
    """The pass is a knot of its segment: a velocity there that the jerk before it does not
    lead to is a continuity violation at the pass's time."""
    from planner.checks.verification import Context, verify_segment

    robot, req, fast, _, _ = mode2
    seg = fast.motion.segments[0]
    k = seg.passes[1]
    v = seg.v.copy()
    v[k] += 1e-3
    found = verify_segment(Context.of(robot, req), replace(seg, v=v), seg.X[0])
    bad = [x for x in found.violations if x.check is Check.CONTINUITY]
    assert bad and min(abs(bad[0].t - seg.t[q]) for q in (k, k + 1)) < 1e-9  # arriving or leaving


def _heuristic(robot, req, base):
    """The pass-through plan of `req` from its at-rest plan `base` with the heuristic chains
    alone (no optimiser's candidates)."""
    from planner.compose.pass_through import pass_through

    return pass_through(robot, replace(req, margins=req.margins.resolve(robot)), base, certify=True, dt=base.dt)


def test_the_optimisers_junction_states_are_never_slower_than_the_heuristic_or_at_rest(mode2):
    """The optimiser leaves the junctions' state free (NodeKind.PASS): the plan is at least as
    fast as the heuristic chains alone and as the plan at rest, here clearly faster."""
    robot, req, fast, slow, _ = mode2
    heuristic = _heuristic(robot, req, slow)
    assert heuristic.verification.ok and fast.verification.certified
    assert fast.duration <= heuristic.duration + 1e-12 and fast.duration < slow.duration
    assert fast.duration < 0.95 * heuristic.duration  # 0.627 s against 0.716 s
    assert fast.output().duration <= heuristic.output().duration + 1e-12


def _jerk_cost(rows) -> float:
    """The integral of the squared jerk over the rows' intervals (each row's jerk holds to the next)."""
    return float(np.sum(np.diff(rows.t)[:, None] * rows.j[:-1] ** 2))


def test_a_smooth_pass_through_plan_is_the_optimisers():
    """With objective smooth the merged motion is the optimiser's (its segment kept in
    `optimised`), smoother than the heuristic's time-optimal chain, never slower than at rest;
    the rows are verified and pass the waypoints in order."""
    from planner.model.problem import Objective

    scenario = Scenario.from_yaml(SCENARIOS / "mode2-pass-through.yaml")
    robot, req = scenario.to_request()
    req = replace(req, objective=Objective.SMOOTH)
    smooth, slow = plan(robot, req), plan(robot, req.at_rest())
    heuristic = _heuristic(robot, req, slow)
    assert len(smooth.segments) == 1 and smooth.optimised[0] is not None  # the optimiser's motion
    assert heuristic.optimised[0] is None and len(heuristic.segments) == 1  # Ruckig's chain
    assert smooth.duration < slow.duration
    rows, rows_h = smooth.trajectory(), heuristic.trajectory()
    assert _jerk_cost(rows) < 0.5 * _jerk_cost(rows_h)
    found = verify_trajectory(robot, req, rows, certify=True, dt=smooth.dt)
    assert found.ok and found.certified, found.lines()
    assert [p.index for p in found.passes] == [0, 1, 2] and all(p.speed > 0.05 for p in found.passes)


def _random_request(rng: np.random.Generator) -> PlanRequest:
    """A mode-2 request from a start to a goal through 1-3 pass-through waypoints near the line
    between them (poses in the workspace region of the shipped mode-2 scenarios)."""
    start = np.array([rng.uniform(0.05, 0.12), rng.uniform(-0.02, 0.05), rng.uniform(-0.2, 0.2)])
    goal = np.array([rng.uniform(-0.12, -0.05), rng.uniform(0.15, 0.22), rng.uniform(-0.2, 0.2)])
    n = int(rng.integers(1, 4))
    ways = []
    for k in range(n):
        s = (k + 1) / (n + 1)
        pose = start + s * (goal - start) + rng.normal(0.0, [0.015, 0.015, 0.05])
        ways.append(Waypoint(2, pose, stop=False))
    return PlanRequest(Waypoint(2, start), Waypoint(2, goal), Limits(1.0, 5.0, 50.0), tuple(ways))


def test_random_pass_through_requests_are_verified_and_never_slower_than_at_rest():
    """A seeded random set: every returned motion's rows are verified (each waypoint passed, in
    order) and never slower than the same request at rest nor than the heuristic chains alone
    (on this set the optimiser's junction states are 0.3-12 % faster than the heuristic's)."""
    from planner.errors import PlanningError

    rng = np.random.default_rng(2222)
    robot, returned = Robot(), 0
    for trial in range(5):
        req = _random_request(rng)
        where = (f"trial {trial}: start {req.start.pose.tolist()}, goal {req.goal.pose.tolist()}, "
                 f"waypoints {[w.pose.tolist() for w in req.waypoints]}")
        try:
            got = plan(robot, req)
        except PlanningError:
            continue  # no motion returned (a stop out of reach): nothing to verify
        returned += 1
        slow = plan(robot, req.at_rest())
        assert got.duration <= min(slow.duration, _heuristic(robot, req, slow).duration) + 1e-12, where
        found = verify_trajectory(robot, req, got.trajectory(), certify=True, dt=got.dt)
        assert found.ok and found.certified, (where, found.lines())
        assert [p.index for p in found.passes] == list(range(len(req.waypoints))), where
    assert returned >= 3


def test_an_optimiser_that_fails_leaves_the_heuristic_chain(mode2, monkeypatch):
    """Without a solution of the chain NLP (here: every solve fails) the plan is the heuristic's."""
    from planner.compose import pass_through

    robot, req, _, slow, _ = mode2
    monkeypatch.setattr(pass_through, "_nlp_chain", lambda *a, **k: None)
    got = plan(robot, req)
    assert got.duration == pytest.approx(_heuristic(robot, req, slow).duration, abs=1e-12)
    assert got.verification.ok and got.optimised == [None] and got.duration < slow.duration


def test_a_merged_motion_that_fails_on_the_grid_leaves_the_heuristic_chain():
    """Planned for dt = 10 ms the optimiser's chain of the shipped mode-2 scenario has no
    motion on that grid as fast as the stops: the plan is the heuristic's chain (not the
    stops), never slower than it, and its failure is reported."""
    from planner import PlannerOptions

    robot, req = Scenario.from_yaml(SCENARIOS / "mode2-pass-through.yaml").to_request()
    options = PlannerOptions(output_dt=0.01)
    got, slow = plan(robot, req, options), plan(robot, req.at_rest(), options)
    heuristic = _heuristic(robot, req, slow)
    assert got.duration <= heuristic.duration + 1e-12 and got.duration < 0.7 * slow.duration
    assert got.output().duration <= heuristic.output().duration + 1e-12
    assert any(f.startswith("pass-through:") for f in got.stats.failures)
    found = verify_trajectory(robot, req, got.trajectory(), certify=True, dt=got.dt)
    assert found.ok and found.certified, found.lines()
