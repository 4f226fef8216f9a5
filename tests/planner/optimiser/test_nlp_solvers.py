"""The stage-ordered NLP (planner.optimiser.stages) solved by fatrop is the chain NLP solved by IPOPT:
the same rows, the same optimum, and IPOPT takes over when fatrop fails."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from kinematics import Mode, Robot
from planner import Limits, PlannerOptions, PlanRequest, SegmentProblem, Transitions, Waypoint, plan
from planner.optimiser import solve as chain
from planner.optimiser.solve import FatropBackend, fatrop_backend, ipopt_backend
from planner.optimiser.nlp import Signature, build
from planner.optimiser.stages import build_stages

ROBOT = Robot()
LIMITS = Limits(1.0, 5.0, 50.0)
REL = 1e-6  # durations of the two solvers, relative

# Start and goal per mode, clear of the margins and in one aspect (two pairs per mode).
PAIRS = {1: [([0.1, 0.0, 0.2], [-0.2, 0.3, -0.1]), ([0.05, -0.1, 0.0], [0.15, 0.2, 0.1])],
         2: [([0.1, 0.0, 0.2], [-0.1, 0.3, -0.3]), ([0.0, -0.2, 0.5], [0.2, 0.1, -0.4])],
         3: [([0.05, -0.05, -0.2], [-0.1, 0.2, 0.3]), ([0.1, 0.1, 0.1], [-0.05, -0.2, -0.4])],
         4: [([0.1, 0.1, -0.3], [-0.2, 0.2, 0.4]), ([0.0, 0.0, 0.2], [0.2, -0.1, -0.5])]}


@pytest.mark.parametrize("mode", [1, 2, 3, 4])
def test_fatrop_and_ipopt_reach_the_same_duration_in_every_mode(mode, monkeypatch):
    monkeypatch.setattr(chain, "DEFAULT_SOLVER", "fatrop")
    seg = SegmentProblem(ROBOT, mode, knots=40)
    for a, b in PAIRS[mode]:
        fatrop = seg.solve(a, b, LIMITS)
        monkeypatch.setattr(chain, "DEFAULT_SOLVER", "ipopt")
        ipopt = seg.solve(a, b, LIMITS)
        monkeypatch.setattr(chain, "DEFAULT_SOLVER", "fatrop")
        assert fatrop.stats["solver"] == "fatrop" and "fallback" not in fatrop.stats
        assert ipopt.stats["solver"] == "IPOPT"
        assert fatrop.check.ok and ipopt.check.ok
        assert fatrop.T == pytest.approx(ipopt.T, rel=REL)
        assert fatrop.stats["t_wall_total"] > 0  # solver time is recorded


@pytest.mark.parametrize("request_", [
    PlanRequest(Waypoint(2, [0.08, 0.05, 0.3]), Waypoint(4, [0.1, 0.1, -0.3]), LIMITS),
    PlanRequest(Waypoint(1, [0.05, 0.0, 0.08]), Waypoint(4, [0.1, 0.1, -0.3]), LIMITS,
                transitions=Transitions("manifold")),
], ids=["2-4 home", "1-4 manifold"])
def test_cross_mode_chains_reach_the_same_optimum(request_):
    """Switch coordinates (y at the home pose; y and z on the 1-4 manifold) are carried as
    stage states; the optimiser's segments and the plan agree."""
    plans = {name: plan(ROBOT, request_, PlannerOptions(shortcut=False, backend=backend))
             for name, backend in (("fatrop", fatrop_backend), ("IPOPT", ipopt_backend))}
    f, i = plans["fatrop"], plans["IPOPT"]
    assert f.stats.solver["solver"] == "fatrop" and "fallback" not in f.stats.solver
    assert f.stats.route == i.stats.route and len(f.stats.route) == 2
    T = {n: [s.T for s in p.optimised] for n, p in plans.items()}
    assert np.allclose(T["fatrop"], T["IPOPT"], rtol=REL, atol=0)
    assert f.duration == pytest.approx(i.duration, rel=REL)
    for a, b in zip(f.switch_poses, i.switch_poses):
        assert np.abs(a - b).max() < 1e-5 * ROBOT.geometry.l


def test_a_fatrop_failure_falls_back_to_ipopt():
    req = PlanRequest(Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(2, [-0.1, 0.3, -0.3]), LIMITS)
    capped = plan(ROBOT, req, PlannerOptions(shortcut=False, backend=FatropBackend(max_iter=1)))
    ipopt = plan(ROBOT, req, PlannerOptions(shortcut=False, backend=ipopt_backend))
    st = capped.stats.solver
    assert st["solver"] == "IPOPT" and st["success"]
    assert st["fallback"]["solver"] == "fatrop" and st["fallback"]["iter_count"] <= 2  # as fatrop counts
    assert "fatrop failed" in st["fallback"]["reason"]
    assert st["t_wall_total"] > st["fallback"]["t_wall_total"] > 0  # the time spent counts both
    assert capped.optimised[0].T == pytest.approx(ipopt.optimised[0].T, rel=1e-9)


def test_a_users_constraint_goes_to_ipopt_with_the_reason(monkeypatch):
    monkeypatch.setattr(chain, "DEFAULT_SOLVER", "fatrop")
    seg = SegmentProblem(ROBOT, 2, knots=20)
    X = seg.X
    seg.add_constraint((X[0, :] - 0.0) ** 2 + (X[1, :] - 0.15) ** 2, lb=0.05 ** 2)
    sol = seg.solve([0.1, 0.0, 0.2], [-0.1, 0.3, -0.3], LIMITS)
    assert sol.stats["solver"] == "IPOPT" and "added constraints" in sol.stats["fallback"]["reason"]
    assert np.hypot(sol.X[:, 0], sol.X[:, 1] - 0.15).min() >= 0.05 - 1e-7


CHAINS = [Signature((Mode(2),), (), (5,)),
          Signature((Mode(1), Mode(4), Mode(4)), ("switch", "stop"), (4, 3, 5), (("x", "alpha"),))]


@pytest.mark.parametrize("sig", CHAINS, ids=["one segment", "switch and stop"])
@pytest.mark.parametrize("stroke", [False, True])
def test_the_stage_rows_are_the_chain_rows_at_any_point(sig, stroke):
    """At x_stage = to_stage(x) for any x: the objective is the chain's, every mapped row
    times its scale is the chain's row, every new row (copies of T, alpha, q; the next
    segment's state) is zero, and the map back is exact."""
    problem = build(ROBOT, sig)
    stage = build_stages(problem, stroke=stroke)
    rng = np.random.default_rng(3)
    x = rng.uniform(-1.0, 1.0, problem.x.size)
    p = rng.uniform(0.5, 2.0, problem.p.size)
    G = ca.vertcat(*problem.g)
    chain_fn = ca.Function("c", [problem.x.vector(), problem.p.vector()], [problem.objective, G])
    stage_fn = ca.Function("s", [stage.x, problem.p.vector()], [stage.f, stage.g])
    fc, gc = (np.asarray(v).ravel() for v in chain_fn(x, p))
    xs = stage.to_stage(x)
    fs, gs = (np.asarray(v).ravel() for v in stage_fn(xs, p))
    assert np.array_equal(stage.to_chain(xs), x)
    assert fs == pytest.approx(fc, rel=1e-12)
    mapped = stage.src >= 0
    assert np.allclose(gs[mapped] * stage.row_scale(p)[mapped], gc[stage.src[mapped]], rtol=1e-12, atol=1e-12)
    assert np.abs(gs[~mapped]).max() < 1e-12
    # Every chain row is there once, but the dead rho_mid rows without a stroke.
    mid = np.zeros(len(gc), bool)
    for name, sl in problem.g_slices.items():
        mid[sl] = mid[sl] | name.endswith("rho_mid")
    expected = np.flatnonzero(~mid) if not stroke else np.arange(len(gc))
    assert np.array_equal(np.sort(stage.src[mapped]), expected)
    assert np.array_equal(problem.rows(stroke=stroke), expected)


def test_active_pose_bounds_are_kept_by_both_solvers():
    """The free optimum overshoots alpha at its knots; with bounds on alpha both solvers keep
    them (the poses are stage controls, bounded as the chain's) at the same duration."""
    a, b = [0.1, 0.0, 0.2], [-0.1, 0.3, -0.3]
    free = plan(ROBOT, PlanRequest(Waypoint(2, a), Waypoint(2, b), LIMITS),
                PlannerOptions(shortcut=False, backend=fatrop_backend))
    assert free.optimised[0].X[:, 2].min() < -0.3 - 1e-4
    req = PlanRequest(Waypoint(2, a), Waypoint(2, b), LIMITS, pose_bounds={"alpha": (-0.3, 0.2)})
    plans = [plan(ROBOT, req, PlannerOptions(shortcut=False, backend=bk)) for bk in (fatrop_backend, ipopt_backend)]
    assert plans[0].stats.solver["solver"] == "fatrop" and "fallback" not in plans[0].stats.solver
    assert plans[0].optimised[0].T == pytest.approx(plans[1].optimised[0].T, rel=REL)
    for p in plans:
        assert p.optimised[0].X[:, 2].min() >= -0.3 - 1e-9


def test_stage_bounds_are_the_chain_bounds():
    """Every chain variable's bounds (stroke per actuator, rest at both ends, pose bounds, T)
    reach its stage variable, T's reach every copy, and the rho_mid rows get the stroke."""
    seg = SegmentProblem(ROBOT, 2, knots=6)
    problem = seg._chain
    lim = Limits(1.0, 5.0, 50.0, stroke=[[0.1, 1.5], [0.2, 1.6], [0.3, 1.7]])
    a, b = np.array([0.1, 0.0, 0.2]), np.array([-0.1, 0.3, -0.3])
    setup = chain.segment_setup(ROBOT, Mode(2), a, np.ones(3), 0.002, 0.05)
    nlp = chain.prepare(problem, ROBOT, [a, b], [], [setup], lim, sigma=np.ones(3), weight=1e-3,
                        node_poses=[(None, a), (b, None)], pose_bounds={"alpha": (-0.4, 0.3)}, bound_inset=0.01)
    assert problem.has_stroke(nlp.lbg, nlp.ubg)
    stage = build_stages(problem, stroke=True)
    lo, hi = stage.bounds(nlp.lbx, nlp.ubx)
    assert np.array_equal(lo[stage.home], nlp.lbx) and np.array_equal(hi[stage.home], nlp.ubx)
    copies = stage.owner == problem.x.slices["s0_T"].start
    assert copies.sum() == 7 and (lo[copies] == nlp.lbx[problem.x.slices["s0_T"]][0]).all()
    unowned = stage.owner < 0
    assert np.isinf(lo[unowned]).all() and np.isinf(hi[unowned]).all()
    glo, ghi = stage.g_bounds(nlp.lbg, nlp.ubg, nlp.p)
    mid = problem.g_slices["s0_rho_mid"]
    rows = (stage.src >= mid.start) & (stage.src < mid.stop)
    actuator = (stage.src[rows] - mid.start) % 3
    assert np.array_equal(glo[rows], np.array([0.1, 0.2, 0.3])[actuator])
    assert np.array_equal(ghi[rows], np.array([1.5, 1.6, 1.7])[actuator])


def test_ipopt_warm_starts_from_a_fatrop_solution_with_its_multipliers(monkeypatch):
    """The multipliers mapped back from the stage problem are the chain's: IPOPT started from
    them (small barrier) needs fewer iterations than a cold start and ends at the same T."""
    monkeypatch.setattr(chain, "DEFAULT_SOLVER", "fatrop")
    seg = SegmentProblem(ROBOT, 2, knots=40)
    a, b = [0.1, 0.0, 0.2], [-0.1, 0.3, -0.3]
    moved = np.array(b) + 1e-3
    first = seg.solve(a, b, LIMITS)
    assert first.stats["solver"] == "fatrop"
    warm = seg.solve(a, moved, LIMITS, warm_start=True)
    monkeypatch.setattr(chain, "DEFAULT_SOLVER", "ipopt")
    cold = seg.solve(a, moved, LIMITS)
    assert warm.stats["solver"] == "IPOPT" and warm.stats["warm_start"]
    assert warm.stats["iter_count"] < cold.stats["iter_count"]
    assert warm.T == pytest.approx(cold.T, rel=1e-7)
