"""Solving a built `ChainProblem` for given stops, switch guesses, signs and limits."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics import Mode, Robot

from .errors import SolverError
from .guess import straight_line
from .nlp import STROKE_NONE, ChainProblem
from .problem import Limits


@dataclass(frozen=True)
class SegmentResult:
    """One solved segment: knot times t (N+1,) from the segment's start (s), poses X, rho, v,
    a (N+1, 3), jerk (N, 3) (piecewise constant), duration T (s)."""

    mode: Mode
    t: np.ndarray
    X: np.ndarray
    rho: np.ndarray
    v: np.ndarray
    a: np.ndarray
    j: np.ndarray

    @property
    def T(self) -> float:
        return float(self.t[-1])

    @property
    def N(self) -> int:
        return len(self.j)


@dataclass(frozen=True)
class SegmentSetup:
    """Per-segment data of a request: aspect signs (of the segment's start) and margins."""

    sign_a: float
    sign_f: np.ndarray
    eps_a: float
    eps_b: float


@dataclass(frozen=True)
class ChainResult:
    segments: list[SegmentResult]
    stats: dict


def solve(problem: ChainProblem, robot: Robot, stops: list[np.ndarray], switch_guess: list[np.ndarray],
          setups: list[SegmentSetup], limits: Limits, sigma, weight: float,
          node_poses: list[np.ndarray], warm: list[dict] | None = None) -> ChainResult:
    """Solve the chain.

    stops: pose (3,) of every stop node (in the mode of its segments, alpha unwrapped);
    switch_guess: free-coordinate guess of every switch node; node_poses: the pose of every
    node in the mode of the segment that starts (or, for the goal, ends) there, used for the
    straight-line guesses; warm: previous segment solutions (same knots) to start from."""
    opti = problem.opti
    opti.set_value(problem.vmax, limits.max_velocity)
    opti.set_value(problem.amax, limits.max_acceleration)
    opti.set_value(problem.jmax, limits.max_jerk)
    lo, hi = limits.stroke if limits.stroke is not None else (-STROKE_NONE, STROKE_NONE)
    opti.set_value(problem.stroke, [lo, hi])
    opti.set_value(problem.sigma, np.asarray(sigma, float))
    opti.set_value(problem.weight, weight)
    for p, value in zip(problem.stop_params, stops):
        opti.set_value(p, value)
    for q, value in zip(problem.switch_vars, switch_guess):
        opti.set_initial(q, value)
    for s, (seg, setup) in enumerate(zip(problem.segments, setups)):
        opti.set_value(seg.sign_a, setup.sign_a)
        opti.set_value(seg.sign_f, setup.sign_f)
        opti.set_value(seg.eps_a, setup.eps_a)
        opti.set_value(seg.eps_b, setup.eps_b)
        g = warm[s] if warm is not None else straight_line(
            robot, seg.mode, node_poses[s][1], node_poses[s + 1][0], sigma, seg.N, limits)
        opti.set_initial(seg.X, g["X"].T)
        opti.set_initial(seg.rho, g["rho"].T)
        opti.set_initial(seg.v_scaled, np.clip(g["v"] / limits.max_velocity, -1, 1).T)
        opti.set_initial(seg.a_scaled, np.clip(g["a"] / limits.max_acceleration, -1, 1).T)
        opti.set_initial(seg.j_scaled, np.clip(g["j"] / limits.max_jerk, -1, 1).T)
        opti.set_initial(seg.T, g["T"])
    try:
        sol = opti.solve()
    except RuntimeError as exc:
        stats = opti.stats()
        raise SolverError(
            f"IPOPT failed ({stats.get('return_status', exc)}) after "
            f"{stats.get('iter_count', '?')} iterations"
        ) from None
    stats = dict(opti.stats())
    segments = []
    for seg in problem.segments:
        T = float(sol.value(seg.T))
        t = np.linspace(0.0, T, seg.N + 1)
        segments.append(SegmentResult(
            mode=seg.mode, t=t,
            X=np.atleast_2d(sol.value(seg.X)).T.copy(),
            rho=np.atleast_2d(sol.value(seg.rho)).T.copy(),
            v=np.atleast_2d(sol.value(seg.v)).T.copy(),
            a=np.atleast_2d(sol.value(seg.a)).T.copy(),
            j=np.atleast_2d(sol.value(seg.j)).T.copy(),
        ))
    return ChainResult(segments, {k: stats[k] for k in ("return_status", "iter_count", "t_wall_total", "success") if k in stats})
