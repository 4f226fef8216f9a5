"""The plan report: what a cell controller or a person needs to know about a plan, as data.

`plan_report(plan, dt)` gives a JSON-ready dict whose times are those of the CSV written at
dt (the motion on the output grid, `Plan.output`): `segments` (one per CSV segment: index,
mode, t_start when its motion starts, t_end when it ends), `switches` (one per mode change,
in order: from_mode, to_mode, t_stop the arrival at rest, the first lock_change row, t_resume
its last, where the new mode may move; the switch pose), the duration, route,
minimum margins, verification and solver statistics; `waypoints` (one per request waypoint,
in order: index, stop, t when it is reached (a stop: its arrival at rest; a pass-through
waypoint: the instant it is passed), speed |rho'| there (0 at rest), acceleration |rho''|
there, pose_rate the pose's velocity in the mode's coordinates); `paths` (one per stop reached
along a task-space path: stop, kind, segment, max_distance in path tolerances, duration);
`certified` (top level) is true only when the certificate proved every segment; `uncertainty`
(None without one in the request): the box of lengths and the tracking error the certificate
holds under (the segments' certified minima are then under it), `uncertainty_inflation` how
much wider the NLP's margins were for it (1: the nominal plan was certified under it), and
`largest_tracking`, the largest tracking error for which the motion written at dt is still
certified (min over segments; per segment in each segment's `largest_tracking`), within
`largest_tracking_precision` relative (`planner.checks.tolerance`).
"""

from __future__ import annotations

from dataclasses import asdict

import numpy as np

from kinematics import FULL_COORDS


def _num(x) -> float | None:
    x = float(x)
    return x if np.isfinite(x) else None


def plan_report(plan, dt: float) -> dict:
    motion = plan.output(dt)
    ver = plan.verification
    tolerance = plan.tracking_tolerance(dt)
    segments = []
    for s, seg in enumerate(motion.segments):
        v = ver.segments[s]
        cert = v.certificate
        segments.append({
            "index": s, "mode": int(seg.mode), "t_start": float(motion.starts[s]),
            "t_end": float(motion.starts[s] + seg.T), "time_optimal": bool(seg.time_optimal),
            "min_det_a": _num(v.min_det_a), "min_det_b": _num(v.min_det_b),
            "margin_det_a": plan.request.margins.det_a[seg.mode],
            "margin_det_b": plan.request.margins.det_b[seg.mode],
            "certified_min_det_a": None if cert is None else _num(cert.min_det_a),
            "certified_min_det_b": None if cert is None else _num(cert.min_det_b),
            "max_ratio": {k: _num(r) for k, r in v.max_ratio.items()},
        } | ({} if tolerance is None else {"largest_tracking": _num(tolerance.segments[s])}))
    switches = []
    for s in range(len(motion.segments) - 1):
        a, b = motion.segments[s], motion.segments[s + 1]
        if a.mode != b.mode:
            node = motion.nodes[s + 1]
            switches.append({
                "from_mode": int(a.mode), "to_mode": int(b.mode),
                "t_stop": float(motion.starts[s] + a.T), "t_resume": float(motion.starts[s + 1]),
                "pose": {c: float(node.full[i]) for i, c in enumerate(FULL_COORDS)},
            })
    stats = asdict(plan.stats)
    return {
        "duration": float(motion.duration), "dt": float(dt), "route": [int(m) for m in plan.modes],
        "working_mode": list(plan.request.working_mode), "status": plan.status.value,
        "certified": bool(ver.certified),
        "segments": segments, "switches": switches,
        "verification": {"ok": ver.ok, "certified": ver.certified,
                         "violations": [str(v) for v in ver.violations]},
        "stats": {k: v for k, v in stats.items() if k != "solver"} | {
            "solver": {k: (v if isinstance(v, (bool, int, float, str)) else str(v))
                       for k, v in plan.stats.solver.items()}},
        "waypoints": waypoint_passes(plan, dt),
        "paths": path_findings(plan),
        "uncertainty": _uncertainty(plan, tolerance),
    }


def _uncertainty(plan, tolerance) -> dict | None:
    """The report's `uncertainty` section (module doc)."""
    u = plan.request.uncertainty
    if u is None:
        return None
    return u.as_dict() | {
        "uncertainty_inflation": float(plan.stats.uncertainty_inflation),
        "largest_tracking": None if tolerance is None else _num(tolerance.tracking),
        "largest_tracking_precision": None if tolerance is None else float(tolerance.precision),
    }


def path_findings(plan) -> list[dict]:
    """Per task-space path of the request (`Waypoint.path`), in order: {stop (its name), kind,
    segment, max_distance (the largest distance of the planned motion from the path, in
    path_tolerance: <= 1), duration (s, the path leg's segment)}; [] without paths."""
    req = plan.request
    names = ["start"] + [f"waypoints[{i}]" for i in range(len(req.waypoints))] + ["goal"]
    kinds = dict(req.paths())
    return [{"stop": names[f.stop], "kind": str(kinds[f.stop].kind), "segment": int(f.segment),
             "max_distance": _num(f.distance), "duration": float(plan.motion.segments[f.segment].T)}
            for f in plan.verification.paths]


def waypoint_passes(plan, dt: float) -> list[dict]:
    """Per request waypoint, in order: {index, mode, stop, t, speed, acceleration, pose_rate} on the motion
    written at dt (module doc); t None for one the motion does not reach (never for a plan)."""
    from planner.checks.verification import Context, check_passes, match_stops  # noqa: PLC0415
    from planner.model.motion import NodeKind  # noqa: PLC0415

    motion = plan.output(dt)
    req = plan.request
    ctx = Context.of(plan.robot, req)
    stops = list(req.stops)
    stop_nodes = [k for k, n in enumerate(motion.nodes) if n.kind is NodeKind.STOP]
    matched = match_stops(ctx, motion, stops, stop_nodes) or {}
    node_of = {q: k for k, q in matched.items()}
    passes = {p.index: p for p in check_passes(ctx, motion, stops, matched, [], [])}
    out = []
    for i, wp in enumerate(req.waypoints):
        entry = {"index": i, "mode": int(wp.mode), "stop": bool(wp.stop), "t": None, "speed": 0.0,
                 "acceleration": 0.0, "pose_rate": [0.0, 0.0, 0.0]}
        if i + 1 in node_of:  # a stop there: the arrival of the segment before the node
            k = node_of[i + 1]
            entry["t"] = float(motion.starts[k - 1] + motion.segments[k - 1].T)
        elif i in passes:
            p = passes[i]
            entry.update(t=float(p.t), speed=float(p.speed), acceleration=float(p.acceleration),
                         pose_rate=[float(x) for x in p.pose_rate])
        out.append(entry)
    return out
