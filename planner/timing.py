"""Jerk-limited time-optimal bounds (Ruckig, one actuator at a time)."""

from __future__ import annotations

import numpy as np
from ruckig import InputParameter, Result, Ruckig, RuckigError, Trajectory


def rest_to_rest_time(distance: np.ndarray, vmax: np.ndarray, amax: np.ndarray,
                      jmax: np.ndarray) -> np.ndarray:
    """Shortest time (s) to move each actuator by |distance| from rest to rest, (3,) -> (3,)."""
    out = np.zeros(len(distance))
    for i, d in enumerate(np.abs(np.asarray(distance, float))):
        if d > 0.0:
            out[i] = _one_dof_time(float(d), float(vmax[i]), float(amax[i]), float(jmax[i]), i)
    return out


def _one_dof_time(d: float, vmax: float, amax: float, jmax: float, i: int) -> float:
    # Ruckig 0.19 raises on some distances that sit exactly where one profile type turns into
    # another (e.g. 0.1 with v, a, j = 1, 5, 50: the jerk-only profile reaches a_max at its
    # end). A relative nudge of 1e-12 is far below anything a bound is used for.
    for scale in (1.0, 1.0 + 1e-12, 1.0 - 1e-12):
        inp = InputParameter(1)
        inp.current_position = [0.0]
        inp.target_position = [d * scale]
        inp.max_velocity = [vmax]
        inp.max_acceleration = [amax]
        inp.max_jerk = [jmax]
        traj = Trajectory(1)
        try:
            if Ruckig(1).calculate(inp, traj) == Result.Working:
                return traj.duration
        except RuckigError:
            continue
    raise ValueError(f"actuator {i + 1}: Ruckig found no rest-to-rest profile for a distance {d}")


def lower_bound(rho_start: np.ndarray, rho_goal: np.ndarray, limits) -> float:
    """No motion from rho_start to rho_goal (at rest) within `limits` can be faster (s)."""
    return float(rest_to_rest_time(np.asarray(rho_goal) - np.asarray(rho_start),
                                   limits.max_velocity, limits.max_acceleration,
                                   limits.max_jerk).max())
