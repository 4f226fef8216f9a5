"""Online use: starts given by rho, moving starts, replanning mid-motion and stopping safely."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from kinematics import Robot
from planner import Limits, PlannerOptions, PlanningError, PlanRequest, Waypoint, plan
from mmpr.plan import main
from planner.errors import StartStateError
from planner.online import replan, splice, state_at, stop, stopped
from planner.pipeline import StopKind
from planner.model.problem import ActuatorStart, AmbiguousStartError
from planner.edge.scenario import Scenario, ScenarioError
from planner.checks.verification import dk_candidates, verify_motion, verify_trajectory

ROBOT = Robot()
LIMITS = Limits(1.0, 5.0, 50.0)
SIGMA = (1, 1, 1)
MOVES = {1: ([0.1, 0.0, 0.05], [-0.1, 0.2, 0.15]), 2: ([0.1, 0.0, 0.2], [-0.1, 0.2, -0.1]),
         3: ([0.05, 0.0, 0.1], [-0.1, 0.15, -0.2]), 4: ([0.0, 0.1, 0.1], [0.2, 0.3, -0.1])}
TWO_SOLUTIONS = [0.9697, 0.9950, 0.5979]  # mode 2: alpha ~ 0.1 and ~ -2.64, both in (1, 1, 1)


def _moving_start(mode: int, rng, scale: float = 0.5) -> ActuatorStart:
    pose = np.array(MOVES[mode][0])
    v = rng.uniform(-scale, scale, 3) * LIMITS.max_velocity
    a = rng.uniform(-scale, scale, 3) * LIMITS.max_acceleration
    return ActuatorStart.from_rho(ROBOT, mode, ROBOT.ik(mode, pose, SIGMA), SIGMA, v, a, hint=pose)


# -- moving starts ----------------------------------------------------------------------------------
@pytest.mark.parametrize("shortcut", [True, False], ids=["shortcut", "nlp"])
@pytest.mark.parametrize("mode", [1, 2, 3, 4])
def test_moving_start_is_the_first_row_exactly(mode, shortcut):
    start = _moving_start(mode, np.random.default_rng(100 + mode))
    result = plan(ROBOT, PlanRequest(start, Waypoint(mode, MOVES[mode][1]), LIMITS),
                  PlannerOptions(shortcut=shortcut))
    assert result.verification.ok and result.verification.certified
    traj = result.trajectory()
    np.testing.assert_array_equal(traj.rho[0], start.rho)
    np.testing.assert_array_equal(traj.v[0], start.velocity)
    np.testing.assert_array_equal(traj.a[0], start.acceleration)
    assert np.abs(traj.v[-1]).max() == 0.0 and np.abs(traj.a[-1]).max() == 0.0
    # what is written passes the CSV verifier too (rows consistent with |jerk| <= j_max from row 0)
    assert verify_trajectory(ROBOT, result.request, traj).ok
    # ... which also holds the first row to the start's state
    at_rest = replace(result.request, start=replace(start, velocity=np.zeros(3), acceleration=np.zeros(3)))
    assert "rest" in verify_trajectory(ROBOT, at_rest, traj).checks
    if not shortcut:
        assert result.optimised[0] is not None  # the NLP's segment, followed by Ruckig from the state


def test_the_verifier_expects_the_start_state():
    start = _moving_start(2, np.random.default_rng(7))
    result = plan(ROBOT, PlanRequest(start, Waypoint(2, MOVES[2][1]), LIMITS))
    req = result.request
    at_rest = replace(req, start=Waypoint(2, start.pose))
    assert "rest" in verify_motion(ROBOT, at_rest, result.motion).checks
    other_v = replace(req, start=replace(start, velocity=start.velocity * (1 + 1e-6)))
    assert "rest" in verify_motion(ROBOT, other_v, result.motion).checks
    moved = replace(req, start=replace(start, rho=start.rho + 1e-5))
    assert "start" in verify_motion(ROBOT, moved, result.motion).checks
    assert verify_motion(ROBOT, req, result.motion).ok


def test_a_state_beyond_the_limits_or_that_cannot_stop_is_a_planning_error():
    pose = np.array(MOVES[2][0])
    rho = ROBOT.ik(2, pose, SIGMA)
    fast = ActuatorStart.from_rho(ROBOT, 2, rho, SIGMA, [1.2, 0, 0], [0, 0, 0], hint=pose)
    with pytest.raises(StartStateError, match=r"start.velocity\[0\] = 1.2 is beyond its limit 1"):
        plan(ROBOT, PlanRequest(fast, Waypoint(2, MOVES[2][1]), LIMITS))
    # full speed towards the end of a stroke 1 cm away: no jerk-limited stop keeps it
    lim = Limits(1.0, 5.0, 50.0, stroke=[(float(rho[0]) - 0.01, 3.0), (-3.0, 3.0), (-3.0, 3.0)])
    rushing = ActuatorStart.from_rho(ROBOT, 2, rho, SIGMA, [-0.9, -0.9, -0.9], [0, 0, 0], hint=pose)
    with pytest.raises(StartStateError, match="cannot be brought to rest inside the margins and limits.*stroke"):
        plan(ROBOT, PlanRequest(rushing, Waypoint(2, MOVES[2][1]), lim))


# Mode 2 at 0.9 of the velocity limit towards a det A = 0 curve where the start's DK branch
# ends: Ruckig's brake leaves the workspace 0.038 s in, and so does every motion (reach box).
RUSHING_POSE, RUSHING_V = np.array([0.1115, 0.0, -0.4798]), np.array([0.9, 0.0251, 0.0288])


def _rushing(scale: float = 1.0) -> PlanRequest:
    rho = ROBOT.ik(2, RUSHING_POSE, SIGMA)
    start = ActuatorStart.from_rho(ROBOT, 2, rho, SIGMA, RUSHING_V * scale, [0, 0, 0], hint=RUSHING_POSE)
    return PlanRequest(start, Waypoint(2, [0.0, 0.1, 0.0]), LIMITS)


def test_a_state_that_cannot_stop_is_proved_so_before_any_nlp_solve(monkeypatch):
    import planner.pipeline as pipeline
    solves = []
    real = pipeline._solve_chain
    monkeypatch.setattr(pipeline, "_solve_chain", lambda *a, **k: solves.append(1) or real(*a, **k))
    with pytest.raises(StartStateError) as info:
        plan(ROBOT, _rushing())
    err = info.value
    assert err.proved and err.nlp_solves == 0 and not solves
    assert err.closest == "Ruckig's brake" and err.check == "working_mode"
    msg = str(err)
    assert "proved before any NLP solve" in msg and "no pose there keeps the working mode [1, 1, 1]" in msg
    assert "the closest stop tried: Ruckig's brake (0.28 s) fails 0.03787 s in" in msg
    assert "no DK solution of working mode [1, 1, 1] remains on the start's branch" in msg


def test_a_stoppable_start_whose_brake_fails_near_there_still_plans():
    # the same direction at 0.5 of the limit: the brake still leaves the workspace, yet a
    # motion that turns away stops; the early verdict must find no proof
    from planner.profile.moving_start import start_verdict
    req = _rushing(0.5 / 0.9)
    verdict = start_verdict(ROBOT, replace(req, margins=req.margins.resolve(ROBOT)))
    assert not verdict.stoppable and verdict.proof is None and verdict.witnesses + (verdict.boxes > 0) >= 1
    assert verdict.closest.name == "Ruckig's brake" and verdict.closest.check == "working_mode"
    result = plan(ROBOT, req)
    assert result.verification.ok and result.verification.certified and result.optimised[0] is not None


def test_without_a_proof_the_nlp_time_of_a_start_state_is_bounded():
    # no proof exists here (the reach box straddles the curve), and the NLP needs seconds to
    # fail: the budget ends it, saying it is no proof and which stop came closest
    rho = ROBOT.ik(2, np.array([0.4408, 0.0, 0.2643]), SIGMA)
    start = ActuatorStart.from_rho(ROBOT, 2, rho, SIGMA, [0.9, -0.4589, 0.1267], [0, 0, 0], hint=[0.4408, 0.0, 0.2643])
    with pytest.raises(StartStateError) as info:
        plan(ROBOT, PlanRequest(start, Waypoint(2, [0.0, 0.1, 0.0]), LIMITS), PlannerOptions(start_state_budget=0.05))
    err = info.value
    assert not err.proved and err.nlp_solves >= 1 and err.closest == "Ruckig's brake"
    assert "within PlannerOptions.start_state_budget = 0.05 s" in str(err) and "not a proof" in str(err)
    assert "the closest stop tried: Ruckig's brake" in str(err)
    for bad in (0, -1.0, float("nan"), True):
        with pytest.raises(ValueError, match="start_state_budget"):
            PlannerOptions(start_state_budget=bad)


def test_an_unstoppable_start_exits_3_saying_why(tmp_path, capsys):
    path = tmp_path / "fast.yaml"
    path.write_text(BASE + f"start: {{mode: 2, rho: {TWO_SOLUTIONS}, velocity: [1.5, 0, 0], "
                           f"pose: {{x: 0.05, y: 0.0, alpha: 0.1}}}}\n")
    out = tmp_path / "fast.csv"
    assert main([str(path), "-o", str(out)]) == 3
    err = capsys.readouterr().err
    assert "StartStateError" in err and "start.velocity[0] = 1.5 is beyond its limit 1" in err
    assert not out.exists()
    rho = ROBOT.ik(2, RUSHING_POSE, SIGMA).tolist()
    path.write_text(BASE + f"start: {{mode: 2, rho: {rho}, velocity: {RUSHING_V.tolist()}, "
                           f"pose: {{x: 0.1115, y: 0.0, alpha: -0.4798}}}}\n")
    assert main([str(path), "-o", str(out)]) == 3
    err = capsys.readouterr().err
    assert "StartStateError" in err and "proved before any NLP solve" in err
    assert "the closest stop tried: Ruckig's brake" in err and "no DK solution of working mode" in err
    assert not out.exists()


# -- starts given by rho ----------------------------------------------------------------------------
BASE = ("limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}\n"
        "goal: {mode: 2, pose: {x: -0.1, y: 0.2, alpha: 0.3}}\n")


def test_rho_start_with_one_solution_needs_no_hint():
    rho = ROBOT.ik(1, np.array(MOVES[1][0]), SIGMA)
    assert np.isfinite(dk_candidates(ROBOT, 1, rho[None], SIGMA)[0]).all(axis=1).sum() == 1
    text = BASE.replace("mode: 2, pose: {x: -0.1, y: 0.2, alpha: 0.3}", "mode: 1, pose: {x: -0.1, y: 0.2, z: 0.15}")
    _, req = Scenario.from_text(text + f"start: {{mode: 1, rho: {rho.tolist()}}}\n").to_request()
    np.testing.assert_allclose(req.start.pose, MOVES[1][0], atol=1e-12)
    np.testing.assert_array_equal(req.start.rho, rho)


def test_rho_start_with_two_solutions_takes_the_hint_or_is_an_input_error(tmp_path, capsys):
    cands = dk_candidates(ROBOT, 2, np.array([TWO_SOLUTIONS]), SIGMA)[0]
    assert np.isfinite(cands).all(axis=1).sum() == 2
    for hint, alpha in ((0.1, 0.0998), (-2.6, -2.6411)):
        _, req = Scenario.from_text(BASE + f"start: {{mode: 2, rho: {TWO_SOLUTIONS}, "
                                           f"pose: {{x: 0.05, y: 0.0, alpha: {hint}}}}}\n").to_request()
        assert req.start.pose[2] == pytest.approx(alpha, abs=1e-4)
    with pytest.raises(AmbiguousStartError) as err:
        ActuatorStart.from_rho(ROBOT, 2, TWO_SOLUTIONS, SIGMA)
    assert err.value.candidates.shape == (2, 3)
    path = tmp_path / "ambiguous.yaml"
    path.write_text(BASE + f"start: {{mode: 2, rho: {TWO_SOLUTIONS}, velocity: [0.3, -0.2, 0.25]}}\n")
    out = tmp_path / "out.csv"
    assert main([str(path), "-o", str(out)]) == 2
    msg = capsys.readouterr().err
    assert "start.pose" in msg and "alpha: 0.0998" in msg and "alpha: -2.641" in msg
    assert not out.exists()
    with pytest.raises(ScenarioError, match="start.rho: no direct-kinematics solution"):
        Scenario.from_text(BASE + "start: {mode: 2, rho: [5, 5, 0]}\n")
    with pytest.raises(ScenarioError, match="start: velocity and acceleration need rho"):
        Scenario.from_text(BASE + "start: {mode: 2, velocity: [0.1, 0, 0], pose: {x: 0, y: 0, alpha: 0}}\n")


def test_the_issue_yaml_plans_from_its_moving_state(tmp_path):
    path = tmp_path / "moving.yaml"
    path.write_text(BASE + "start: {mode: 2, rho: [0.9697, 0.9950, 0.5979], velocity: [0.3, -0.2, 0.25],\n"
                           "        acceleration: [1.0, 0.5, -0.8], pose: {x: 0.05, y: 0.0, alpha: 0.1}}\n")
    out = tmp_path / "moving.csv"
    assert main([str(path), "-o", str(out), "-q"]) == 0
    row = np.loadtxt(out, delimiter=",", skiprows=1, max_rows=1)
    np.testing.assert_allclose(row[4:13], [0.9697, 0.9950, 0.5979, 0.3, -0.2, 0.25, 1.0, 0.5, -0.8], atol=1e-9)


# -- replanning and stopping ------------------------------------------------------------------------
@pytest.fixture(scope="module")
def plans():
    opts = PlannerOptions(warm_start=True)
    return [plan(ROBOT, PlanRequest(Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(4, [0.3, 0.2, -0.1]), LIMITS), opts),
            plan(ROBOT, PlanRequest(Waypoint(3, MOVES[3][0]), Waypoint(3, MOVES[3][1]), LIMITS), opts),
            plan(ROBOT, PlanRequest(Waypoint(1, MOVES[1][0]), Waypoint(1, MOVES[1][1]), LIMITS), opts)]


GOALS = {1: [Waypoint(1, [0.0, 0.1, 0.1]), Waypoint(2, [-0.1, 0.1, 0.1])],
         2: [Waypoint(2, [-0.1, 0.2, 0.3]), Waypoint(4, [0.2, 0.1, 0.1])],
         3: [Waypoint(3, [0.0, 0.1, 0.1]), Waypoint(4, [0.1, 0.2, 0.1])],
         4: [Waypoint(4, [0.1, 0.25, 0.0]), Waypoint(2, [0.05, 0.1, 0.1])]}


def test_replans_at_random_times_are_continuous_at_the_junction(plans):
    rng = np.random.default_rng(11)
    for old in plans:
        for t in rng.uniform(0.0, old.duration, 2):
            here = state_at(old, t)
            for goal in GOALS[int(here.mode)]:
                new = replan(old, t, goal)
                assert new.verification.ok
                _, rho, v, a, _ = new.motion.state(np.array([0.0]))
                _, rho_o, v_o, a_o, _ = old.motion.state(np.array([t]))
                for x, y in ((rho, rho_o), (v, v_o), (a, a_o)):
                    np.testing.assert_allclose(x, y, rtol=0, atol=1e-9)
                joined = splice(old, t, new)
                assert joined.verification.ok
                assert len(joined.optimised) == len(joined.segments)
                tr = joined.trajectory()
                assert verify_trajectory(ROBOT, joined.request, tr).ok  # no jump a 1 ms row could see
                assert int(tr.mode[-1]) == int(goal.mode)


def test_stops_from_random_states_never_cross_a_margin(plans):
    rng = np.random.default_rng(5)
    kinds = set()
    for old in plans:
        eps_a, eps_b = old.request.margins.det_a, old.request.margins.det_b
        for t in rng.uniform(0.0, old.duration, 3):
            halt = stop(old, t)
            kinds.add(halt.stats.stop)
            here = state_at(old, t)
            first = halt.motion.state(np.array([0.0]))
            np.testing.assert_array_equal(first[1][0], here.rho)
            np.testing.assert_array_equal(first[2][0], here.velocity)
            joined = splice(old, t, halt)
            ver = joined.verification
            assert ver.ok and ver.certified
            for seg, cert in zip(joined.segments, ver.certified_margins()):
                assert cert[0] >= eps_a[seg.mode] and cert[1] >= eps_b[seg.mode]
            tr = joined.trajectory()
            assert np.abs(tr.v[-1]).max() == 0.0 and np.abs(tr.a[-1]).max() == 0.0
    assert "brake" in kinds  # Ruckig's brake passed somewhere


def test_replan_and_stop_during_a_switch_dwell(plans):
    old = plans[0]  # 2 -> 4 through the home pose, 0.5 s at rest there
    t = 0.5 * (old.motion.starts[0] + old.segments[0].T + old.motion.starts[1])
    here = state_at(old, t)
    assert not here.moving and int(here.mode) == 2
    halt = stop(old, t)
    assert halt.stats.stop is StopKind.BRAKE and halt.duration == 0.0
    joined = splice(old, t, halt)
    assert joined.verification.ok and joined.duration <= old.motion.starts[1]
    new = splice(old, t, replan(old, t, Waypoint(4, [0.2, 0.1, 0.1])))
    assert new.verification.ok and new.modes == [2, 2, 4]
    tr = new.trajectory()
    switch = int(np.argmax(tr.mode == 4))  # the mode changes on the arrival at rest: a lock_change run
    locks = np.flatnonzero(tr.lock_change)
    assert locks[0] == switch and np.abs(tr.v[locks]).max() == 0.0
    assert tr.t[locks[-1]] - tr.t[locks[0]] >= 0.5 - 1e-9  # the dwell, before the new mode moves


def test_stop_falls_back_when_the_brake_leaves_the_workspace():
    # mid-way through this mode-2 move the per-actuator brake takes the legs out of reach
    old = plan(ROBOT, PlanRequest(Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(2, [-0.1, 0.2, 0.3]), LIMITS))
    halt = stop(old, 0.2)
    assert halt.stats.stop in (StopKind.TO_REST, StopKind.TAIL) and halt.verification.ok
    # never slower than going on to the end of the segment, which is at rest
    assert halt.duration <= old.duration - 0.2 + 1e-9
    assert splice(old, 0.2, halt).verification.ok


def test_stop_at_on_the_command_line(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}\n"
                    "start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}\n"
                    "goal: {mode: 4, pose: {y: 0.3, z: 0.2, alpha: -0.1}}\n")
    full, cut = tmp_path / "full.csv", tmp_path / "cut.csv"
    assert main([str(path), "-o", str(full), "-q"]) == 0
    assert main([str(path), "-o", str(cut), "-q", "--stop-at", "0.1"]) == 0
    a = np.loadtxt(full, delimiter=",", skiprows=1)
    b = np.loadtxt(cut, delimiter=",", skiprows=1)
    n = int(np.searchsorted(a[:, 0], 0.1 - 1e-12))
    # the same motion up to T (each put on the grid on its own: to the grid's change, 1e-5 l)
    np.testing.assert_allclose(a[:n, 4:7], b[:n, 4:7], atol=1e-5)
    assert len(b) < len(a) and np.abs(b[-1, 7:13]).max() == 0.0  # then stopped, at rest
    assert main([str(path), "-o", str(tmp_path / "never.csv"), "--stop-at", "nan"]) == 2
    assert not (tmp_path / "never.csv").exists()
    result = plan(*Scenario.from_yaml(path).to_request())
    assert stopped(result, result.duration + 1.0) is result
    with pytest.raises(ValueError, match="stop-at"):
        stopped(result, -0.5)


def test_replan_reports_why_it_cannot(plans):
    with pytest.raises(PlanningError, match="goal"):
        replan(plans[1], 0.1, Waypoint(3, [3.0, 0.1, 0.0]))  # x = 3 l: no leg reaches it


def test_replan_stop_and_splice_take_a_time_of_the_motion(plans):
    old = plans[1]
    goal = Waypoint(3, [0.0, 0.1, 0.1])
    valid = rf"^t: must be a time in \[0, {old.duration!r}\] s \(the plan's duration\), got "
    for bad in (-1, -1e-12, old.duration + 1e-9, 1e9, float("inf"), float("-inf"), float("nan")):
        with pytest.raises(ValueError, match=valid):
            stop(old, bad)
        with pytest.raises(ValueError, match=valid):
            replan(old, bad, goal)
    halt = stop(old, 0.1)
    with pytest.raises(ValueError, match=valid):
        splice(old, old.duration * 2, halt)
    with pytest.raises(ValueError, match=valid + "'soon'"):
        stop(old, "soon")
    # t = duration: the end of the motion, at rest at the goal
    end = stop(old, old.duration)
    assert end.duration == 0.0 and end.verification.ok
    np.testing.assert_allclose(end.request.start.pose, old.request.goal.pose, atol=1e-9)
    again = replan(old, old.duration, goal)
    assert again.verification.ok
    assert splice(old, old.duration, again).verification.ok
    assert stop(old, 0) is not None  # t = 0, the start, is a time of the motion too


def test_stop_at_beyond_the_end_writes_the_whole_motion(tmp_path, capsys):
    """--stop-at T is a time >= 0 s (else exit 2 naming --stop-at, tests/commands/test_cli_bad_input.py);
    T at or after the end writes the whole motion, as documented."""
    path = tmp_path / "s.yaml"
    path.write_text("limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}\n"
                    "start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}\n"
                    "goal: {mode: 2, pose: {x: -0.1, y: 0.2, alpha: -0.1}}\n")
    full, late = tmp_path / "full.csv", tmp_path / "late.csv"
    assert main([str(path), "-o", str(full), "-q"]) == 0
    assert main([str(path), "-o", str(late), "-q", "--stop-at", "1e9"]) == 0
    assert late.read_bytes() == full.read_bytes()
    assert main([str(path), "-o", str(tmp_path / "never.csv"), "--stop-at=-1"]) == 2
    assert "--stop-at" in capsys.readouterr().err and not (tmp_path / "never.csv").exists()
