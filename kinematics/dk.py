"""Direct kinematics: every real solution, in closed form, vectorised, polished by Newton.

Legs whose constraint does not involve alpha are spheres (mode 1) or circles (modes 2-4) in
the translation coordinates: intersecting them gives 0 or 2 positions. In modes 2-4 the
remaining leg is then k0 + kc cos(alpha) + ks sin(alpha) = 0, which gives 0 or 2 angles per
position. So mode 1 has 0 or 2 solutions and modes 2-4 have 0, 2 or 4 (paper, Sec. 3.2).
"""

from __future__ import annotations

import numpy as np

from .angles import pose_difference, wrap
from .symbolic import ModeModel

POLISH_TOL = 1e-13
POLISH_ITERATIONS = 6
TANGENCY_TOL = 1e-12
"""Relative size of a negative discriminant (or of |cos| - 1 for the angle) that is taken as
rounding of a tangency: a double root, which is where the robot is in a parallel singularity
(e.g. the home pose in modes 1 and 3 when sigma1 != sigma2)."""
ACCEPT_TOL = 1e-10
"""A solution is returned only if, after polishing, max |F_i| <= ACCEPT_TOL * l^2."""


def _line_sphere_roots(p0: np.ndarray, d: np.ndarray, g0: np.ndarray, h0: np.ndarray) -> np.ndarray:
    """Parameters t (..., 2) where p0 + t d meets |w|^2 + g0.w + h0 = 0 (NaN if none)."""
    a = np.einsum("...i,...i->...", d, d)
    b = 2.0 * np.einsum("...i,...i->...", p0, d) + np.einsum("...i,...i->...", g0, d)
    c = np.einsum("...i,...i->...", p0, p0) + np.einsum("...i,...i->...", g0, p0) + h0
    disc = b * b - 4.0 * a * c
    # Rounding scale of disc: a tangency (double root) computes as disc = +-that. h0 is
    # |g0|^2/4 - radius^2 computed from terms of size |g0|^2/4, hence that term.
    pp = np.einsum("...i,...i->...", p0, p0)
    gg = np.einsum("...i,...i->...", g0, g0)
    scale = b * b + 4.0 * np.abs(a) * (pp + np.sqrt(pp * gg) + 0.25 * gg + np.abs(h0))
    disc = np.where((disc < 0.0) & (disc >= -TANGENCY_TOL * scale), 0.0, disc)
    with np.errstate(invalid="ignore", divide="ignore"):
        root = np.sqrt(disc)
        return np.stack([(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)], axis=-1)


def _intersect_spheres(h: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Common points (..., 2, k) of k spheres |w|^2 + g_i.w + h_i = 0 in R^k, k = 2 or 3."""
    k = g.shape[-1]
    # Differences of sphere equations are planes (radical planes) n_j . w = c_j.
    n = g[..., 1:, :] - g[..., :1, :]
    c = -(h[..., 1:] - h[..., :1])
    with np.errstate(invalid="ignore", divide="ignore"):
        if k == 2:
            n1 = n[..., 0, :]
            d = np.stack([-n1[..., 1], n1[..., 0]], axis=-1)
            p0 = n1 * (c[..., 0] / np.einsum("...i,...i->...", n1, n1))[..., None]
        elif k == 3:
            n1, n2 = n[..., 0, :], n[..., 1, :]
            d = np.cross(n1, n2)
            n11 = np.einsum("...i,...i->...", n1, n1)
            n22 = np.einsum("...i,...i->...", n2, n2)
            n12 = np.einsum("...i,...i->...", n1, n2)
            det = n11 * n22 - n12 * n12
            a1 = (c[..., 0] * n22 - c[..., 1] * n12) / det
            a2 = (c[..., 1] * n11 - c[..., 0] * n12) / det
            p0 = n1 * a1[..., None] + n2 * a2[..., None]
        else:
            raise NotImplementedError(f"sphere intersection in R^{k}")
    t = _line_sphere_roots(p0, d, g[..., 0, :], h[..., 0])
    return p0[..., None, :] + t[..., :, None] * d[..., None, :]


def solve_all(model: ModeModel, rho: np.ndarray) -> np.ndarray:
    """All real DK solutions: (..., K, 3) mode poses, NaN rows where there are fewer than
    K = 2 (mode 1) or 4 (modes 2-4). Angles are in [-pi, pi)."""
    rho = np.asarray(rho, dtype=float)
    h, g = model.numpy["dk_circles"](rho)
    w = _intersect_spheres(h, g)  # (..., 2, ntrans)
    trans = model.translation_index
    if model.angle_leg is None:
        poses = np.empty(rho.shape[:-1] + (2, 3))
        poses[..., list(trans)] = w
    else:
        ai = model.spec.angle_index
        X = np.zeros(rho.shape[:-1] + (2, 3))
        X[..., list(trans)] = w
        k0, kc, ks = np.moveaxis(model.numpy["dk_trig"](X, rho[..., None, :])[0], -1, 0)
        with np.errstate(invalid="ignore", divide="ignore"):
            phi = np.arctan2(ks, kc)
            ratio = -k0 / np.hypot(kc, ks)
            # |ratio| rounded just above 1 is a tangency (double root in alpha).
            ratio = np.where((np.abs(ratio) > 1.0) & (np.abs(ratio) <= 1.0 + TANGENCY_TOL),
                             np.sign(ratio), ratio)
            delta = np.arccos(ratio)
        angles = np.stack([phi - delta, phi + delta], axis=-1)  # (..., 2, 2)
        poses = np.repeat(X[..., :, None, :], 2, axis=-2)  # (..., 2, 2, 3)
        poses[..., ai] = wrap(angles)
        poses = poses.reshape(rho.shape[:-1] + (4, 3))
    poses[~np.isfinite(poses).all(axis=-1)] = np.nan
    poses = polish(model, poses, rho[..., None, :])
    if model.angle_leg is not None:  # Newton may step across -pi: wrap again
        ai = model.spec.angle_index
        poses[..., ai] = wrap(poses[..., ai])
    with np.errstate(invalid="ignore"):
        F = model.numpy["F"](poses, rho[..., None, :])[0]
        poses[~(np.abs(F).max(axis=-1) <= ACCEPT_TOL * model.geometry.l**2)] = np.nan
    return poses


def polish(model: ModeModel, poses: np.ndarray, rho: np.ndarray) -> np.ndarray:
    """Newton steps X <- X - A^-1 F on the entries whose |F| exceeds POLISH_TOL."""
    poses = poses.copy()
    rho_b = np.broadcast_to(rho, poses.shape)
    for _ in range(POLISH_ITERATIONS):
        F = model.numpy["F"](poses, rho_b)[0]
        bad = np.isfinite(F).all(axis=-1) & (np.abs(F).max(axis=-1) > POLISH_TOL)
        if not bad.any():
            break
        A, _ = model.numpy["jacobians"](poses[bad], rho_b[bad])
        with np.errstate(invalid="ignore", divide="ignore"):
            try:
                step = np.linalg.solve(A, F[bad][..., None])[..., 0]
            except np.linalg.LinAlgError:
                step = np.stack([np.linalg.lstsq(a, f, rcond=None)[0] for a, f in zip(A, F[bad])])
        poses[bad] -= step
    return poses


def select_nearest(
    model: ModeModel,
    solutions: np.ndarray,
    rho: np.ndarray,
    working_mode: np.ndarray,
    reference: np.ndarray,
) -> np.ndarray:
    """From solutions (..., K, 3), the one in `working_mode` nearest to `reference` (..., 3)
    (angle distance modulo 2 pi). Its angle is returned unwrapped next to the reference's,
    so that following a moving robot gives a continuous alpha. NaN where none matches."""
    rho_b = np.broadcast_to(np.asarray(rho, float)[..., None, :], solutions.shape)
    signs = np.sign(model.numpy["det_b_factors"](solutions, rho_b)[0])
    ok = np.all(signs == working_mode, axis=-1) & np.isfinite(solutions).all(axis=-1)
    ref = np.asarray(reference, float)[..., None, :]
    diff = pose_difference(model.spec.angle_index, solutions, ref)
    dist = np.where(ok, np.einsum("...i,...i->...", diff, diff), np.inf)
    best = np.argmin(dist, axis=-1)
    chosen = np.take_along_axis(diff, best[..., None, None], axis=-2)[..., 0, :] + ref[..., 0, :]
    found = np.isfinite(np.take_along_axis(dist, best[..., None], axis=-1)[..., 0])
    chosen[~found] = np.nan
    return chosen
