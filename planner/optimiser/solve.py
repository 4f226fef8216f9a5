"""Solving a built `ChainProblem` for given stops, switch guesses, signs and limits."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable, NamedTuple

import numpy as np

from kinematics import Mode, Robot, spec

from planner.errors import SolverError, SolverOutcome
from planner.model.motion import NodeKind
from planner.model.segment import SegmentResult
from planner.search.guess import straight_line
from planner.optimiser.nlp import ChainProblem, WarmStart
from planner.model.problem import Limits
from planner.optimiser.stages import FATROP_OPTIONS, build_stages


@dataclass(frozen=True)
class SegmentSetup:
    """Per-segment data of a request: aspect signs (of the segment's start) and margins."""

    sign_a: float
    sign_f: np.ndarray
    eps_a: float
    eps_b: float


def segment_setup(robot: Robot, mode: Mode, start_pose: np.ndarray, sigma, eps_a: float,
                  eps_b: float) -> SegmentSetup:
    """Aspect signs of a segment taken at its start pose (working mode sigma)."""
    rho0 = robot.ik(mode, start_pose, sigma)
    fac = robot.det_a_factors(mode, start_pose, rho0)
    return SegmentSetup(float(np.sign(np.prod(fac))), np.sign(fac), eps_a, eps_b)


@dataclass(frozen=True)
class ChainResult:
    """The solved chain: its segments, the solver's statistics, and the solution to warm-start
    a re-solve of the same problem from (`solve`'s `warm_start`; None if the backend gave none)."""

    segments: list[SegmentResult]
    stats: dict
    warm: WarmStart | None = None


@dataclass(frozen=True)
class NumericNLP:
    """A ChainProblem's numbers for one request: initial guess x0, simple bounds lbx/ubx,
    parameters p, constraint bounds lbg/ubg (all 1-D arrays)."""

    x0: np.ndarray
    lbx: np.ndarray
    ubx: np.ndarray
    p: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray


class Solved(NamedTuple):
    """What a backend returns: the solution x, stats (with 'success' and 'return_status'), and
    the solution with its multipliers to warm-start from (None: the backend has none)."""

    x: np.ndarray
    stats: dict
    warm: WarmStart | None = None


Backend = Callable[[ChainProblem, NumericNLP], "Solved | tuple[np.ndarray, dict]"]
"""Solves a prepared NLP: returns `Solved` (or a plain (x, stats), stats with 'success' and
'return_status'). A backend keeps no state between calls that its results depend on."""

DEFAULT_SOLVER = "fatrop"
"""The solver `solve` uses when given no backend: 'fatrop' (`fatrop_backend`: the stage-ordered
problem, IPOPT when fatrop fails or cannot take the problem) or 'ipopt' (`ipopt_backend`)."""

_STAT_KEYS = ("return_status", "iter_count", "success", "t_wall_total", "t_proc_total")


IPOPT_OUTCOMES = {
    "Solve_Succeeded": SolverOutcome.SOLVED, "Solved_To_Acceptable_Level": SolverOutcome.SOLVED,
    "Infeasible_Problem_Detected": SolverOutcome.INFEASIBLE,
    "Maximum_Iterations_Exceeded": SolverOutcome.LIMIT, "Maximum_CpuTime_Exceeded": SolverOutcome.LIMIT,
    "Maximum_WallTime_Exceeded": SolverOutcome.LIMIT,
}
"""IPOPT's return statuses in common terms (fatrop reports numbers: failed otherwise)."""


def outcome_of(stats: dict) -> SolverOutcome:
    """What a backend's stats (`return_status`, `success`) mean."""
    if stats.get("success"):
        return SolverOutcome.SOLVED
    found = IPOPT_OUTCOMES.get(str(stats.get("return_status")), SolverOutcome.FAILED)
    return SolverOutcome.FAILED if found is SolverOutcome.SOLVED else found


def _stats(raw: dict, name: str) -> dict:
    stats = {k: raw[k] for k in _STAT_KEYS if k in raw}
    stats["solver"] = name
    return stats


WALL_TIME_STATUS = "Maximum_WallTime_Exceeded"
"""The return status of a solve stopped by its wall-time budget (IPOPT's own status; the
fatrop backend reports it too when fatrop alone used the budget up)."""


def ipopt_backend(problem: ChainProblem, nlp: NumericNLP, *, warm: WarmStart | None = None,
                  max_iter: int | None = None, time_budget: float | None = None) -> Solved:
    """IPOPT through CasADi's nlpsol. With `warm` (a solution of this problem), IPOPT starts
    from it (primal and dual) instead of from nlp.x0. `max_iter`: its iteration cap (None:
    IPOPT_OPTIONS'); `time_budget`: its wall-time limit in s (IPOPT's max_wall_time; None: none),
    kept in stats['time_budget']. The result's `warm` is its solution (None when IPOPT failed)."""
    if isinstance(warm, bool):
        raise TypeError("warm: the WarmStart to start from (or None), not a bool")
    stroke = problem.has_stroke(nlp.lbg, nlp.ubg)
    rows = problem.rows(stroke=stroke)
    start = dict(x0=warm.x, lam_g0=warm.lam_g[rows], lam_x0=warm.lam_x) if warm is not None else dict(x0=nlp.x0)
    out, raw = problem.call(warm=warm is not None, stroke=stroke, max_iter=max_iter, max_wall_time=time_budget,
                            p=nlp.p, lbx=nlp.lbx, ubx=nlp.ubx, lbg=nlp.lbg[rows], ubg=nlp.ubg[rows], **start)
    stats = _stats(raw, "IPOPT")
    stats["warm_start"] = warm is not None
    if time_budget is not None:
        stats["time_budget"] = float(time_budget)
    x = np.asarray(out["x"]).ravel()
    solution = None
    if stats["success"]:
        lam_g = np.zeros(len(nlp.lbg))
        lam_g[rows] = np.asarray(out["lam_g"]).ravel()
        solution = WarmStart(x, lam_g, np.asarray(out["lam_x"]).ravel())
    return Solved(x, stats, solution)


class FatropBackend:
    """`Backend`: the stage-ordered problem (`planner.optimiser.stages`) with CasADi's fatrop, capped at
    `max_iter` iterations (None: FATROP_OPTIONS' cap); IPOPT (`ipopt_backend`, capped at
    `ipopt_max_iter`) when fatrop fails, and for problems it cannot take (a user's added
    constraints or costs, or a structure it does not detect). stats['fallback'] then holds why
    and fatrop's own statistics.

    `time_budget` (s, None: none): the wall time of one solve. fatrop has no time limit of its
    own (only its iteration cap), so the budget is checked when it returns: a failed fatrop run
    that used the budget up ends the solve (status WALL_TIME_STATUS) instead of falling back;
    the fallback IPOPT runs with the budget as its max_wall_time."""

    def __init__(self, max_iter: int | None = None, *, ipopt_max_iter: int | None = None,
                 time_budget: float | None = None):
        self.max_iter = max_iter
        self.ipopt_max_iter = ipopt_max_iter
        self.time_budget = time_budget

    def __call__(self, problem: ChainProblem, nlp: NumericNLP) -> Solved:
        stroke = problem.has_stroke(nlp.lbg, nlp.ubg)
        stage, reason = _stage_problem(problem, stroke=stroke)
        if stage is None:
            return self._fallback(problem, nlp, {"reason": reason})
        x0 = stage.to_stage(nlp.x0)
        lbx, ubx = stage.bounds(nlp.lbx, nlp.ubx)
        lbg, ubg = stage.g_bounds(nlp.lbg, nlp.ubg, nlp.p)
        t0 = time.perf_counter()
        try:
            out, raw = stage.call(self.max_iter, x0=np.clip(x0, lbx, ubx), p=nlp.p, lbx=lbx, ubx=ubx,
                                  lbg=lbg, ubg=ubg)
        except RuntimeError as exc:  # fatrop raises on some numerical failures
            return self._fallback(problem, nlp, {"reason": f"fatrop raised: {_first_line(exc)}"},
                                  time.perf_counter() - t0)
        elapsed = time.perf_counter() - t0
        stats = _stats(raw, "fatrop")
        stats["warm_start"] = False
        if not stats["success"]:
            stats["reason"] = f"fatrop failed (return status {stats.get('return_status')})"
            if self.time_budget is not None and elapsed >= self.time_budget:
                stats.update(return_status=WALL_TIME_STATUS, fatrop_status=raw.get("return_status"),
                             time_budget=float(self.time_budget))
                return Solved(np.asarray(out["x"]).ravel(), stats, None)
            return self._fallback(problem, nlp, stats, elapsed)
        xs = np.asarray(out["x"]).ravel()
        x = stage.to_chain(xs)
        lam_g, lam_x = stage.duals_to_chain(np.asarray(out["lam_g"]).ravel(), np.asarray(out["lam_x"]).ravel(),
                                            nlp.p, len(nlp.lbg), len(nlp.lbx))
        return Solved(x, stats, WarmStart(x, lam_g, lam_x))

    def _fallback(self, problem: ChainProblem, nlp: NumericNLP, why: dict, spent: float = 0.0) -> Solved:
        """IPOPT's result; its times include fatrop's failed attempt (the time spent, `spent` s,
        which IPOPT's budget leaves out: rounded up to whole seconds, so that a fast fatrop
        failure reuses the one IPOPT solver built with the whole budget)."""
        budget = self.time_budget
        if budget is not None and spent > 0:
            budget = min(budget, max(1.0, float(math.ceil(budget - spent))))
        solved = ipopt_backend(problem, nlp, max_iter=self.ipopt_max_iter, time_budget=budget)
        stats = solved.stats
        if budget is not None:
            stats["time_budget"] = float(self.time_budget)  # the solve's, fatrop's part included
        for k in ("t_wall_total", "t_proc_total"):
            if k in stats and k in why:
                stats[k] += why[k]
        stats["fallback"] = why
        return solved


def budget_message(stats: dict) -> str | None:
    """What a failed solve's stats say about an exhausted limit, naming it (None: no limit
    was reached)."""
    status, iters = str(stats.get("return_status")), stats.get("iter_count", "?")
    if status == WALL_TIME_STATUS and stats.get("time_budget") is not None:
        return (f"{stats.get('solver', 'the NLP solver')} used up the solve time budget of "
                f"{stats['time_budget']:g} s (PlannerOptions.solve_time_budget) after {iters} iterations")
    if status == "Maximum_Iterations_Exceeded":
        return (f"{stats.get('solver', 'the NLP solver')} reached its iteration cap after {iters} iterations "
                f"(PlannerOptions.max_iterations)")
    return None


def _first_line(exc: Exception) -> str:
    """The line of a CasADi error that says what went wrong (not where, nor the help text)."""
    text = str(exc)  # for the report only: nothing branches on it
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    said = [ln for ln in lines if "fatrop" in ln.lower()]
    plain = [ln for ln in said if not ln.startswith(".")]  # not a source location
    return (plain or said or lines or ["?"])[0][:300]


fatrop_backend = FatropBackend()


def _stage_problem(problem: ChainProblem, *, stroke: bool):
    """The stage form of `problem` (and its solver), built once per problem, or None and why not."""
    def make():
        if problem.customised:
            return None, "added constraints or costs (no stage structure)"
        try:
            stage = build_stages(problem, stroke=stroke)
            stage.solver()  # structure detection happens here
            return stage, None
        except RuntimeError as exc:
            return None, f"fatrop cannot take the structure: {_first_line(exc)}"

    return problem.cache.get(("stages", stroke), make)


def prepare(problem: ChainProblem, robot: Robot, stops: list[np.ndarray], switch_guess: list[np.ndarray],
            setups: list[SegmentSetup], limits: Limits, *, sigma, weight: float,
            node_poses: list[tuple], guesses: list[dict] | None = None,
            pose_bounds: dict[str, tuple[float, float]] | None = None,
            bound_inset: float = 0.0, start_state=None, passes: list[np.ndarray] = (),
            durations: list[float | None] | None = None) -> NumericNLP:
    """The numbers of the chain NLP for one request.

    stops: pose (3,) of every stop node (in the mode of its segments, alpha unwrapped);
    switch_guess: free-coordinate guess of every switch node; node_poses: per node, its pose
    in the mode of the segment ending there and of the one starting there (None at the ends),
    for the straight-line guesses; guesses: per segment, a solution (same knots: a dict of X,
    rho, v, a, j, T) to start from instead of the straight line;
    pose_bounds: bounds on full-pose coordinates, kept by every knot, the inner knots
    `bound_inset` x (max - min) inside; the stroke holds at knots and mid-interval;
    start_state: (rho, v, a) (3,) each that the first knot is fixed to (a moving start; None:
    at rest); passes: pose (3,) of every pass-through node (`NodeKind.PASS`: the segments there
    are not at rest); durations: per segment its duration T (s) fixed, or None (free, in
    [1e-3, 1e3] s); None: all free."""
    xs, ps = problem.x.slices, problem.p.slices
    kinds = (NodeKind.STOP, *problem.signature.nodes, NodeKind.STOP)
    if len(passes) != sum(k is NodeKind.PASS for k in kinds):
        raise ValueError(f"passes: one pose per pass-through node ({sum(k is NodeKind.PASS for k in kinds)}), "
                         f"not {len(passes)}")
    lbg, ubg = (b.copy() for b in problem.bounds_g)
    x0 = np.zeros(problem.x.size)
    lbx = np.full(problem.x.size, -np.inf)
    ubx = np.full(problem.x.size, np.inf)
    pv = np.zeros(problem.p.size)
    pv[ps["vmax"]], pv[ps["amax"]], pv[ps["jmax"]] = limits.max_velocity, limits.max_acceleration, limits.max_jerk
    pv[ps["sigma"]] = np.asarray(sigma, float)
    pv[ps["weight"]] = weight
    for n, value in enumerate(stops):
        pv[ps[f"stop{n}"]] = value
    for n, value in enumerate(passes):
        pv[ps[f"pass{n}"]] = value
    for n, value in enumerate(switch_guess):
        x0[xs[f"switch{n}"]] = value
    for s, (seg, setup) in enumerate(zip(problem.segments, setups)):
        key = seg.key
        pv[ps[key + "sign_a"]] = setup.sign_a
        pv[ps[key + "sign_f"]] = setup.sign_f
        pv[ps[key + "eps_a"]] = setup.eps_a
        pv[ps[key + "eps_b"]] = setup.eps_b
        g = guesses[s] if guesses is not None else straight_line(robot, seg.mode, x0=node_poses[s][1],
                                                                 x1=node_poses[s + 1][0], sigma=sigma, N=seg.N,
                                                                 limits=limits)
        x0[xs[key + "X"]] = g["X"].ravel()
        x0[xs[key + "rho"]] = g["rho"].ravel()
        x0[xs[key + "v"]] = np.clip(g["v"] / limits.max_velocity, -1, 1).ravel()
        x0[xs[key + "a"]] = np.clip(g["a"] / limits.max_acceleration, -1, 1).ravel()
        x0[xs[key + "j"]] = np.clip(g["j"] / limits.max_jerk, -1, 1).ravel()
        x0[xs[key + "T"]] = g["T"]
        if limits.stroke is not None:
            lo, hi = limits.stroke  # (3,) each; rho and rho_mid are stored actuator-fastest
            for sl, lb, ub in ((xs[key + "rho"], lbx, ubx), (problem.g_slices[key + "rho_mid"], lbg, ubg)):
                reps = (sl.stop - sl.start) // 3
                lb[sl], ub[sl] = np.tile(lo, reps), np.tile(hi, reps)
        for name in ("v", "a", "j"):
            lbx[xs[key + name]], ubx[xs[key + name]] = -1.0, 1.0
        for name in ("v", "a"):  # at rest at both ends, but where a waypoint is passed
            sl = xs[key + name]
            if kinds[s] is not NodeKind.PASS:
                lbx[sl.start:sl.start + 3] = ubx[sl.start:sl.start + 3] = 0.0
            if kinds[s + 1] is not NodeKind.PASS:
                lbx[sl.stop - 3:sl.stop] = ubx[sl.stop - 3:sl.stop] = 0.0
        fixed = None if durations is None else durations[s]
        lbx[xs[key + "T"]], ubx[xs[key + "T"]] = (1e-3, 1e3) if fixed is None else (fixed, fixed)
        for c, (lo, hi) in (pose_bounds or {}).items():
            coords = spec(seg.mode).coords
            if c in coords:
                sl = xs[key + "X"]
                rows = np.arange(sl.start + coords.index(c), sl.stop, 3)
                # Inner knots keep a little inside, so that the motion between knots does too.
                inset = bound_inset * (hi - lo)
                lbx[rows], ubx[rows] = lo + inset, hi - inset
                lbx[rows[[0, -1]]], ubx[rows[[0, -1]]] = lo, hi
    if start_state is not None:  # the first knot is the measured state, not rest
        key = problem.segments[0].key
        for name, value, scale in zip(("rho", "v", "a"), start_state,
                                      (1.0, limits.max_velocity, limits.max_acceleration)):
            first = xs[key + name].start
            lbx[first:first + 3] = ubx[first:first + 3] = np.asarray(value, float) / scale
    x0 = np.clip(x0, lbx, ubx)
    return NumericNLP(x0, lbx, ubx, pv, lbg, ubg)


def unpack(problem: ChainProblem, x: np.ndarray, limits: Limits) -> list[SegmentResult]:
    """Segment results from a solution vector x of `problem`."""
    xs = problem.x.slices
    segments = []
    for seg in problem.segments:
        key, N = seg.key, seg.N
        T = float(x[xs[key + "T"]][0])
        part = {name: x[xs[key + name]].reshape(-1, 3) for name in ("X", "rho", "v", "a", "j")}
        segments.append(SegmentResult(
            mode=seg.mode, t=np.linspace(0.0, T, N + 1), X=part["X"], rho=part["rho"],
            v=part["v"] * limits.max_velocity, a=part["a"] * limits.max_acceleration,
            j=part["j"] * limits.max_jerk))
    return segments


def solve(problem: ChainProblem, robot: Robot, stops: list[np.ndarray], switch_guess: list[np.ndarray],
          setups: list[SegmentSetup], limits: Limits, *, sigma, weight: float,
          node_poses: list[tuple], guesses: list[dict] | None = None,
          pose_bounds: dict[str, tuple[float, float]] | None = None,
          bound_inset: float = 0.0, backend: Backend | None = None,
          warm_start: WarmStart | None = None, start_state=None, max_iterations: int | None = None,
          time_budget: float | None = None, passes: list[np.ndarray] = (),
          durations: list[float | None] | None = None) -> ChainResult:
    """Prepare (see `prepare`) and solve the chain with `backend` (fatrop by default;
    `warm_start`: a solution of this problem, a `ChainResult.warm`, to start from with IPOPT,
    see `ipopt_backend`). Without a backend, DEFAULT_SOLVER picks it. The result's `warm` is the
    solution to warm-start the next solve from: the problem itself keeps nothing.
    `passes`: the pose (3,) of each pass-through node, in order; `durations`: fixed segment
    durations (s; None: free) (see `prepare`).
    `max_iterations` (None: the solvers' own caps, 300 for IPOPT, 75 for fatrop) caps each
    solver run's iterations (fatrop's at most its 75); `time_budget` (s, None: none) bounds the
    solve's wall time (see `FatropBackend`); both apply to the default backends only, a given
    `backend` keeps its own. A solve that exhausts the time budget raises a SolverError with
    `time_budget` set and outcome LIMIT."""
    if isinstance(warm_start, bool):
        raise TypeError("warm_start: the WarmStart to start from (a ChainResult.warm) or None, not a bool")
    nlp = prepare(problem, robot, stops, switch_guess, setups, limits, sigma=sigma, weight=weight,
                  node_poses=node_poses, guesses=guesses, pose_bounds=pose_bounds, bound_inset=bound_inset,
                  start_state=start_state, passes=passes, durations=durations)
    if backend is None:
        ipopt = DEFAULT_SOLVER == "ipopt" or warm_start is not None
        if ipopt:
            solved = ipopt_backend(problem, nlp, warm=warm_start, max_iter=max_iterations, time_budget=time_budget)
        elif max_iterations is None and time_budget is None:
            solved = fatrop_backend(problem, nlp)
        else:
            fatrop_cap = FATROP_OPTIONS["fatrop"]["max_iter"]
            solved = FatropBackend(None if max_iterations is None or max_iterations >= fatrop_cap else max_iterations,
                                   ipopt_max_iter=max_iterations, time_budget=time_budget)(problem, nlp)
    else:
        solved = Solved(*backend(problem, nlp))
    x, stats = solved.x, solved.stats
    if not stats["success"]:
        limit = budget_message(stats)
        exhausted = stats.get("time_budget") if str(stats.get("return_status")) == WALL_TIME_STATUS else None
        text = limit or (f"{stats.get('solver', 'the NLP solver')} failed ({stats['return_status']}) after "
                         f"{stats.get('iter_count', '?')} iterations")
        raise SolverError(text, status=str(stats["return_status"]), outcome=outcome_of(stats),
                          time_budget=exhausted)
    return ChainResult(unpack(problem, x, limits), stats, solved.warm)
