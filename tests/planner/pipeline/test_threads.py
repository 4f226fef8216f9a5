"""The cached problems are immutable in what they return (issue 19): `plan` depends on its
arguments only, not on what the process planned before, and `plan` from several threads at
once returns exactly the sequential results (the solvers are built and called under locks)."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import fields, replace
from pathlib import Path

import numpy as np
import pytest

from planner.edge.scenario import Scenario
from planner.model.problem import Waypoint
from planner.optimiser.solve import ipopt_backend
from planner import pipeline
from planner.pipeline import PlannerOptions, plan
from planner.model.trajectory import Trajectory

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"
NLP = PlannerOptions(shortcut=False)


def _request(name: str):
    return Scenario.from_yaml(SCENARIOS / f"{name}.yaml").to_request()


def _jobs():
    """(name, robot, request, options): fatrop, IPOPT and warm-start NLPs, in one mode and across
    modes (2-4 home, 2-3), the time-optimal shortcut, and another robot; three of them twice, so
    that two threads solve with the same solver at once."""
    jobs = [("bounds-and-scaling", PlannerOptions()),  # 2 -> 4, fatrop
            ("mode3-move", PlannerOptions()),  # fatrop
            ("mode2-to-mode4", replace(NLP, backend=ipopt_backend)),
            ("mode2-to-mode3", replace(NLP, backend=ipopt_backend)),
            ("mode1-move", replace(NLP, warm_start=True)),
            ("aspect-change-mode2", PlannerOptions()),  # shortcut, 2 -> 1 -> 2
            ("other-robot", PlannerOptions()),
            ("mode3-move", PlannerOptions()),
            ("mode2-to-mode4", replace(NLP, backend=ipopt_backend)),
            ("mode2-to-mode4", NLP),  # fatrop, the signature of bounds-and-scaling, other bounds
            ("bounds-and-scaling", PlannerOptions())]
    return [(name, *_request(name), options) for name, options in jobs]


def _untimed(stats: dict) -> dict:
    """Solver statistics without the wall and CPU times (also those of a fallback's attempt)."""
    return {k: _untimed(v) if isinstance(v, dict) else v for k, v in stats.items() if not k.startswith("t_")}


def _fingerprint(p):
    """Everything a plan's user reads: the rows, the verdict, the route and statistics that do
    not measure time."""
    traj = p.trajectory(0.01)
    rows = {f.name: np.asarray(getattr(traj, f.name)) for f in fields(Trajectory)}
    ver = p.verification
    solver = _untimed(p.stats.solver)
    return rows, (ver.ok, ver.certified, ver.lines(), ver.min_margins()), \
        (p.status, p.stats.route, p.stats.attempts, p.stats.knots, p.duration, solver)


def _same(a, b) -> bool:
    rows_a, rest_a = a[0], a[1:]
    rows_b, rest_b = b[0], b[1:]
    return rows_a.keys() == rows_b.keys() and all(np.array_equal(rows_a[k], rows_b[k]) for k in rows_a) \
        and rest_a == rest_b


def test_plans_on_four_threads_are_the_sequential_plans():
    jobs = _jobs()
    sequential = [_fingerprint(plan(robot, req, opts)) for _, robot, req, opts in jobs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        futures = [pool.submit(plan, robot, req, opts) for _, robot, req, opts in jobs]
        threaded = [_fingerprint(f.result()) for f in futures]
    for (name, *_), s, t in zip(jobs, sequential, threaded):
        assert _same(s, t), name


def _a_b_a(options, b_name=None):
    robot, a = _request("mode3-move")
    if b_name is None:  # the same route signature: the same cached problem and solvers
        b = replace(a, goal=Waypoint(a.goal.mode, a.goal.pose + np.array([0.02, -0.02, 0.05])))
        robot_b = robot
    else:
        robot_b, b = _request(b_name)
    first = plan(robot, a, options)
    other = plan(robot_b, b, options)
    again = plan(robot, a, options)
    assert other.duration != first.duration
    return first, again


@pytest.mark.parametrize("options", [replace(NLP, backend=ipopt_backend),
                                     replace(NLP, backend=ipopt_backend, warm_start=True),
                                     replace(NLP, warm_start=True)],
                         ids=["IPOPT", "IPOPT warm start", "warm start"])
def test_a_then_b_then_a_gives_a_both_times(options):
    """B shares A's cached problem (same route signature): A's second plan starts from neither
    B's solution nor A's first, and IPOPT keeps nothing between solves."""
    first, again = _a_b_a(options)
    assert _same(_fingerprint(first), _fingerprint(again))


def test_a_then_b_then_a_with_fatrop_across_signatures():
    first, again = _a_b_a(NLP, "mode2-to-mode4")
    assert _same(_fingerprint(first), _fingerprint(again))


def test_a_solve_is_the_fresh_solve_whatever_was_solved_before():
    """A and B share a route signature and a stroke variant but not which bounds are finite; a
    fatrop instance keeps data of B that A's solve would read (33 iterations fresh, 37 after B),
    so each bound pattern has its own instance."""
    robot, a = _request("bounds-and-scaling")
    robot_b, b = _request("mode2-to-mode4")  # the same (2, 4) problem and stroke variant
    pipeline._problem.cache_clear()  # new solvers: A's first solve is a fresh process's
    first = plan(robot, a, NLP)
    plan(robot_b, b, NLP)
    again = plan(robot, a, NLP)
    assert _same(_fingerprint(first), _fingerprint(again))


def test_warm_starts_are_the_callers():
    """A plan returns its NLP solutions; a warm-started plan starts from those it is given, and
    from none it is not (whatever the process solved before)."""
    robot, a = _request("mode3-move")
    b = replace(a, goal=Waypoint(a.goal.mode, a.goal.pose + np.array([1e-3, -1e-3, 1e-3])))
    warm = replace(NLP, warm_start=True)
    first = plan(robot, a, warm)
    assert len(first.warm_starts) == 1 and not first.stats.solver["warm_start"]
    with pytest.raises(TypeError):
        first.warm_starts[next(iter(first.warm_starts))] = None  # read-only
    cold = plan(robot, b, warm)
    assert not cold.stats.solver["warm_start"] and cold.stats.solver["solver"] == "fatrop"
    hot = plan(robot, b, warm, warm_starts=first.warm_starts)
    assert hot.stats.solver["warm_start"] and hot.stats.solver["solver"] == "IPOPT"
    assert hot.stats.solver["iter_count"] < 10
    assert hot.duration == pytest.approx(cold.duration, rel=1e-6)
    unused = plan(robot, b, NLP, warm_starts=first.warm_starts)  # warm_start off: ignored
    assert _same(_fingerprint(unused), _fingerprint(plan(robot, b, NLP)))


@pytest.mark.slow
def test_smooth_plans_on_four_threads_ten_rounds_are_the_sequential_plans():
    """The NLP on every plan ('smooth': no time-optimal shortcut), both solvers, four threads,
    ten rounds: no crash, and every plan is its sequential self. (Requests of one route
    signature on fatrop are kept apart: see `test_fatrop_keeps_state_between_solves`.)"""
    from planner.model.problem import Objective

    jobs = []
    for name, options in (("mode3-move", PlannerOptions()), ("mode1-move", PlannerOptions()),
                          ("mode4-move", PlannerOptions()), ("mode2-to-mode4", replace(NLP, backend=ipopt_backend)),
                          ("mode2-to-mode3", replace(NLP, backend=ipopt_backend))):
        robot, req = _request(name)
        jobs.append((name, robot, replace(req, objective=Objective.SMOOTH), options))
    sequential = [_fingerprint(plan(robot, req, opts)) for _, robot, req, opts in jobs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        for round_ in range(10):
            futures = [pool.submit(plan, robot, req, opts) for _, robot, req, opts in jobs]
            for (name, *_), s, f in zip(jobs, sequential, futures):
                assert _same(s, _fingerprint(f.result())), (round_, name)


@pytest.mark.slow
def test_stops_and_replans_on_four_threads_are_the_sequential_ones():
    """`stop` and `replan` from states of one plan, on four threads at once: each is its
    sequential self."""
    from planner.online import replan, stop

    robot, req = _request("mode2-move")
    base = plan(robot, req)
    goal = Waypoint(req.goal.mode, req.goal.pose + np.array([0.01, -0.01, 0.02]))
    times = np.linspace(0.0, base.duration, 6)[1:-1]
    calls = [(stop, base, float(t)) for t in times] + [(replan, base, float(t), goal) for t in times]
    sequential = [_fingerprint(fn(*args)) for fn, *args in calls]
    with ThreadPoolExecutor(max_workers=4) as pool:
        for round_ in range(3):
            futures = [pool.submit(fn, *args) for fn, *args in calls]
            for k, (s, f) in enumerate(zip(sequential, futures)):
                assert _same(s, _fingerprint(f.result())), (round_, calls[k][0].__name__, calls[k][2])


def test_one_segment_problem_solved_on_four_threads_gives_the_sequential_solutions():
    """`SegmentProblem.solve` (without warm_start, which reads the instance's last solution)
    from several threads on one instance: each solution is its sequential self."""
    from kinematics import Mode, Robot
    from planner import Limits
    from planner.segment import SegmentProblem

    robot = Robot()
    problem = SegmentProblem(robot, Mode(2), knots=12)
    x0 = robot.home_pose(Mode(2))
    goals = [x0 + np.array([0.02 * k, 0.01 * (k % 3), 0.05 * (k - 2)]) for k in range(1, 7)]
    limits = Limits(1.0, 5.0, 50.0)
    sequential = [problem.solve(x0, g, limits) for g in goals]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threaded = [f.result() for f in [pool.submit(problem.solve, x0, g, limits) for g in goals]]
    for k, (s, t) in enumerate(zip(sequential, threaded)):
        assert s.check.ok and np.array_equal(s.rho, t.rho) and np.array_equal(s.j, t.j) and s.T == t.T, k


def test_a_plan_crosses_a_process_boundary_whole():
    """A plan pickles (a worker process's result, a plan sent to another): the unpickled plan
    writes the same rows, on its own grid and on one it never computed, keeps its warm starts
    read-only, and warm-starts the next plan as the original does."""
    import pickle

    robot, a = _request("mode3-move")
    b = replace(a, goal=Waypoint(a.goal.mode, a.goal.pose + np.array([1e-3, -1e-3, 1e-3])))
    warm = replace(NLP, warm_start=True)
    first = plan(robot, a, warm)
    first.trajectory()  # a cached grid motion travels too
    copy = pickle.loads(pickle.dumps(first))
    for dt in (None, 4e-3):
        mine, theirs = first.trajectory(dt), copy.trajectory(dt)
        assert np.array_equal(mine.t, theirs.t) and np.array_equal(mine.rho, theirs.rho)
        assert np.array_equal(mine.j, theirs.j)
    assert copy.duration == first.duration and copy.verification.certified == first.verification.certified
    assert dict(copy.warm_starts).keys() == dict(first.warm_starts).keys()
    with pytest.raises(TypeError):
        copy.warm_starts[next(iter(copy.warm_starts))] = None  # still read-only
    hot = plan(robot, b, warm, warm_starts=copy.warm_starts)
    assert hot.stats.solver["warm_start"] and hot.stats.solver["iter_count"] < 10
