"""Jerk-limited time-optimal bounds: the shortest rest-to-rest time of one actuator.

The time-optimal rest-to-rest motion of one degree of freedom under |v| <= v_max,
|a| <= a_max, |j| <= j_max is the symmetric seven-phase profile, in closed form: with
a_max reachable before v_max (v_max j_max >= a_max^2) it cruises at v_max when the distance
allows (d >= v_max (v_max / a_max + a_max / j_max)), else holds a_max for a while
(d >= 2 a_max^3 / j_max^2), else only ramps the jerk; otherwise it cruises at v_max
(d >= 2 v_max sqrt(v_max / j_max)) or only ramps the jerk. This is the duration Ruckig's
time-optimal profile has (`tests/planner/search/test_timing.py` checks them against each other); the closed
form costs a few microseconds where a Ruckig call costs twenty, and the switch height search
evaluates it hundreds of times per plan.
"""

from __future__ import annotations

import math

import numpy as np


def one_dof_time(d: float, vmax: float, amax: float, jmax: float) -> float:
    """Shortest time (s) to move by |d| from rest to rest within vmax, amax, jmax."""
    d = abs(d)
    if d == 0.0:
        return 0.0
    if vmax * jmax >= amax * amax:  # a_max is reached before v_max
        if d >= vmax * (vmax / amax + amax / jmax):
            return d / vmax + vmax / amax + amax / jmax
        if d >= 2.0 * amax**3 / jmax**2:
            peak = (-amax * amax / jmax + math.sqrt(amax**4 / jmax**2 + 4.0 * amax * d)) / 2.0
            return 2.0 * (peak / amax + amax / jmax)
        return 4.0 * (d / (2.0 * jmax)) ** (1.0 / 3.0)
    if d >= 2.0 * vmax * math.sqrt(vmax / jmax):
        return d / vmax + 2.0 * math.sqrt(vmax / jmax)
    return 4.0 * (d / (2.0 * jmax)) ** (1.0 / 3.0)


def rest_to_rest_time(distance: np.ndarray, vmax: np.ndarray, amax: np.ndarray,
                      jmax: np.ndarray) -> np.ndarray:
    """Shortest time (s) to move each actuator by |distance| from rest to rest, (3,) -> (3,)."""
    return np.array([one_dof_time(float(d), float(v), float(a), float(j))
                     for d, v, a, j in zip(np.asarray(distance, float), vmax, amax, jmax)])


def lower_bound(rho_start: np.ndarray, rho_goal: np.ndarray, limits) -> float:
    """No motion from rho_start to rho_goal (at rest) within `limits` can be faster (s)."""
    # Python floats (tolist: the same doubles as float(x[i])): the closed form is scalar
    # arithmetic, and the switch height search calls this hundreds of times per plan
    d = (np.asarray(rho_goal, float) - np.asarray(rho_start, float)).tolist()
    v, a, j = limits.max_velocity.tolist(), limits.max_acceleration.tolist(), limits.max_jerk.tolist()
    return max(one_dof_time(d[0], v[0], a[0], j[0]), one_dof_time(d[1], v[1], a[1], j[1]),
               one_dof_time(d[2], v[2], a[2], j[2]))
