"""A moving start (`ActuatorStart` with velocity or acceleration): the checks that come before
planning from it, and Ruckig's brake from it (what `planner.online.stop` tries first, and what
the pipeline uses to tell why a moving start has no motion)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from kinematics import Mode, Robot

from planner.profile import ruckig_stage
from planner.model.segment import SegmentResult
from planner.model.problem import ActuatorStart, PlanRequest
from planner.model.properties import Check
from planner.checks.verification import CheckedSegment, Context, branch_poses, verify_segment


def _linear_reference(robot: Robot, mode: Mode, x0: np.ndarray, rho0: np.ndarray, rho: np.ndarray) -> np.ndarray:
    """First-order poses (m, 3) at actuator positions rho (m, 3) near (x0, rho0): x0 - A^-1 B
    (rho - rho0); a reference for the verifier's branch following, which checks it."""
    A, B = robot.jacobians(mode, x0, rho0)
    out = x0 - np.linalg.solve(A, B @ (rho - rho0).T).T
    out[0] = x0
    return out


def _branch_reference(robot: Robot, mode: Mode, sigma, x0: np.ndarray, rho0: np.ndarray,
                      rho: np.ndarray) -> np.ndarray | None:
    """Poses (m, 3) at actuator samples rho (m, 3) on the DK branch through x0, the first-order
    guess first (`verification.branch_poses`)."""
    return branch_poses(robot, mode, rho, sigma=sigma, start=x0,
                        reference=_linear_reference(robot, mode, x0, rho0, rho))


def state_to_rest_segment(robot: Robot, ctx: Context, start: ActuatorStart, goal: np.ndarray, *,
                          sign_f: np.ndarray, certify: bool, index: int = 0) -> CheckedSegment:
    """Ruckig's time-optimal motion from `start`'s state to rest at pose `goal` (3,), in the
    start's mode, as segment `index` with its verification (or why there is none)."""
    rho1 = robot.ik(start.mode, goal, ctx.sigma)
    if not np.isfinite(rho1).all():
        return CheckedSegment(None, why=("the target is out of reach",))
    ph = ruckig_stage.rest_to_rest(start.mode, start.rho, rho1, ctx.limits, v0=start.velocity,
                                   a0=start.acceleration)
    if ph is None or ph.T <= 0:
        return CheckedSegment(None, why=("Ruckig finds no motion to the target",))
    seg = ph.as_segment(np.zeros((2, 3)), np.array([0.0, ph.T]), time_optimal=True, start_state=start.state,
                        end_rho=rho1)
    return _verified(robot, ctx, start, seg, sign_f=sign_f, certify=certify, index=index)


def brake_segment(robot: Robot, ctx: Context, start: ActuatorStart, *, sign_f: np.ndarray,
                  certify: bool) -> CheckedSegment:
    """Ruckig's brake (`ruckig_stage.brake`) from `start` as a segment with its verification
    (or why there is none)."""
    if not start.moving:  # already at rest: the stop is this one state
        z = np.zeros((1, 3))
        seg = SegmentResult(start.mode, np.zeros(1), start.pose[None].copy(), start.rho[None].copy(), z, z,
                            np.zeros((0, 3)), time_optimal=True)
    else:
        ph = ruckig_stage.brake(start.mode, start.rho, start.velocity, start.acceleration, ctx.limits)
        if ph is None:
            return CheckedSegment(None, why=("Ruckig finds no brake profile",))
        seg = ph.as_segment(np.zeros((2, 3)), np.array([0.0, ph.T]), time_optimal=True, start_state=start.state)
    return _verified(robot, ctx, start, seg, sign_f=sign_f, certify=certify)


def _verified(robot: Robot, ctx: Context, start: ActuatorStart, seg: SegmentResult, *, sign_f: np.ndarray,
              certify: bool, index: int = 0) -> CheckedSegment:
    """The segment from `start` with its verification (segment `index`), its knot poses the
    DK's on the followed branch; or why it fails."""
    if seg.N:
        seg = replace(seg, X=_linear_reference(robot, start.mode, start.pose, start.rho, seg.rho))
    found = verify_segment(ctx, seg, start.pose, index=index, sign_f=sign_f, certify=certify)
    if {v.check for v in found.violations} & {Check.DK_BRANCH, Check.WORKING_MODE} and seg.N:
        # The first-order reference may pick another branch far from the start: follow the
        # DK knot by knot instead, and check again.
        X = _branch_reference(robot, start.mode, ctx.sigma, start.pose, start.rho, seg.rho)
        if X is None:
            return CheckedSegment(None, why=("the brake leaves the workspace (no DK solution in the working "
                                             "mode on the start's branch)",))
        seg = replace(seg, X=X)
        found = verify_segment(ctx, seg, start.pose, index=index, sign_f=sign_f, certify=certify)
    if found.violations:
        return CheckedSegment(None, found, tuple(found.violations))
    return CheckedSegment(replace(seg, X=found.dense.poses[np.searchsorted(found.dense.t, seg.t)]), found)


def state_problem(request: PlanRequest) -> str | None:
    """Why a moving start cannot begin any motion within the limits (a velocity or acceleration
    beyond its limit), or None."""
    start, lim = request.start, request.limits
    for name, value, bound in (("velocity", start.velocity, lim.max_velocity),
                               ("acceleration", start.acceleration, lim.max_acceleration)):
        over = np.abs(value) > bound * (1 + 1e-9)
        if over.any():
            i = int(np.argmax(over))
            return f"start.{name}[{i}] = {value[i]:.6g} is beyond its limit {bound[i]:.6g}"
    return None


def unstoppable(robot: Robot, request: PlanRequest) -> str | None:
    """Why the moving start's fastest stop (Ruckig's brake) is not a verified motion, or None."""
    start = request.start
    sign_f = np.sign(robot.det_a_factors(start.mode, start.pose, start.rho))
    brake = brake_segment(robot, Context.of(robot, request), start, sign_f=sign_f, certify=False)
    return None if brake.segment is not None else "; ".join(str(w) for w in brake.why[:2])


def brake_leaves_stroke(robot: Robot, request: PlanRequest) -> str | None:
    """Why the moving start cannot stop inside the stroke, or None. Ruckig's brake (each actuator
    decelerating as hard as the limits allow) has the shortest stopping distance of every
    actuator, so if it leaves the stroke, every motion from the state does."""
    lim = request.limits
    if lim.stroke is None:
        return None
    start = request.start
    ph = ruckig_stage.brake(start.mode, start.rho, start.velocity, start.acceleration, lim)
    if ph is None:
        return None
    seg = ph.as_segment(np.zeros((2, 3)), np.array([0.0, ph.T]), start_state=start.state)
    from planner.checks.verification import piece_extrema  # noqa: PLC0415
    _, _, _, rmin, rmax, _ = piece_extrema(seg)
    lo, hi = lim.stroke_bounds()
    tol = 1e-7 * robot.geometry.l
    for i in range(3):
        if rmin[i] < lo[i] - tol:
            return f"rho{i + 1} reaches {rmin[i]:.6g} below its stroke {lo[i]:.6g} even at the hardest braking"
        if rmax[i] > hi[i] + tol:
            return f"rho{i + 1} reaches {rmax[i]:.6g} above its stroke {hi[i]:.6g} even at the hardest braking"
    return None
