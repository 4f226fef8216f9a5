"""Piecewise-constant-jerk motion: the exact continuous trajectory between optimiser knots.

On interval k (length h_k) with state (p, v, a) at its start and jerk j:
  p(tau) = p + v tau + a tau^2/2 + j tau^3/6, v(tau) = v + a tau + j tau^2/2, a(tau) = a + j tau.
"""

from __future__ import annotations

import numpy as np


def integrate(p0: np.ndarray, v0: np.ndarray, a0: np.ndarray, jerk: np.ndarray, h: np.ndarray):
    """Knot states from an initial state (3,) and jerks (N, 3) held for durations h (N,).

    Returns (p, v, a), each (N + 1, 3). Each step adds the exact increments of its cubic to the
    running sums (np.cumsum), so the states agree with `step` from the previous knot to
    rounding (a few ulps times N)."""
    jerk = np.asarray(jerk, dtype=float)
    hh = np.asarray(h, dtype=float)[:, None]
    da = jerk * hh
    a = np.concatenate([np.asarray(a0, float)[None] * np.ones((1, jerk.shape[1])),
                        np.asarray(a0, float) + np.cumsum(da, axis=0)])
    dv = a[:-1] * hh + jerk * hh**2 / 2.0
    v = np.concatenate([np.asarray(v0, float)[None] * np.ones((1, jerk.shape[1])),
                        np.asarray(v0, float) + np.cumsum(dv, axis=0)])
    dp = v[:-1] * hh + a[:-1] * hh**2 / 2.0 + jerk * hh**3 / 6.0
    p = np.concatenate([np.asarray(p0, float)[None] * np.ones((1, jerk.shape[1])),
                        np.asarray(p0, float) + np.cumsum(dp, axis=0)])
    return p, v, a


def step(p, v, a, j, tau):
    """State after holding jerk j for time tau (broadcasts)."""
    tau = np.asarray(tau)[..., None] if np.ndim(tau) else tau
    return (
        p + v * tau + a * tau**2 / 2.0 + j * tau**3 / 6.0,
        v + a * tau + j * tau**2 / 2.0,
        a + j * tau,
    )


def evaluate(t_knots: np.ndarray, p: np.ndarray, v: np.ndarray, a: np.ndarray, jerk: np.ndarray,
             t: np.ndarray):
    """States (p, v, a, j), each (m, 3), at times t (m,) within [t_knots[0], t_knots[-1]].

    t_knots (N + 1,), knot states (N + 1, 3), jerk (N, 3)."""
    t = np.asarray(t, dtype=float)
    k = np.clip(np.searchsorted(t_knots, t, side="right") - 1, 0, len(jerk) - 1)
    tau = t - t_knots[k]
    pk, vk, ak = step(p[k], v[k], a[k], jerk[k], tau)
    return pk, vk, ak, jerk[k].copy()


def interval_extrema_times(t_knots: np.ndarray, a: np.ndarray, jerk: np.ndarray) -> np.ndarray:
    """Times inside intervals where a velocity component has a stationary point (a = 0):
    the places where |v| can peak between knots. Shape (m,)."""
    h = np.diff(t_knots)
    with np.errstate(divide="ignore", invalid="ignore"):
        tau = -a[:-1] / jerk
    inside = np.isfinite(tau) & (tau > 0) & (tau < h[:, None])
    k = np.nonzero(inside)[0]
    return t_knots[k] + tau[inside]
