"""`plan`: the one pipeline from a `PlanRequest` to a verified motion.

    stops checked -> routes -> per route and turn direction:
        switch heights minimising the legs' jerk-limited bounds
        -> time-optimal shortcut per segment (Ruckig rest-to-rest), verified   ('time' objective)
        -> the NLP for the chain where a shortcut fails, verified
        -> Ruckig follows the optimised segments (or takes their shortcut), verified
        -> the whole motion verified and certified
        -> on failure: refine (more knots; wider margins or tighter limits, by the failed check)

Every decision reads typed fields (the verifier's `Violation.check`, the solver's status),
never message text. The result, `Plan`, holds the final verified motion: `trajectory(dt)`
only samples it.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from enum import Enum, StrEnum
from functools import lru_cache
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from kinematics import FULL_COORDS, HOME_COORDS, Mode, Robot, UnreachableError, manifold, wrap

from planner.profile import ruckig_stage
from planner.model.segment import SegmentResult
from .errors import (GridError, NoRouteError, PlanningError, ProfileError, SingularPoseError, SolverError, SolverOutcome,
                     StartStateError, UnreachablePoseError, VerificationError)
from planner.model.motion import Motion, Node, NodeKind, aligned_starts, node_rests
from planner.model.problem import (MAX_DT, MIN_DT, ActuatorStart, Objective, PlanRequest, Policy, Waypoint, check_flag,
                                   check_instance, check_int, check_number, start_state)
from planner.search.route import Route, factor_signs, find_routes, ik_point, label
from planner.search.timing import lower_bound
from planner.model.trajectory import MAX_ROWS, Trajectory
from planner.model.properties import LIMIT_CHECKS, MARGIN_CHECKS, Check
from planner.checks.verification import (CheckedSegment, Context, SegmentFindings, Verification, Violation,
                                         branch_poses, pose_bound_excess, verify_motion, verify_segment)

# CasADi's NLP (planner.optimiser: its problem builder and solver) is loaded when a plan first
# needs it: a plan that Ruckig's shortcut solves (most, and `mmpr-plan`'s cold start) does not.
if TYPE_CHECKING:
    from planner.optimiser.nlp import ChainProblem, Signature, WarmStart
    from planner.optimiser.solve import Backend

SAME_KNOTS = frozenset({Check.DET_A_MARGIN, Check.DET_B_MARGIN, Check.ASPECT, Check.VELOCITY, Check.ACCELERATION,
                        Check.JERK})
"""Failures whose first refinement keeps the knots (wider margins or tighter limits suffice;
leaving the workspace between knots, "working_mode", needs more knots)."""

OBJECTIVE_WEIGHT = {Objective.TIME: 1e-3, Objective.SMOOTH: 1.0}
"""Weight of the jerk term sum_k h_k |j_k / j_max|^2 / 3 (<= total time) against total time."""

DEFAULT_DT = 1e-3
"""Output (control) period, s: segments start on its grid."""
MAX_KNOTS = 10_000
"""Most knots per segment `PlannerOptions.knots` and `SegmentProblem` accept (40 is the default;
the NLP's size grows with them, and each refinement may double them)."""
MAX_REFINEMENTS = 10
"""Most refinements `PlannerOptions.refinements` accepts (each may double the knots)."""
UNCERTAINTY_INFLATION = 2.0
"""Factor on the margin inflation after a plan that is verified but not certified under the
request's `Uncertainty` (a wider margin is what keeps the box of robots clear of det A = 0)."""
MAX_UNCERTAINTY_INFLATION = 64.0
"""Largest margin inflation tried for an uncertainty (x the margins: beyond it a stop's own
det A caps the margin in the modes' usual workspaces)."""


@dataclass(frozen=True)
class PlannerOptions:
    """Knots per segment; refinements after a failed verification (by the failed check: inflate
    the margins or tighten the limits, at the same knots first when every failed check is in
    SAME_KNOTS, then with the knots doubled). The optimiser plans
    within `limit_factor` x the limits and `margin_inflation` x the margins (inner knots only:
    a stop accepted at its margin keeps it), its inner knots `bound_inset` x the range inside
    pose bounds. `warm_start`: start each route's first NLP from a solution of the same route
    signature, the caller's (`plan`'s `warm_starts`, e.g. the previous plan's in a replanning
    loop) or one this call found before; never from what the process planned before. `shortcut`: 'time' objective, try Ruckig's time-optimal rest-to-rest
    motion first. `certify`: prove the margins between samples (planner.checks.certify).
    `output_dt`: the grid on which every segment starts (s).

    Every NLP solve is bounded (with the default `backend`; a given one keeps its own limits):
    `max_iterations` caps each solver run's iterations (IPOPT's max_iter; fatrop keeps its own
    cap of 75 when that is lower, then hands over to IPOPT); `solve_time_budget` (s; None: no
    limit) bounds each solve's wall time (IPOPT's max_wall_time; fatrop, which has no time limit,
    is checked when it returns). An iteration cap reached is a failed attempt like any other
    (the next refinement or route is tried); a used-up time budget ends the plan at once with a
    `SolverError` (outcome LIMIT, `time_budget` set) whose message names the budget.
    `plan_time_budget` (s; None: none) bounds the solves of one `plan` call together: no NLP
    solve starts once that much time has passed since the call began, so a plan's solving
    ends within about plan_time_budget + solve_time_budget. The defaults are far above what
    any shipped scenario needs (seconds), so they change no plan.
    `start_state_budget` (s; None: none) bounds the NLP attempts from a moving start whose
    fastest stop (Ruckig's brake) fails the verifier: before the first NLP solve the planner
    tries to prove that the state cannot be stopped (`planner.profile.moving_start.
    start_verdict`; a proof ends the plan at once with a `StartStateError`, no NLP solved);
    without a proof, the solves get this much time together, counted from the first (each
    solve's own budget cut to what is left, rounded up to whole seconds: the plan may overrun
    it by about a second and a fatrop run), then the plan ends with a `StartStateError`
    that names the closest stop tried and why it fails, and says that it is not a proof.

    The rules (each a ValueError naming the argument): `knots` an integer in [2, MAX_KNOTS];
    `refinements` an integer in [0, MAX_REFINEMENTS]; `limit_factor` and `limit_refinement`
    in (0, 1]; `margin_inflation` finite and >= 1; `max_routes` an integer >= 1;
    `bound_inset` in [0, 0.5); `backend` None or a callable (`Backend`); `warm_start`,
    `shortcut`, `certify` True or False; `output_dt` in [MIN_DT, MAX_DT] s (the scenario
    layer's output.dt rule); `max_iterations` an integer >= 1; `solve_time_budget`,
    `plan_time_budget` and `start_state_budget` None or finite and > 0. Bools and strings are
    not numbers."""

    knots: int = 40
    refinements: int = 2
    limit_factor: float = 0.995  # the NLP bounds v at the knots only: room for the cubic between
    limit_refinement: float = 0.97  # factor on limit_factor after a limit failure
    margin_inflation: float = 1.1
    max_routes: int = 4
    bound_inset: float = 2e-3
    backend: Backend | None = None
    warm_start: bool = False
    shortcut: bool = True
    certify: bool = True
    output_dt: float = DEFAULT_DT
    max_iterations: int = 300
    solve_time_budget: float | None = 45.0
    plan_time_budget: float | None = 60.0
    start_state_budget: float | None = 2.0

    def __post_init__(self) -> None:
        put = lambda name, value: object.__setattr__(self, name, value)  # noqa: E731 (frozen)
        put("knots", check_int("knots", self.knots, ge=2, le=MAX_KNOTS))
        put("refinements", check_int("refinements", self.refinements, ge=0, le=MAX_REFINEMENTS))
        put("limit_factor", check_number("limit_factor", self.limit_factor, gt=0, le=1))
        put("limit_refinement", check_number("limit_refinement", self.limit_refinement, gt=0, le=1))
        put("margin_inflation", check_number("margin_inflation", self.margin_inflation, ge=1))
        put("max_routes", check_int("max_routes", self.max_routes, ge=1))
        put("bound_inset", check_number("bound_inset", self.bound_inset, ge=0, lt=0.5))
        if self.backend is not None and not callable(self.backend):
            raise ValueError(f"backend: must be None or a callable (a Backend), got {self.backend!r:.60}")
        for name in ("warm_start", "shortcut", "certify"):
            put(name, check_flag(name, getattr(self, name)))
        put("output_dt", check_number("output_dt", self.output_dt, ge=MIN_DT, le=MAX_DT))
        put("max_iterations", check_int("max_iterations", self.max_iterations, ge=1))
        for name in ("solve_time_budget", "plan_time_budget", "start_state_budget"):
            if getattr(self, name) is not None:
                put(name, check_number(name, getattr(self, name), gt=0))


class PlanStatus(Enum):
    SHORTCUT = "shortcut"  # every segment time-optimal, no NLP solved
    SOLVED = "solved"  # first NLP attempt verified
    REFINED = "refined"  # verified after refinement


class StopKind(StrEnum):
    """Which motion a stop (`planner.online.stop`) is: Ruckig's brake, the fastest verified
    motion to rest at a pose further along, or the old motion to the end of its segment."""

    BRAKE = "brake"
    TO_REST = "to_rest"
    TAIL = "tail"


@dataclass
class PlanStats:
    """How the plan was found: route (modes), routes and turn directions tried, NLP attempts,
    knots, the optimiser's limit factor and margin inflation, segments that took the
    time-optimal shortcut, the NLP solver's statistics, wall times (s), failures of earlier
    attempts; `stop`: for a stop, which motion it is (None for a plan)."""

    route: list[int]
    routes_tried: int = 1
    attempts: int = 0
    knots: int = 0
    limit_factor: float = 1.0
    margin_inflation: float = 1.0
    uncertainty_inflation: float = 1.0
    """The part of margin_inflation that the request's uncertainty asked for: the nominal plan
    was not certified under it, so the NLP planned with margins this many times wider."""
    shortcuts: list[int] = field(default_factory=list)
    solver: dict = field(default_factory=dict)
    jerk_caps: list[tuple[int, ...]] = field(default_factory=list)
    t_plan: float = 0.0
    t_nlp: float = 0.0
    t_verify: float = 0.0
    failures: list[str] = field(default_factory=list)
    stop: StopKind | None = None


@dataclass
class Plan:
    """A verified motion: `motion` (segments, nodes, start times on the `dt` grid) is the final
    actuator profile, `verification` its verifier's result (certified when asked for),
    `optimised` the optimiser's segment where one was solved (None: time-optimal shortcut).
    The `dt` of `timeline`, `output`, `trajectory` and `report`: None (the plan's) or a number
    in [MIN_DT, MAX_DT] s (the scenario layer's output.dt rule), else a ValueError naming dt."""

    robot: Robot
    request: PlanRequest
    motion: Motion
    verification: Verification
    status: PlanStatus
    stats: PlanStats
    optimised: list[SegmentResult | None]
    dt: float = DEFAULT_DT
    warm_starts: Mapping[Signature, WarmStart] = field(default_factory=dict, repr=False, compare=False)
    """The NLP solutions known when the plan was made, by route signature: `plan`'s
    `warm_starts` and those its solves found (read-only). Pass them to the next `plan` call to
    warm-start it (`PlannerOptions.warm_start`), as `planner.online.replan` does."""

    def __getstate__(self) -> dict:
        # a mappingproxy cannot be pickled (a plan sent to another process, a worker's result)
        state = dict(self.__dict__)
        state["warm_starts"] = dict(self.warm_starts)
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self.warm_starts = MappingProxyType(dict(state["warm_starts"]))

    @property
    def segments(self) -> tuple[SegmentResult, ...]:
        return self.motion.segments

    @property
    def nodes(self) -> tuple[Node, ...]:
        return self.motion.nodes

    @property
    def modes(self) -> list[Mode]:
        return self.motion.modes

    @property
    def switch_poses(self) -> list[np.ndarray]:
        """Full poses (4,) of the mode switches, in order."""
        return [n.full for n in self.motion.nodes if n.kind is NodeKind.SWITCH]

    @property
    def duration(self) -> float:
        """Total time, s, dwells included (segments start on the `dt` grid)."""
        return self.motion.duration

    def timeline(self, dt: float | None = None) -> Motion:
        """The motion with every segment starting on the grid of dt (default: the plan's)."""
        dt = self.dt if dt is None else check_number("dt", dt, ge=MIN_DT, le=MAX_DT)
        return self.motion.retimed(self.request.transitions.dwell, dt)

    def output(self, dt: float | None = None) -> Motion:
        """The motion on the output grid of dt (default: the plan's output period): the one
        that is written, verified and certified on its own pieces (`planner.profile.grid`). A
        plan through pass-through waypoints that has no motion on another grid is planned
        again for it (its options with output_dt = dt): the rows then pass the waypoints as that
        plan does, and may take longer."""
        dt = self.dt if dt is None else check_number("dt", dt, ge=MIN_DT, le=MAX_DT)
        rows = self.duration / dt + 1
        if not rows <= MAX_ROWS:  # before any work: the grid would take minutes and gigabytes
            raise ValueError(f"dt: {dt:g} s gives {rows:.3g} rows over the plan's {self.duration:.6g} s, more "
                             f"than MAX_ROWS = {MAX_ROWS:,} (planner.model.trajectory); use dt >= "
                             f"{self.duration / (MAX_ROWS - 1):.3g} s")
        cache = self.__dict__.setdefault("_outputs", {})
        if dt not in cache:
            from planner.profile.grid import motion_on_grid  # noqa: PLC0415 (scipy's LP, only when writing)

            try:
                cache[dt] = motion_on_grid(self.motion, self.robot, working_mode=self.request.working_mode,
                                           limits=self.request.limits, dwell=self.request.transitions.dwell, dt=dt)
            except GridError:
                # A motion through pass-through waypoints made for its own grid (the optimiser's
                # states at the passes, at the limits) may have none on another: the request is
                # planned again for that grid, which keeps only motions it can write there.
                options = self.__dict__.get("_pass_through_options")
                if options is None or dt == self.dt:
                    raise
                cache[dt] = plan(self.robot, self.request, replace(options, output_dt=dt)).output(dt)
        return cache[dt]

    def trajectory(self, dt: float | None = None) -> Trajectory:
        """The rows a controller plays, every dt s (default: the plan's output period): the
        motion on the output grid (`output`), with t, segment, mode, lock_change, rho, v, a,
        j (the jerk of the interval from the row on), pose, det_a, det_b (`Motion.rows`)."""
        return self.output(dt).rows(self.robot)

    def tracking_tolerance(self, dt: float | None = None):
        """The largest tracking error for which the motion written at dt (default: the plan's
        output period) is still certified, on the request's box of lengths
        (`planner.checks.tolerance.largest_tracking`: a `TrackingTolerance`, cached per dt); None
        when the request has no uncertainty or the plan is not certified."""
        if self.request.uncertainty is None or not self.verification.certified:
            return None
        dt = self.dt if dt is None else check_number("dt", dt, ge=MIN_DT, le=MAX_DT)
        cache = self.__dict__.setdefault("_tolerances", {})
        if dt not in cache:
            from planner.checks.tolerance import largest_tracking  # noqa: PLC0415

            cache[dt] = largest_tracking(self.robot, self.request, self.output(dt))
        return cache[dt]

    def report(self, dt: float | None = None) -> dict:
        """The plan as data (JSON-ready): segments and switches with their times on the dt
        grid, duration, route, margins, verification and solver statistics."""
        from .report import plan_report  # noqa: PLC0415

        return plan_report(self, self.dt if dt is None else check_number("dt", dt, ge=MIN_DT, le=MAX_DT))


def solve(*args, **kwargs):
    """`planner.optimiser.solve.solve`, loaded on the first call (a name of this module, so that
    tests can count or slow the NLP solves of a plan)."""
    from planner.optimiser.solve import solve as solve_nlp  # noqa: PLC0415

    return solve_nlp(*args, **kwargs)


@lru_cache(maxsize=128)
def _built(robot: Robot, sig: Signature) -> ChainProblem:
    from planner.optimiser.nlp import build  # noqa: PLC0415

    return build(robot, sig)


_BUILD_GUARD = threading.Lock()
_BUILD_LOCKS: dict[tuple[Robot, Signature], threading.Lock] = {}


def _problem(robot: Robot, sig: Signature) -> ChainProblem:
    """The built problem of a signature (an LRU cache: `_problem.cache_clear()`, `cache_info()`),
    shared by every plan and thread: immutable (it keeps no solution; warm starts are the
    caller's, `Plan.warm_starts`). Built under a lock per signature, so that threads asking
    for one at once build it once."""
    with _BUILD_GUARD:
        lock = _BUILD_LOCKS.setdefault((robot, sig), threading.Lock())
    with lock:
        return _built(robot, sig)


_problem.cache_clear = _built.cache_clear  # type: ignore[attr-defined]
_problem.cache_info = _built.cache_info  # type: ignore[attr-defined]


def least_duration(robot: Robot, request: PlanRequest) -> float:
    """A lower bound (s) on the duration of any motion that `plan(robot, request)` returns,
    found without planning: per leg between consecutive stops the jerk-limited rest-to-rest
    time of the actuators (a path through switch poses is no faster: that time is subadditive
    in the distance), plus the dwell of each change of mode; 0 for a leg from a moving start
    or to a stop out of reach (plan() says why). A pass-through waypoint (`Waypoint.stop` False)
    is no stop: a leg runs from stop to stop (any motion from rest to rest takes that long)."""
    stops = tuple(wp for wp in request.stops if wp.stop)
    rho = [np.asarray(wp.rho, float) if isinstance(wp, ActuatorStart)
           else robot.ik(wp.mode, wp.pose, request.working_mode) for wp in stops]
    total = 0.0
    for k in range(len(stops) - 1):
        if k == 0 and start_state(request) is not None:
            continue
        if np.isfinite(rho[k]).all() and np.isfinite(rho[k + 1]).all():
            total += lower_bound(rho[k], rho[k + 1], request.limits)
        if stops[k].mode != stops[k + 1].mode:
            total += request.transitions.dwell
    return total


# -- stops ------------------------------------------------------------------------------------------
def check_stop(robot: Robot, req: PlanRequest, which: str, wp: Waypoint) -> np.ndarray:
    """rho (3,) of a stop; raises UnreachablePoseError or SingularPoseError (with both values)."""
    rho = ik_point(robot, wp.mode, wp.pose, req.working_mode)  # the IK the plan asks for again (cached)
    if not np.isfinite(rho).all():
        try:  # the strict IK says which leg cannot reach, and how far
            robot.ik(wp.mode, wp.pose, req.working_mode, strict=True)
        except UnreachableError as exc:
            raise UnreachablePoseError(f"{which}: {exc}", leg=exc.leg, discriminant=exc.discriminant) from exc
    da, db = robot.margins(wp.mode, wp.pose, rho)
    ea, eb = req.margins.det_a[wp.mode], req.margins.det_b[wp.mode]
    if da < ea:
        raise SingularPoseError(
            f"{which}: |det A| = {float(da):.4g} is below the mode-{int(wp.mode)} margin {ea:.4g} "
            f"(too close to a parallel singularity)", value=float(da), margin=ea, check=Check.DET_A_MARGIN)
    if db < eb:
        raise SingularPoseError(
            f"{which}: |det B| = {float(db):.4g} is below the mode-{int(wp.mode)} margin {eb:.4g} "
            f"(too close to a serial singularity)", value=float(db), margin=eb, check=Check.DET_B_MARGIN)
    for c, col, excess, tol in (pose_bound_excess(Context.of(robot, req), wp.mode, wp.pose[None])
                                if req.pose_bounds else ()):
        if not excess[0] <= tol:
            raise UnreachablePoseError(f"{which}: {c} = {col[0]:.6g} is outside the pose bounds "
                                       f"{list(req.pose_bounds[c])}", check=Check.POSE_BOUND)
    if req.limits.stroke is not None:
        lo, hi = req.limits.stroke_bounds()
        if np.any(rho < lo) or np.any(rho > hi):
            raise UnreachablePoseError(f"{which}: rho = {np.round(rho, 6).tolist()} is outside the "
                                       f"stroke {lo.tolist()} .. {hi.tolist()}", check=Check.STROKE)
    return rho


def certify_stop(robot: Robot, req: PlanRequest, which: str, wp: Waypoint, *, segment: int | None = None,
                 where: str = "") -> None:
    """Under the request's uncertainty: the certificate of the stop itself, at rest (for every
    robot in the box of lengths and every rho within the tracking band of the stop's). A motion
    through the stop is certified only if this is (its boxes there hold this one), so a stop
    that fails it ends the plan at once, on every route: a VerificationError (check
    `certificate`) naming the uncertainty, the stop and its segment: `segment` (the start's is
    0) or, before the route is known, `where` (e.g. "the last segment")."""
    from planner.checks.certify import certify_segment  # noqa: PLC0415

    sigma = np.asarray(req.working_mode, float)
    rho = robot.ik(wp.mode, wp.pose, req.working_mode)
    x = np.asarray(wp.pose, float)
    sign_f = np.sign(robot.det_a_factors(wp.mode, x, rho))
    still = np.zeros((2, 3))
    cert = certify_segment(robot, wp.mode, sigma, sign_f=sign_f, t=[0.0, 1.0], rho=np.vstack([rho, rho]), v=still,
                           a=still, j_lo=still[:1], j_hi=still[:1], x_knots=np.vstack([x, x]),
                           eps_a=req.margins.det_a[wp.mode], eps_b=req.margins.det_b[wp.mode],
                           uncertainty=req.uncertainty)
    if not cert.certified:
        u = req.uncertainty
        at = f"segment {segment}, {which}" if segment is not None else f"{which} ({where})" if where else which
        raise VerificationError(
            f"{at}: not certified under the uncertainty (geometry +-{max(u.geometry):g}, tracking "
            f"+-{u.tracking:g}) even at rest there, so no motion through it can be (on any route): {cert.reason}",
            segment=segment, check=Check.CERTIFICATE)


def stop_names(req: PlanRequest) -> list[str]:
    return ["start"] + [f"waypoints[{i}]" for i in range(len(req.stops) - 2)] + ["goal"]


# -- the pipeline -------------------------------------------------------------------------------------
class _StartGate:
    """A moving start's verdict (`moving_start.start_verdict`), made once per `plan` call just
    before its first NLP solve (a state with a verified stop from it needs none), and the NLP
    time of `PlannerOptions.start_state_budget` when its fastest stop fails; counts the solves."""

    def __init__(self, robot: Robot, req: PlanRequest, budget: float | None):
        self.robot, self.req, self.budget = robot, req, budget
        self.moving = start_state(req) is not None and req.start.moving
        self.stoppable = not self.moving  # a verified motion to rest from the state is known
        self.verdict = None
        self.t_first: float | None = None
        self.cut = False  # the last solve's time budget is what was left of start_state_budget
        self.solves = 0

    def judge(self):
        """The verdict (made on the first call)."""
        if self.verdict is None:
            from planner.profile.moving_start import start_verdict  # noqa: PLC0415
            self.verdict = start_verdict(self.robot, self.req)
        return self.verdict

    def before_solve(self, solve_budget: float | None) -> float | None:
        """Called before every NLP solve: the solve's time budget (s or None); raises
        StartStateError if the state is proved unstoppable or its NLP budget is used up."""
        self.cut = False
        if not self.stoppable:
            verdict = self.judge()
            if verdict.proof is not None:
                raise self.error()
            if verdict.stoppable:
                self.stoppable = True
            elif self.budget is not None:
                now = time.perf_counter()
                self.t_first = self.t_first or now
                left = self.budget - (now - self.t_first)
                if left <= 0:
                    raise self.error()
                # rounded up to whole seconds (to the budget below 1 s): IPOPT is built per
                # max_wall_time, and a new value each call would build it again each time
                step = min(1.0, self.budget)
                left = step * math.ceil(left / step)
                if solve_budget is None or left < solve_budget:
                    solve_budget, self.cut = left, True
        self.solves += 1
        return solve_budget

    def error(self, last: PlanningError | None = None) -> StartStateError:
        """The StartStateError of the verdict: the proof, or the budget used up, or (`last`:
        the planner's first failure) every route failed; each naming the closest stop."""
        verdict, req = self.judge(), self.req
        closest = verdict.closest
        head = (f"the start's state (velocity {np.round(req.start.velocity, 6).tolist()}, acceleration "
                f"{np.round(req.start.acceleration, 6).tolist()})")
        near = f"the closest stop tried: {closest}" if closest is not None else "no stop could be tried"
        if verdict.proof is not None:
            msg = (f"{head} cannot be brought to rest inside the margins and limits (proved before any NLP "
                   f"solve): {verdict.proof}; {near}")
        elif last is None:
            msg = (f"{head}: no motion bringing it to rest inside the margins and limits was found within "
                   f"PlannerOptions.start_state_budget = {self.budget:g} s of NLP solving ({self.solves} solves; "
                   f"not a proof that none exists): its fastest stop fails; {near}")
        else:
            msg = (f"{head} cannot be brought to rest inside the margins and limits: its fastest stop fails, "
                   f"and no planned motion from it passed ({last}); {near}")
        return StartStateError(msg, check=None if closest is None else closest.check,
                               proved=verdict.proof is not None, closest=None if closest is None else closest.name,
                               nlp_solves=self.solves)


def plan(robot: Robot, request: PlanRequest, options: PlannerOptions = PlannerOptions(), *,
         warm_starts: Mapping[Signature, WarmStart] | None = None) -> Plan:
    """Plan and verify a motion; raises a `PlanningError` subclass saying why when none is found.
    `warm_starts`: NLP solutions to start from (`Plan.warm_starts` of an earlier plan) where
    `options.warm_start` is set. With task-space paths (`Waypoint.path`) each path is scanned
    first (a `PathError` names the path parameter, the pose and the margin where it fails),
    then its leg is the motion along it (`planner.compose.task_paths`). With pass-through waypoints (`Waypoint.stop` False) the
    request with every waypoint at rest is planned first, then its runs through them merged
    where that is faster and verified (`planner.compose.pass_through`): never slower than that plan.
    The result depends on the arguments only (and, where one of the options' wall-time
    budgets ends a search, on how fast the machine is): no state is kept between calls, and
    calls from several threads at once are safe. `robot` a `Robot`,
    `request` a `PlanRequest`, `options` a `PlannerOptions` (None: the defaults), `warm_starts`
    None or a mapping; else a ValueError naming the argument."""
    t0 = time.perf_counter()
    check_instance("robot", robot, Robot, "a Robot")
    check_instance("request", request, PlanRequest, "a PlanRequest")
    check_instance("request.goal", request.goal, Waypoint, "a Waypoint")
    options = PlannerOptions() if options is None else check_instance(
        "options", options, PlannerOptions, "a PlannerOptions or None")
    if request.uncertainty is not None:
        try:
            request.uncertainty.check(robot.geometry)
        except ValueError as exc:
            raise ValueError(f"uncertainty.{exc}") from None
    if warm_starts is not None and not isinstance(warm_starts, Mapping):
        raise ValueError(f"warm_starts: must be None or a mapping (Plan.warm_starts), got {warm_starts!r:.60}")
    if request.has_paths:
        # Task-space paths (planner.compose.task_paths): the stops, then every path scanned (a PathError
        # names where it fails), then the runs of legs without a path planned here and each
        # path's leg timed along it.
        from planner.compose.task_paths import plan_paths, scan_paths  # noqa: PLC0415
        req = replace(request, margins=request.margins.resolve(robot))
        for name, wp in zip(stop_names(req), req.stops):
            check_stop(robot, req, name, wp)
        scan_paths(robot, req)
        return _joined(robot, req, options, plan_paths(robot, req, options, planner=plan, warm_starts=warm_starts))
    if request.passes_through:
        # The motion with every waypoint at rest first: the fallback, never slower (planner.compose.pass_through).
        from planner.compose.pass_through import Optimiser, pass_through  # noqa: PLC0415
        base = plan(robot, request.at_rest(), options, warm_starts=warm_starts)
        optimiser = Optimiser(_problem, OBJECTIVE_WEIGHT, knots=options.knots, limit_factor=options.limit_factor,
                              margin_inflation=options.margin_inflation, bound_inset=options.bound_inset,
                              backend=options.backend, max_iterations=options.max_iterations,
                              time_budget=options.solve_time_budget)
        merged = pass_through(robot, replace(request, margins=request.margins.resolve(robot)), base,
                              certify=options.certify, dt=options.output_dt, optimiser=optimiser)
        merged._pass_through_options = options  # `Plan.output` on another grid plans again with them
        return merged
    deadline = None if options.plan_time_budget is None else t0 + options.plan_time_budget
    warm: dict[Signature, WarmStart] = dict(warm_starts or {})  # this call's own
    margins = request.margins.resolve(robot)
    # (the request itself when its margins are already this robot's: a frozen request that
    # a replace would only validate again, ~40 us)
    req = request if margins is request.margins else replace(request, margins=margins)
    sigma = np.asarray(req.working_mode, float)
    names = stop_names(req)
    for name, wp in zip(names, req.stops):
        check_stop(robot, req, name, wp)
    if req.uncertainty is not None and options.certify:
        last = len(req.stops) - 1
        for k, (name, wp) in enumerate(zip(names, req.stops)):
            certify_stop(robot, req, name, wp, segment=0 if k == 0 else None,
                         where="the last segment" if k == last else "the segments either side of it")
    if start_state(req) is not None:
        from planner.profile.moving_start import brake_leaves_stroke, state_problem  # noqa: PLC0415
        why = state_problem(req)
        if why:
            raise StartStateError(f"the start's state cannot begin a motion within the limits: {why}")
        why = brake_leaves_stroke(robot, req)
        if why:
            raise StartStateError(f"the start's state cannot be brought to rest inside the margins and "
                                  f"limits: {why}", check=Check.STROKE)
    gate = _StartGate(robot, req, options.start_state_budget)
    legs: list[list[Route]] = []
    for i, (a, b) in enumerate(zip(req.stops[:-1], req.stops[1:])):
        routes = find_routes(robot, (a.mode, a.pose), goal=(b.mode, b.pose), sigma=sigma, margins=req.margins,
                             policy=req.transitions.policy, limit=options.max_routes, limits=req.limits,
                             dwell=req.transitions.dwell)
        if not routes:
            raise NoRouteError(_no_route_message(robot, req, names[i], a, names[i + 1], b))
        legs.append(routes)
    first_error: PlanningError | None = None
    failures: list[str] = []
    tried = 0
    # First pass: a local infeasibility (IPOPT) moves on to the next turn direction or route
    # at once; only if every one fails are those refined (more knots) in a second pass.
    infeasible: list = []
    candidates = [(c, f) for c in _route_choices(legs, options.max_routes) for f in _alpha_flips(robot, req, c)]
    uncertified: Plan | None = None  # under an uncertainty: the first plan verified but not certified
    for refine_infeasible, todo in ((False, candidates), (True, infeasible)):
        for choice, flips in list(todo):
            tried += 1
            try:
                result = _plan_route(robot, req, choice=choice, flips=flips, options=options,
                                     refine_infeasible=refine_infeasible, warm=warm, deadline=deadline, gate=gate)
            except (SolverError, VerificationError, ProfileError) as exc:
                if isinstance(exc, SolverError) and exc.time_budget is not None:
                    raise  # a used-up budget ends the plan: no other route nor refinement
                first_error = first_error or exc
                failures.append(f"route {'-'.join(str(int(m)) for r in choice for m in r.modes)}: {exc}")
                if not refine_infeasible and isinstance(exc, SolverError) and exc.infeasible:
                    infeasible.append((choice, flips))
                continue
            if req.uncertainty is not None and options.certify and not result.verification.certified:
                # Not certified under the uncertainty on this route even with wider margins:
                # another route or turn direction may keep further from the singularities.
                failures.append(f"route {'-'.join(str(m) for m in result.stats.route)}: verified, not certified "
                                f"under the uncertainty: {next(iter(result.verification.violations), 'no certificate')}")
                uncertified = uncertified or result
                continue
            result.stats.routes_tried = tried
            result.stats.failures = failures + result.stats.failures
            result.stats.t_plan = time.perf_counter() - t0
            result.warm_starts = MappingProxyType(dict(warm))
            return result
    if uncertified is not None:
        uncertified.stats.routes_tried = tried
        uncertified.stats.failures = failures + uncertified.stats.failures
        uncertified.stats.t_plan = time.perf_counter() - t0
        uncertified.warm_starts = MappingProxyType(dict(warm))
        return uncertified
    assert first_error is not None
    if gate.moving and not gate.stoppable and not gate.judge().stoppable:
        raise gate.error(first_error)
    if tried > 1:
        raise first_error.reworded(f"{first_error} ({tried} routes and turn directions tried)")
    raise first_error


def _joined(robot: Robot, req: PlanRequest, options: PlannerOptions, joined) -> Plan:
    """The `Plan` of a request with task-space paths (`planner.compose.task_paths.JoinedPaths`): the
    statistics of its runs without a path added up, the status the least good of theirs."""
    plans = joined.plans
    segments = joined.motion.segments
    stats = PlanStats(route=[int(s.mode) for s in segments],
                      routes_tried=sum(p.stats.routes_tried for p in plans),
                      attempts=sum(p.stats.attempts for p in plans),
                      knots=max((p.stats.knots for p in plans), default=0),
                      shortcuts=[s for s, seg in enumerate(segments) if seg.time_optimal],
                      solver=next((p.stats.solver for p in reversed(plans) if p.stats.solver), {}),
                      t_plan=joined.t_plan, t_nlp=sum(p.stats.t_nlp for p in plans),
                      t_verify=sum(p.stats.t_verify for p in plans),
                      failures=[f for p in plans for f in p.stats.failures])
    status = (PlanStatus.REFINED if any(p.status is PlanStatus.REFINED for p in plans) else
              PlanStatus.SOLVED if any(p.status is PlanStatus.SOLVED for p in plans) else PlanStatus.SHORTCUT)
    result = Plan(robot, req, joined.motion, joined.verification, status, stats, joined.optimised,
                  options.output_dt, MappingProxyType(dict(joined.warm)))
    result.path_laws = joined.laws  # the time laws by stop index (the benchmark reads them)
    result._findings = joined.findings
    return result


def _no_route_message(robot, req, na, a, nb, b) -> str:
    la, lb = label(robot, a.mode, a.pose, req.working_mode), label(robot, b.mode, b.pose, req.working_mode)
    policy = req.transitions.policy
    if a.mode == b.mode and la != lb:
        return (f"{nb} is in another aspect of mode {int(b.mode)} than {na} (det A factor signs "
                f"{list(lb)} vs {list(la)}); no change of aspect is possible with the "
                f"'{policy}' transition policy" + (" (try policy: manifold)" if policy is Policy.HOME else ""))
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
        crosses = _lines_leave_aspect(robot, wp.mode, prev.pose, wp.pose, ai, ways, req.working_mode)
        if crosses[0] and not crosses[1]:
            preferred[i] = 1
    if any(preferred):
        flips.insert(0, tuple(preferred))
        flips = list(dict.fromkeys(flips))
    return flips


def _lines_leave_aspect(robot: Robot, mode: Mode, a: np.ndarray, b: np.ndarray, ai: int,
                        turns: list[float], sigma) -> list[bool]:
    """For each turn, whether the straight line from a to b (alpha turning by it) changes a
    det A factor's sign or leaves the workspace; the lines' IK and det A factors evaluated in
    one call each (point by point: the same values as one line at a time)."""
    s = np.linspace(0.0, 1.0, 101)[:, None]
    lines = []
    for turn in turns:
        d = b - a
        d[ai] = turn
        lines.append(a + s * d)
    line = np.stack(lines)
    rho = robot.ik(mode, line, sigma)
    finite = np.isfinite(rho).all(axis=(1, 2))
    if not finite.any():
        return [True] * len(turns)
    signs = robot.aspect_signs(mode, line[finite], rho[finite])
    out, k = [], 0
    for ok in finite:
        if ok:
            out.append(bool((signs[k] != signs[k][0]).any()))
            k += 1
        else:
            out.append(True)
    return out


# -- one route ------------------------------------------------------------------------------------------
@dataclass
class _Layout:
    """A route laid out: nodes, the mode of each segment, each stop's pose (alpha unwrapped)."""

    nodes: list[Node]
    modes: list[Mode]
    stop_pose: dict[int, np.ndarray]

    def pose(self, robot: Robot, k: int, mode: Mode) -> np.ndarray:
        """Pose of node k in `mode`."""
        n = self.nodes[k]
        if n.kind is NodeKind.STOP and k in self.stop_pose:
            return self.stop_pose[k]
        return robot.from_full(mode, n.full)


def _lay_out(robot: Robot, req: PlanRequest, choice: tuple[Route, ...], flips) -> _Layout:
    nodes: list[Node] = []
    modes: list[Mode] = []
    stop_full = [robot.to_full(wp.mode, wp.pose) for wp in req.stops]
    nodes.append(Node(NodeKind.STOP, stop_full[0], (None, req.stops[0].mode)))
    for i, route in enumerate(choice):
        for k, m in enumerate(route.modes):
            modes.append(m)
            if k < len(route.switches):
                sw = route.switches[k]
                full = sw.full.copy()
                full[1] = 0.5 * (stop_full[i][1] + stop_full[i + 1][1])
                zero = HOME_COORDS if req.transitions.policy is Policy.HOME else manifold(sw.a, sw.b).zero
                nodes.append(Node(NodeKind.SWITCH, full, (sw.a, sw.b), zero))
        nodes.append(Node(NodeKind.STOP, stop_full[i + 1], (req.stops[i + 1].mode, None)))
    chain = _Layout(nodes, modes, {})
    stop_idx = [k for k, n in enumerate(nodes) if n.kind is NodeKind.STOP]
    for s_i, k in enumerate(stop_idx):
        wp = req.stops[s_i]
        pose = wp.pose.copy()
        ai = robot.model(wp.mode).spec.angle_index
        if ai is not None and k > 0:
            prev = chain.pose(robot, k - 1, modes[k - 1])
            d = wrap(pose[ai] - prev[ai])
            pose[ai] = prev[ai] + d + 2 * np.pi * flips[s_i] * (-np.sign(d) or 1.0)
        chain.stop_pose[k] = pose
    return chain


def _switch_heights(robot: Robot, req: PlanRequest, chain: _Layout, sigma) -> None:
    """Move every home-policy switch along y (where every mode's margins are the same: the robot
    is invariant under a translation along y) to the global minimiser of the sum of the
    jerk-limited bounds of the segments on either side; nodes are updated in place."""
    for k, n in enumerate(chain.nodes):
        if n.kind is not NodeKind.SWITCH or n.zero != HOME_COORDS:
            continue
        prev_m, next_m = chain.modes[k - 1], chain.modes[k]
        r_prev = ik_point(robot, prev_m, chain.pose(robot, k - 1, prev_m), sigma)
        r_next = ik_point(robot, next_m, chain.pose(robot, k + 1, next_m), sigma)
        r_home = ik_point(robot, prev_m, robot.home_pose(prev_m, 0.0), sigma)  # rho(y) = r_home + y
        if not (np.isfinite(r_prev).all() and np.isfinite(r_next).all() and np.isfinite(r_home).all()):
            continue

        def cost(y: float) -> float:
            return lower_bound(r_prev, r_home + y, req.limits) + lower_bound(r_home + y, r_next, req.limits)

        ys = np.concatenate([r_prev - r_home, r_next - r_home])
        lo, hi = float(ys.min()), float(ys.max())
        if hi - lo < 1e-12:
            y = lo
        else:
            grid = np.linspace(lo, hi, 25)
            vals = np.array([cost(y) for y in grid])
            best = (float(grid[int(np.argmin(vals))]), float(vals.min()))
            # Refine every local minimum of the grid (the bound has several): exact, not gridded.
            for i in np.nonzero((vals[1:-1] <= vals[:-2]) & (vals[1:-1] <= vals[2:]))[0] + 1:
                x, fx = _golden(cost, grid[i - 1], grid[i + 1], 1e-10 * robot.geometry.l)
                if fx < best[1]:
                    best = (x, fx)
            y = best[0]
        if req.pose_bounds and "y" in req.pose_bounds:
            blo, bhi = req.pose_bounds["y"]
            y = min(max(y, blo), bhi)
        full = n.full.copy()
        full[1] = y
        chain.nodes[k] = Node(n.kind, full, n.modes, n.zero)


def _golden(f, a: float, b: float, tol: float) -> tuple[float, float]:
    """Golden-section search for a minimum of f on [a, b] to tol: (x, f(x)). (scipy.optimize
    would do, but importing it costs 0.6 s of every CLI start.)"""
    g = (np.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    while b - a > tol:
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = f(d)
    return (c, fc) if fc <= fd else (d, fd)


def _signs(robot: Robot, chain: _Layout, sigma) -> list[np.ndarray]:
    """det A factor signs of each segment's aspect, at its start node."""
    out = []
    for s, m in enumerate(chain.modes):
        out.append(factor_signs(robot, m, chain.pose(robot, s, m), sigma))
    return out


def _shortcut(robot: Robot, ctx: Context, mode: Mode, x0: np.ndarray, x1: np.ndarray, *, index: int,
              sign_f: np.ndarray, certify: bool, reference: SegmentResult | None = None,
              state=None) -> CheckedSegment | None:
    """The time-optimal rest-to-rest segment `index` from pose x0 to x1 with its verification,
    or None when Ruckig finds no motion. `state`:
    (rho, v, a) (3,) each of a moving start at x0 (Ruckig's state-to-state motion to rest)."""
    sigma = ctx.sigma
    r0, r1 = ik_point(robot, mode, x0, sigma), ik_point(robot, mode, x1, sigma)
    if state is not None:
        r0 = state[0]
    if not (np.isfinite(r0).all() and np.isfinite(r1).all()):
        return None
    if state is not None:
        from planner.profile.moving_start import state_to_rest_segment  # noqa: PLC0415
        checked = state_to_rest_segment(robot, ctx, ActuatorStart(mode, x0, *state, unwrapped=True), x1, sign_f=sign_f,
                                        certify=certify, index=index)
        return None if checked.segment is None else checked
    if np.abs(r1 - r0).max() <= 1e-12 * robot.geometry.l:  # a stop reached by a motion is 1e-16 off
        seg = SegmentResult(mode, np.array([0.0]), x0[None].copy(), r0[None].copy(), np.zeros((1, 3)),
                            np.zeros((1, 3)), np.zeros((0, 3)), time_optimal=True)
        return CheckedSegment(seg, verify_segment(ctx, seg, x0, index=index, sign_f=sign_f, certify=certify))
    ph = ruckig_stage.rest_to_rest(mode, r0, r1, ctx.limits)
    if ph is None:
        return None
    if reference is not None:
        X, tr = reference.X, reference.t
    else:  # no path known yet: the straight pose line is the DK reference to start with
        tr = np.array([0.0, ph.T])
        X = np.stack([x0, x1])
    seg = ph.as_segment(X, tr, time_optimal=True)
    found = verify_segment(ctx, seg, x0, index=index, sign_f=sign_f, certify=certify)
    if reference is None and any(v.check is Check.DK_BRANCH for v in found.violations):
        # The line strays too far from the branch for the vectorised follow: find the branch
        # along Ruckig's motion by small steps, then check again.
        tr = np.linspace(0.0, ph.T, 201)
        X = _branch_path(robot, mode, ph.evaluate(tr)[0], sigma, x0, x1)
        if X is None:
            return None
        seg = ph.as_segment(X, tr, time_optimal=True)
        found = verify_segment(ctx, seg, x0, index=index, sign_f=sign_f, certify=certify)
    return CheckedSegment(_on_branch(seg, found), found)


def _on_branch(seg: SegmentResult, found: SegmentFindings) -> SegmentResult:
    """The segment with its knot poses X replaced by the verifier's DK poses (the interpolated
    reference it was built with is only a guess of the path)."""
    if found.dense is None:
        return seg
    ts, poses = found.dense
    return replace(seg, X=poses[np.clip(np.searchsorted(ts, seg.t), 0, len(ts) - 1)])


def _branch_path(robot: Robot, mode: Mode, rho: np.ndarray, sigma, x0: np.ndarray,
                 x1: np.ndarray) -> np.ndarray | None:
    """Poses (m, 3) along actuator samples rho (m, 3) on the DK branch through x0, the straight
    pose line to x1 as the first guess (`verification.branch_poses`)."""
    line = x0 + np.linspace(0.0, 1.0, len(rho))[:, None] * (x1 - x0)
    return branch_poses(robot, mode, rho, sigma=sigma, start=x0, reference=line)


def _plan_route(robot: Robot, req: PlanRequest, *, choice: tuple[Route, ...], flips, options: PlannerOptions,
                refine_infeasible: bool = True, warm: dict[Signature, WarmStart],
                deadline: float | None = None, gate: _StartGate | None = None) -> Plan:
    """A verified plan along one route choice; `warm`: the plan call's NLP solutions by
    signature (read for warm starts, extended by every solve); `deadline` (time.perf_counter):
    no solve starts after it (`PlannerOptions.plan_time_budget`); `gate`: the moving start's
    verdict and budget, asked before every solve."""
    sigma = np.asarray(req.working_mode, float)
    ctx = Context.of(robot, req)
    chain = _lay_out(robot, req, choice, flips)
    if req.transitions.policy is Policy.HOME:
        _switch_heights(robot, req, chain, sigma)
    signs = _signs(robot, chain, sigma)
    S = len(chain.modes)
    stats = PlanStats(route=[int(m) for m in chain.modes])
    t_verify = 0.0
    # 1. The time-optimal shortcut of every segment (objective 'time').
    final: list = [None] * S
    if options.shortcut and req.objective is Objective.TIME:
        tv = time.perf_counter()
        for s, m in enumerate(chain.modes):
            found = _shortcut(robot, ctx, m, chain.pose(robot, s, m), chain.pose(robot, s + 1, m), index=s,
                              sign_f=signs[s], certify=options.certify, state=None if s else start_state(req))
            if found is not None and found.findings.ok:
                final[s] = found
                if s == 0 and gate is not None:
                    gate.stoppable = True  # a verified motion to rest from the state
        t_verify += time.perf_counter() - tv
    if all(f is not None for f in final):
        stats.shortcuts = list(range(S))
        stats.t_verify = t_verify
        return _assemble(robot, req, chain=chain, final=final, optimised=[None] * S, signs=signs,
                         options=options, status=PlanStatus.SHORTCUT, stats=stats)
    # 2. The NLP for the chain, refined while the verifier finds fault.
    knots = options.knots
    inflate, lf = options.margin_inflation, options.limit_factor
    last: PlanningError | None = None
    fallback: Plan | None = None
    attempts = options.refinements + 1
    attempt = -1
    while attempt + 1 < attempts:
        attempt += 1
        stats.attempts, stats.knots, stats.limit_factor, stats.margin_inflation = attempt + 1, knots, lf, inflate
        tn = time.perf_counter()
        if deadline is not None and tn >= deadline:
            from planner.optimiser.solve import WALL_TIME_STATUS  # noqa: PLC0415

            raise SolverError(f"route {' -> '.join(str(int(m)) for m in chain.modes)}: the plan time budget of "
                              f"{options.plan_time_budget:g} s (PlannerOptions.plan_time_budget) is used up; "
                              f"no further NLP solve started", status=WALL_TIME_STATUS,
                              outcome=SolverOutcome.LIMIT, time_budget=options.plan_time_budget)
        budget = options.solve_time_budget if gate is None else gate.before_solve(options.solve_time_budget)
        try:
            opt = _solve_chain(robot, req, chain=chain, knots=knots, inflate=inflate, lf=lf, attempt=attempt,
                               options=options, warm=warm, time_budget=budget)
        except SolverError as exc:
            stats.t_nlp += time.perf_counter() - tn
            last = exc.reworded(f"route {' -> '.join(str(int(m)) for m in chain.modes)}: {exc}")
            if exc.time_budget is not None:
                if gate is not None and gate.cut:  # what was left of the start state's budget
                    raise gate.error() from None
                raise last from None
            if not refine_infeasible and exc.infeasible:
                break  # try the other turn directions and routes before more knots
            stats.failures.append(f"attempt {attempt + 1}: {exc}")
            knots *= 2
            continue
        stats.t_nlp += time.perf_counter() - tn
        stats.solver = opt.stats
        tv = time.perf_counter()
        final, bad = _profile(robot, ctx, objective=req.objective, segments=opt.segments, signs=signs,
                              options=options, stats=stats, state=start_state(req))
        t_verify += time.perf_counter() - tv
        if not bad:
            stats.t_verify = t_verify
            try:
                result = _assemble(robot, req, chain=chain, final=final, optimised=list(opt.segments),
                                   signs=signs, options=options,
                                   status=PlanStatus.SOLVED if attempt == 0 else PlanStatus.REFINED,
                                   stats=stats)
                if result.verification.certified or not options.certify:
                    return result
                # Verified, but the certificate could not prove a piece: refine (wider
                # margins) and keep this plan in case no refinement is certified either.
                fallback = fallback or result
                bad = result.verification.violations
                last = VerificationError("not certified: " + "; ".join(str(v) for v in bad[:2]),
                                         segment=bad[0].segment, check=bad[0].check)
            except VerificationError as exc:
                bad = exc.verification.violations
                last = exc
        else:
            last = VerificationError(
                f"segment {bad[0].segment} (mode {int(chain.modes[bad[0].segment or 0])}): "
                + "; ".join(str(v) for v in bad[:3]), segment=bad[0].segment, check=bad[0].check)
        stats.failures.append(f"attempt {attempt + 1} ({knots} knots): {last}")
        checks = {v.check for v in bad}
        if (checks == {Check.CERTIFICATE} and req.uncertainty is not None and fallback is not None
                and inflate * UNCERTAINTY_INFLATION <= MAX_UNCERTAINTY_INFLATION):
            # Verified, not certified under the uncertainty: plan with wider margins at the
            # same knots, an extra attempt (the box of robots needs room the nominal one does
            # not); the margin inflation that was certified is reported (PlanStats).
            inflate *= UNCERTAINTY_INFLATION
            stats.uncertainty_inflation *= UNCERTAINTY_INFLATION
            attempts += 1
            continue
        if checks & MARGIN_CHECKS:
            inflate *= 1.5
        if checks & LIMIT_CHECKS:
            lf *= options.limit_refinement
        # The first refinement of a margin or limit failure keeps the knots (a wider margin or
        # a tighter limit at the same knots is a quarter of the cost of twice the knots);
        # after that, and for anything else, the knots double.
        if attempt >= 1 or not checks <= SAME_KNOTS:
            knots *= 2
    if fallback is not None:
        return fallback
    assert last is not None
    raise last


def _solve_chain(robot: Robot, req: PlanRequest, *, chain: _Layout, knots: int, inflate: float, lf: float,
                 attempt: int, options: PlannerOptions, warm: dict[Signature, WarmStart],
                 time_budget: float | None):
    from planner.optimiser.nlp import Signature  # noqa: PLC0415
    from planner.optimiser.solve import segment_setup  # noqa: PLC0415

    sigma = np.asarray(req.working_mode, float)
    nodes, modes = chain.nodes, chain.modes
    switch_zero = tuple(n.zero for n in nodes if n.kind is NodeKind.SWITCH)
    kinds = tuple(n.kind for n in nodes[1:-1])
    sig = Signature(tuple(modes), kinds, tuple([knots] * len(modes)), switch_zero)
    problem = _problem(robot, sig)
    setups, node_poses = [], []
    for s, m in enumerate(modes):
        x0, x1 = chain.pose(robot, s, m), chain.pose(robot, s + 1, m)
        node_poses.append((x0, x1))
        ea, eb = req.margins.det_a[m], req.margins.det_b[m]
        # The inflation keeps the motion between knots clear of the margin; a stop is a fixed
        # knot, so it may sit between the margin and the inflated margin (never below it).
        fixed = [x for k, x in ((s, x0), (s + 1, x1)) if nodes[k].kind is NodeKind.STOP]
        if fixed:
            rho_f = robot.ik(m, np.array(fixed), sigma)
            da, db = robot.margins(m, np.array(fixed), rho_f)
            ea_s = max(ea, min(ea * inflate, float(da.min()) * (1 - 1e-9)))
            eb_s = max(eb, min(eb * inflate, float(db.min()) * (1 - 1e-9)))
        else:
            ea_s, eb_s = ea * inflate, eb * inflate
        setups.append(segment_setup(robot, m, x0, sigma, ea_s, eb_s))
    guess_nodes = [(None, node_poses[0][0])] + [
        (node_poses[s][1], node_poses[s + 1][0] if s + 1 < len(modes) else None) for s in range(len(modes))]
    stops = [chain.stop_pose[k] for k in sorted(chain.stop_pose)]
    switch_guess = [n.full[[FULL_COORDS.index(c) for c in n.free]] for n in nodes if n.kind is NodeKind.SWITCH]
    result = solve(problem, robot, stops, switch_guess, setups, req.limits.scaled(lf), sigma=sigma,
                   weight=OBJECTIVE_WEIGHT[req.objective], node_poses=guess_nodes, pose_bounds=req.pose_bounds,
                   bound_inset=options.bound_inset * (1 + attempt), backend=options.backend,
                   warm_start=warm.get(sig) if options.warm_start and attempt == 0 else None,
                   start_state=start_state(req), max_iterations=options.max_iterations,
                   time_budget=time_budget)
    if result.warm is not None:
        warm[sig] = result.warm
    return result


def _profile(robot: Robot, ctx: Context, *, objective: str, segments, signs, options: PlannerOptions,
             stats: PlanStats, state=None):
    """Per optimised segment: verify it; then its time-optimal shortcut between the optimiser's
    node poses ('time' objective) if that passes, else Ruckig following its knots, verified.
    Returns (per segment its `CheckedSegment`, the first violations)."""
    final = []
    stats.shortcuts, stats.jerk_caps = [], []
    take = options.shortcut and objective is Objective.TIME
    for s, seg in enumerate(segments):
        x0 = seg.X[0]
        st = state if s == 0 else None
        if st is not None:  # the measured state exactly (the solver's first knot is within its tolerance)
            seg = replace(seg, rho=np.vstack([st[0], seg.rho[1:]]), v=np.vstack([st[1], seg.v[1:]]),
                          a=np.vstack([st[2], seg.a[1:]]))
        found = verify_segment(ctx, seg, x0, index=s, sign_f=signs[s])
        if found.violations:
            return final, found.violations

        def take_shortcut() -> bool:
            short = _shortcut(robot, ctx, seg.mode, x0, seg.X[-1], index=s, sign_f=signs[s],
                              certify=options.certify, reference=seg, state=st)
            if short is None or not short.findings.ok:
                return False
            final.append(short)
            stats.shortcuts.append(s)
            stats.jerk_caps.append(())
            return True

        if take and take_shortcut():
            continue
        try:
            ph = ruckig_stage.follow(seg, ctx.limits, s)
        except ProfileError as exc:
            # Knot intervals too short for Ruckig (a segment of almost no motion): its
            # rest-to-rest motion is the profile, if it passes.
            if take_shortcut():
                continue
            return final, [Violation(Check.CONTINUITY, s, None, 0.0, 0.0, str(exc))]
        stats.jerk_caps.append(ph.caps)
        prof = ph.as_segment(seg.X, seg.t, start_state=st)
        checked = verify_segment(ctx, prof, x0, index=s, sign_f=signs[s], certify=options.certify)
        found = [v for v in checked.violations if v.check is not Check.CERTIFICATE]
        if found:
            return final, found
        final.append(CheckedSegment(_on_branch(prof, checked), checked))
    return final, []


def _assemble(robot: Robot, req: PlanRequest, *, chain: _Layout, final, optimised, signs,
              options: PlannerOptions, status: PlanStatus, stats: PlanStats) -> Plan:
    """The final motion (segments on the output grid), verified as a whole (nodes, stops,
    switches; each segment's own check reused): raises VerificationError if it fails."""
    segments = [f.segment for f in final]
    nodes = [chain.nodes[0]]
    for s, seg in enumerate(segments):
        n = chain.nodes[s + 1]
        dense = final[s].findings.dense
        end_pose = dense.poses[-1] if dense is not None else seg.X[-1]
        nodes.append(Node(n.kind, robot.to_full(seg.mode, end_pose), n.modes, n.zero))
    starts = aligned_starts([s.T for s in segments], node_rests(nodes, req.transitions.dwell), options.output_dt)
    refs = tuple(f.findings.dense for f in final)
    motion = Motion(tuple(segments), tuple(nodes), starts, refs)
    tv = time.perf_counter()
    verification = verify_motion(robot, req, motion, certify=options.certify, signs=signs,
                                 known=[f.findings for f in final])
    stats.t_verify += time.perf_counter() - tv
    if not verification.ok:
        v = verification.violations[0]
        raise VerificationError("verification failed: " + "; ".join(verification.lines()[:3]),
                                segment=v.segment, check=v.check, verification=verification)
    result = Plan(robot, req, motion, verification, status, stats, optimised, options.output_dt)
    result._findings = [f.findings for f in final]  # reused when pass-through waypoints are merged in
    return result
