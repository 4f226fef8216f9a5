"""`plan`: from a `PlanRequest` to a verified `Plan` across modes and aspects."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from enum import Enum
from functools import lru_cache

import numpy as np

from kinematics import FULL_COORDS, HOME_COORDS, Mode, Robot, UnreachableError, manifold, wrap

from . import jerk_profile
from .chain import Backend, SegmentResult, segment_setup, solve
from .errors import (NoRouteError, PlanningError, SingularPoseError, SolverError,
                     UnreachablePoseError, VerificationError)
from .nlp import ChainProblem, Signature, build
from .problem import PlanRequest, Waypoint
from .route import Route, find_routes
from .shortcut import try_shortcut
from .trajectory import Trajectory
from .verify import SegmentCheck, check_segment, follow_dk

OBJECTIVE_WEIGHT = {"time": 1e-3, "smooth": 1.0}
"""Weight of the jerk term sum_k h_k |j_k / j_max|^2 / 3 (<= total time) against total time."""


@dataclass(frozen=True)
class PlannerOptions:
    """Knots per segment; refinements after a failed dense check (each doubles the knots,
    tightens the limits and inflates the margins). The optimiser plans within `limit_factor` x
    the limits and `margin_inflation` x the margins, and its inner knots `bound_inset` x the
    range inside pose bounds, so that the continuous motion between knots (and Ruckig's
    profile) keeps the real ones. `warm_start` re-solves from the cached problem's previous
    solution: for replanning loops whose requests change a little (a plan then depends on
    what was planned before it, so it is off by default)."""

    knots: int = 40
    refinements: int = 2
    limit_factor: float = 0.97
    margin_inflation: float = 1.1
    samples_per_interval: int = 16
    max_routes: int = 4
    bound_inset: float = 2e-3
    backend: Backend | None = None  # NLP solver; None: IPOPT (benchmarks plug in others)
    warm_start: bool = False  # start IPOPT from the cached problem's last solution (replanning)
    shortcut: bool = True  # 'time' objective: segments whose time-optimal rest-to-rest motion
    # of the actuators passes the dense check take it (planner.shortcut)


class PlanStatus(Enum):
    SOLVED = "solved"  # first attempt passed the dense check
    REFINED = "refined"  # passed after refinement


@dataclass(frozen=True)
class Node:
    """A point where segments meet, at rest: a stop or a mode switch. `full` (4,) pose."""

    kind: str  # "stop" | "switch"
    full: np.ndarray
    modes: tuple[Mode | None, Mode | None]  # mode before and after (None at the ends)
    zero: tuple[str, ...] = ()  # switch: full-pose coordinates held at 0 (the rest are free)

    @property
    def free(self) -> tuple[str, ...]:
        return tuple(c for c in FULL_COORDS if c not in self.zero)


@dataclass
class Plan:
    """A verified motion: segments (mode, knots) joined at nodes; dwell at each switch."""

    robot: Robot
    request: PlanRequest
    segments: list[SegmentResult]
    nodes: list[Node]
    status: PlanStatus
    stats: dict = field(default_factory=dict)
    checks: list[SegmentCheck] = field(default_factory=list)

    @property
    def switch_poses(self) -> list[np.ndarray]:
        """Full poses (4,) of the mode switches, in order."""
        return [n.full for n in self.nodes if n.kind == "switch"]

    @property
    def modes(self) -> list[Mode]:
        return [s.mode for s in self.segments]

    def _dwell_after(self, s: int) -> float:
        return self.request.transitions.dwell if self.nodes[s + 1].kind == "switch" else 0.0

    @property
    def duration(self) -> float:
        """Total time, s, dwells included."""
        return float(sum(seg.T + self._dwell_after(s) for s, seg in enumerate(self.segments)))

    def segment_starts(self) -> np.ndarray:
        """Start time of each segment, s."""
        starts, t = [], 0.0
        for s, seg in enumerate(self.segments):
            starts.append(t)
            t += seg.T + self._dwell_after(s)
        return np.array(starts)

    def sample(self, dt: float = 1e-3) -> Trajectory:
        """The optimiser's continuous motion sampled every dt s (and at the end): rho and its
        derivatives exactly (piecewise-constant jerk), the pose by DK followed continuously."""
        if not dt > 0:
            raise ValueError(f"dt: must be positive, got {dt}")
        total = self.duration
        t = np.arange(0.0, total, dt)
        t = np.append(t, total) if t[-1] < total - 1e-12 else t
        return sample_segments(self.robot, self.request.working_mode, self.segments,
                               self.segment_starts(), t)

    def trajectory(self, dt: float = 1e-3) -> Trajectory:
        """The motion an actuator controller plays, sampled every dt s: the verified Ruckig
        profile (planner.actuator_profile; `profile(plan, dt)` gives its phases and findings)."""
        from .actuator_profile import profile

        return profile(self, dt).trajectory


def sample_segments(robot: Robot, sigma, segments: list[SegmentResult], starts: np.ndarray,
                    t: np.ndarray) -> Trajectory:
    """Sample chained segments starting at `starts` (s) at times t (m,); between a segment's
    end and the next start (a dwell) the robot is at rest."""
    cols = {k: [] for k in ("t", "segment", "mode", "rho", "v", "a", "j", "pose", "det_a", "det_b")}
    for s, seg in enumerate(segments):
        lo = starts[s]
        hi = starts[s + 1] if s + 1 < len(segments) else np.inf
        ts = t[(t >= lo) & (t < hi)] if s + 1 < len(segments) else t[t >= lo]
        # Follow the DK from the segment's start (prepended, then dropped).
        tl = np.concatenate([[0.0], np.clip(ts - lo, 0.0, seg.T)])
        rho, v, a, j = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, tl)
        moving = np.concatenate([[True], ts - lo < seg.T])
        v[~moving] = 0.0
        a[~moving] = 0.0
        j[~moving] = 0.0
        rho[~moving] = seg.rho[-1]
        ref = np.column_stack([np.interp(tl, seg.t, seg.X[:, i]) for i in range(3)])
        poses, problem = follow_dk(robot, seg.mode, rho, sigma, ref, seg.X[0])
        if problem:
            raise VerificationError(f"segment {s} (mode {int(seg.mode)}): {problem}")
        rho, v, a, j, poses = rho[1:], v[1:], a[1:], j[1:], poses[1:]
        cols["t"].append(ts)
        cols["segment"].append(np.full(len(ts), s))
        cols["mode"].append(np.full(len(ts), int(seg.mode)))
        for k, arr in (("rho", rho), ("v", v), ("a", a), ("j", j)):
            cols[k].append(arr)
        cols["pose"].append(robot.to_full(seg.mode, poses))
        cols["det_a"].append(robot.det_a(seg.mode, poses, rho))
        cols["det_b"].append(robot.det_b(seg.mode, poses, rho))
    return Trajectory(**{k: np.concatenate(v) for k, v in cols.items()})


@lru_cache(maxsize=128)
def _problem(robot: Robot, sig: Signature) -> ChainProblem:
    return build(robot, sig)


def _check_stop(robot: Robot, req: PlanRequest, which: str, wp: Waypoint) -> None:
    try:
        rho = robot.ik(wp.mode, wp.pose, req.working_mode, strict=True)
    except UnreachableError as exc:
        raise UnreachablePoseError(f"{which}: {exc}") from None
    da, db = robot.margins(wp.mode, wp.pose, rho)
    ea, eb = req.margins.det_a[wp.mode], req.margins.det_b[wp.mode]
    if da < ea:
        raise SingularPoseError(
            f"{which}: |det A| = {float(da):.4g} is below the mode-{int(wp.mode)} margin {ea:.4g} "
            f"(too close to a parallel singularity)")
    if db < eb:
        raise SingularPoseError(
            f"{which}: |det B| = {float(db):.4g} is below the mode-{int(wp.mode)} margin {eb:.4g} "
            f"(too close to a serial singularity)")
    full = robot.to_full(wp.mode, wp.pose)
    for c, (lo, hi) in (req.pose_bounds or {}).items():
        v = full[FULL_COORDS.index(c)]
        if not lo <= v <= hi:
            raise UnreachablePoseError(f"{which}: {c} = {v:.6g} is outside the pose bounds [{lo}, {hi}]")
    if req.limits.stroke is not None:
        lo, hi = req.limits.stroke
        if rho.min() < lo or rho.max() > hi:
            raise UnreachablePoseError(f"{which}: rho = {np.round(rho, 6).tolist()} is outside the stroke [{lo}, {hi}]")


def _stop_names(req: PlanRequest) -> list[str]:
    return ["start"] + [f"waypoints[{i}]" for i in range(len(req.waypoints))] + ["goal"]


def plan(robot: Robot, request: PlanRequest, options: PlannerOptions = PlannerOptions()) -> Plan:
    """Plan and verify a motion; raises a `PlanningError` subclass saying why when none is found."""
    t0 = time.perf_counter()
    req = request
    sigma = np.asarray(req.working_mode, float)
    names = _stop_names(req)
    for name, wp in zip(names, req.stops):
        _check_stop(robot, req, name, wp)
    legs: list[list[Route]] = []
    for i, (a, b) in enumerate(zip(req.stops[:-1], req.stops[1:])):
        routes = find_routes(robot, (a.mode, a.pose), (b.mode, b.pose), sigma, req.margins,
                             req.transitions.policy, limit=options.max_routes, limits=req.limits,
                             dwell=req.transitions.dwell)
        if not routes:
            raise NoRouteError(_no_route_message(robot, req, names[i], a, names[i + 1], b))
        legs.append(routes)
    first_error: PlanningError | None = None
    tried = 0
    # First pass: a local infeasibility (IPOPT) moves on to the next turn direction or route
    # at once; only if every one fails are those refined (more knots) in a second pass.
    infeasible: list = []
    candidates = [(c, f) for c in _route_choices(legs, options.max_routes) for f in _alpha_flips(robot, req, c)]
    for refine_infeasible, todo in ((False, candidates), (True, infeasible)):
        for choice, flips in list(todo):
            tried += 1
            try:
                result = _plan_route(robot, req, choice, flips, options, refine_infeasible)
                result.stats["routes_tried"] = tried
                result.stats["t_plan"] = time.perf_counter() - t0
                return result
            except (SolverError, VerificationError) as exc:
                # The first attempt (preferred route, short way round) says most about why.
                first_error = first_error or exc
                if not refine_infeasible and "Infeasible_Problem_Detected" in str(exc):
                    infeasible.append((choice, flips))
    assert first_error is not None
    if tried > 1:
        raise type(first_error)(f"{first_error} ({tried} routes and turn directions tried)")
    raise first_error


def _no_route_message(robot, req, na, a, nb, b) -> str:
    from .route import label

    la, lb = label(robot, a.mode, a.pose, req.working_mode), label(robot, b.mode, b.pose, req.working_mode)
    policy = req.transitions.policy
    if a.mode == b.mode and la != lb:
        return (f"{nb} is in another aspect of mode {int(b.mode)} than {na} (det A factor signs "
                f"{list(lb)} vs {list(la)}); no change of aspect is possible with the "
                f"'{policy}' transition policy" + (" (try policy: manifold)" if policy == "home" else ""))
    msg = (f"no sequence of mode switches ({policy} policy) joins {na} (mode {int(a.mode)}, aspect "
           f"{list(la)}) to {nb} (mode {int(b.mode)}, aspect {list(lb)}) with the margins kept")
    blocked = []
    for m in Mode:  # the home pose is where every switch of the home policy happens
        home = robot.home_pose(m)
        rho = robot.ik(m, home, req.working_mode)
        da, db = robot.margins(m, home, rho)
        if not (da >= req.margins.det_a[m] and db >= req.margins.det_b[m]):
            blocked.append(f"mode {int(m)} (|det A| = {float(da):.3g}, |det B| = {float(db):.3g})")
    if blocked:
        msg += (f"; in working mode {list(req.working_mode)} the home pose is within the margins of a "
                f"singularity in " + ", ".join(blocked))
    return msg


def _route_choices(legs: list[list[Route]], limit: int):
    """Route per leg: first choices first, then one leg at a time switched to its next."""
    yield tuple(r[0] for r in legs)
    for i, routes in enumerate(legs):
        for alt in routes[1:limit]:
            yield tuple(alt if k == i else r[0] for k, r in enumerate(legs))


def _alpha_flips(robot: Robot, req: PlanRequest, choice) -> list[tuple[int, ...]]:
    """Turn direction per stop (0: the short way, 1: the other way round through +-pi).

    All short first, then one stop at a time the other way. A stop reached directly from the
    stop before it (same mode, no switch) whose short way's straight line leaves the aspect,
    while the other way's does not, is tried the other way first."""
    n = len(req.stops)
    flips = [tuple([0] * n)]
    for i, wp in enumerate(req.stops[1:], start=1):
        if wp.mode != Mode.TRANSLATION:
            f = [0] * n
            f[i] = 1
            flips.append(tuple(f))
    preferred = [0] * n
    for i, (route, prev, wp) in enumerate(zip(choice, req.stops[:-1], req.stops[1:]), start=1):
        ai = robot.model(wp.mode).spec.angle_index
        if ai is None or route.switches or prev.mode != wp.mode:
            continue
        short = wrap(wp.pose[ai] - prev.pose[ai])
        ways = [short, short - 2 * np.pi * np.sign(short or 1.0)]
        crosses = [_line_leaves_aspect(robot, wp.mode, prev.pose, wp.pose, ai, d, req.working_mode) for d in ways]
        if crosses[0] and not crosses[1]:
            preferred[i] = 1
    if any(preferred):
        flips.insert(0, tuple(preferred))
        flips = list(dict.fromkeys(flips))
    return flips


def _line_leaves_aspect(robot: Robot, mode: Mode, a: np.ndarray, b: np.ndarray, ai: int,
                        turn: float, sigma) -> bool:
    """Whether the straight line from a to b (alpha turning by `turn`) changes a det A factor's
    sign or leaves the workspace."""
    s = np.linspace(0.0, 1.0, 101)[:, None]
    d = b - a
    d[ai] = turn
    line = a + s * d
    rho = robot.ik(mode, line, sigma)
    if not np.isfinite(rho).all():
        return True
    signs = robot.aspect_signs(mode, line, rho)
    return bool((signs != signs[0]).any())


def _plan_route(robot: Robot, req: PlanRequest, choice: tuple[Route, ...], flips, options,
                refine_infeasible: bool = True) -> Plan:
    sigma = np.asarray(req.working_mode, float)
    # Nodes and segment modes of the whole chain.
    nodes: list[Node] = []
    seg_modes: list[Mode] = []
    stop_full = [robot.to_full(wp.mode, wp.pose) for wp in req.stops]
    nodes.append(Node("stop", stop_full[0], (None, req.stops[0].mode)))
    for i, route in enumerate(choice):
        for k, m in enumerate(route.modes):
            seg_modes.append(m)
            if k < len(route.switches):
                sw = route.switches[k]
                full = sw.full.copy()
                full[1] = 0.5 * (stop_full[i][1] + stop_full[i + 1][1])
                zero = HOME_COORDS if req.transitions.policy == "home" else manifold(sw.a, sw.b).zero
                nodes.append(Node("switch", full, (sw.a, sw.b), zero))
        nodes.append(Node("stop", stop_full[i + 1], (req.stops[i + 1].mode, None)))
    # Unwrap the angle of each stop relative to the node before it (in the same mode).
    stop_idx = [k for k, n in enumerate(nodes) if n.kind == "stop"]
    stop_pose: dict[int, np.ndarray] = {}
    for s_i, k in enumerate(stop_idx):
        wp = req.stops[s_i]
        pose = wp.pose.copy()
        ai = robot.model(wp.mode).spec.angle_index
        if ai is not None and k > 0:
            prev = _node_pose(robot, nodes[k - 1], seg_modes[k - 1], stop_pose.get(k - 1))
            pose[ai] = prev[ai] + wrap(pose[ai] - prev[ai]) + 2 * np.pi * flips[s_i] * (
                -np.sign(wrap(pose[ai] - prev[ai])) or 1.0)
        stop_pose[k] = pose
    switch_zero = tuple(n.zero for n in nodes if n.kind == "switch")
    kinds = tuple(n.kind for n in nodes[1:-1])
    last: Exception | None = None
    knots = options.knots
    for attempt in range(options.refinements + 1):
        inflate = options.margin_inflation * (1.0 + 0.5 * attempt)
        lf = options.limit_factor ** (1 + attempt)
        sig = Signature(tuple(seg_modes), kinds, tuple([knots] * len(seg_modes)), switch_zero)
        problem = _problem(robot, sig)
        setups = []
        node_poses = []
        for s, m in enumerate(seg_modes):
            start_pose = _node_pose(robot, nodes[s], m, stop_pose.get(s))
            end_pose = _node_pose(robot, nodes[s + 1], m, stop_pose.get(s + 1))
            node_poses.append((start_pose, end_pose))
            setups.append(segment_setup(robot, m, start_pose, sigma, req.margins.det_a[m] * inflate,
                                        req.margins.det_b[m] * inflate))
        # node_poses for the guess: pose of node s in the mode of the segment starting there.
        guess_nodes = [(None, node_poses[0][0])] + [
            (node_poses[s][1], node_poses[s + 1][0] if s + 1 < len(seg_modes) else None)
            for s in range(len(seg_modes))]
        stops = [stop_pose[k] for k in stop_idx]
        switch_guess = [n.full[[FULL_COORDS.index(c) for c in n.free]] for n in nodes if n.kind == "switch"]
        try:
            res = solve(problem, robot, stops, switch_guess, setups, req.limits.scaled(lf), sigma,
                        OBJECTIVE_WEIGHT[req.objective], guess_nodes, pose_bounds=req.pose_bounds,
                        bound_inset=options.bound_inset * (1 + attempt), backend=options.backend,
                        warm_start=options.warm_start and attempt == 0)
        except SolverError as exc:
            last = SolverError(f"route {' -> '.join(str(int(m)) for m in seg_modes)}: {exc}")
            if not refine_infeasible and "Infeasible_Problem_Detected" in str(exc):
                break  # try the other turn directions and routes before more knots
            knots *= 2
            continue
        checks = []
        for s, seg in enumerate(res.segments):
            setup = setups[s]
            # Stops are where the request says; switch poses are where the optimiser put them.
            x_start = node_poses[s][0] if nodes[s].kind == "stop" else seg.X[0]
            x_goal = node_poses[s][1] if nodes[s + 1].kind == "stop" else seg.X[-1]
            checks.append(check_segment(
                robot, seg.mode, seg.t, seg.X, seg.rho, seg.v, seg.a, seg.j, sigma, setup.sign_a,
                setup.sign_f, req.margins.det_a[seg.mode], req.margins.det_b[seg.mode], req.limits,
                x_start, x_goal, options.samples_per_interval, req.pose_bounds))
            if nodes[s + 1].kind == "switch":
                checks[-1].failures.extend(_check_switch(robot, nodes[s + 1], seg, res.segments[s + 1]))
        failed = [(s, c) for s, c in enumerate(checks) if not c.ok]
        if not failed:
            segments = list(res.segments)
            shortcuts = []
            # The shortcut is the fastest motion there is: it serves the 'time' objective only.
            take = options.shortcut and req.objective == "time"
            for s, seg in enumerate(segments if take else []):
                x_goal = node_poses[s][1] if nodes[s + 1].kind == "stop" else seg.X[-1]
                found = try_shortcut(robot, seg, setups[s], sigma, req.margins.det_a[seg.mode],
                                     req.margins.det_b[seg.mode], req.limits, x_goal,
                                     seg.N * options.samples_per_interval, req.pose_bounds)
                if found is not None:
                    segments[s], checks[s] = found
                    shortcuts.append(s)
            final_nodes = _final_nodes(robot, nodes, segments)
            return Plan(robot, req, segments, final_nodes,
                        PlanStatus.SOLVED if attempt == 0 else PlanStatus.REFINED,
                        {"ipopt": res.stats, "attempts": attempt + 1, "knots": knots,
                         "route": [int(m) for m in seg_modes], "options": options,
                         "limit_factor": lf, "margin_inflation": inflate, "shortcuts": shortcuts},
                        checks)
        s, c = failed[0]
        last = VerificationError(f"segment {s} (mode {int(res.segments[s].mode)}): dense check failed: "
                                 + "; ".join(c.failures))
        knots *= 2
    assert last is not None
    raise last


def _check_switch(robot: Robot, node: Node, before: SegmentResult, after: SegmentResult) -> list[str]:
    """A switch happens on the manifold, with the same platform pose and rho on both sides."""
    fa, fb = robot.to_full(before.mode, before.X[-1]), robot.to_full(after.mode, after.X[0])
    out = []
    idx = [FULL_COORDS.index(c) for c in node.zero]
    off = float(max(np.abs(fa[idx]).max(), np.abs(fb[idx]).max()))
    if off > 1e-8 or not manifold(*node.modes).contains(fa, 1e-8):
        out.append(f"switch {int(before.mode)}->{int(after.mode)} is off its manifold by {off:.3g}")
    if np.abs(fa - fb).max() > 1e-8 or np.abs(before.rho[-1] - after.rho[0]).max() > 1e-8:
        out.append(f"switch {int(before.mode)}->{int(after.mode)}: pose or rho differs across the switch")
    return out


def _node_pose(robot: Robot, node: Node, mode: Mode, stop_pose: np.ndarray | None) -> np.ndarray:
    if node.kind == "stop" and stop_pose is not None:
        return stop_pose
    return robot.from_full(mode, node.full)


def _final_nodes(robot: Robot, nodes: list[Node], segments: list[SegmentResult]) -> list[Node]:
    out = [Node(nodes[0].kind, robot.to_full(segments[0].mode, segments[0].X[0]), nodes[0].modes)]
    for s, seg in enumerate(segments):
        n = nodes[s + 1]
        out.append(Node(n.kind, robot.to_full(seg.mode, seg.X[-1]), n.modes, n.zero))
    return out
