"""Piecewise-constant-jerk motion: the exact continuous trajectory between optimiser knots.

On interval k (length h_k) with state (p, v, a) at its start and jerk j:
  p(tau) = p + v tau + a tau^2/2 + j tau^3/6, v(tau) = v + a tau + j tau^2/2, a(tau) = a + j tau.
"""

from __future__ import annotations

import numpy as np


def integrate(p0: np.ndarray, v0: np.ndarray, a0: np.ndarray, jerk: np.ndarray, h: np.ndarray):
    """Knot states from an initial state (3,) and jerks (N, 3) held for durations h (N,).

    Returns (p, v, a), each (N + 1, 3)."""
    n = len(h)
    p = np.empty((n + 1, 3)); v = np.empty((n + 1, 3)); a = np.empty((n + 1, 3))
    p[0], v[0], a[0] = p0, v0, a0
    for k in range(n):
        p[k + 1], v[k + 1], a[k + 1] = step(p[k], v[k], a[k], jerk[k], h[k])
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
