"""Jerk-limited actuator profiles with Ruckig, verified sample by sample.

The optimiser's knots of every segment (rho, rho', rho'' at the knot times) are handed to
Ruckig as a chain of state-to-state problems: interval k goes from the state where Ruckig's
interval k-1 ended to the optimiser's knot k+1, with the knot interval h_k as
`minimum_duration`, time synchronisation (all three actuators start and finish each interval
together, so they cannot drift apart) and the scenario's actuator limits. The optimiser
plans inside those limits (`PlannerOptions.limit_factor`, 0.97) so that its own cubic on
every interval is a witness that h_k is feasible: Ruckig then returns exactly h_k.

Every segment starts and ends at rest (the optimiser's end knots are at rest and Ruckig's
last target is rho' = rho'' = 0); a mode switch's dwell is held at rest at the switch pose.

Ruckig's piecewise-constant-jerk phases (its `profiles`: per phase duration t, jerk j and
the state p, v, a at the phase start, optional brake pre-phases) are evaluated with numpy at
the output period, the platform pose is followed by DK continuously, and every sample is
checked (`verify_profile`): |F|, the det A / det B margins, the aspect (each det A factor
keeps the sign of the segment start) and the working mode, the velocity / acceleration /
jerk limits (on the samples and exactly on the phases), the stroke, the continuity of rho,
rho', rho'' across knots and segments, the start, waypoints and goal. A failure refines the
plan (`plan()` again with twice the knots and a tighter internal limit factor) a bounded
number of times; then a `ProfileError` says why.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np
from ruckig import InputParameter, Result, Ruckig, RuckigError, Synchronization
from ruckig import Trajectory as RuckigTrajectory

from kinematics import Mode, Robot, pose_difference

from . import jerk_profile
from .chain import SegmentResult
from .errors import PlanningError, ProfileError
from .problem import Limits
from .trajectory import Trajectory
from .verify import GOAL_TOL, SegmentCheck, check_kinematics, check_limits, follow_dk

DEFAULT_DT = 1e-3
"""Output (control) period, s."""

SYNCHRONIZATION = Synchronization.Time
JERK_SLACK = 0.02
"""Ruckig's jerk limit on an interval is first (1 + JERK_SLACK) x the optimiser's |jerk| there
(plus JERK_FLOOR x j_max), never above the actuator's limit."""
JERK_FLOOR = 1e-3
"""All actuators start and end every knot interval together (Phase synchronisation would
fall back to Time for the non-collinear knot states of a path anyway; `No` lets them drift)."""

DURATION_RTOL = 1e-9
"""Ruckig's duration of a knot interval may exceed h by this much (relative)."""

CONTINUITY_TOL = 1e-9
"""Largest jump of rho, rho', rho'' across a knot or a segment boundary, relative to one
unit of length, the velocity and the acceleration limit respectively."""

KNOT_TOL = 1e-8
"""Largest distance between Ruckig's state at a knot and the optimiser's knot (Ruckig's own
target precision is about 1e-8 on positions)."""

REFINEMENTS = 2
"""How many times a plan whose profile fails is re-planned (each time: twice the knots, the
internal limit factor times `REFINE_FACTOR`, the margin inflation times `REFINE_INFLATION`)."""

REFINE_FACTOR = 0.97
REFINE_INFLATION = 1.25

_PHASES = 10
"""Phases per actuator and interval: 2 brake pre-phases, Ruckig's 7 phases, and a
constant-acceleration tail (zero length under time synchronisation)."""


@dataclass(frozen=True)
class SegmentPhases:
    """Ruckig's motion of one segment: per actuator i, phases starting at t0[i] (P,) (s from
    the segment's start, non-decreasing) of length dur[i], jerk j[i] and state p, v, a [i] at
    their start; `t_knots` (N+1,) Ruckig's knot times; `T` its duration."""

    mode: Mode
    t_knots: np.ndarray
    t0: np.ndarray
    dur: np.ndarray
    j: np.ndarray
    p: np.ndarray
    v: np.ndarray
    a: np.ndarray

    @property
    def T(self) -> float:
        return float(self.t_knots[-1])

    def evaluate(self, t: np.ndarray):
        """(rho, v, a, j), each (m, 3), at times t (m,) in [0, T] from the segment start."""
        t = np.asarray(t, float)
        out = [np.empty((len(t), 3)) for _ in range(4)]
        for i in range(3):
            k = np.clip(np.searchsorted(self.t0[i], t, side="right") - 1, 0, self.t0.shape[1] - 1)
            tau = t - self.t0[i, k]
            p, v, a, j = self.p[i, k], self.v[i, k], self.a[i, k], self.j[i, k]
            out[0][:, i] = p + tau * (v + tau * (a / 2 + tau * j / 6))
            out[1][:, i] = v + tau * (a + tau * j / 2)
            out[2][:, i] = a + tau * j
            out[3][:, i] = j
        return tuple(out)

    def end_state(self):
        """(rho, v, a) (3,) each, at the end of the last phase."""
        r, v, a, _ = self.evaluate(np.array([self.T]))
        return r[0], v[0], a[0]

    def extrema(self):
        """Exact max |v|, |a|, |j| (3,) over the phases, and (min, max) rho (3,) each."""
        live = self.dur > 0
        tau_end = self.dur
        v_end = self.v + tau_end * (self.a + tau_end * self.j / 2)
        a_end = self.a + tau_end * self.j
        with np.errstate(divide="ignore", invalid="ignore"):
            tau_v = -self.a / self.j  # rho'' = 0: a velocity peak
        inside = live & np.isfinite(tau_v) & (tau_v > 0) & (tau_v < self.dur)
        tau_v = np.where(inside, tau_v, 0.0)
        v_peak = np.where(inside, self.v + tau_v * (self.a + tau_v * self.j / 2), 0.0)
        vmax = np.max(np.abs(np.where(live, np.maximum(np.abs(self.v), np.abs(v_end)), 0.0)), axis=1)
        vmax = np.maximum(vmax, np.abs(v_peak).max(axis=1))
        amax = np.max(np.where(live, np.maximum(np.abs(self.a), np.abs(a_end)), 0.0), axis=1)
        jmax = np.max(np.where(live, np.abs(self.j), 0.0), axis=1)
        # rho extrema: phase ends and the roots of v + a tau + j tau^2 / 2 inside a phase.
        cands = [self.p, self.p + tau_end * (self.v + tau_end * (self.a / 2 + tau_end * self.j / 6))]
        qa, qb, qc = self.j / 2, self.a, self.v
        with np.errstate(divide="ignore", invalid="ignore"):
            disc = qb * qb - 4 * qa * qc
            sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
            roots = [np.where(qa != 0, (-qb + sq) / (2 * qa), -qc / qb),
                     np.where(qa != 0, (-qb - sq) / (2 * qa), np.nan)]
        for r in roots:
            ok = live & np.isfinite(r) & (r > 0) & (r < self.dur)
            r = np.where(ok, r, 0.0)
            cands.append(np.where(ok, self.p + r * (self.v + r * (self.a / 2 + r * self.j / 6)), self.p))
        stack = np.stack(cands)
        return vmax, amax, jmax, (stack.min(axis=(0, 2)), stack.max(axis=(0, 2)))


@dataclass
class SegmentReport(SegmentCheck):
    """Verification findings on one segment of a profile (`failures` empty when it passed);
    max_ratio is exact, over Ruckig's phases."""

    max_deviation: float = 0.0  # max |rho_ruckig - rho_opt| over the samples
    max_pose_deviation: float = 0.0  # max |pose_ruckig - pose_opt| (alpha wrapped)
    max_knot_error: float = 0.0  # max |Ruckig state - optimiser knot| (rho)


@dataclass
class Profile:
    """The verified Ruckig profile of a plan: what an actuator controller plays.

    plan: the plan profiled (a refined re-plan when the given one failed; `refinements` says
    how many); segments: Ruckig's phases per segment; trajectory: the samples every dt s;
    reports: per-segment findings; failures: why the earlier attempts were rejected."""

    plan: object
    dt: float
    segments: list[SegmentPhases]
    trajectory: Trajectory
    reports: list[SegmentReport]
    refinements: int = 0
    failures: list[str] = field(default_factory=list)
    stats: dict = field(default_factory=dict)

    @property
    def max_deviation(self) -> float:
        """Max |rho_ruckig - rho_optimiser| over all samples (robot length unit)."""
        return max(r.max_deviation for r in self.reports)

    @property
    def max_pose_deviation(self) -> float:
        return max(r.max_pose_deviation for r in self.reports)

    @property
    def max_ratio(self) -> dict[str, float]:
        """Largest |v|/vmax, |a|/amax, |j|/jmax over the whole profile (exact, on the phases)."""
        return {k: max(r.max_ratio[k] for r in self.reports) for k in self.reports[0].max_ratio}

    def starts(self) -> np.ndarray:
        return _starts(self.plan, self.segments)


# --------------------------------------------------------------------------------------------
# Ruckig


def _input(limits: Limits) -> InputParameter:
    inp = InputParameter(3)
    inp.max_velocity = limits.max_velocity.tolist()
    inp.max_acceleration = limits.max_acceleration.tolist()
    inp.max_jerk = limits.max_jerk.tolist()
    inp.synchronization = SYNCHRONIZATION
    return inp


def ruckig_segment(seg: SegmentResult, limits: Limits, index: int = 0,
                   otg: Ruckig | None = None) -> SegmentPhases:
    """Ruckig's chain of state-to-state problems over one segment's knots (see module doc).

    Raises ProfileError (segment `index`, knot) when Ruckig rejects an input or cannot reach
    a knot within the limits in its interval."""
    otg = otg or Ruckig(3)
    inp = _input(limits)
    traj = RuckigTrajectory(3)
    n = seg.N
    P = _PHASES
    # Per actuator, the phases' durations, jerks and start states, as flat Python lists
    # (numpy arrays are built once at the end: per-interval array writes cost more than Ruckig).
    cols = [[[] for _ in range(5)] for _ in range(3)]
    bases = [0.0]
    cur_p, cur_v, cur_a = seg.rho[0].tolist(), [0.0] * 3, [0.0] * 3  # segments start at rest
    rho_t, v_t, a_t = seg.rho.tolist(), seg.v.tolist(), seg.a.tolist()
    v_t[-1], a_t[-1] = [0.0] * 3, [0.0] * 3  # and end at rest
    where = f"segment {index} (mode {int(seg.mode)})"
    jmax = limits.max_jerk.tolist()
    jerk_cap = np.minimum(np.abs(seg.j) * (1.0 + JERK_SLACK) + JERK_FLOOR * limits.max_jerk,
                          limits.max_jerk).tolist()
    # A time-optimal segment (planner.shortcut) is Ruckig's own rest-to-rest motion: one
    # problem end to end reproduces it; re-solving its phases one by one would sit exactly on
    # the limits. Otherwise one problem per knot interval.
    steps = [(0, n)] if seg.time_optimal else [(k, k + 1) for k in range(n)]
    t_seg = seg.t.tolist()
    h = [t_seg[k1] - t_seg[k0] for k0, k1 in steps]
    for q, (k0, k1) in enumerate(steps):
        k = k0
        inp.current_position, inp.current_velocity, inp.current_acceleration = cur_p, cur_v, cur_a
        inp.target_position, inp.target_velocity, inp.target_acceleration = rho_t[k1], v_t[k1], a_t[k1]
        inp.minimum_duration = h[q]
        # First with the jerk capped just above the optimiser's own jerk on this interval:
        # the profile then stays close to the optimiser's cubic instead of switching between
        # +-j_max (Ruckig's choice when it has room). If Ruckig needs more room, the
        # actuators' limits.
        for cap in ((jmax,) if seg.time_optimal else (jerk_cap[k], jmax)):
            inp.max_jerk = cap
            try:
                result = otg.calculate(inp, traj)
            except (RuckigError, ValueError) as exc:
                if cap is jmax:
                    raise ProfileError(f"{where}, knot {k} -> {k1}: Ruckig rejected the input: "
                                       f"{str(exc).strip()}") from None
                continue
            if result in (Result.Working, Result.Finished) and traj.duration <= h[q] * (1 + DURATION_RTOL) + 1e-15:
                break
        if result not in (Result.Working, Result.Finished):
            raise ProfileError(f"{where}, knot {k} -> {k1}: Ruckig failed ({result})")
        d = traj.duration
        if d > h[q] * (1 + DURATION_RTOL) + 1e-15:
            raise ProfileError(
                f"{where}, knot {k} -> {k1}: Ruckig needs {d:.9g} s > the knot interval "
                f"{h[q]:.9g} s within the actuator limits (the knot states are on or beyond them)")
        bases.append(bases[-1] + d)
        end_p, end_v, end_a = [0.0] * 3, [0.0] * 3, [0.0] * 3
        for i, prof in enumerate(traj.profiles[0]):
            br = prof.brake
            bt = br.duration
            ts, js, ps, vs, as_ = prof.t, prof.j, prof.p, prof.v, prof.a
            c = cols[i]
            if bt > 0:
                c[0] += br.t
                c[1] += br.j
                c[2] += br.p
                c[3] += br.v
                c[4] += br.a
            else:
                c[0] += (0.0, 0.0)
                c[1] += (0.0, 0.0)
                c[2] += (ps[0], ps[0])
                c[3] += (vs[0], vs[0])
                c[4] += (as_[0], as_[0])
            # The tail after Ruckig's 7 phases holds a constant acceleration (zero length
            # when the actuator is synchronised to the interval, as here).
            tail = max(d - bt - sum(ts), 0.0)
            c[0] += ts; c[0].append(tail)
            c[1] += js; c[1].append(0.0)
            c[2] += ps
            c[3] += vs
            c[4] += as_
            end_p[i] = ps[7] + tail * (vs[7] + tail * as_[7] / 2)
            end_v[i] = vs[7] + tail * as_[7]
            end_a[i] = as_[7]
        cur_p, cur_v, cur_a = end_p, end_v, end_a
    dur, jj, pp, vv, aa = (np.array([cols[i][q] for i in range(3)]) for q in range(5))
    starts = np.array(bases)
    D = dur.reshape(3, len(steps), P)
    t0 = (starts[None, :-1, None] + np.cumsum(D, axis=2) - D).reshape(3, len(steps) * P)
    # Knot times: where Ruckig's problems start and end; for a time-optimal segment, its own
    # knots (the phase switches of the same Ruckig motion), the last one Ruckig's duration.
    t_knots = starts if not seg.time_optimal else np.append(seg.t[:-1], starts[-1])
    return SegmentPhases(seg.mode, t_knots, t0, dur, jj, pp, vv, aa)


# --------------------------------------------------------------------------------------------
# Sampling and verification


def _starts(plan, phases: list[SegmentPhases]) -> np.ndarray:
    starts, t = [], 0.0
    for s, ph in enumerate(phases):
        starts.append(t)
        t += ph.T + plan._dwell_after(s)
    return np.array(starts)


def _grid(total: float, dt: float) -> np.ndarray:
    t = np.arange(0.0, total, dt)
    return np.append(t, total) if t[-1] < total - 1e-12 else t


def _stop_poses(plan) -> dict[int, object]:
    """Node index -> the request's Waypoint for every stop node."""
    stops = iter(plan.request.stops)
    return {k: next(stops) for k, n in enumerate(plan.nodes) if n.kind == "stop"}


def _pose_error(robot: Robot, wp, mode: Mode, pose: np.ndarray) -> float:
    """Distance of a pose (in `mode`) from a waypoint (in its own mode), alpha wrapped."""
    full = robot.to_full(mode, pose)
    other = robot.from_full(wp.mode, full, tol=np.inf)
    return float(np.abs(pose_difference(robot.model(wp.mode).spec.angle_index, other, wp.pose)).max())


def sample_and_verify(plan, phases: list[SegmentPhases], dt: float, limits: Limits | None = None
                      ) -> tuple[Trajectory, list[SegmentReport]]:
    """Sample the chained Ruckig segments every dt s and check every sample (module doc).

    `limits` defaults to the plan's request limits. Returns the samples and one report per
    segment (the caller decides what a failure means)."""
    robot: Robot = plan.robot
    req = plan.request
    limits = limits or req.limits
    sigma = np.asarray(req.working_mode, float)
    starts = _starts(plan, phases)
    total = float(starts[-1] + phases[-1].T + plan._dwell_after(len(phases) - 1))
    t = _grid(total, dt)
    stops = _stop_poses(plan)
    cols = {k: [] for k in ("t", "segment", "mode", "rho", "v", "a", "j", "pose", "det_a", "det_b")}
    reports: list[SegmentReport] = []
    prev_end = None  # (full pose, rho) at the end of the previous segment
    for s, (seg, ph) in enumerate(zip(plan.segments, phases)):
        rep = SegmentReport()
        reports.append(rep)
        m = seg.mode
        ai = robot.model(m).spec.angle_index
        lo = starts[s]
        ts = t[(t >= lo) & (t < starts[s + 1])] if s + 1 < len(phases) else t[t >= lo]
        # The segment's start and end are prepended and appended (checked, then dropped).
        tl = np.concatenate([[0.0], np.clip(ts - lo, 0.0, ph.T), [ph.T]])
        rho, v, a, j = ph.evaluate(tl)
        rest = np.concatenate([[False], ts - lo >= ph.T, [True]])
        v[rest] = a[rest] = j[rest] = 0.0
        rho[rest] = rho[-1]
        end_rho, end_v, end_a = ph.end_state()
        # Continuity: Ruckig's end of the segment is at rest (the dwell holds it).
        jump_v = float(np.abs(end_v).max() / limits.max_velocity.min())
        jump_a = float(np.abs(end_a).max() / limits.max_acceleration.min())
        if max(jump_v, jump_a) > CONTINUITY_TOL:
            rep.failures.append(f"does not end at rest: |rho'| = {np.abs(end_v).max():.3g}, "
                                f"|rho''| = {np.abs(end_a).max():.3g}")
        rho[-1] = end_rho
        # Knots: Ruckig's states at the knot times against the optimiser's knots, and the
        # continuity of the phase chain at every knot (end of interval k = start of k+1).
        kr, kv, ka, _ = ph.evaluate(ph.t_knots)
        rep.max_knot_error = float(np.abs(kr - seg.rho).max())
        v_ref = seg.v.copy(); a_ref = seg.a.copy()
        v_ref[[0, -1]] = 0.0; a_ref[[0, -1]] = 0.0
        knot_v = float(np.abs(kv - v_ref).max() / limits.max_velocity.min())
        knot_a = float(np.abs(ka - a_ref).max() / limits.max_acceleration.min())
        if rep.max_knot_error > KNOT_TOL or max(knot_v, knot_a) > KNOT_TOL:
            k = int(np.argmax(np.abs(kr - seg.rho).max(axis=1)))
            rep.failures.append(f"Ruckig's state misses the optimiser's knots by {rep.max_knot_error:.3g} "
                                f"(rho, knot {k}), {knot_v:.3g} (rho'/vmax), {knot_a:.3g} (rho''/amax)")
        _chain_continuity(ph, limits, rep)
        # Pose by DK, followed continuously from the segment's start.
        ref = np.column_stack([np.interp(tl, ph.t_knots, seg.X[:, i]) for i in range(3)])
        poses, problem = follow_dk(robot, m, rho, sigma, ref, seg.X[0])
        if problem:
            rep.failures.append(problem)
            raise ProfileError(f"segment {s} (mode {int(m)}): {problem}")
        fac0 = robot.det_a_factors(m, poses[:1], rho[:1])[0]
        sign_f = np.sign(fac0)
        det_a, det_b = check_kinematics(rep, robot, m, poses, rho, lo + tl, sigma, float(np.prod(sign_f)),
                                        sign_f, req.margins.det_a[m], req.margins.det_b[m])
        # Limits: on the samples and exactly on Ruckig's phases.
        check_limits(rep, v, a, j, rho, limits, exact=ph.extrema())
        # Start, goal, waypoints; the switch: same full pose and rho on both sides.
        for node, pose, name in ((s, poses[0], "start"), (s + 1, poses[-1], "end")):
            if node in stops:
                err = _pose_error(robot, stops[node], m, pose)
                if err > GOAL_TOL:
                    rep.failures.append(f"{name} of the segment misses its stop by {err:.3g}")
        full0 = robot.to_full(m, poses[0])
        if prev_end is not None:
            fe, re_ = prev_end
            dp = np.abs(pose_difference(3, full0, fe)).max()
            dr = np.abs(rho[0] - re_).max()
            if max(dp, dr) > CONTINUITY_TOL:
                rep.failures.append(f"the pose or rho jumps at the switch into this segment "
                                    f"(by {dp:.3g} / {dr:.3g})")
        prev_end = (robot.to_full(m, poses[-1]), rho[-1].copy())
        # Deviation from the optimiser's motion at the same times.
        tl_opt = np.clip(tl, 0.0, seg.T)
        ro, vo, ao, _ = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, tl_opt)
        ro[rest] = seg.rho[-1]
        rep.max_deviation = float(np.abs(rho - ro).max())
        poses_o, problem_o = follow_dk(robot, m, ro, sigma, poses, seg.X[0])
        rep.max_pose_deviation = (float(np.abs(pose_difference(ai, poses, poses_o)).max())
                                  if problem_o is None else float("nan"))
        keep = slice(1, len(tl) - 1)
        cols["t"].append(ts)
        cols["segment"].append(np.full(len(ts), s))
        cols["mode"].append(np.full(len(ts), int(m)))
        for key, arr in (("rho", rho), ("v", v), ("a", a), ("j", j)):
            cols[key].append(arr[keep])
        cols["pose"].append(robot.to_full(m, poses[keep]))
        cols["det_a"].append(det_a[keep])
        cols["det_b"].append(det_b[keep])
    traj = Trajectory(**{k: np.concatenate(v) for k, v in cols.items()})
    return traj, reports


def _chain_continuity(ph: SegmentPhases, limits: Limits, rep: SegmentReport) -> None:
    """The state at the end of every phase is the state at the start of the next one."""
    end = ph.dur
    p_end = ph.p + end * (ph.v + end * (ph.a / 2 + end * ph.j / 6))
    v_end = ph.v + end * (ph.a + end * ph.j / 2)
    a_end = ph.a + end * ph.j
    jumps = (np.abs(p_end[:, :-1] - ph.p[:, 1:]).max(),
             np.abs(v_end[:, :-1] - ph.v[:, 1:]).max() / limits.max_velocity.min(),
             np.abs(a_end[:, :-1] - ph.a[:, 1:]).max() / limits.max_acceleration.min())
    if max(jumps) > CONTINUITY_TOL:
        k = int(np.argmax(np.abs(v_end[:, :-1] - ph.v[:, 1:]).max(axis=0)) // _PHASES)
        rep.failures.append(f"rho, rho', rho'' jump by {jumps[0]:.3g}, {jumps[1]:.3g} vmax, "
                            f"{jumps[2]:.3g} amax near knot {k}")


# --------------------------------------------------------------------------------------------
# The stage


def profile_once(plan, dt: float = DEFAULT_DT) -> Profile:
    """Ruckig profile of `plan`, sampled and verified; ProfileError on any failure."""
    if not dt > 0:
        raise ValueError(f"dt: must be positive, got {dt}")
    limits = plan.request.limits
    otg = Ruckig(3)
    t0 = time.perf_counter()
    phases, t_seg = [], []
    for s, seg in enumerate(plan.segments):
        ts = time.perf_counter()
        phases.append(ruckig_segment(seg, limits, s, otg))
        t_seg.append(time.perf_counter() - ts)
    t1 = time.perf_counter()
    traj, reports = sample_and_verify(plan, phases, dt, limits)
    t2 = time.perf_counter()
    failed = [(s, r) for s, r in enumerate(reports) if not r.ok]
    if failed:
        raise ProfileError("; ".join(
            f"segment {s} (mode {int(plan.segments[s].mode)}): " + "; ".join(r.failures)
            for s, r in failed))
    stats = {"t_ruckig": t1 - t0, "t_ruckig_per_segment": t_seg, "t_sample_verify": t2 - t1,
             "t_profile": t2 - t0, "samples": len(traj), "intervals": sum(s.N for s in plan.segments)}
    return Profile(plan, dt, phases, traj, reports, stats=stats)


def profile(plan, dt: float = DEFAULT_DT, refinements: int = REFINEMENTS) -> Profile:
    """The verified Ruckig profile of `plan` (see module doc), re-planning up to
    `refinements` times (twice the knots, tighter internal limits and wider margins) when it
    fails; raises ProfileError saying which segment and knot, or which check, failed."""
    from .planning import PlannerOptions, plan as make_plan  # noqa: PLC0415 (cycle)

    failures: list[str] = []
    current = plan
    default = PlannerOptions()
    knots = int(plan.stats.get("knots", plan.segments[0].N))
    opts = plan.stats.get("options")
    opts = opts if isinstance(opts, PlannerOptions) else default
    # The factor and inflation of the plan's last attempt (plan() tightens them per attempt).
    factor = float(plan.stats.get("limit_factor", opts.limit_factor ** plan.stats.get("attempts", 1)))
    inflation = float(plan.stats.get("margin_inflation", opts.margin_inflation))
    for r in range(refinements + 1):
        try:
            prof = profile_once(current, dt)
        except ProfileError as exc:
            failures.append(f"attempt {r + 1} ({knots} knots, limit factor {factor:.4g}): {exc}")
            if r == refinements:
                break
            knots *= 2
            factor *= REFINE_FACTOR
            if "margin" in str(exc) or "aspect" in str(exc):
                inflation *= REFINE_INFLATION
            try:
                current = make_plan(plan.robot, plan.request, dataclasses.replace(
                    opts, knots=knots, limit_factor=factor, margin_inflation=inflation))
            except PlanningError as exc2:
                raise ProfileError("Ruckig profile failed and re-planning failed: "
                                   + " | ".join(failures) + f" | re-plan: {exc2}") from None
            continue
        prof.refinements = r
        prof.failures = failures
        return prof
    raise ProfileError(f"no verified Ruckig profile after {refinements} refinement(s): "
                       + " | ".join(failures))
