"""The contenders of the comparison, each a callable Problem -> Outcome.

A success is a motion that passes mmpr's dense verification (`planner.checks.verification.verify_segment`:
DK followed continuously along the actuator trajectory, |F|, the sign-consistent det A / det B
margins and the aspect, the working mode, the velocity / acceleration / jerk limits, the
goal) with the request's own limits and margins. Planning time is the wall time from the
request to a verified motion (verification included, for every contender).

- `Mmpr(cold=False)`: `plan()` with the built problem cached (a call that builds nothing:
  `planner.pipeline._problem`'s cache has no miss during it);
- `Mmpr(cold=True)`: the first call: `planner.pipeline._problem.cache_clear()` first, so the
  NLP is built and IPOPT set up again;
- `Slsqp`: the very same chain NLP (`ChainProblem`: knots, constraints, bounds, x0 from
  `planner.optimiser.solve.prepare`) solved by `scipy.optimize.minimize(method='SLSQP')` with exact CasADi
  derivatives (f and grad f, g and its Jacobian as CasADi Functions built once per route
  signature), through `PlannerOptions(backend=...)`, so that the route, the verification and
  the refinement are mmpr's; bounded by `maxiter` and a per-problem time cap (a failure);
- `StraightLine`: rest-to-rest, time-synchronised Ruckig motion of the actuators from IK(start)
  to IK(goal), checked densely;
- `OmplRrt`: OMPL RRTConnect in the mode's pose space (lengths in a box, alpha on SO2, so that
  it may go either way round) with the margins (x 1.1, as mmpr's optimiser) and the start's
  aspect as the validity check, the path shortcut, then each straight piece mapped to the
  actuators by IK and timed by Ruckig rest to rest, checked densely (a piece that fails is
  split at its pose-space midpoint, up to `max_splits` times).
Cross-mode problems: the baselines go through the home-pose switches of mmpr's route
(`planner.search.route.find_routes`, home policy) at the mean height of start and goal, with the
request's dwell at each switch, planning each mode's piece separately.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np
from ruckig import InputParameter, Result, Ruckig, Synchronization
from ruckig import Trajectory as RuckigTrajectory
from scipy.optimize import Bounds, minimize, minimize_scalar

import kinematics
from kinematics import Mode, Robot, spec, wrap
from kinematics.dk import select_nearest
from planner import PlannerOptions, PlanningError, PlanRequest, plan
from planner import pipeline
from planner.optimiser.solve import NumericNLP, segment_setup
from planner.optimiser.nlp import ChainProblem
from planner.search.route import find_routes
from planner.edge.scenario import Scenario
from planner.search.timing import lower_bound
from planner.model.segment import SegmentResult
from planner.checks.verification import Context, verify_segment


# -- problems and outcomes ---------------------------------------------------------------------
@dataclass
class Problem:
    path: Path
    name: str
    family: str
    robot: Robot
    request: PlanRequest

    @classmethod
    def load(cls, path: Path) -> "Problem":
        from .generator import family_of

        sc = Scenario.from_yaml(path)
        robot, req = sc.to_request()
        return cls(Path(path), sc.display_name, family_of(path), robot, req)

    @property
    def cross(self) -> bool:
        return self.request.start.mode != self.request.goal.mode


@dataclass
class Outcome:
    success: bool
    t_plan: float  # s
    duration: float = float("nan")  # s, motion (dwells included)
    error: str | None = None
    extra: dict = field(default_factory=dict)


# -- geometry of a request: pieces through the home pose, the lower bound -----------------------
def route_modes(robot: Robot, req: PlanRequest) -> tuple[Mode, ...]:
    sigma = np.asarray(req.working_mode, float)
    routes = find_routes(robot, (req.start.mode, req.start.pose), goal=(req.goal.mode, req.goal.pose),
                         sigma=sigma, margins=req.margins, policy=req.transitions.policy, limit=1)
    if not routes:
        raise PlanningError("no route")
    return routes[0].modes


def pieces(robot: Robot, req: PlanRequest) -> list[tuple[Mode, np.ndarray, np.ndarray]]:
    """(mode, start pose, goal pose) of each moving piece; switches at the home pose at the mean
    height of start and goal. Pieces between two switches do not move and are left out."""
    modes = route_modes(robot, req)
    if len(modes) == 1:
        return [(modes[0], req.start.pose, req.goal.pose)]
    y = 0.5 * (robot.to_full(req.start.mode, req.start.pose)[1] + robot.to_full(req.goal.mode, req.goal.pose)[1])
    return [(modes[0], req.start.pose, robot.home_pose(modes[0], y)),
            (modes[-1], robot.home_pose(modes[-1], y), req.goal.pose)]


def n_switches(robot: Robot, req: PlanRequest) -> int:
    return len(route_modes(robot, req)) - 1


def time_lower_bound(robot: Robot, req: PlanRequest) -> float:
    """The jerk-limited time-optimal bound: the longest per-actuator rest-to-rest Ruckig time.
    Across modes the motion must stop at the home pose (at any height y) for each switch: the
    bound is min over y of the two legs' bounds, plus the dwells."""
    sigma = req.working_mode
    lim = req.limits
    r0 = robot.ik(req.start.mode, req.start.pose, sigma)
    r1 = robot.ik(req.goal.mode, req.goal.pose, sigma)
    if not (req.start.mode != req.goal.mode or len(route_modes(robot, req)) > 1):
        return lower_bound(r0, r1, lim)
    k = n_switches(robot, req)
    rh = robot.ik(Mode.TRANSLATION, robot.home_pose(Mode.TRANSLATION, 0.0), sigma)  # rho(y) = rh + y

    def total(y: float) -> float:
        return lower_bound(r0, rh + y, lim) + lower_bound(rh + y, r1, lim)

    ys = np.linspace(min(r0.min(), r1.min()) - rh.max() - 0.5, max(r0.max(), r1.max()) - rh.min() + 0.5, 401)
    vals = [total(y) for y in ys]
    i = int(np.argmin(vals))
    lo, hi = ys[max(i - 1, 0)], ys[min(i + 1, len(ys) - 1)]
    best = minimize_scalar(total, bounds=(lo, hi), method="bounded", options={"xatol": 1e-10})
    return float(min(best.fun, vals[i])) + k * req.transitions.dwell


# -- Ruckig rest-to-rest motion as piecewise-constant-jerk knots -------------------------------
def ruckig_rest_to_rest(rho0: np.ndarray, rho1: np.ndarray, limits, h_max: float = 5e-3):
    """Time-synchronised, jerk-limited rest-to-rest motion rho0 -> rho1 (Ruckig), returned as
    knots (t, rho, v, a, j) of a piecewise-constant-jerk motion, exact: the union of every
    actuator's phase boundaries, intervals longer than h_max split (so that the dense check
    samples it at least as finely as mmpr's 40 knots)."""
    inp = InputParameter(3)
    inp.current_position = np.asarray(rho0, float).tolist()
    inp.target_position = np.asarray(rho1, float).tolist()
    inp.current_velocity = inp.current_acceleration = [0.0] * 3
    inp.target_velocity = inp.target_acceleration = [0.0] * 3
    inp.max_velocity = limits.max_velocity.tolist()
    inp.max_acceleration = limits.max_acceleration.tolist()
    inp.max_jerk = limits.max_jerk.tolist()
    inp.synchronization = Synchronization.Time
    traj = RuckigTrajectory(3)
    if Ruckig(3).calculate(inp, traj) not in (Result.Working, Result.Finished):
        raise PlanningError("Ruckig found no rest-to-rest profile")
    T = traj.duration
    phases = []
    bounds = [0.0, T]
    for prof in traj.profiles[0]:
        ts = np.asarray(prof.t, float)
        t0 = np.concatenate([[0.0], np.cumsum(ts)])
        phases.append((t0, np.asarray(prof.j, float), np.asarray(prof.p, float),
                       np.asarray(prof.v, float), np.asarray(prof.a, float)))
        bounds += [b for b in t0 if 0.0 < b < T]
    tk = np.unique(np.asarray(bounds))
    tk = tk[np.concatenate([[True], np.diff(tk) > 1e-12])]
    fine = [tk[:1]]
    for a, b in zip(tk[:-1], tk[1:]):
        n = max(1, int(np.ceil((b - a) / h_max)))
        fine.append(np.linspace(a, b, n + 1)[1:])
    tk = np.concatenate(fine)
    tk[-1] = T
    N = len(tk) - 1
    rho, v, a = (np.empty((N + 1, 3)) for _ in range(3))
    j = np.empty((N, 3))
    mid = 0.5 * (tk[:-1] + tk[1:])
    for i, (t0, jj, pp, vv, aa) in enumerate(phases):
        for arr_t, outs in ((tk, (rho, v, a)), (mid, None)):
            k = np.clip(np.searchsorted(t0, arr_t, side="right") - 1, 0, len(jj))
            tau = arr_t - t0[k]
            jk = np.append(jj, 0.0)[k]
            if outs is None:
                j[:, i] = jk
                continue
            outs[0][:, i] = pp[k] + tau * (vv[k] + tau * (aa[k] / 2 + tau * jk / 6))
            outs[1][:, i] = vv[k] + tau * (aa[k] + tau * jk / 2)
            outs[2][:, i] = aa[k] + tau * jk
    rho[-1], v[-1], a[-1] = rho1, 0.0, 0.0
    return tk, rho, v, a, j


def follow(robot: Robot, mode: Mode, rho: np.ndarray, sigma, start: np.ndarray) -> np.ndarray | None:
    """Poses along rho (m, 3), each the DK solution in working mode sigma nearest its
    predecessor's (from `start`): the reference handed to the dense check. None if lost."""
    model = robot.model(mode)
    sols = robot.dk(mode, rho)
    sig = np.asarray(sigma, float)
    out = np.empty((len(rho), 3))
    prev = np.asarray(start, float)
    for k in range(len(rho)):
        x = select_nearest(model, sols[k:k + 1], rho[k:k + 1], sig, prev[None])[0]
        if not np.all(np.isfinite(x)):
            return None
        out[k] = prev = x
    return out


def check_piece(robot: Robot, req: PlanRequest, mode: Mode, x0: np.ndarray, x1: np.ndarray,
                knots) -> list[str]:
    """mmpr's dense check of one rest-to-rest piece (knots from `ruckig_rest_to_rest`)."""
    t, rho, v, a, j = knots
    sigma = np.asarray(req.working_mode, float)
    X = follow(robot, mode, rho, sigma, x0)
    if X is None:
        return ["DK branch lost (no solution in the working mode)"]
    req = dataclasses.replace(req, margins=req.margins.resolve(robot))
    seg = SegmentResult(mode, np.asarray(t), X, rho, v, a, j)
    found = verify_segment(Context.of(robot, req), seg, x0)
    end = np.abs(kinematics.pose_difference(robot.model(mode).spec.angle_index, X[-1], x1)).max()
    return [str(v) for v in found.violations] + ([f"goal missed by {end:.3g}"] if end > 1e-8 else [])


# -- contenders -------------------------------------------------------------------------------
class Mmpr:
    def __init__(self, cold: bool = False, repeats: int = 3):
        self.cold = cold
        self.repeats = repeats
        self.name = "mmpr cold" if cold else "mmpr"

    def __call__(self, pb: Problem) -> Outcome:
        if self.cold:
            pipeline._problem.cache_clear()
            return self._once(pb)
        # Warm: a call that builds no problem (lru_cache miss) is timed; the median of
        # `repeats` such calls (one only when a call takes more than 0.5 s).
        runs: list[Outcome] = []
        for _ in range(self.repeats + 2):
            misses = pipeline._problem.cache_info().misses
            out = self._once(pb)
            if pipeline._problem.cache_info().misses == misses:
                runs.append(out)
            if len(runs) >= self.repeats or (runs and runs[0].t_plan > 0.5):
                break
        out = runs[0] if runs else out
        out.t_plan = float(np.median([r.t_plan for r in runs])) if runs else out.t_plan
        return out

    def _once(self, pb: Problem) -> Outcome:
        t0 = time.perf_counter()
        try:
            # verified like every contender (dense check); the certificate is timed in
            # pipeline_bench.py
            p = plan(pb.robot, pb.request, PlannerOptions(certify=False))
        except PlanningError as exc:
            return Outcome(False, time.perf_counter() - t0, error=f"{type(exc).__name__}: {exc}")
        p.trajectory()  # request -> verified actuator profile, as for the contenders
        t = time.perf_counter() - t0
        margin = min(min(c.min_det_a / p.request.margins.det_a[c.mode],
                         c.min_det_b / p.request.margins.det_b[c.mode])
                     for c in p.verification.segments)
        return Outcome(True, t, p.duration, extra={"status": p.status.value, "margin_ratio": margin,
                                                   "route": p.stats.route})


class _Timeout(Exception):
    pass


class SlsqpBackend:
    """`PlannerOptions.backend`: the chain NLP with scipy SLSQP and exact CasADi derivatives.

    The CasADi Functions (f with grad f; g; jac g, densified for SLSQP) are built once per
    route signature and kept; their build time is recorded in `build_time` (the runner does
    not count it, as mmpr warm does not count building its problem). `start()` arms a time
    cap shared by all solves of one `plan()` call (refinements included)."""

    def __init__(self, maxiter: int = 200, ftol: float = 1e-9, time_cap: float = 30.0):
        self.maxiter = maxiter
        self.ftol = ftol
        self.time_cap = time_cap
        self._fns: dict = {}
        self.deadline = np.inf
        self.build_time = 0.0
        self.iterations = 0

    def start(self) -> None:
        self.deadline = time.perf_counter() + self.time_cap
        self.build_time = 0.0
        self.iterations = 0

    def functions(self, problem: ChainProblem):
        key = (problem.robot, problem.signature, problem.x.size, problem.p.size, len(problem.g))
        if key not in self._fns:
            t0 = time.perf_counter()
            x, p = problem.x.vector(), problem.p.vector()
            f = problem.objective + problem.extra_cost
            g = ca.vertcat(*problem.g)
            self._fns[key] = (ca.Function("f", [x, p], [f, ca.gradient(f, x)]),
                              ca.Function("g", [x, p], [g]),
                              ca.Function("jg", [x, p], [ca.jacobian(g, x)]))
            self.build_time += time.perf_counter() - t0
        return self._fns[key]

    def __call__(self, problem: ChainProblem, nlp: NumericNLP):
        fF, fG, fJ = self.functions(problem)
        p = nlp.p
        if time.perf_counter() > self.deadline:
            return nlp.x0, {"success": False, "return_status": "time cap", "iter_count": 0}
        eq = nlp.lbg == nlp.ubg
        lo = ~eq & np.isfinite(nlp.lbg)
        hi = ~eq & np.isfinite(nlp.ubg)
        cache: dict = {}

        def g_of(x):
            if cache.get("gx") is None or not np.array_equal(cache["gx"], x):
                if time.perf_counter() > self.deadline:
                    raise _Timeout
                cache["gx"] = x.copy()
                cache["g"] = np.asarray(fG(x, p)).ravel()
            return cache["g"]

        def j_of(x):
            if cache.get("jx") is None or not np.array_equal(cache["jx"], x):
                cache["jx"] = x.copy()
                cache["j"] = np.asarray(fJ(x, p).full())
            return cache["j"]

        def fun(x):
            if time.perf_counter() > self.deadline:
                raise _Timeout
            fv, gv = fF(x, p)
            return float(fv), np.asarray(gv).ravel()

        cons = [{"type": "eq", "fun": lambda x: g_of(x)[eq] - nlp.lbg[eq],
                 "jac": lambda x: j_of(x)[eq]},
                {"type": "ineq", "fun": lambda x: np.concatenate([g_of(x)[lo] - nlp.lbg[lo],
                                                                  nlp.ubg[hi] - g_of(x)[hi]]),
                 "jac": lambda x: np.vstack([j_of(x)[lo], -j_of(x)[hi]])}]
        iters = [0]

        def count(*_):
            iters[0] += 1

        try:
            res = minimize(fun, nlp.x0, jac=True, method="SLSQP", bounds=Bounds(nlp.lbx, nlp.ubx),
                           constraints=cons, callback=count,
                           options={"maxiter": self.maxiter, "ftol": self.ftol})
        except _Timeout:
            self.iterations += iters[0]
            return nlp.x0, {"success": False, "return_status": f"time cap {self.time_cap:g} s",
                            "iter_count": iters[0]}
        self.iterations += int(res.nit)
        return np.asarray(res.x), {"success": bool(res.success), "return_status": str(res.message),
                                   "iter_count": int(res.nit)}


class Slsqp:
    name = "SLSQP"

    def __init__(self, maxiter: int = 200, time_cap: float = 30.0):
        self.backend = SlsqpBackend(maxiter=maxiter, time_cap=time_cap)
        self.options = PlannerOptions(backend=self.backend)

    def __call__(self, pb: Problem) -> Outcome:
        self.backend.start()
        t0 = time.perf_counter()
        try:
            p = plan(pb.robot, pb.request, self.options)
            ok, dur, err = True, p.duration, None
        except PlanningError as exc:
            ok, dur, err = False, float("nan"), f"{type(exc).__name__}: {exc}"
        t = time.perf_counter() - t0 - self.backend.build_time
        if not ok and time.perf_counter() > self.backend.deadline:
            err = f"time cap {self.backend.time_cap:g} s reached ({err})"
        return Outcome(ok, t, dur, err, {"iterations": self.backend.iterations,
                                         "build_time": self.backend.build_time})


class StraightLine:
    name = "straight line + Ruckig"

    def __call__(self, pb: Problem) -> Outcome:
        t0 = time.perf_counter()
        robot, req = pb.robot, pb.request
        try:
            legs = pieces(robot, req)
            total = n_switches(robot, req) * req.transitions.dwell
            for mode, x0, x1 in legs:
                r0, r1 = robot.ik(mode, x0, req.working_mode), robot.ik(mode, x1, req.working_mode)
                kn = ruckig_rest_to_rest(r0, r1, req.limits)
                fails = check_piece(robot, req, mode, x0, x1, kn)
                if fails:
                    raise PlanningError(f"mode {int(mode)} piece: " + "; ".join(fails[:2]))
                total += kn[0][-1]
        except PlanningError as exc:
            return Outcome(False, time.perf_counter() - t0, error=str(exc))
        return Outcome(True, time.perf_counter() - t0, total)


def ompl_available() -> bool:
    try:
        import ompl  # noqa: F401
    except ImportError:
        return False
    return True


class OmplRrt:
    """OMPL RRTConnect in pose space + shortcut + Ruckig (see the module docstring)."""

    name = "OMPL RRTConnect + Ruckig"

    def __init__(self, time_limit: float = 5.0, simplify_rounds: int = 3, inflate: float = 1.1,
                 resolution: float = 0.002, max_splits: int = 7, seed: int = 1, angle_weight: float = 0.5):
        from ompl import util as ou

        ou.setLogLevel(ou.LogLevel.LOG_NONE)
        try:
            ou.RNG.setSeed(seed)
        except Exception:  # noqa: BLE001 - only once per process; later calls keep the first seed
            pass
        self.time_limit = time_limit
        self.simplify_rounds = simplify_rounds
        self.inflate = inflate
        self.resolution = resolution
        self.max_splits = max_splits
        self.angle_weight = angle_weight

    def _path(self, robot: Robot, req: PlanRequest, mode: Mode, x0: np.ndarray, x1: np.ndarray):
        from ompl import base as ob
        from ompl import geometric as og

        sigma = req.working_mode
        eps_a, eps_b = req.margins.det_a[mode] * self.inflate, req.margins.det_b[mode] * self.inflate
        rho0 = robot.ik(mode, x0, sigma)
        lab0 = robot.aspect_signs(mode, x0, rho0)
        coords = spec(mode).coords
        ai = spec(mode).angle_index
        lin = [i for i in range(3) if i != ai]  # the lengths; alpha (if any) is an SO2 subspace
        lo = [min(-1.0, x0[i], x1[i]) - 0.1 for i in lin]
        hi = [max(1.0, x0[i], x1[i]) + 0.1 for i in lin]
        rv = ob.RealVectorStateSpace(len(lin))
        bounds = ob.RealVectorBounds(len(lin))
        for k in range(len(lin)):
            bounds.setLow(k, float(lo[k]))
            bounds.setHigh(k, float(hi[k]))
        rv.setBounds(bounds)
        if ai is None:
            space = rv

            def to_pose(s) -> np.ndarray:
                return np.array([s[0], s[1], s[2]])

            def set_state(s, x) -> None:
                for i in range(3):
                    s[i] = float(x[i])
        else:
            space = ob.CompoundStateSpace()
            space.addSubspace(rv, 1.0)
            space.addSubspace(ob.SO2StateSpace(), self.angle_weight)

            def to_pose(s) -> np.ndarray:
                x = np.empty(3)
                x[lin[0]], x[lin[1]], x[ai] = s[0][0], s[0][1], s[1].value
                return x

            def set_state(s, x) -> None:
                s[0][0], s[0][1], s[1].value = float(x[lin[0]]), float(x[lin[1]]), float(wrap(x[ai]))
        ss = og.SimpleSetup(space)

        def valid(s) -> bool:
            x = to_pose(s)
            rho = robot.ik(mode, x, sigma)
            if not np.all(np.isfinite(rho)):
                return False
            da, db = robot.margins(mode, x, rho)
            if da < eps_a or db < eps_b:
                return False
            return bool(np.all(robot.aspect_signs(mode, x, rho) == lab0))

        ss.setStateValidityChecker(valid)
        si = ss.getSpaceInformation()
        si.setStateValidityCheckingResolution(self.resolution)
        st, gl = space.allocState(), space.allocState()
        set_state(st, x0)
        set_state(gl, x1)
        ss.setStartAndGoalStates(st, gl)
        ss.setPlanner(og.RRTConnect(si))
        status = ss.solve(self.time_limit)
        if not ss.haveExactSolutionPath():
            raise PlanningError(f"RRTConnect found no path in {self.time_limit:g} s ({status})")
        path = ss.getSolutionPath()
        simp = og.PathSimplifier(si)
        # OMPL 2's partialShortcutPath is 1.x's shortcutPath; every vertex left is a stop
        # (rest-to-rest pieces), so the rounds end with reduceVertices.
        for _ in range(self.simplify_rounds):
            simp.reduceVertices(path)
            simp.partialShortcutPath(path)
        simp.reduceVertices(path)
        simp.collapseCloseVertices(path)
        pts = np.array([to_pose(path.getState(k)) for k in range(path.getStateCount())])
        if ai is not None:  # alpha continuous along the path (SO2 interpolates the short way)
            pts[:, ai] = x0[ai] + np.concatenate([[0.0], np.cumsum(wrap(np.diff(pts[:, ai])))])
        del ss, path, simp
        return pts

    def __call__(self, pb: Problem) -> Outcome:
        t0 = time.perf_counter()
        robot, req = pb.robot, pb.request
        try:
            total = n_switches(robot, req) * req.transitions.dwell
            n_pieces = 0
            for mode, x0, x1 in pieces(robot, req):
                pts = self._path(robot, req, mode, np.asarray(x0, float), np.asarray(x1, float))
                stack = [(pts[k], pts[k + 1], 0) for k in range(len(pts) - 1)][::-1]
                while stack:
                    a, b, depth = stack.pop()
                    ra, rb = robot.ik(mode, a, req.working_mode), robot.ik(mode, b, req.working_mode)
                    if np.abs(rb - ra).max() < 1e-12:
                        continue
                    kn = ruckig_rest_to_rest(ra, rb, req.limits)
                    fails = check_piece(robot, req, mode, a, b, kn)
                    if fails:
                        if depth >= self.max_splits:
                            raise PlanningError(f"mode {int(mode)} piece still fails after {depth} "
                                                f"splits: " + "; ".join(fails[:2]))
                        m = 0.5 * (a + b)
                        stack += [(m, b, depth + 1), (a, m, depth + 1)]
                        continue
                    total += kn[0][-1]
                    n_pieces += 1
        except PlanningError as exc:
            return Outcome(False, time.perf_counter() - t0, error=str(exc))
        return Outcome(True, time.perf_counter() - t0, total, extra={"pieces": n_pieces})
