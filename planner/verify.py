"""Independent dense verification of a planned motion.

Nothing here trusts the optimiser's poses: the actuator trajectory is sampled finely
(between the knots, and where a velocity peaks), the platform pose is recovered from the
direct kinematics by following the solution continuously from the start in the working
mode, and the constraints, margins and limits are checked on those samples.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from kinematics import Mode, Robot, pose_difference
from kinematics.dk import select_nearest

from . import jerk_profile
from .problem import Limits

LIMIT_RTOL = 1e-9
F_TOL = 1e-9
GOAL_TOL = 1e-8


@dataclass
class SegmentCheck:
    """Findings on one segment: `failures` is empty when it passed."""

    failures: list[str] = field(default_factory=list)
    min_det_a: float = np.inf  # min of sign_a * det A over the samples
    min_det_b: float = np.inf  # min of |det B|
    max_ratio: dict[str, float] = field(default_factory=dict)  # max |v|/vmax etc.
    max_residual: float = 0.0

    @property
    def ok(self) -> bool:
        return not self.failures


def follow_dk(robot: Robot, mode: Mode, rho: np.ndarray, sigma, reference: np.ndarray,
              start: np.ndarray) -> tuple[np.ndarray, str | None]:
    """Platform poses (m, 3) for actuator samples rho (m, 3), following the DK branch from
    `start` in working mode sigma.

    Each sample takes the DK solution nearest to `reference` (the optimiser's interpolated
    poses, used only to vectorise the search); then the choice is checked to be exactly the
    continuation: every sample's pose must be the solution nearest to its predecessor's, and
    the first must be `start`. Returns (poses, None) or (poses, reason) when the branch is
    ambiguous or lost."""
    model = robot.model(mode)
    sols = robot.dk(mode, rho)
    sigma = np.asarray(sigma, float)
    chosen = select_nearest(model, sols, rho, sigma, reference)
    if not np.all(np.isfinite(chosen)):
        k = int(np.argmax(~np.isfinite(chosen).all(axis=1)))
        return chosen, f"no DK solution in working mode {sigma.astype(int).tolist()} at sample {k}"
    first = select_nearest(model, sols[:1], rho[:1], sigma, start[None])[0]
    if np.abs(pose_difference(model.spec.angle_index, first, start)).max() > 1e-7:
        return chosen, "DK at the start is not the start pose"
    chosen[0] = first
    cont = select_nearest(model, sols[1:], rho[1:], sigma, chosen[:-1])
    jump = np.abs(pose_difference(model.spec.angle_index, cont, chosen[1:])).max(axis=1)
    if jump.size and jump.max() > 1e-9:
        k = int(np.argmax(jump)) + 1
        return chosen, f"DK branch is not followed continuously at sample {k}"
    # Unwrap alpha along the motion so that it is continuous.
    ai = model.spec.angle_index
    if ai is not None:
        steps = pose_difference(ai, chosen[1:], chosen[:-1])[:, ai]
        chosen[:, ai] = first[ai] + np.concatenate([[0.0], np.cumsum(steps)])
    return chosen, None


def check_kinematics(out: SegmentCheck, robot: Robot, mode: Mode, poses: np.ndarray, rho: np.ndarray,
                     t: np.ndarray, sigma, sign_a: float, sign_f: np.ndarray, eps_a: float,
                     eps_b: float) -> tuple[np.ndarray, np.ndarray]:
    """Closure (|F|), sign-consistent margins and working mode on samples (m, 3) at times t;
    findings go into `out`. Returns (det A, det B), each (m,)."""
    F = robot.constraints(mode, poses, rho)
    out.max_residual = float(np.abs(F).max())
    if out.max_residual > F_TOL:
        out.failures.append(f"|F| = {out.max_residual:.3g} > {F_TOL}")
    det_a = robot.det_a(mode, poses, rho)
    det_b = robot.det_b(mode, poses, rho)
    fac = robot.det_a_factors(mode, poses, rho)
    fb = robot.det_b_factors(mode, poses, rho)
    out.min_det_a = float(np.min(sign_a * det_a))
    out.min_det_b = float(np.min(np.abs(det_b)))
    if out.min_det_a < eps_a * (1 - LIMIT_RTOL):
        k = int(np.argmin(sign_a * det_a))
        out.failures.append(f"det A margin: {sign_a * det_a[k]:.4g} < {eps_a:.4g} at t = {t[k]:.4f} s")
    if np.any(fac * sign_f <= 0):
        k = int(np.argmax((fac * sign_f <= 0).any(axis=1)))
        out.failures.append(f"a det A factor changes sign at t = {t[k]:.4f} s (aspect left)")
    if np.any(fb * np.asarray(sigma) <= 0):
        k = int(np.argmax((fb * np.asarray(sigma) <= 0).any(axis=1)))
        out.failures.append(f"working mode changes (a B_ii changes sign) at t = {t[k]:.4f} s")
    if out.min_det_b < eps_b * (1 - LIMIT_RTOL):
        k = int(np.argmin(np.abs(det_b)))
        out.failures.append(f"det B margin: {abs(det_b[k]):.4g} < {eps_b:.4g} at t = {t[k]:.4f} s")
    return det_a, det_b


def check_limits(out: SegmentCheck, v: np.ndarray, a: np.ndarray, j: np.ndarray, rho: np.ndarray,
                 limits: Limits, exact: tuple | None = None) -> None:
    """Velocity, acceleration, jerk and stroke limits on samples (m, 3) (relative tolerance
    LIMIT_RTOL). `exact` = (max |v|, max |a|, max |j|, (min rho, max rho)) per actuator, when the
    caller knows the extremes between samples too."""
    ex = exact or (0.0, 0.0, 0.0, (np.inf, -np.inf))
    for name, arr, top, lim in (("velocity", v, ex[0], limits.max_velocity),
                                ("acceleration", a, ex[1], limits.max_acceleration),
                                ("jerk", j, ex[2], limits.max_jerk)):
        ratio = float(max(np.max(np.abs(arr) / lim), np.max(np.asarray(top) / lim)))
        out.max_ratio[name] = ratio
        if ratio > 1 + LIMIT_RTOL:
            out.failures.append(f"{name} limit exceeded by a factor {ratio:.9f}")
    if limits.stroke is not None:
        lo, hi = limits.stroke
        rmin, rmax = min(rho.min(), np.min(ex[3][0])), max(rho.max(), np.max(ex[3][1]))
        if rmin < lo - LIMIT_RTOL * max(1.0, abs(lo)) or rmax > hi + LIMIT_RTOL * max(1.0, abs(hi)):
            out.failures.append(f"stroke [{lo}, {hi}] left: rho in [{rmin:.6g}, {rmax:.6g}]")


def dense_times(t_knots: np.ndarray, a: np.ndarray, jerk: np.ndarray, per_interval: int) -> np.ndarray:
    """Knot times, `per_interval` points inside every interval and every velocity peak."""
    frac = np.linspace(0.0, 1.0, per_interval + 1)[:-1]
    h = np.diff(t_knots)
    inner = (t_knots[:-1, None] + frac[None, :] * h[:, None]).ravel()
    peaks = jerk_profile.interval_extrema_times(t_knots, a, jerk)
    return np.unique(np.concatenate([inner, peaks, t_knots[-1:]]))


def check_segment(robot: Robot, mode: Mode, t_knots, X_knots, rho_k, v_k, a_k, j_k, sigma,
                  sign_a: float, sign_f: np.ndarray, eps_a: float, eps_b: float, limits: Limits,
                  x_start: np.ndarray, x_goal: np.ndarray, per_interval: int = 16,
                  pose_bounds: dict[str, tuple[float, float]] | None = None) -> SegmentCheck:
    """Check one segment's continuous trajectory (see module docstring)."""
    out = SegmentCheck()
    t = dense_times(t_knots, a_k, j_k, per_interval)
    rho, v, a, j = jerk_profile.evaluate(t_knots, rho_k, v_k, a_k, j_k, t)
    ai = robot.model(mode).spec.angle_index
    ref = np.column_stack([np.interp(t, t_knots, X_knots[:, i]) for i in range(3)])
    poses, problem = follow_dk(robot, mode, rho, sigma, ref, x_start)
    if problem:
        out.failures.append(problem)
        return out
    check_kinematics(out, robot, mode, poses, rho, t, sigma, sign_a, sign_f, eps_a, eps_b)
    check_limits(out, v, a, j, rho, limits)
    coords = robot.model(mode).spec.coords
    for c, (lo, hi) in (pose_bounds or {}).items():
        if c in coords:
            col = poses[:, coords.index(c)]
            if col.min() < lo - LIMIT_RTOL or col.max() > hi + LIMIT_RTOL:
                out.failures.append(f"pose bound {c} in [{lo}, {hi}] left: [{col.min():.6g}, {col.max():.6g}]")
    end_err = float(np.abs(pose_difference(ai, poses[-1], x_goal)).max())
    if end_err > GOAL_TOL:
        out.failures.append(f"goal missed by {end_err:.3g}")
    return out
