"""A moving start (`ActuatorStart` with velocity or acceleration): the checks that come before
planning from it, and Ruckig's brake from it (what `planner.online.stop` tries first, and what
the pipeline uses to tell why a moving start has no motion)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from kinematics import Mode, Robot

from . import ruckig_stage
from .chain import SegmentResult
from .problem import ActuatorStart, PlanRequest
from .verification import Context, follow_dk, verify_segment


def _linear_reference(robot: Robot, mode: Mode, x0: np.ndarray, rho0: np.ndarray, rho: np.ndarray) -> np.ndarray:
    """First-order poses (m, 3) at actuator positions rho (m, 3) near (x0, rho0): x0 - A^-1 B
    (rho - rho0); a reference for the verifier's branch following, which checks it."""
    A, B = robot.jacobians(mode, x0, rho0)
    out = x0 - np.linalg.solve(A, B @ (rho - rho0).T).T
    out[0] = x0
    return out


def _branch_reference(robot: Robot, mode: Mode, sigma, x0: np.ndarray, rho0: np.ndarray,
                      rho: np.ndarray) -> np.ndarray | None:
    """Poses (m, 3) at actuator samples rho (m, 3) on the DK branch through x0: the first-order
    guess if the branch following accepts it, else the DK followed sample by sample."""
    guess = _linear_reference(robot, mode, x0, rho0, rho)
    poses, problem, _ = follow_dk(robot, mode, rho, sigma, guess, x0)
    if problem is None:
        return poses
    out = np.empty_like(guess)
    out[0] = x0
    for i in range(1, len(rho)):
        out[i] = robot.dk_nearest(mode, rho[i], sigma, out[i - 1])
        if not np.isfinite(out[i]).all():
            return None
    return out


def brake_segment(robot: Robot, ctx: Context, start: ActuatorStart, sign_f: np.ndarray, certify: bool
                  ) -> tuple[SegmentResult | None, tuple | None, list]:
    """Ruckig's brake (`ruckig_stage.brake`) from `start` as a segment and its verification
    (`verify_segment`'s triple), or (None, None, why: violations or reasons)."""
    if not start.moving:  # already at rest: the stop is this one state
        z = np.zeros((1, 3))
        seg = SegmentResult(start.mode, np.zeros(1), start.pose[None].copy(), start.rho[None].copy(), z, z,
                            np.zeros((0, 3)), time_optimal=True)
    else:
        ph = ruckig_stage.brake(start.mode, start.rho, start.velocity, start.acceleration, ctx.limits)
        if ph is None:
            return None, None, ["Ruckig finds no brake profile"]
        seg = ph.as_segment(np.zeros((2, 3)), np.array([0.0, ph.T]), time_optimal=True, start_state=start.state)
        seg = replace(seg, X=_linear_reference(robot, start.mode, start.pose, start.rho, seg.rho))
    found = verify_segment(ctx, seg, 0, 0.0, start.pose, sign_f, certify)
    if {v.check for v in found[0]} & {"dk_branch", "working_mode"} and seg.N:
        # The first-order reference may pick another branch far from the start: follow the
        # DK knot by knot instead, and check again.
        X = _branch_reference(robot, start.mode, ctx.sigma, start.pose, start.rho, seg.rho)
        if X is None:
            return None, None, ["the brake leaves the workspace (no DK solution in the working mode on "
                                "the start's branch)"]
        seg = replace(seg, X=X)
        found = verify_segment(ctx, seg, 0, 0.0, start.pose, sign_f, certify)
    if found[0]:
        return None, None, found[0]
    return seg, found, []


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
    seg, _, why = brake_segment(robot, Context.of(robot, request), start, sign_f, False)
    return None if seg is not None else "; ".join(str(w) for w in why[:2])
