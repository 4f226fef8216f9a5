"""Every NLP solve is bounded: an iteration cap and a wall-time budget (PlannerOptions
max_iterations, solve_time_budget). A reached cap is a failed attempt; a used-up budget ends
the plan at once with a SolverError (outcome LIMIT) naming the budget."""

from __future__ import annotations

import time

import pytest

from kinematics import Robot
from planner import Limits, PlannerOptions, PlanRequest, Waypoint, plan
from planner.errors import SolverError, SolverOutcome
from planner.optimiser import solve as chain

ROBOT = Robot()
REQ = PlanRequest(Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(2, [-0.1, 0.3, -0.3]), Limits(1.0, 5.0, 50.0))


def test_the_defaults_are_far_above_what_a_plan_needs():
    opts = PlannerOptions()
    assert opts.max_iterations == 300 and opts.solve_time_budget == 45.0 and opts.plan_time_budget == 60.0
    result = plan(ROBOT, REQ, PlannerOptions(shortcut=False))
    assert result.stats.solver["success"] and "fallback" not in result.stats.solver


def test_an_iteration_cap_fails_every_attempt_and_is_named():
    with pytest.raises(SolverError) as info:
        plan(ROBOT, REQ, PlannerOptions(shortcut=False, max_iterations=2))
    err = info.value
    assert err.outcome is SolverOutcome.LIMIT and err.time_budget is None
    assert err.status == "Maximum_Iterations_Exceeded"
    assert "iteration cap" in str(err) and "PlannerOptions.max_iterations" in str(err)


@pytest.mark.parametrize("solver", ["fatrop", "ipopt"])
def test_a_used_up_time_budget_ends_the_plan_and_is_named(solver, monkeypatch):
    monkeypatch.setattr(chain, "DEFAULT_SOLVER", solver)
    calls = []
    real = chain.solve

    def counted(*args, **kwargs):
        calls.append(kwargs["time_budget"])
        return real(*args, **kwargs)

    monkeypatch.setattr("planner.pipeline.solve", counted)
    # fatrop has no time limit of its own: capped at one iteration it fails, past the budget.
    opts = PlannerOptions(shortcut=False, solve_time_budget=1e-9, max_iterations=1 if solver == "fatrop" else 300)
    t0 = time.perf_counter()
    with pytest.raises(SolverError) as info:
        plan(ROBOT, REQ, opts)
    err = info.value
    assert err.outcome is SolverOutcome.LIMIT and err.time_budget == 1e-9
    assert err.status == chain.WALL_TIME_STATUS
    assert "solve time budget of 1e-09 s" in str(err) and "PlannerOptions.solve_time_budget" in str(err)
    assert calls == [1e-9], "no refinement nor other route after the budget is used up"
    assert time.perf_counter() - t0 < 30


def test_a_used_up_plan_budget_starts_no_further_solve(monkeypatch):
    """The plan's budget is checked before each solve: after one slow solve, none more."""
    real = chain.solve
    calls = []

    def slow(*args, **kwargs):
        calls.append(1)
        time.sleep(0.3)
        return real(*args, **kwargs)

    monkeypatch.setattr("planner.pipeline.solve", slow)
    with pytest.raises(SolverError) as info:  # capped: every attempt fails, refinements follow
        plan(ROBOT, REQ, PlannerOptions(shortcut=False, max_iterations=2, plan_time_budget=0.2))
    err = info.value
    assert calls == [1] and err.outcome is SolverOutcome.LIMIT and err.time_budget == 0.2
    assert "plan time budget of 0.2 s (PlannerOptions.plan_time_budget)" in str(err)


@pytest.mark.parametrize("budget, spent, given", [(45.0, 0.3, 45.0), (45.0, 1.5, 44.0), (45.0, 44.9, 1.0),
                                                  (0.5, 0.1, 0.5)])
def test_the_fallback_ipopt_gets_what_fatrop_left_of_the_budget(budget, spent, given, monkeypatch):
    seen = {}

    def fake_ipopt(problem, nlp, *, max_iter=None, time_budget=None):
        seen["budget"] = time_budget
        return chain.Solved(None, {"success": True, "t_wall_total": 1.0})

    monkeypatch.setattr(chain, "ipopt_backend", fake_ipopt)
    solved = chain.FatropBackend(time_budget=budget)._fallback(None, None, {"t_wall_total": spent}, spent)
    assert seen["budget"] == given
    assert solved.stats["time_budget"] == budget and solved.stats["t_wall_total"] == 1.0 + spent
