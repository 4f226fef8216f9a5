"""Direct kinematics: every real solution, in closed form, vectorised, polished by Newton.

Legs whose constraint does not involve alpha are spheres (mode 1) or circles (modes 2-4) in
the translation coordinates: intersecting them gives 0 or 2 positions. In modes 2-4 the
remaining leg is then k0 + kc cos(alpha) + ks sin(alpha) = 0, which gives 0 or 2 angles per
position. So mode 1 has 0 or 2 solutions and modes 2-4 have 0, 2 or 4 (paper, Sec. 3.2).
"""

from __future__ import annotations

import numpy as np

from .angles import pose_difference, wrap
from .symbolic import TANGENCY_TOL, ModeModel  # noqa: F401  (TANGENCY_TOL: see symbolic.py)

POLISH_TOL = 1e-13
POLISH_ITERATIONS = 6
ACCEPT_TOL = 1e-10
"""A solution is returned only if, after polishing, max |F_i| <= ACCEPT_TOL * l^2."""


def _max_abs(F: np.ndarray) -> np.ndarray:
    """max_i |F_i| over the last axis (size 3), NaN if any is NaN; cheaper than .max(-1)."""
    return np.maximum(np.maximum(np.abs(F[..., 0]), np.abs(F[..., 1])), np.abs(F[..., 2]))


def solve_all(model: ModeModel, rho: np.ndarray) -> np.ndarray:
    """All real DK solutions: (..., K, 3) mode poses, NaN rows where there are fewer than
    K = 2 (mode 1) or 4 (modes 2-4). Angles are in [-pi, pi).

    The closed form (`dk_solve`, derived in symbolic.py) gives every candidate and its F;
    only candidates with max |F_i| > POLISH_TOL get Newton steps, and those still above
    ACCEPT_TOL * l^2 afterwards are dropped."""
    rho = np.asarray(rho, dtype=float)
    batch = rho.shape[:-1]
    flat, F = model.numpy["dk_solve"](rho.reshape(-1, 3))
    k = flat.shape[-1] // 3
    poses = flat.reshape(-1, k, 3)
    res = _max_abs(F.reshape(-1, k, 3))
    finite = np.isfinite(res)
    todo = finite & (res > POLISH_TOL)
    if todo.any():
        idx = np.nonzero(todo)
        rho_b = np.broadcast_to(rho.reshape(-1, 1, 3), poses.shape)
        fixed, fres = polish(model, poses[idx], rho_b[idx], with_residual=True)
        if model.spec.angle_index is not None:  # Newton may step across -pi: wrap again
            ai = model.spec.angle_index
            fixed[:, ai] = wrap(fixed[:, ai])
        poses[idx] = fixed
        finite[idx] = fres <= ACCEPT_TOL * model.geometry.l**2
    poses[~finite] = np.nan
    ai = model.spec.angle_index
    if ai is not None:  # alpha = pi by rounding of the closed form's wrap
        col = poses[..., ai]
        col[col >= np.pi] -= 2.0 * np.pi
    return poses.reshape(batch + (k, 3))


def polish(model: ModeModel, poses: np.ndarray, rho: np.ndarray, with_residual: bool = False):
    """Newton steps X <- X - A^-1 F on the entries whose |F| exceeds POLISH_TOL.
    Returns the poses (and, with_residual, their final max |F_i|)."""
    poses = np.array(poses, dtype=float)
    rho_b = np.broadcast_to(rho, poses.shape)
    for _ in range(POLISH_ITERATIONS + 1):
        F = model.numpy["F"](poses, rho_b)[0]
        res = _max_abs(F)
        bad = np.isfinite(res) & (res > POLISH_TOL)
        if not bad.any() or _ == POLISH_ITERATIONS:
            break
        A, _B = model.numpy["jacobians"](poses[bad], rho_b[bad])
        with np.errstate(invalid="ignore", divide="ignore"):
            try:
                step = np.linalg.solve(A, F[bad][..., None])[..., 0]
            except np.linalg.LinAlgError:
                step = np.stack([np.linalg.lstsq(a, f, rcond=None)[0] for a, f in zip(A, F[bad])])
        poses[bad] -= step
    return (poses, res) if with_residual else poses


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
