"""The verifier's check of task-space paths (`Waypoint.path`, `Check.PATH`).

A stop reached along a path is reached from the stop before it by one segment (in the path's
mode), and on that segment the DK pose stays within `PlanRequest.path_tolerance` of the path:
the distance (`planner.model.path.Path.nearest`: each coordinate's deviation divided by its
tolerance, the Euclidean norm of those, alpha modulo 2 pi) is at most 1 (+1e-9) on the
verifier's dense samples (every knot, so every CSV row, and one every MAX_GAP s) and at
`BETWEEN` more instants inside every piece (between rows), where the exact cubic's rho is put
through the DK on the segment's branch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.model import jerk_profile
from planner.model.properties import Check

BETWEEN = 3
"""Instants checked inside every piece besides the dense samples (at 1/4, 1/2, 3/4 of it)."""


@dataclass(frozen=True)
class PathFinding:
    """How closely a path is followed: `stop` (index in request.stops of the stop reached along
    it), `segment`, the largest `distance` found (in tolerances, <= 1 passes), the time `t`
    (s from the motion's start) and path parameter `parameter` there, `samples` checked."""

    stop: int
    segment: int
    distance: float
    t: float
    parameter: float
    samples: int


def path_samples(ctx, seg, dense) -> tuple[np.ndarray, np.ndarray]:
    """(t (m,) from the segment's start, DK poses (m, 3)): the dense samples and BETWEEN instants
    inside every piece, the latter by the DK on the branch (nearest to the dense poses)."""
    ts, poses = dense
    if seg.N == 0:
        return ts, poses
    frac = np.arange(1, BETWEEN + 1) / (BETWEEN + 1)
    inner = (seg.t[:-1, None] + frac[None, :] * np.diff(seg.t)[:, None]).ravel()
    rho = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, inner)[0]
    ref = np.column_stack([np.interp(inner, ts, poses[:, q]) for q in range(3)])
    extra = ctx.robot.dk_nearest(seg.mode, rho, ctx.sigma, ref)
    t = np.concatenate([ts, inner])
    order = np.argsort(t, kind="stable")
    return t[order], np.vstack([poses, extra])[order]


def check_paths(ctx, request, motion, matched: dict[int, int], refs: list, out: list) -> list[PathFinding]:
    """Each path of `request` followed within its tolerance (module doc): a `Check.PATH`
    violation in `out` naming the stop, the time, the path parameter and the distance when it
    is not, or when the stop is not reached from the one before by one segment in the path's
    mode. Returns a `PathFinding` per path checked."""
    from planner.checks.verification import _add  # noqa: PLC0415 (verification imports this module)

    found = []
    node_of = {q: k for k, q in matched.items()}
    names = ["start"] + [f"waypoints[{i}]" for i in range(len(request.waypoints))] + ["goal"]
    for q, path in request.paths():
        name = f"{names[q]}.path ({path.kind})"
        if q not in node_of or q - 1 not in node_of:
            continue  # the stops' own checks report a missing stop
        a, b = node_of[q - 1], node_of[q]
        if b != a + 1 or a >= len(motion.segments) or motion.segments[a].mode != path.mode:
            _add(out, Check.PATH, a if a < len(motion.segments) else None, None, b - a, 1,
                 f"{name}: the stop is not reached from the stop before it by one segment in mode "
                 f"{int(path.mode)} (value: segments between them)")
            continue
        seg = motion.segments[a]
        dense = refs[a] if a < len(refs) else None
        if dense is None:
            continue  # no DK branch: the segment's own violations say why
        tol = request.path_tolerance.per_coordinate(path.mode, ctx.robot.geometry.l)
        dist, t, s, pose, m = segment_distance(ctx, path, seg, dense, tol)
        t0 = float(motion.starts[a])
        found.append(PathFinding(q, a, dist, t0 + t, s, m))
        if not dist <= 1.0 + 1e-9:
            _add(out, Check.PATH, a, t0 + t, dist, 1.0, off_path_message(ctx, name, path, pose, s))
    return found


def off_path_message(ctx, name: str, path, pose, s: float) -> str:
    coords = ctx.robot.model(path.mode).spec.coords
    shown = ", ".join(f"{c} = {v:.9g}" for c, v in zip(coords, pose))
    return f"{name}: the pose ({shown}) is off the path near s = {s:.6f} (value: distance in path tolerances)"


def segment_distance(ctx, path, seg, dense, tol) -> tuple[float, float, float, np.ndarray, int]:
    """The largest distance (in tolerances) of the segment's poses from `path` (`path_samples`):
    (distance, t from the segment's start, path parameter s, pose (3,) there, samples)."""
    t, poses = path_samples(ctx, seg, dense)
    bad = ~np.isfinite(poses).all(axis=1)
    s, dist = path.nearest(np.where(bad[:, None], 0.0, poses), tol)
    dist[bad] = np.inf
    k = int(np.argmax(dist))
    return float(dist[k]), float(t[k]), float(s[k]), poses[k], len(t)
