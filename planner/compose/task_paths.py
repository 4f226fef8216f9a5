"""Stops reached along task-space paths (`Waypoint.path`: a line or an arc).

`plan` hands a request with paths here (`plan_paths`):

1. every stop is checked as usual (`pipeline.check_stop`), then every path is scanned densely
   in s (`scan_path`, SCAN_SAMPLES points, the first failure located by bisection): the IK
   along it (the workspace), the kinematic bounds of `KINEMATIC_BOUNDS` (s_A det A >= eps_A,
   every det A factor keeping its sign at the previous stop, sigma_i B_ii > 0, sigma_1 sigma_2
   sigma_3 det B >= eps_B), the pose bounds and the stroke. A path that fails is refused
   before any timing with a `PathError` naming the stop, the path parameter s, the pose there
   and the margin (mmpr-plan: exit 3);
2. each run of legs without a path is planned by the pipeline as a request of its own
   (`plan_paths`' `planner`; pass-through waypoints, mode switches and the NLP as for any
   request), so that no path's leg is planned straight first;
3. each path's leg is the motion along the path (`time_path`: the jerk-limited
   time-optimal law of `planner.profile.path_timing` on the output grid), verified (limits
   exactly, margins on dense samples, the distance from the path: `Check.PATH`) and certified
   like every segment; a limit failure (the law's constraints hold at its knots and midpoints
   only, and the grid's spline overshoots the law's jerk near its jumps) plans the law again
   with that limit cut by the ratio found (`LIMIT_RETRIES`);
4. the pieces are joined at their stops and the whole motion is verified again
   (`verify_motion`, which checks the paths too).

A path's leg is one segment from rest to rest in one mode (no switch, no pass-through
waypoint on it); the pipeline makes the `Plan` of the joined pieces (`JoinedPaths`,
`planner.pipeline._joined`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from kinematics import Robot

from planner.errors import PathError, VerificationError
from planner.model.motion import Motion, NodeKind, aligned_starts, node_rests
from planner.model.path import Path
from planner.model.segment import SegmentResult
from planner.model.properties import (KINEMATIC_BOUNDS, Bound, Check, bound_values,
                                      kinematic_bound_name, kinematic_values)
from planner.checks.paths import off_path_message, segment_distance
from planner.checks.verification import (CheckedSegment, Context, piece_extrema, pose_bound_excess, verify_motion,
                                         verify_segment)
from planner.profile import path_timing

SCAN_SAMPLES = 4001
"""Points of s in [0, 1] at which a path is scanned before it is timed."""
LIMIT_RETRIES = 4
"""Laws planned per path at most: after one whose motion passes a limit (the law's constraints
hold at its knots and midpoints, and the output grid's spline overshoots its jerk near the
law's jerk jumps), that limit's factor is cut by the ratio found, times RETRY_ROOM."""
RETRY_ROOM = 0.99


def _conditions(robot: Robot, ctx: Context, path: Path, s: np.ndarray, sign_f: np.ndarray | None):
    """Per condition (name, check, ok (m,), value (m,), bound) at path parameters s (m,); and the
    det A factor signs at s[0] (the aspect kept, when sign_f is None)."""
    mode = path.mode
    X = path.pose(s)
    rho = robot.ik(mode, X, ctx.sigma)
    reach = np.isfinite(rho).all(axis=1)
    Xs, rs = np.where(reach[:, None], X, X[0]), np.where(reach[:, None], rho, rho[0])
    if sign_f is None:
        sign_f = np.sign(robot.det_a_factors(mode, X[0], rho[0]))
    out = [("the pose is out of the working mode's reach (the IK has no solution)", Check.WORKING_MODE,
            reach, np.where(reach, 0.0, np.nan), None)]
    vals = kinematic_values(robot, mode, Xs, rs, sign_f=sign_f, sigma=ctx.sigma)
    bounds = bound_values(ctx.eps_a[mode], ctx.eps_b[mode])
    for row in KINEMATIC_BOUNDS:
        v = np.asarray(vals[row.check], float)
        b = bounds[row.bound]
        cols = v.reshape(len(s), -1)
        for n in range(cols.shape[1]):
            ok = (cols[:, n] > b) if row.bound is Bound.POSITIVE else (cols[:, n] >= b)
            label = kinematic_bound_name(row, n + 1 if row.per_factor else None)
            out.append((label, row.check, ok | ~reach, cols[:, n], b))
    for c, col, excess, tol in pose_bound_excess(ctx, mode, Xs):
        out.append((f"{c} = {{value}} leaves pose_bounds.{c} {list(ctx.pose_bounds[c])}", Check.POSE_BOUND,
                    (excess <= tol) | ~reach, col, None))
    if ctx.limits.stroke is not None:
        lo, hi = ctx.limits.stroke_bounds()
        for i in range(3):
            ok = (rs[:, i] >= lo[i]) & (rs[:, i] <= hi[i])
            out.append((f"rho_{i + 1} = {{value}} leaves the stroke [{lo[i]:g}, {hi[i]:g}]", Check.STROKE, ok | ~reach,
                        rs[:, i], None))
    return out, sign_f


def scan_path(robot: Robot, ctx: Context, path: Path, name: str) -> None:
    """Raise a `PathError` at the first path parameter where `path` (the path of stop `name`)
    leaves the workspace or crosses a bound (module doc, step 1), located to 1e-9 in s."""
    s = np.linspace(0.0, 1.0, SCAN_SAMPLES)
    conds, sign_f = _conditions(robot, ctx, path, s, None)
    first = [(int(np.argmax(~ok)), q) for q, (_, _, ok, _, _) in enumerate(conds) if not ok.all()]
    if not first:
        return
    k, q = min(first)
    lo, hi = (s[k - 1], s[k]) if k > 0 else (0.0, 0.0)
    while hi - lo > 1e-9:  # bisection on this condition: where it first fails
        mid = 0.5 * (lo + hi)
        if _conditions(robot, ctx, path, np.array([0.0, mid]), sign_f)[0][q][2][1]:
            lo = mid
        else:
            hi = mid
    conds_at = _conditions(robot, ctx, path, np.array([0.0, hi]), sign_f)[0][q]
    label, check, _, value, bound = conds_at
    pose = path.pose(np.array([hi]))[0]
    coords = robot.model(path.mode).spec.coords
    shown = ", ".join(f"{c} = {v:.6g}" for c, v in zip(coords, pose))
    what = (label.replace("{value}", f"{value[1]:.6g}") if bound is None else
            f"{label} = {value[1]:.4g}, below its bound {bound:.4g}")
    if check is Check.ASPECT:
        what += " (the path crosses det A = 0: a parallel singularity)"
    elif check is Check.DET_A_MARGIN:
        what += f" (the det A margin of mode {int(path.mode)}: the path comes too close to a parallel singularity)"
    elif check is Check.DET_B_MARGIN:
        what += f" (the det B margin of mode {int(path.mode)}: too close to a serial singularity)"
    raise PathError(f"{name}.path ({path.kind}): at path parameter s = {hi:.6f} (pose {shown}): {what}; no motion "
                    f"can follow this path", stop=name, parameter=float(hi), pose=pose, check=check,
                    value=None if bound is None else float(value[1]), margin=bound)


def _within_limits(fn, limits, robot: Robot, dt: float, factors: np.ndarray):
    """(law, segment on the grid of dt, factors) with the segment's exact velocity, acceleration
    and jerk peaks within the limits: the law planned within `factors` x the limits, and again
    with a limit's factor cut by the ratio its peak passed it by (LIMIT_RETRIES laws at most;
    the last one's segment when none keeps them)."""
    factors = np.array(factors, float)
    for _ in range(LIMIT_RETRIES):
        law = path_timing.optimal_law(fn, limits, factor=factors)
        seg = path_timing.segment_on_path(fn, law, robot, dt=dt)
        peaks = piece_extrema(seg)[:3]
        ratios = [float(np.max(np.asarray(p) / np.asarray(b))) for p, b in
                  zip(peaks, (limits.max_velocity, limits.max_acceleration, limits.max_jerk))]
        if max(ratios) <= 1.0:
            break
        for q, ratio in enumerate(ratios):
            if ratio > 1.0:
                factors[q] *= RETRY_ROOM / ratio
    return law, seg, factors


@dataclass(frozen=True)
class PathLeg:
    """A path's leg as its segment can be made again on another output grid (`on_grid`, which
    `planner.profile.grid.motion_on_grid` calls through `SegmentResult.on_grid`): the path's
    functions, the limits and the factors that kept them on the planned grid."""

    fn: object
    limits: object
    robot: Robot
    factors: tuple[float, float, float]
    dt: float
    segment: SegmentResult

    def follows(self, seg: SegmentResult) -> bool:
        """Whether `seg` is still this leg's segment (a segment cut or changed since, by
        `dataclasses.replace`, keeps `on_grid` but is another motion: the grid's own then)."""
        return seg.N == self.segment.N and seg.T == self.segment.T and np.array_equal(seg.rho, self.segment.rho)

    def __call__(self, dt: float) -> SegmentResult:
        if dt == self.dt:
            return self.segment
        return _within_limits(self.fn, self.limits, self.robot, dt, np.array(self.factors))[1]


def time_path(robot: Robot, ctx: Context, path: Path, *, name: str, tolerance, index: int, dt: float,
              certify: bool) -> tuple[CheckedSegment, path_timing.TimeLaw]:
    """The verified (and, with `certify`, certified) segment along `path` on the output grid of
    dt (module doc, step 3) and its time law; a PathError (limits or margins the motion along
    it cannot keep, or off the path between the rows of a coarse grid) when none is found."""
    fn = path_timing.path_functions(robot, path, ctx.sigma)
    tol = tolerance.per_coordinate(path.mode, robot.geometry.l)
    rho0 = robot.ik(path.mode, path.start, ctx.sigma)
    sign_f = np.sign(robot.det_a_factors(path.mode, path.start, rho0))
    law, seg, factors = _within_limits(fn, ctx.limits, robot, dt, np.full(3, path_timing.LIMIT_FACTOR))
    found = verify_segment(ctx, seg, seg.X[0], index=index, sign_f=sign_f, certify=certify)
    bad = [v for v in found.violations if v.check is not Check.CERTIFICATE]
    if bad or found.dense is None:
        v = bad[0] if bad else found.violations[0]
        raise PathError(f"{name}.path ({path.kind}): no motion along the path passes the verifier: {v}",
                        stop=name, check=v.check)
    dist, t, s, pose, _ = segment_distance(ctx, path, seg, found.dense, tol)
    if not dist <= 1.0:  # between the rows of a coarse grid, a cubic cannot follow a curved path
        raise PathError(off_path_message(ctx, f"{name}.path ({path.kind})", path, pose, s)
                        + f", {dist:.3g} path tolerances, at {t:.6f} s into the leg on the output grid of dt = "
                        f"{dt:g} s (a shorter output.dt follows the path more closely)", stop=name, parameter=s,
                        pose=pose, check=Check.PATH, value=dist, margin=1.0, segment=index)
    ts, poses = found.dense
    seg = replace(seg, X=poses[np.clip(np.searchsorted(ts, seg.t), 0, len(ts) - 1)])
    seg = replace(seg, on_grid=PathLeg(fn, ctx.limits, robot, tuple(factors), dt, seg))
    return CheckedSegment(seg, found), law


def scan_paths(robot: Robot, request) -> None:
    """`scan_path` on every path of `request` (margins resolved for `robot`), in order."""
    ctx = Context.of(robot, request)
    names = ["start"] + [f"waypoints[{i}]" for i in range(len(request.waypoints))] + ["goal"]
    for q, path in request.paths():
        scan_path(robot, ctx, path, names[q])


def _pieces(req) -> list[tuple[str, int, int]]:
    """The request cut at its paths, in order: ("path", q - 1, q) for the leg to stop q along its
    path, ("plan", i, j) for each run of legs without one, from stop i to stop j."""
    along = {q for q, _ in req.paths()}
    out, i = [], 0
    for q in range(1, len(req.stops)):
        if q in along:
            if q - 1 > i:
                out.append(("plan", i, q - 1))
            out.append(("path", q - 1, q))
            i = q
    if len(req.stops) - 1 > i:
        out.append(("plan", i, len(req.stops) - 1))
    return out


def plan_paths(robot: Robot, req, options, *, planner, warm_starts=None) -> "JoinedPaths":
    """The motion of `req` (margins resolved for `robot`; every path scanned:
    `scan_paths`) with every path's leg along its path (module doc, steps 2 to 4): each run of
    legs without a path planned by `planner` (`planner.pipeline.plan`) as a request of its own,
    each path's leg timed along it (`time_path`), joined at their stops and verified as a
    whole. `warm_starts`: as for `plan`."""
    from planner.model.motion import Node  # noqa: PLC0415

    t0 = time.perf_counter()
    ctx = Context.of(robot, req)
    names = ["start"] + [f"waypoints[{i}]" for i in range(len(req.waypoints))] + ["goal"]
    paths = dict(req.paths())
    stops = req.stops
    segments, nodes, refs, found, optimised = [], [], [], [], []
    laws, plans = {}, []
    warm = dict(warm_starts or {})
    for kind, i, j in _pieces(req):
        if kind == "plan":
            plain = lambda wp: replace(wp, path=None) if wp.path is not None else wp  # noqa: E731
            sub = replace(req, start=plain(stops[i]), goal=plain(stops[j]),
                          waypoints=tuple(plain(wp) for wp in stops[i + 1:j]))
            got = planner(robot, sub, options, warm_starts=warm)
            warm.update(got.warm_starts)
            plans.append(got)
            m = got.motion
            nodes += list(m.nodes) if not nodes else list(m.nodes[1:])
            segments += list(m.segments)
            refs += list(m.references or [None] * len(m.segments))
            found += list(getattr(got, "_findings", None) or [None] * len(m.segments))
            optimised += list(got.optimised)
            continue
        path = paths[j]
        checked, law = time_path(robot, ctx, path, name=names[j], tolerance=req.path_tolerance, index=len(segments),
                                 dt=options.output_dt, certify=options.certify)
        laws[j] = law
        if not nodes:
            nodes.append(Node(NodeKind.STOP, robot.to_full(path.mode, path.start), (None, path.mode)))
        segments.append(checked.segment)
        nodes.append(Node(NodeKind.STOP, robot.to_full(path.mode, checked.findings.dense.poses[-1]), (path.mode, None)))
        refs.append(checked.findings.dense)
        found.append(checked.findings)
        optimised.append(None)
    # the findings were computed from time 0 of their segment: verify_motion shifts their times
    starts = aligned_starts([s.T for s in segments], node_rests(nodes, req.transitions.dwell), options.output_dt)
    motion = Motion(tuple(segments), tuple(nodes), starts, tuple(refs))
    verification = verify_motion(robot, req, motion, certify=options.certify, known=found)
    if not verification.ok:
        v = verification.violations[0]
        raise VerificationError("verification failed: " + "; ".join(verification.lines()[:3]), segment=v.segment,
                                check=v.check, verification=verification)
    return JoinedPaths(motion, verification, tuple(plans), optimised, warm, laws, found,
                       time.perf_counter() - t0)


@dataclass(frozen=True)
class JoinedPaths:
    """What `plan_paths` made, for the pipeline to return as its `Plan`: the joined `motion`, its
    `verification`, the `plans` of the runs without a path (in order), per segment the
    optimiser's segment or None (`optimised`) and the verifier's findings (`findings`), the NLP
    solutions known (`warm`), the time laws by stop index (`laws`), and the wall time (s)."""

    motion: Motion
    verification: object
    plans: tuple
    optimised: list
    warm: dict
    laws: dict
    findings: list
    t_plan: float
