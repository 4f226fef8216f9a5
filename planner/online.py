"""Online use of a plan: its state at any time, replanning from that state, stopping safely.

- `state_at(plan, t)`: the actuator state (rho, v, a) of a plan's motion at time t (s from its
  start) and its pose on the motion's DK branch, as an `ActuatorStart`.
- `replan(plan, t, goal)`: a new verified plan that starts exactly in that state (its time 0
  is the old plan's t) and ends at rest at `goal`, in the same or another mode. Warm-started
  from the old plan's NLP solutions (`Plan.warm_starts`) by default. The old plan's remaining waypoints are dropped.
- `stop(plan, t)`: the fastest jerk-limited stop from that state inside the margins and limits:
  Ruckig's brake where the verifier passes it; else the fastest verified of Ruckig's
  time-optimal motions from the state to rest at poses further along the old motion's segment
  (`STOP_TARGETS`) and the old motion itself to the end of its segment (at rest there, and
  verified as part of the old motion, so a stop always exists).
- `splice(plan, t, new)`: the old motion up to t followed by the new one, as one verified plan
  (what `mmpr-plan --stop-at` writes).

`replan`, `stop` and `splice` take a time t in [0, plan.duration] (s from the plan's start;
`Plan.duration`, dwells included) and raise ValueError naming `t` and that range for any other
value (negative, beyond the end, inf, nan). t = plan.duration is the end of the motion, at rest
at its goal: `stop` there is a stop of zero duration and `replan` plans from the goal. (The
written trajectory's last row may lie a fraction of output.dt after plan.duration, on the grid.)
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from kinematics import Mode, Robot

from planner.model.segment import SegmentResult
from .errors import VerificationError
from planner.model.jerk_profile import evaluate
from planner.model.motion import Motion, Node, NodeKind
from .pipeline import Plan, PlannerOptions, PlanStats, PlanStatus, StopKind, plan
from planner.model.problem import ActuatorStart, PlanRequest, Waypoint, check_flag, check_instance, check_number
from planner.profile.moving_start import brake_segment, state_to_rest_segment
from planner.checks.verification import CheckedSegment, Context, verify_motion

REPLAN_OPTIONS = PlannerOptions(warm_start=True)
"""Replanning loops warm-start from the old plan's solutions of the same route signature
(`Plan.warm_starts`)."""

STOP_TARGETS = (0.25, 0.5, 0.75)
"""When Ruckig's brake fails the verifier, the stop comes to rest at one of the old motion's poses
this far (fraction of the time left in the current segment) ahead, or at the segment's end."""


def check_time(result: Plan, t: float) -> float:
    """t (s) as a float if it is a time of `result`'s motion, 0 <= t <= result.duration; else a
    ValueError naming `t` and that range (module doc); `result` must be a `Plan` (else a
    ValueError naming it)."""
    check_instance("result", result, Plan, "a Plan")
    duration = result.duration
    try:
        value = check_number("t", t)
    except ValueError:
        raise ValueError(f"t: must be a time in [0, {duration!r}] s (the plan's duration), got {t!r:.60}") from None
    if not 0.0 <= value <= duration:
        raise ValueError(f"t: must be a time in [0, {duration!r}] s (the plan's duration), got {t!r}")
    return value


def _is_time(t) -> bool:
    try:
        check_number("t", t)
    except ValueError:
        return False
    return True


def state_at(result: Plan, t: float) -> ActuatorStart:
    """The state of `result`'s motion at time t (s, clipped to [0, duration]): mode of the
    segment in force, pose (3,) on its DK branch, rho, v, a (3,) each. `result` a `Plan`, t a
    finite number; else a ValueError naming the argument."""
    check_instance("result", result, Plan, "a Plan")
    motion = result.motion
    t = float(np.clip(check_number("t", t), 0.0, motion.duration))
    seg_idx, rho, v, a, _ = motion.state(np.array([t]))
    s = int(seg_idx[0])
    seg = motion.segments[s]
    # the DK solution nearest the segment's dense reference there: its branch (as Motion.sample)
    rt, rp = _reference(motion, s)
    tl = min(max(t - float(motion.starts[s]), 0.0), seg.T)
    ref = np.array([np.interp(tl, rt, rp[:, i]) for i in range(3)])
    pose = result.robot.dk_nearest(seg.mode, rho[0], result.request.working_mode, ref)
    return ActuatorStart(seg.mode, pose, rho[0], v[0], a[0], unwrapped=True)


def replan(result: Plan, t: float, goal: Waypoint, options: PlannerOptions = REPLAN_OPTIONS) -> Plan:
    """A verified plan from the state of `result` at time t (s, in [0, result.duration]; else a
    ValueError naming t) to rest at `goal` (module doc); its time 0 is t; t = result.duration
    plans from the goal, at rest. Raises a PlanningError saying why when none is found.
    `result` a `Plan`, `goal` a `Waypoint`, `options` a `PlannerOptions` (None: REPLAN_OPTIONS);
    else a ValueError naming the argument."""
    t = check_time(result, t)
    check_instance("goal", goal, Waypoint, "a Waypoint")
    options = REPLAN_OPTIONS if options is None else check_instance(
        "options", options, PlannerOptions, "a PlannerOptions or None")
    start = state_at(result, t)
    req = replace(result.request, start=start, goal=goal, waypoints=())
    return plan(result.robot, req, options, warm_starts=result.warm_starts)


# -- segments cut and joined ---------------------------------------------------------------------
def _reference(motion: Motion, s: int) -> tuple[np.ndarray, np.ndarray]:
    seg = motion.segments[s]
    return motion.references[s] if motion.references is not None else (seg.t, seg.X)


def _cut(robot: Robot, sigma, seg: SegmentResult, ref, lo: float, hi: float) -> tuple[SegmentResult, tuple]:
    """The piece [lo, hi] (s from the segment's start) of a segment, re-timed from 0, and its
    DK reference (times, poses) cut alike; the poses at the cuts are the DK's exactly (the
    verifier follows the branch from the first)."""
    inner = seg.t[(seg.t > lo) & (seg.t < hi)]
    knots = np.concatenate([[lo], inner, [hi]]) if hi > lo else np.array([lo])
    if seg.N:
        rho, v, a, _ = evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, knots)
        mid = 0.5 * (knots[:-1] + knots[1:])
        j = evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, mid)[3] if len(knots) > 1 else np.zeros((0, 3))
    else:
        rho, v, a, j = seg.rho[:1].copy(), seg.v[:1].copy(), seg.a[:1].copy(), np.zeros((0, 3))
    rt, rp = ref
    X = np.column_stack([np.interp(knots, rt, rp[:, i]) for i in range(3)])
    X[[0, -1]] = robot.dk_nearest(seg.mode, rho[[0, -1]], sigma, X[[0, -1]])
    keep = (rt > lo) & (rt < hi)
    ref_t = np.concatenate([[lo], rt[keep], [hi]]) - lo
    ref_p = np.vstack([X[:1], rp[keep], X[-1:]])
    return SegmentResult(seg.mode, knots - lo, X, rho, v, a, j), (ref_t, ref_p)


def _join(a: SegmentResult, ra, b: SegmentResult, rb) -> tuple[SegmentResult, tuple]:
    """Segment b appended to segment a (same mode; b starts in a's end state)."""
    T = a.T
    seg = SegmentResult(a.mode, np.concatenate([a.t, b.t[1:] + T]), np.vstack([a.X, b.X[1:]]),
                        np.vstack([a.rho, b.rho[1:]]), np.vstack([a.v[:-1], b.v]),
                        np.vstack([a.a[:-1], b.a]), np.vstack([a.j, b.j]))
    return seg, (np.concatenate([ra[0], rb[0][1:] + T]), np.vstack([ra[1], rb[1][1:]]))


def splice(result: Plan, t: float, new: Plan, certify: bool | None = None) -> Plan:
    """`result`'s motion up to time t followed by `new` (which starts in its state at t, e.g. from
    `replan` or `stop`), as one plan verified as a whole against start -> the waypoints passed
    before t -> new's stops. t in [0, result.duration], else a ValueError naming t. Raises
    VerificationError if the joined motion fails. `result` and `new` `Plan`s, `certify` None
    (as `result`) or True / False; else a ValueError naming the argument."""
    t = check_time(result, t)
    check_instance("new", new, Plan, "a Plan")
    if certify is not None:
        certify = check_flag("certify", certify)
    old, nxt = result.motion, new.motion
    k = int(np.clip(np.searchsorted(old.starts, t, side="right") - 1, 0, len(old.segments) - 1))
    tau = t - float(old.starts[k])
    first = nxt.segments[0]
    if first.mode != old.segments[k].mode:
        raise ValueError(f"splice: the new plan starts in mode {int(first.mode)}, the old one is in mode "
                         f"{int(old.segments[k].mode)} at t = {t}")
    extra: tuple[Waypoint, ...] = ()
    if tau >= old.segments[k].T:
        # At rest after segment k (a dwell or the end): the new motion starts from that node,
        # which becomes a stop of the joined motion (its segments start on the grid after it).
        end = old.nodes[k + 1]
        segments = list(old.segments[:k + 1]) + list(nxt.segments)
        refs = [_reference(old, s) for s in range(k + 1)] + [_reference(nxt, s) for s in range(len(nxt.segments))]
        # the robot rests there until t (in a switch's dwell too: the new motion starts from the
        # old mode, so the switch is not made), then the new motion starts
        wait = t - float(old.starts[k] + old.segments[k].T)
        nodes = list(old.nodes[:k + 1]) + [Node(NodeKind.STOP, end.full, (old.segments[k].mode, first.mode), wait=wait)] \
            + list(nxt.nodes[1:])
        starts = np.concatenate([old.starts[:k + 1], t + nxt.starts])
        extra = (Waypoint(first.mode, new.request.start.pose, unwrapped=True),)
    else:
        sigma = np.asarray(result.request.working_mode, float)
        head, rhead = _cut(result.robot, sigma, old.segments[k], _reference(old, k), 0.0, tau)
        joined, rjoined = _join(head, rhead, first, _reference(nxt, 0))
        segments = list(old.segments[:k]) + [joined] + list(nxt.segments[1:])
        refs = [_reference(old, s) for s in range(k)] + [rjoined] + [_reference(nxt, s) for s in range(1, len(nxt.segments))]
        nodes = list(old.nodes[:k + 1]) + list(nxt.nodes[1:])
        starts = np.concatenate([old.starts[:k + 1], t + nxt.starts[1:]])
    motion = Motion(tuple(segments), tuple(nodes), starts, tuple(refs)).retimed(
        result.request.transitions.dwell, result.dt)
    passed = sum(1 for n in old.nodes[1:k + 1] if n.kind is NodeKind.STOP)
    req = replace(new.request, start=result.request.start,
                  waypoints=result.request.waypoints_to_stop(passed) + extra + tuple(new.request.waypoints))
    certify = result.verification.certify if certify is None else certify
    verification = verify_motion(result.robot, req, motion, certify=certify)
    if not verification.ok:
        v = verification.violations[0]
        raise VerificationError("the joined motion fails verification: " + "; ".join(verification.lines()[:3]),
                                segment=v.segment, check=v.check, verification=verification)
    stats = replace(new.stats, route=[int(s.mode) for s in segments])
    if extra:  # joined at a node: every old segment up to it, then every new one
        optimised = list(result.optimised[:k + 1]) + list(new.optimised)
    else:  # the joined segment is neither the old optimiser's nor the new one's
        optimised = list(result.optimised[:k]) + [None] + list(new.optimised[1:])
    return Plan(result.robot, req, motion, verification, new.status, stats, optimised, result.dt)


# -- stopping --------------------------------------------------------------------------------------
def brake_plan(robot: Robot, request: PlanRequest, start: ActuatorStart, *, sign_f: np.ndarray,
               certify: bool, dt: float) -> tuple[Plan | None, list]:
    """Ruckig's brake from `start` as a verified one-segment plan, or (None, the violations)."""
    brake = brake_segment(robot, Context.of(robot, request), start, sign_f=sign_f, certify=certify)
    if brake.segment is None:
        return None, list(brake.why)
    done = _one_segment_plan(robot, request, start, brake, sign_f=sign_f, certify=certify, dt=dt, kind=StopKind.BRAKE)
    return (done, []) if done is not None else (None, ["the stop fails the motion's checks"])


def _one_segment_plan(robot: Robot, request: PlanRequest, start: ActuatorStart, checked: CheckedSegment, *,
                      sign_f: np.ndarray, certify: bool, dt: float, kind: StopKind) -> Plan | None:
    """A verified segment from `start` to rest as a plan (its nodes checked too), or None;
    `kind` is recorded as stats.stop."""
    seg, found = checked.segment, checked.findings
    end = found.dense.poses[-1]
    req = replace(request, start=start, goal=Waypoint(start.mode, end, unwrapped=True), waypoints=())
    nodes = (Node(NodeKind.STOP, robot.to_full(start.mode, start.pose), (None, start.mode)),
             Node(NodeKind.STOP, robot.to_full(start.mode, end), (start.mode, None)))
    motion = Motion((seg,), nodes, np.zeros(1), (found.dense,))
    verification = verify_motion(robot, req, motion, certify=certify, signs=[sign_f], known=[found])
    if not verification.ok:
        return None
    stats = PlanStats(route=[int(start.mode)], shortcuts=[0], stop=StopKind(kind))
    return Plan(robot, req, motion, verification, PlanStatus.SHORTCUT, stats, [None], dt)


def stop(result: Plan, t: float, options: PlannerOptions | None = None) -> Plan:
    """The fastest verified jerk-limited stop from the state of `result` at time t (s, in
    [0, result.duration]; else a ValueError naming t) (module doc), as a plan whose time 0 is t;
    `splice(result, t, stop(result, t))` is the stopped motion. At t = result.duration (at rest
    at the goal) the stop lasts 0 s. `result` a `Plan`, `options` a `PlannerOptions` or None
    (REPLAN_OPTIONS, certifying as `result` was); else a ValueError naming the argument."""
    t = check_time(result, t)
    if options is not None:
        check_instance("options", options, PlannerOptions, "a PlannerOptions or None")
    options = options or replace(REPLAN_OPTIONS, certify=result.verification.certify)
    robot, req = result.robot, result.request
    start = state_at(result, t)
    k = int(np.clip(np.searchsorted(result.motion.starts, t, side="right") - 1, 0, len(result.segments) - 1))
    sign_f = np.sign(robot.det_a_factors(start.mode, start.pose, start.rho))
    done, why = brake_plan(robot, req, start, sign_f=sign_f, certify=options.certify, dt=result.dt)
    if done is not None:
        return done
    # The old motion is verified: its poses further along its segment are inside the margins,
    # so they make stop targets; the fastest verified motion to rest at one of them is the stop,
    # and the old motion itself to the end of its segment (at rest there) always is one.
    best = _tail(result, t, k, start)
    seg_end = float(result.motion.starts[k] + result.segments[k].T)
    ctx = Context.of(robot, req)
    for f in STOP_TARGETS:
        target = state_at(result, t + f * (seg_end - t))
        checked = state_to_rest_segment(robot, ctx, start, target.pose, sign_f=sign_f, certify=options.certify)
        if checked.segment is not None and checked.segment.T < best.duration:
            candidate = _one_segment_plan(robot, req, start, checked, sign_f=sign_f, certify=options.certify,
                                          dt=result.dt, kind=StopKind.TO_REST)
            if candidate is not None:
                best = candidate
    return best


def _tail(result: Plan, t: float, k: int, start: ActuatorStart) -> Plan:
    """The old motion from t to the end of its segment k (at rest there): a stop that is always
    verified, because it is part of the verified motion."""
    motion = result.motion
    tau = max(t - float(motion.starts[k]), 0.0)
    sigma = np.asarray(result.request.working_mode, float)
    seg, ref = _cut(result.robot, sigma, motion.segments[k], _reference(motion, k), tau, motion.segments[k].T)
    end = ref[1][-1]
    req = replace(result.request, start=start, goal=Waypoint(seg.mode, end, unwrapped=True), waypoints=())
    nodes = (Node(NodeKind.STOP, result.robot.to_full(seg.mode, start.pose), (None, seg.mode)),
             Node(NodeKind.STOP, result.robot.to_full(seg.mode, end), (seg.mode, None)))
    m = Motion((seg,), nodes, np.zeros(1), (ref,))
    verification = verify_motion(result.robot, req, m, certify=result.verification.certify)
    if not verification.ok:
        raise VerificationError("stop: the rest of the segment fails verification: "
                                + "; ".join(verification.lines()[:3]), verification=verification)
    return Plan(result.robot, req, m, verification, PlanStatus.SOLVED,
                PlanStats(route=[int(seg.mode)], stop=StopKind.TAIL), [None], result.dt)


def stopped(result: Plan, t: float) -> Plan:
    """`result` stopped at time t (s): its motion up to t, then the fastest verified stop
    (`stop`), as one verified plan; t inside a switch's dwell: the dwell completes and the plan
    ends at rest in the new mode; t at or after the end: `result` itself (already at rest).
    `result` a `Plan`; else a ValueError naming the argument."""
    check_instance("result", result, Plan, "a Plan")
    if not (_is_time(t) and t >= 0):
        raise ValueError(f"stop-at: must be a time >= 0 s, got {t!r:.60}")
    if t >= result.duration:
        return result
    motion = result.motion
    k = int(np.clip(np.searchsorted(motion.starts, t, side="right") - 1, 0, len(result.segments) - 1))
    if (k + 1 < len(result.segments) and t >= motion.starts[k] + result.segments[k].T
            and motion.nodes[k + 1].kind is NodeKind.SWITCH):
        # inside a switch's dwell the robot rests while its locks change: the stop lets the
        # change complete (at rest in the new mode at the dwell's end) rather than leave the
        # locks half-changed
        t = float(motion.starts[k + 1])
    return splice(result, t, stop(result, t))
