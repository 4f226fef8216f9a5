"""A moving start (`ActuatorStart` with velocity or acceleration): the checks that come before
planning from it, Ruckig's brake from it (what `planner.online.stop` tries first), and the
verdict the pipeline asks for before its first NLP solve from it (`start_verdict`: does the
brake pass; if not, the stops tried and how far each got, and a proof, when one is found, that
no motion from the state keeps the margins: `planner.checks.reach`)."""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from kinematics import Mode, Robot, pose_difference, spec

from planner.profile import ruckig_stage
from planner.model import jerk_profile
from planner.model.segment import SegmentResult
from planner.model.problem import ActuatorStart, PlanRequest
from planner.model.properties import Check
from planner.checks import reach
from planner.checks.verification import (CheckedSegment, Context, Violation, branch_poses, dense_times, dk_candidates,
                                         mode_pose_bounds, verify_segment)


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


def brake_leaves_stroke(robot: Robot, request: PlanRequest) -> str | None:
    """Why the moving start cannot stop inside the stroke, or None: an actuator whose least
    excursion (`reach.least_excursion`: decelerating as hard as the limits allow, through v = 0
    if need be, not Ruckig's brake, which goes further) leaves the stroke. Every motion from
    the state reaches that far, so that is a proof."""
    lim = request.limits
    if lim.stroke is None:
        return None
    start = request.start
    up, t_up, down, t_down = reach.least_excursion(start.state, lim)
    lo, hi = lim.stroke_bounds()
    tol = 1e-7 * robot.geometry.l  # the verifier's position tolerance
    for i in range(3):
        if down[i] < lo[i] - tol:
            return (f"rho{i + 1} reaches {down[i]:.6g} below its stroke {lo[i]:.6g} (by t = {t_down[i]:.4g} s) "
                    f"even at the hardest braking")
        if up[i] > hi[i] + tol:
            return (f"rho{i + 1} reaches {up[i]:.6g} above its stroke {hi[i]:.6g} (by t = {t_up[i]:.4g} s) "
                    f"even at the hardest braking")
    return None


# -- the verdict on a moving start: the stops tried, and a proof that none exists ------------------
PROOF_TIMES = (1.1, 1.25, 1.5, 2.0, 3.0)
"""Times (x the time at which Ruckig's brake first fails) at which `start_verdict` tries to
prove that no pose reachable from the state keeps the margins (`reach.exclude`): early the
reach box is small, later it lies further past where the brake failed."""
PROOF_BOXES = 12_000
"""Boxes per attempt of the proof (`reach.exclude`'s max_boxes; about 10-20 ms of numpy each)."""


@dataclass(frozen=True)
class StopTrial:
    """One motion from a moving start to rest that was checked and failed: `name` (what it is),
    its `duration` (s), `reached` (s: how far along it the first failure is), `check` (the
    failed `Check`, None when unnamed) and `why` (that check, where and when)."""

    name: str
    duration: float
    reached: float
    check: Check | None
    why: str

    @property
    def fraction(self) -> float:
        """How much of the motion passed before it failed (0..1)."""
        return self.reached / self.duration if self.duration > 0 else 0.0

    def __str__(self) -> str:
        return (f"{self.name} ({self.duration:.4g} s) fails {self.reached:.4g} s in "
                f"({100 * self.fraction:.0f} % of it): {self.why}")


@dataclass(frozen=True)
class StartVerdict:
    """What `start_verdict` found for a moving start: `stoppable` (Ruckig's brake passes the
    verifier: a stop exists), the failed stops tried (`trials`; `closest`: the one that got
    furthest), `proof` (None, or why no motion from the state keeps the margins: then it
    cannot be stopped), the proof's boxes, the proof times at which the reach box held a pose
    keeping every condition (`witnesses`: no proof was tried there) and its wall time (s)."""

    stoppable: bool
    trials: tuple[StopTrial, ...] = ()
    proof: str | None = None
    boxes: int = 0
    witnesses: int = 0
    seconds: float = 0.0

    @property
    def closest(self) -> StopTrial | None:
        """The failed stop that got furthest (the largest share of its duration), or None."""
        return max(self.trials, key=lambda s: s.fraction) if self.trials else None


def _first_failure(robot: Robot, ctx: Context, start: ActuatorStart, checked: CheckedSegment,
                   seg: SegmentResult) -> tuple[float, Check | None, str]:
    """(time s, check, description) of the first failure of a stop `seg` from `start` that
    `checked` refused: where its DK branch ends when it ends (followed sample by sample), else
    its earliest violation."""
    ts = dense_times(seg)
    rho = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, ts)[0] if seg.N else seg.rho[:1]
    cands = dk_candidates(robot, start.mode, rho, ctx.sigma)  # (m, K, 3), one DK call for all
    ai = robot.model(start.mode).spec.angle_index
    x = start.pose
    for k in range(1, len(ts)):
        diff = pose_difference(ai, cands[k], x[None])
        dist = np.where(np.isfinite(diff).all(axis=1), (diff * diff).sum(axis=1), np.inf)
        nxt = x + diff[int(np.argmin(dist))] if np.isfinite(dist).any() else None
        if nxt is None:
            da, db = robot.margins(start.mode, x, rho[k - 1])
            m = start.mode
            return float(ts[k]), Check.WORKING_MODE, (
                f"at t = {ts[k]:.4g} s (rho = {np.round(rho[k], 4).tolist()}) no DK solution of working mode "
                f"{ctx.sigma.astype(int).tolist()} remains on the start's branch: it ends at a parallel "
                f"singularity (det A = 0) or the workspace's boundary (det B = 0); at t = {ts[k - 1]:.4g} s, pose "
                f"{np.round(x, 4).tolist()}: |det A| = {float(da):.3g} (margin {ctx.eps_a[m]:.3g}), "
                f"|det B| = {float(db):.3g} (margin {ctx.eps_b[m]:.3g})")
        x = nxt
    found = [v for v in (checked.findings.violations if checked.findings else ()) if v.t is not None]
    found += [v for v in checked.why if isinstance(v, Violation) and v.t is not None]
    if found:
        v = min(found, key=lambda v: v.t)
        return float(v.t), v.check, str(v)
    why = "; ".join(str(w) for w in checked.why[:2]) or "it fails the verifier"
    return 0.0, None, why


def _trial(robot: Robot, ctx: Context, start: ActuatorStart, name: str, seg: SegmentResult | None,
           checked: CheckedSegment) -> StopTrial:
    """The failed stop `seg` (None: none was made; `checked` says why) as a StopTrial."""
    if seg is None:
        return StopTrial(name, 0.0, 0.0, None, "; ".join(str(w) for w in checked.why[:2]))
    t, check, why = _first_failure(robot, ctx, start, checked, seg)
    return StopTrial(name, float(seg.T), t, check, why)


def start_verdict(robot: Robot, request: PlanRequest) -> StartVerdict:
    """The verdict on the moving start of `request` (margins resolved), before any NLP: is its
    fastest stop (Ruckig's brake) verified; if not, which stops were tried (the brake, Ruckig's
    motion to rest at the first stop) and how far each got, and the proof, if one is found,
    that every motion from the state leaves the poses that keep the margins (`reach`)."""
    t0 = time.perf_counter()
    start, lim = request.start, request.limits
    ctx = Context.of(robot, request)
    mode = start.mode
    sign_f = np.sign(robot.det_a_factors(mode, start.pose, start.rho))
    ph = ruckig_stage.brake(mode, start.rho, start.velocity, start.acceleration, lim)
    brake_seg = None if ph is None else ph.as_segment(np.zeros((2, 3)), np.array([0.0, ph.T]), time_optimal=True,
                                                     start_state=start.state)
    checked = brake_segment(robot, ctx, start, sign_f=sign_f, certify=False)
    if checked.segment is not None:
        return StartVerdict(True, seconds=time.perf_counter() - t0)
    trials = [_trial(robot, ctx, start, "Ruckig's brake", brake_seg, checked)]
    nxt = request.stops[1]
    if nxt.mode == mode:
        to_rest = state_to_rest_segment(robot, ctx, start, nxt.pose, sign_f=sign_f, certify=False)
        if to_rest.segment is not None:  # a stop exists after all
            return StartVerdict(True, tuple(trials), seconds=time.perf_counter() - t0)
        rho1 = robot.ik(mode, nxt.pose, ctx.sigma)
        rest = None if not np.isfinite(rho1).all() else ruckig_stage.rest_to_rest(
            mode, start.rho, rho1, lim, v0=start.velocity, a0=start.acceleration)
        seg = None if rest is None else rest.as_segment(np.zeros((2, 3)), np.array([0.0, rest.T]), time_optimal=True,
                                                        start_state=start.state, end_rho=rho1)
        trials.append(_trial(robot, ctx, start, f"Ruckig's motion to rest at the {_stop_name(request)}", seg, to_rest))
    # The proof: a time at which no pose any motion can reach keeps the margins.
    brake_fail = trials[0].reached if trials[0].duration > 0 else 0.0
    stroke = None if lim.stroke is None else lim.stroke_bounds()
    bounds = {k: b for k, b in mode_pose_bounds(ctx, mode).items() if spec(mode).coords[k] != "alpha"}
    boxes = witnesses = 0
    if brake_fail > 0:
        for f in PROOF_TIMES:
            t = f * brake_fail
            lo, hi = reach.reach_box(start.state, lim, t, robot.geometry.l)
            if reach.witness(robot, mode, ctx.sigma, sign_f, ctx.eps_a[mode], ctx.eps_b[mode], lo, hi,
                             stroke=stroke, pose_bounds=bounds) is not None:
                witnesses += 1
                continue  # a pose there keeps every condition: no proof at this t
            ex = reach.exclude(robot, mode, ctx.sigma, sign_f, ctx.eps_a[mode], ctx.eps_b[mode], lo, hi,
                               stroke=stroke, pose_bounds=bounds, max_boxes=PROOF_BOXES)
            boxes += ex.boxes
            if ex.proved:
                proof = (f"every motion from it within the limits has rho in {np.round(lo, 5).tolist()} .. "
                         f"{np.round(hi, 5).tolist()} at t = {t:.4g} s, and no pose there keeps the working mode "
                         f"{ctx.sigma.astype(int).tolist()}, the start's aspect and the mode-{int(mode)} margins "
                         f"(|det A| >= {ctx.eps_a[mode]:.3g}, |det B| >= {ctx.eps_b[mode]:.3g}): interval proof "
                         f"on {ex.boxes} boxes, dropped for {ex.reasons()}")
                return StartVerdict(False, tuple(trials), proof, boxes, witnesses, time.perf_counter() - t0)
    return StartVerdict(False, tuple(trials), None, boxes, witnesses, time.perf_counter() - t0)


def _stop_name(request: PlanRequest) -> str:
    """What the request's next stop after the start is called in messages."""
    return "goal" if len(request.stops) == 2 else "first waypoint"
