"""Jerk-limited time-optimal bounds (Ruckig, one actuator at a time)."""

from __future__ import annotations

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Trajectory


def rest_to_rest_time(distance: np.ndarray, vmax: np.ndarray, amax: np.ndarray,
                      jmax: np.ndarray) -> np.ndarray:
    """Shortest time (s) to move each actuator by |distance| from rest to rest, (3,) -> (3,)."""
    out = np.zeros(len(distance))
    otg = Ruckig(1)
    for i, d in enumerate(np.abs(np.asarray(distance, float))):
        if d == 0.0:
            continue
        inp = InputParameter(1)
        inp.current_position = [0.0]
        inp.target_position = [float(d)]
        inp.max_velocity = [float(vmax[i])]
        inp.max_acceleration = [float(amax[i])]
        inp.max_jerk = [float(jmax[i])]
        traj = Trajectory(1)
        if otg.calculate(inp, traj) != Result.Working:
            raise ValueError(f"actuator {i + 1}: Ruckig found no rest-to-rest profile")
        out[i] = traj.duration
    return out


def lower_bound(rho_start: np.ndarray, rho_goal: np.ndarray, limits) -> float:
    """No motion from rho_start to rho_goal (at rest) within `limits` can be faster (s)."""
    return float(rest_to_rest_time(np.asarray(rho_goal) - np.asarray(rho_start),
                                   limits.max_velocity, limits.max_acceleration,
                                   limits.max_jerk).max())
