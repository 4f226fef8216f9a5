"""Initial guesses that do not need luck: a straight line in pose space through the IK,
timed by a smooth rest-to-rest law and the jerk-limited bound of the actuators' travel."""

from __future__ import annotations

import numpy as np

from kinematics import Mode, Robot

from planner.model.problem import Limits
from planner.search.timing import rest_to_rest_time


def smooth_step(tau: np.ndarray) -> np.ndarray:
    """s(tau) on [0, 1] with zero velocity, acceleration and jerk at both ends."""
    return tau**4 * (35.0 - 84.0 * tau + 70.0 * tau**2 - 20.0 * tau**3)


def straight_line(robot: Robot, mode: Mode, *, x0: np.ndarray, x1: np.ndarray, sigma, N: int,
                  limits: Limits) -> dict[str, np.ndarray | float]:
    """Guess for one segment: knots X, rho, v, a (N+1, 3), jerk (N, 3), duration T (s).

    Poses along the line that a leg cannot reach get rho interpolated from reachable
    neighbours (the optimiser then bends the path)."""
    dense = np.linspace(0.0, 1.0, 201)
    line = x0 + dense[:, None] * (x1 - x0)
    rho_line = _fill_nan(robot.ik(mode, line, sigma))
    travel = np.abs(np.diff(rho_line, axis=0)).sum(axis=0)
    T = 1.3 * max(float(rest_to_rest_time(travel, limits.max_velocity, limits.max_acceleration,
                                          limits.max_jerk).max()), 0.05)
    tau = np.linspace(0.0, 1.0, N + 1)
    X = x0 + smooth_step(tau)[:, None] * (x1 - x0)
    rho = _fill_nan(robot.ik(mode, X, sigma))
    t = tau * T
    v = np.gradient(rho, t, axis=0)
    a = np.gradient(v, t, axis=0)
    v[0] = v[-1] = 0.0
    a[0] = a[-1] = 0.0
    j = np.diff(a, axis=0) / (T / N)
    return {"X": X, "rho": rho, "v": v, "a": a, "j": j, "T": T}


def _fill_nan(rho: np.ndarray) -> np.ndarray:
    rho = rho.copy()
    ok = np.isfinite(rho).all(axis=1)
    if ok.all() or not ok.any():
        return np.nan_to_num(rho)
    idx = np.arange(len(rho))
    for i in range(3):
        rho[:, i] = np.interp(idx, idx[ok], rho[ok, i])
    return rho
