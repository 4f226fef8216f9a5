"""Enclosures of an actuator motion's cubic pieces (the certificate's, planner.checks.certify).

On a piece, rho(tau) = r + v tau + a tau^2 / 2 + J tau^3 / 6 with J in [j_lo, j_hi] per
actuator (J may vary in time within it: its contributions lie in [j_lo, j_hi] tau^2 / 2 and
[j_lo, j_hi] tau^3 / 6). `rho_range` encloses rho over a time box, `velocity_range` rho',
`rho_at` rho at an instant; every array is (n, 3) and the times (n,). Each runs as a
compiled kernel (kinematics.interval_c's CUBIC, the same operations in the same order: the
same bits) where the kernels are built, else as the numpy code here, which is the reference.
"""

from __future__ import annotations

import numpy as np

from . import interval as iv
from .kernels import cubic_kernel

_EPS = np.finfo(float).eps


def _half(x):
    return iv.down(0.5 * x), iv.up(0.5 * x)


def _poly(r, v, a, j6l, j6h, tl, th):
    """r + tau (v + tau (a/2 + tau J/6)) for tau in [tl, th], J/6 in [j6l, j6h] (intervals)."""
    ql, qh = iv.mul(tl, th, j6l, j6h)
    ql, qh = iv.add(ql, qh, *_half(a))
    ql, qh = iv.mul(tl, th, ql, qh)
    ql, qh = iv.add(ql, qh, v, v)
    ql, qh = iv.mul(tl, th, ql, qh)
    return iv.add(ql, qh, r, r)


def _dpoly(v, a, j, tau):
    """v + tau (a + tau j/2) at a point tau (interval result), j a point."""
    ql, qh = iv.mul(tau, tau, *_half(j))
    ql, qh = iv.add(ql, qh, a, a)
    ql, qh = iv.mul(tau, tau, ql, qh)
    return iv.add(ql, qh, v, v)


def _rho_range(r, v, a, j_lo, j_hi, s0, s1):
    """Enclosure of rho(tau) over tau in [s0, s1] (0 <= s0 <= s1), every J in [j_lo, j_hi].

    r, v, a, j_lo, j_hi: (n, 3); s0, s1: (n,). The quadratic part's exact range (endpoints and
    vertex value r - v^2 / 2a) plus the range of J tau^3 / 6; where j_lo == j_hi != 0 it is
    intersected with the exact cubic's range (endpoints and the values near each stationary
    point, whose location is proved by a sign change of rho' around it)."""
    s0 = np.asarray(s0, dtype=float)[:, None] * np.ones_like(r)
    s1 = np.asarray(s1, dtype=float)[:, None] * np.ones_like(r)
    zero = np.zeros_like(r)
    lo, hi = iv.hull(*_poly(r, v, a, zero, zero, s0, s0), *_poly(r, v, a, zero, zero, s1, s1))
    with np.errstate(all="ignore"):  # a = 0 or tiny: the vertex is at +-inf, outside
        tv = -v / a
        slack = 8.0 * _EPS * (np.abs(tv) + s1)
    # errs towards including the vertex value, which only widens the range
    has_vertex = (a != 0) & np.isfinite(tv) & (tv >= s0 - slack) & (tv <= s1 + slack)
    vl, vh = iv.sub(r, r, *iv.div(*iv.sq(v, v), 2.0 * a, 2.0 * a))
    lo = np.where(has_vertex, np.minimum(lo, vl), lo)
    hi = np.where(has_vertex, np.maximum(hi, vh), hi)
    t3l = iv.down(iv.down(s0 * s0) * s0)
    t3h = iv.up(iv.up(s1 * s1) * s1)
    j6l, j6h = iv.down(j_lo / 6.0), iv.up(j_hi / 6.0)
    lo, hi = iv.add(lo, hi, *iv.mul(t3l, t3h, j6l, j6h))

    exact = (j_lo == j_hi) & (j_lo != 0)
    if not exact.any():
        return lo, hi
    j = np.where(exact, j_lo, 1.0)
    el, eh = iv.hull(*_poly(r, v, a, j6l, j6h, s0, s0), *_poly(r, v, a, j6l, j6h, s1, s1))
    dl, dh = iv.sub(*iv.sq(a, a), *iv.mul(2.0 * j, 2.0 * j, v, v))
    monotone = dh < 0  # rho' has no real root
    with np.errstate(all="ignore"):  # a tiny j puts roots at +-inf: outside, not verified
        root = np.sqrt(np.maximum(a * a - 2.0 * j * v, 0.0))
        roots = ((-a - root) / j, (-a + root) / j)
    delta = 1e-9 * (s1 - s0) + 16.0 * _EPS * (np.abs(roots[0]) + np.abs(roots[1]) + s1)
    verified = np.abs(roots[1] - roots[0]) > 2.0 * delta
    for tr in roots:
        pl, ph = _dpoly(v, a, j, tr - delta)
        ql, qh = _dpoly(v, a, j, tr + delta)
        verified &= ((ph < 0) & (ql > 0)) | ((pl > 0) & (qh < 0))
        bl = np.maximum(tr - delta, s0)
        bh = np.minimum(tr + delta, s1)
        meets = (bl <= bh) & ~monotone
        xl, xh = _poly(r, v, a, j6l, j6h, np.where(meets, bl, s0), np.where(meets, bh, s0))
        el = np.where(meets, np.minimum(el, xl), el)
        eh = np.where(meets, np.maximum(eh, xh), eh)
    use = exact & (monotone | verified)
    return np.where(use, np.maximum(lo, el), lo), np.where(use, np.minimum(hi, eh), hi)


def _velocity_range(v, a, j_lo, j_hi, s0, s1):
    """Enclosure of rho'(tau) = v + a tau + J tau^2 / 2 over tau in [s0, s1] (n,), every J in
    [j_lo, j_hi] (natural interval extension); (n, 3) each."""
    s0 = np.asarray(s0, dtype=float)[:, None] * np.ones_like(v)
    s1 = np.asarray(s1, dtype=float)[:, None] * np.ones_like(v)
    ql, qh = iv.mul(s0, s1, iv.down(0.5 * j_lo), iv.up(0.5 * j_hi))
    ql, qh = iv.add(ql, qh, a, a)
    ql, qh = iv.mul(s0, s1, ql, qh)
    return iv.add(ql, qh, v, v)


def _rho_at(r, v, a, j_lo, j_hi, s):
    """Enclosure of rho at tau = s (n,) for every J in [j_lo, j_hi]; (n, 3) each."""
    s = np.asarray(s, dtype=float)[:, None] * np.ones_like(r)
    return _poly(r, v, a, iv.down(j_lo / 6.0), iv.up(j_hi / 6.0), s, s)


def _run(name: str, numpy_form, arrays: tuple, times: tuple) -> tuple[np.ndarray, np.ndarray]:
    """`name`'s compiled kernel on the arrays (n, 3) and times (n,), or numpy_form."""
    with np.errstate(all="ignore"):  # inf - inf and the like are NaN bounds: never proved
        arrays = tuple(np.asarray(a, dtype=float) for a in arrays)
        times = tuple(np.asarray(t, dtype=float) for t in times)
        run = cubic_kernel(name)
        n = arrays[0].shape[0] if arrays[0].ndim == 2 else -1
        if run is None or any(a.shape != (n, 3) for a in arrays) or any(t.shape != (n,) for t in times):
            return numpy_form(*arrays, *times)  # numpy broadcasts what the kernel does not take
        return run(n, arrays, times)


def rho_range(r, v, a, j_lo, j_hi, s0, s1) -> tuple[np.ndarray, np.ndarray]:
    """Enclosure of rho(tau) over tau in [s0, s1] (0 <= s0 <= s1), every J in [j_lo, j_hi].

    r, v, a, j_lo, j_hi: (n, 3); s0, s1: (n,). The quadratic part's exact range (endpoints and
    vertex value r - v^2 / 2a) plus the range of J tau^3 / 6; where j_lo == j_hi != 0 it is
    intersected with the exact cubic's range (endpoints and the values near each stationary
    point, whose location is proved by a sign change of rho' around it)."""
    return _run("range", _rho_range, (r, v, a, j_lo, j_hi), (s0, s1))


def velocity_range(v, a, j_lo, j_hi, s0, s1) -> tuple[np.ndarray, np.ndarray]:
    """Enclosure of rho'(tau) = v + a tau + J tau^2 / 2 over tau in [s0, s1] (n,), every J in
    [j_lo, j_hi] (natural interval extension); (n, 3) each."""
    return _run("velocity", _velocity_range, (v, a, j_lo, j_hi), (s0, s1))


def rho_at(r, v, a, j_lo, j_hi, s) -> tuple[np.ndarray, np.ndarray]:
    """Enclosure of rho at tau = s (n,) for every J in [j_lo, j_hi]; (n, 3) each."""
    return _run("at", _rho_at, (r, v, a, j_lo, j_hi), (s,))
