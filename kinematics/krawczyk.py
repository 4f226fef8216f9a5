"""Krawczyk's test: a rigorous enclosure of the pose X solving F(X, rho) = 0 for every rho in a box.

For a pose box X, a point x~ in it, a box R of actuator positions and a point matrix Y
(here inv(A(x~, rho~)) at the midpoints), the Krawczyk operator is

    K = x~ - Y F(x~, R) + (I - Y A(X, R)) (X - x~),

evaluated in interval arithmetic (kinematics.interval). Every solution in X of
F(x, rho) = 0 with rho in R lies in K. If K lies strictly inside X, then for every rho in R
there is exactly one solution in X, and every matrix of A(X, R) is nonsingular (Krawczyk,
Moore; Neumaier, "Interval methods for systems of equations", Thm. 5.1.8). The angle
coordinate is an ordinary real coordinate here. Y only has to be some point matrix for this
to hold, so it (and Newton's box centres) may come from the parametric point programs,
whose last bits differ from the numeric models'.

The iterations (`_iterations`), Newton's method, Y and the pose spread run as compiled
kernels where they are built (kinematics.kernels; the same bits as the numpy code here,
which is the reference and the fallback).
"""

from __future__ import annotations

from functools import partial

import numpy as np

from . import interval as iv
from .kernels import krawczyk_kernel, model_interval, newton_kernel, point_functions, pose_kernels
from .modes import Mode


def inv3(A: np.ndarray) -> np.ndarray:
    """Inverse of 3x3 matrices (..., 3, 3) by the adjugate; inf/NaN where singular (no raise)."""
    a, b, c = A[..., 0, 0], A[..., 0, 1], A[..., 0, 2]
    d, e, f = A[..., 1, 0], A[..., 1, 1], A[..., 1, 2]
    g, h, k = A[..., 2, 0], A[..., 2, 1], A[..., 2, 2]
    adj = np.stack([
        np.stack([e * k - f * h, c * h - b * k, b * f - c * e], axis=-1),
        np.stack([f * g - d * k, a * k - c * g, c * d - a * f], axis=-1),
        np.stack([d * h - e * g, b * g - a * h, a * e - b * d], axis=-1),
    ], axis=-2)
    det = a * adj[..., 0, 0] + b * adj[..., 1, 0] + c * adj[..., 2, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        return adj / det[..., None, None]


def newton(robot, mode: int | Mode, x: np.ndarray, rho: np.ndarray, iterations: int = 4) -> np.ndarray:
    """Newton's method on F(., rho) = 0 from x (..., 3) (point arithmetic; NaN where singular).

    F and A are the parametric model's point programs (`numpy_eval.point_program`, the
    geometry's lengths as input) and the step Y F is summed in index order, so the compiled
    kernel (`kernels.newton_kernel`) and this numpy form give the same bits."""
    model = robot.model(mode)
    x = np.array(x, dtype=float)
    rho = np.asarray(rho, dtype=float)
    shape = np.broadcast_shapes(x.shape, rho.shape)
    x = np.broadcast_to(x, shape).reshape(-1, 3)
    rho = np.broadcast_to(rho, shape).reshape(-1, 3)
    run = newton_kernel(model)
    if run is not None:
        return run(x, rho, iterations).reshape(shape)
    F, jac = point_functions(Mode(int(model.spec.mode)))
    g = np.broadcast_to(np.asarray(model.geometry.lengths(), dtype=float), (x.shape[0], 5))
    x = x.copy()
    with np.errstate(all="ignore"):
        for _ in range(iterations):
            Y = inv3(jac(x, rho, g)[0].reshape(-1, 3, 3).swapaxes(-1, -2))
            f = F(x, rho, g)[0]
            step = Y[:, :, 0] * f[:, 0, None] + Y[:, :, 1] * f[:, 1, None] + Y[:, :, 2] * f[:, 2, None]
            x = x - step
    return x.reshape(shape)


def _point_jacobians(model, x: np.ndarray, rho: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, B (n, 3, 3), F (n, 3)) at points (n, 3): the parametric model's point programs
    (the compiled kernels' reference)."""
    F, jac = point_functions(Mode(int(model.spec.mode)))
    g = np.broadcast_to(np.asarray(model.geometry.lengths(), dtype=float), (x.shape[0], 5))
    A, B = jac(x, rho, g)  # column-major (n, 9) each
    return A.reshape(-1, 3, 3).swapaxes(-1, -2), B.reshape(-1, 3, 3).swapaxes(-1, -2), F(x, rho, g)[0]


def jacobian_inverse(model, x: np.ndarray, rho: np.ndarray) -> np.ndarray:
    """Y = A(x, rho)^-1 (n, 3, 3) at points (n, 3), all NaN where it is not finite (Krawczyk's
    point matrix); compiled where the kernels are built (the same bits)."""
    kernels = pose_kernels(model)
    if kernels is not None:
        return kernels[0](x, rho)
    with np.errstate(all="ignore"):
        Y = inv3(_point_jacobians(model, np.asarray(x, dtype=float), np.asarray(rho, dtype=float))[0])
    return np.where(np.isfinite(Y).all(axis=(-2, -1), keepdims=True), Y, np.nan)


def pose_spread(model, x: np.ndarray, rho: np.ndarray, mid: tuple, velocity: tuple | None = None,
                half_time: np.ndarray | None = None) -> np.ndarray:
    """Linearised spread (n, 3) of the pose around points x (n, 3) at rho (n, 3): |A^-1 B| times
    the radius of rho's box mid = (lo, hi), plus the Newton residual |A^-1 F|, and, given the
    velocity box (lo, hi) and the half time box (n,), |A^-1 B rho'_mid| h + |A^-1 B| rho'_radius h
    (the motion's direction kept). Sums in index order; compiled where the kernels are built
    (the same bits)."""
    kernels = pose_kernels(model)
    if kernels is not None:
        return kernels[1](x, rho, mid, velocity, half_time)
    with np.errstate(all="ignore"):
        A, B, F = _point_jacobians(model, np.asarray(x, dtype=float), np.asarray(rho, dtype=float))
        Y = inv3(A)

        def times(M, u):  # M (n, 3, 3) u (n, 3), summed in index order
            return M[:, :, 0] * u[:, 0, None] + M[:, :, 1] * u[:, 1, None] + M[:, :, 2] * u[:, 2, None]

        YB = Y[:, :, 0, None] * B[:, None, 0, :] + Y[:, :, 1, None] * B[:, None, 1, :] + Y[:, :, 2, None] * B[:, None, 2, :]
        spread = times(np.abs(YB), 0.5 * (mid[1] - mid[0]))
        spread = spread + np.abs(times(Y, F))
        if velocity is not None:
            vm, vr = 0.5 * (velocity[0] + velocity[1]), 0.5 * (velocity[1] - velocity[0])
            h = np.broadcast_to(np.asarray(half_time, dtype=float), (x.shape[0],))[:, None]
            spread = spread + h * np.abs(times(YB, vm))
            spread = spread + h * times(np.abs(YB), vr)
    return spread


def enclose_pose(robot, mode: int | Mode, rho_lo, rho_hi, x_guess, radius,
                 iterations: int = 3, *, rho_mid: tuple | None = None,
                 velocity: tuple | None = None, half_time: np.ndarray | None = None,
                 retries: int = 1,
                 out_radius: np.ndarray | None = None,
                 lengths: tuple | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Prove, for each of n boxes, that F(X, rho) = 0 has exactly one solution X in the pose
    box [x_guess - radius, x_guess + radius] for every rho in [rho_lo, rho_hi].

    rho_lo, rho_hi, x_guess: (n, 3); radius: (n, 3) or broadcastable (> 0; lengths in the
    robot's unit, the angle in rad). Krawczyk's operator is iterated (K intersected with the
    box) to tighten the enclosure. Returns (proved (n,) bool, X_lo, X_hi (n, 3)): where proved,
    the solution for every rho in the box lies in [X_lo, X_hi] (which is inside the box).

    Path form: when the box of rho is the range of a motion rho(t) over a time box
    [t_m - half_time, t_m + half_time] (n,), with rho(t_m) in rho_mid = (lo, hi) and rho'(t) in
    velocity = (lo, hi) (each (n, 3)), the claim is made for every rho(t) of the motion, and
    F(x~, rho(t)) is also enclosed by the mean-value form F(x~, rho_mid) + (B(x~, R) velocity)
    [-half_time, half_time]. That form keeps the direction of motion: the box of rho alone
    holds combinations of the actuators far off the path, which near a singularity map to
    poses far apart (the wrapping effect), and Krawczyk's test would fail on it.

    A box that is not proved is tried again (`retries` times) with its radius raised to twice
    the first K's extent around x_guess (epsilon-inflation): a radius guessed from the
    linearised spread misses second-order motion. `out_radius` (n, 3), if given, receives the
    radius of the box in which uniqueness was proved.

    `lengths` = (lo (5,), hi (5,)): a box of the robot's lengths (d1, d2, d3, d4, l; e.g.
    `Uncertainty.lengths`); F and A are then enclosed over it too, and the claim is made for
    every robot in the box: for each one and every rho, exactly one solution in the pose box
    (the theorem holds for each fixed set of lengths, and each one's K lies in the K computed
    over the box). None: the geometry's own lengths."""
    with np.errstate(all="ignore"):  # inf - inf etc. give NaN bounds: never "proved"
        return _enclose_pose(robot, mode, rho_lo, rho_hi, x_guess, radius, iterations,
                             rho_mid=rho_mid, velocity=velocity, half_time=half_time,
                             retries=retries, out_radius=out_radius, lengths=lengths)


def _enclose_pose(robot, mode: int | Mode, rho_lo, rho_hi, x_guess, radius,
                 iterations: int = 3, *, rho_mid: tuple | None = None,
                 velocity: tuple | None = None,
                 half_time: np.ndarray | None = None,
                 retries: int = 1,
                 out_radius: np.ndarray | None = None,
                 lengths: tuple | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The work of `enclose_pose`."""
    rho_lo = np.asarray(rho_lo, dtype=float)
    rho_hi = np.asarray(rho_hi, dtype=float)
    xc = np.asarray(x_guess, dtype=float)
    n = rho_lo.shape[0] if rho_lo.ndim == 2 else -1
    for name, arr in (("rho_lo", rho_lo), ("rho_hi", rho_hi), ("x_guess", xc)):
        if arr.shape != (n, 3):
            raise ValueError(f"{name}: expected shape ({n}, 3), got {arr.shape}")
    radius = np.broadcast_to(np.asarray(radius, dtype=float), (n, 3))
    if out_radius is not None:
        out_radius[...] = radius
    if np.any(~(radius > 0)):
        raise ValueError("radius: must be positive (and finite)")
    if np.any(~(rho_lo <= rho_hi)):
        raise ValueError("rho_lo: must be <= rho_hi (and finite)")
    model = robot.model(mode)
    Xl, Xh = iv.down(xc - radius), iv.up(xc + radius)
    rho_m = 0.5 * (rho_lo + rho_hi)
    Y = jacobian_inverse(model, xc, rho_m)
    path = rho_mid is not None
    if path:
        rho_mid = tuple(np.asarray(m, dtype=float) for m in rho_mid)
        velocity = tuple(np.asarray(m, dtype=float) for m in velocity)
        half_time = np.asarray(half_time, dtype=float)
    proved, Xl, Xh, first_K = krawczyk_iterations(model, rho_lo, rho_hi, xc, Xl, Xh, Y, iterations,
                                                  rho_mid if path else None, velocity if path else None,
                                                  half_time if path else None, lengths=lengths)
    if retries > 0 and not proved.all():
        with np.errstate(invalid="ignore"):
            reach = np.maximum(np.abs(first_K[0] - xc), np.abs(first_K[1] - xc))
            wider = np.maximum(radius, 2.0 * reach)
        again = ~proved & np.all(np.isfinite(wider) & (wider > radius), axis=-1)
        if again.any():
            idx = np.flatnonzero(again)
            sub = (lambda pair: None if pair is None else (pair[0][idx], pair[1][idx]))
            r2 = np.empty((idx.size, 3))
            p2, l2, h2 = _enclose_pose(
                robot, mode, rho_lo[idx], rho_hi[idx], xc[idx], wider[idx], iterations,
                rho_mid=sub(rho_mid), velocity=sub(velocity),
                half_time=None if half_time is None else np.asarray(half_time)[idx],
                retries=retries - 1, out_radius=r2, lengths=lengths)
            proved[idx], Xl[idx], Xh[idx] = p2, l2, h2
            if out_radius is not None:
                out_radius[idx] = np.where(p2[:, None], r2, out_radius[idx])
    return proved, Xl, Xh


def krawczyk_iterations(model, rho_lo, rho_hi, xc, Xl, Xh, Y, iterations, rho_mid, velocity, half_time,
                        lengths=None):
    """Krawczyk's operator iterated on the boxes [Xl, Xh] (n, 3) around xc (n, 3) with the
    point matrices Y (n, 3, 3), for rho in [rho_lo, rho_hi] (n, 3), over the lengths' box
    `lengths` ((lo (5,), hi (5,)), None: the geometry's): (proved (n,), X_lo, X_hi, the first
    K (lo, hi)). rho_mid, velocity ((lo, hi) each) and half_time (n,): the mean-value form
    along a motion, else None (F over the box of rho). The compiled kernel where it is built,
    else numpy: the same bits. What `enclose_pose` runs, and what a re-check of a stored
    enclosure runs (no Newton, no retry)."""
    iterate = krawczyk_kernel(model, lengths) or partial(_iterations, lengths=lengths)
    return iterate(model, rho_lo, rho_hi, xc, Xl, Xh, Y, iterations, rho_mid, velocity, half_time)


def _iterations(model, rho_lo, rho_hi, xc, Xl, Xh, Y, iterations, rho_mid, velocity, half_time, *,
                lengths=None):
    """Krawczyk's operator iterated on n boxes [Xl, Xh] (n, 3) around xc with the point
    matrices Y (n, 3, 3), in numpy: (proved (n,), X_lo, X_hi, the first K (lo, hi)); `lengths`
    the lengths' box (None: the geometry's). The compiled kernel (`kernels.krawczyk_kernel`,
    generated by `interval_c.KRAWCZYK`) does the same operations in the same order and gives
    the same bits."""
    jac_iv = model_interval(model, "jacobians", lengths)
    eye = np.eye(3)
    n = xc.shape[0]
    proved = np.zeros(n, dtype=bool)
    empty = np.zeros(n, dtype=bool)
    path = rho_mid is not None
    if path:
        hl = -np.asarray(half_time, dtype=float)[:, None]
        hh = -hl
    g_lo, g_hi = (None, None) if lengths is None else (np.asarray(b, dtype=float) for b in lengths)
    unc = g_lo is not None and bool(np.any(g_lo != g_hi))
    if unc:
        # Over a box of lengths G, F(x~, rho, g) = F(x~, rho, g0) + F_g(x~, rho, xi) (g - g0):
        # the mean-value form keeps the rows' correlation through the lengths (the natural
        # form over G loses it); F_g over the first box, which x~ never leaves.
        g0 = 0.5 * (g_lo + g_hi)
        dgl, dgh = iv.sub(g_lo, g_hi, g0, g0)
        F_iv = model_interval(model, "F", (g0, g0))
        FGl, FGh = model_interval(model, "F_lengths", lengths)(Xl, Xh, rho_lo, rho_hi)[0]
        YGl, YGh = iv.point_matmat(Y, FGl, FGh)
        Tl, Th = iv.matvec(YGl, YGh, np.broadcast_to(dgl, (n, 5)), np.broadcast_to(dgh, (n, 5)))
    else:
        F_iv = model_interval(model, "F", lengths)

    def y_f(xt):
        """Enclosure of Y F(xt, rho) for every rho of the box (or of the path)."""
        if not path:
            out = iv.point_matvec(Y, *F_iv(xt, xt, rho_lo, rho_hi)[0])
            return iv.add(*out, Tl, Th) if unc else out
        # mean-value form along the path (the natural form adds nothing here: the
        # path's enclosure is the tighter one by far)
        Fl, Fh = F_iv(xt, xt, rho_mid[0], rho_mid[1])[0]
        _, (Bl, Bh) = jac_iv(xt, xt, rho_lo, rho_hi)
        BVl, BVh = iv.matvec(Bl, Bh, velocity[0], velocity[1])
        Gl, Gh = iv.mul(*iv.point_matvec(Y, BVl, BVh), hl, hh)
        out = iv.add(*iv.point_matvec(Y, Fl, Fh), Gl, Gh)
        return iv.add(*out, Tl, Th) if unc else out

    xt = xc
    YFl, YFh = y_f(xt)
    first_K = None
    for it in range(iterations):
        (Al, Ah), _ = jac_iv(Xl, Xh, rho_lo, rho_hi)
        YAl, YAh = iv.point_matmat(Y, Al, Ah)
        Ml, Mh = iv.sub(eye, eye, YAl, YAh)
        dl, dh = iv.sub(Xl, Xh, xt, xt)
        Dl, Dh = iv.matvec(Ml, Mh, dl, dh)
        Kl, Kh = iv.add(*iv.sub(xt, xt, YFl, YFh), Dl, Dh)
        if first_K is None:
            first_K = (Kl, Kh)
        with np.errstate(invalid="ignore"):
            inside = np.all((Kl > Xl) & (Kh < Xh), axis=-1)
        # Every solution in the box lies in K, so K n X keeps them all: a later strict
        # inclusion proves uniqueness in the original box too.
        proved |= inside & ~empty
        Xl = np.where(np.isnan(Kl), Xl, np.maximum(Xl, Kl))
        Xh = np.where(np.isnan(Kh), Xh, np.minimum(Xh, Kh))
        empty |= np.any(Xl > Xh, axis=-1)
        Xl = np.where(empty[:, None], xc, Xl)  # keep shapes sane; empty boxes stay unproved
        Xh = np.where(empty[:, None], xc, Xh)
        if it + 1 < iterations:
            # x~ must stay in the box (the mean-value argument runs from x~ to the solution)
            out = np.any((xt < Xl) | (xt > Xh), axis=-1)
            if out.any():
                xt = np.where(out[:, None], 0.5 * (Xl + Xh), xt)
                YFl, YFh = y_f(xt)
    proved &= ~empty
    return proved, Xl, Xh, first_K
