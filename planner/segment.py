"""`SegmentProblem`: one segment's NLP as a library, for use inside other planners.

Build it, add constraints or costs on its symbols with CasADi (`problem.X`, `problem.rho`,
`problem.v`, `problem.a`, `problem.j`, `problem.T`: SX matrices), solve, read the result; the
result carries the dense check of mmpr's own constraints (your added ones are yours to check).

    seg = SegmentProblem(Robot(), mode=2, knots=40)
    X = seg.X                                      # (3, N+1) platform poses (SX)
    seg.add_constraint((X[0, :] - 0.0)**2 + (X[1, :] - 0.12)**2, lb=0.05**2)   # an obstacle
    sol = seg.solve(start=[0.1, 0, 0.2], goal=[-0.1, 0.3, -0.3], limits=Limits(1, 5, 50))
    sol.T, sol.X, sol.rho, sol.check.ok
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from kinematics import Mode, Robot, as_mode, wrap

from planner.model.segment import SegmentResult
from planner.optimiser.solve import segment_setup, solve
from .errors import NoRouteError
from planner.optimiser.nlp import Signature, build
from .pipeline import MAX_KNOTS, OBJECTIVE_WEIGHT, PlannerOptions, check_stop
from planner.model.problem import (Limits, Margins, PlanRequest, Waypoint, check_flag, check_instance, check_int,
                                   check_vector)
from planner.checks.verification import Context, SegmentVerdict, Violation, verify_segment


def _bound_values(name: str, value, n: int) -> np.ndarray:
    """A constraint bound: a number or an array of n numbers (+-inf allowed, NaN not), as (n,)."""
    try:
        arr = None if isinstance(value, (str, bytes, dict, set)) else np.asarray(value)
    except (TypeError, ValueError, OverflowError):
        arr = None
    if arr is None or arr.dtype.kind not in "iuf" or np.isnan(arr.astype(float)).any() \
            or arr.size not in (1, n):
        raise ValueError(f"{name}: must be a number or {n} numbers (the expression's size; +-inf allowed, "
                         f"NaN not), got {value!r:.60}")
    return np.broadcast_to(arr.astype(float).reshape(-1), (n,))


@dataclass(frozen=True)
class SegmentSolution(SegmentResult):
    """A solved segment (see `SegmentResult`) with its verification (`check.ok`, its
    `violations` and `verdict`) and the solver's statistics."""

    check: "SegmentCheck" = None
    stats: dict = None


@dataclass(frozen=True)
class SegmentCheck:
    """The verifier's findings on one segment (planner.checks.verification)."""

    violations: list[Violation]
    verdict: SegmentVerdict

    @property
    def ok(self) -> bool:
        return not self.violations


class SegmentProblem:
    """Rest-to-rest motion in one mode and working mode on `knots` intervals.

    `robot` a `Robot`; `mode` 1-4; `knots` an integer in [2, MAX_KNOTS]; `options` a
    `PlannerOptions` (None: the defaults); else a ValueError naming the argument."""

    def __init__(self, robot: Robot, mode: int | Mode, knots: int = 40,
                 options: PlannerOptions = PlannerOptions()):
        check_instance("robot", robot, Robot, "a Robot")
        knots = check_int("knots", knots, ge=2, le=MAX_KNOTS)
        self.robot = robot
        self.mode = as_mode(mode)
        self.options = PlannerOptions() if options is None else check_instance(
            "options", options, PlannerOptions, "a PlannerOptions or None")
        self._chain = build(robot, Signature((self.mode,), (), (int(knots),)))  # this object's own
        self._warm = None  # the last solution (a WarmStart), for `solve(warm_start=True)`
        seg = self._chain.segments[0]
        self.X, self.rho, self.v, self.a, self.j, self.T = seg.X, seg.rho, seg.v, seg.a, seg.j, seg.T

    @property
    def knots(self) -> int:
        return self._chain.segments[0].N

    def add_constraint(self, expr: ca.SX, lb=0.0, ub=np.inf) -> None:
        """Impose lb <= expr <= ub element-wise; expr is built from X, rho, v, a, j, T. (The
        last solution no longer warm-starts: it has no multipliers for the new rows.) `expr` a
        CasADi SX; `lb`, `ub` numbers or arrays of expr's size (+-inf allowed, NaN not), lb <= ub;
        else a ValueError naming the argument."""
        check_instance("expr", expr, ca.SX, "a CasADi SX expression (built from this problem's symbols)")
        n = expr.numel()
        lo, hi = (_bound_values(name, v, n) for name, v in (("lb", lb), ("ub", ub)))
        if np.any(lo > hi):
            raise ValueError(f"lb, ub: need lb <= ub element-wise, got lb = {lb!r:.60}, ub = {ub!r:.60}")
        self._chain = self._chain.with_constraint(expr, lb, ub)
        self._warm = None

    def add_cost(self, expr: ca.SX) -> None:
        """Add a scalar cost (built from this problem's symbols) to the objective; `expr` a
        scalar CasADi SX, else a ValueError naming it."""
        check_instance("expr", expr, ca.SX, "a CasADi SX expression (built from this problem's symbols)")
        if expr.numel() != 1:
            raise ValueError(f"expr: a cost must be a scalar, got shape {expr.shape}")
        self._chain = self._chain.with_cost(expr)

    def solve(self, start, goal, limits: Limits, working_mode=(1, 1, 1),
              margins: Margins | None = None, objective: str = "time", *,
              warm_start: bool = False) -> SegmentSolution:
        """Solve from `start` to `goal` (mode poses (3,), at rest). The goal's alpha is reached
        the short way round; give goal alpha +- 2 pi to go the other way. `warm_start`: start
        from this problem's previous solution (replanning a nearby request).

        `start` a pose (3,) (|alpha| <= pi), `goal` a pose (3,) (|alpha| <= 3 pi: the long way
        round), `limits` a `Limits`, `margins` a `Margins` or None (the robot's defaults),
        `objective` 'time' or 'smooth', `warm_start` True or False; else a ValueError naming the
        argument (`PlanRequest`'s rules)."""
        warm_start = check_flag("warm_start", warm_start)
        goal = check_vector("goal", goal)
        ai = self.robot.model(self.mode).spec.angle_index
        if ai is not None and abs(goal[ai]) > 3 * np.pi:
            raise ValueError(f"goal.alpha: must be within [-3 pi, 3 pi] rad (a pose, or the long way round), "
                             f"got {goal[ai]!r}")
        if margins is not None:
            check_instance("margins", margins, Margins, "a Margins or None")
        req = PlanRequest(Waypoint(self.mode, start), Waypoint(self.mode, goal, unwrapped=True), limits,
                          working_mode=working_mode, margins=(margins or Margins(robot=self.robot)).resolve(self.robot),
                          objective=objective)
        margins = req.margins
        for name, wp in (("start", req.start), ("goal", req.goal)):
            check_stop(self.robot, req, name, wp)
        sigma = np.asarray(req.working_mode, float)
        x0, x1 = req.start.pose, req.goal.pose.copy()
        if ai is not None and abs(x1[ai] - x0[ai]) <= np.pi:
            x1[ai] = x0[ai] + wrap(x1[ai] - x0[ai])
        inflate = self.options.margin_inflation
        ea, eb = margins.det_a[self.mode], margins.det_b[self.mode]
        setup = segment_setup(self.robot, self.mode, x0, sigma, ea * inflate, eb * inflate)
        end = segment_setup(self.robot, self.mode, x1, sigma, ea, eb)
        if not np.array_equal(setup.sign_f, end.sign_f):
            raise NoRouteError(
                f"goal is in another aspect (det A factor signs {end.sign_f.astype(int).tolist()} vs "
                f"{setup.sign_f.astype(int).tolist()}): no motion inside mode {int(self.mode)} joins them")
        res = solve(self._chain, self.robot, [x0, x1], [], [setup], limits.scaled(self.options.limit_factor),
                    sigma=sigma, weight=OBJECTIVE_WEIGHT[req.objective], node_poses=[(None, x0), (x1, None)],
                    warm_start=self._warm if warm_start else None)
        if res.warm is not None:
            self._warm = res.warm
        seg = res.segments[0]
        found = verify_segment(Context.of(self.robot, req), seg, x0, sign_f=setup.sign_f)
        check = SegmentCheck(found.violations, found.verdict)
        return SegmentSolution(seg.mode, seg.t, seg.X, seg.rho, seg.v, seg.a, seg.j, check=check,
                               stats=res.stats)
