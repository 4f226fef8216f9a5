"""The time along a task-space path (`planner.model.path.Path`), jerk-limited.

The actuators follow rho(s) = IK(P(s)) for the path parameter s in [0, 1] (`path_functions`:
rho and its first three derivatives in s, by CasADi's differentiation of the symbolic IK).
The time law s(t) is piecewise-constant jerk in s (s''' constant on each of `KNOTS` equal
intervals of a free duration T), and through the chain rule

    rho' = r1 s',  rho'' = r1 s'' + r2 s'^2,  rho''' = r1 s''' + 3 r2 s' s'' + r3 s'^3

(r_k = d^k rho / ds^k) the actuators' velocity, acceleration and jerk limits are constraints on
(s, s', s'', s''') at every knot and interval midpoint: the jerk-limited time-optimal path
parameterisation written as a small NLP (IPOPT; TOPP-RA and its jerk-limited variants solve the
same problem by passes over a grid of s, which a jerk limit makes non-convex). It starts from
the baseline (`baseline_law`: the rest-to-rest polynomial s(tau) = 35 tau^4 - 84 tau^5 +
70 tau^6 - 20 tau^7 slowed down until every limit holds) and plans within `LIMIT_FACTOR` x the
limits (the constraints hold at the knots and midpoints only; the verifier checks the result
exactly).

The motion written is piecewise-constant jerk in rho on the output grid of dt
(`segment_on_path`): per actuator the C2 cubic spline through rho(s(t)) at the grid points
(a piecewise cubic with continuous acceleration is piecewise-constant jerk), at rest at both
stops (`_spline_moments`: the second and second-last points give way to v = 0 at the ends),
and a last least-squares change of the jerks that meets the goal's rho at rest to rounding.
Measured on mode4-line and a mode-2 quarter circle: within 5e-10 l of rho(s(t)) at 1 ms,
5e-8 l at 4 ms, 9e-7 l at 10 ms, between the rows too. Near a jump of the law's s''' the
spline's jerk overshoots the law's by up to ~10 %: `planner.compose.task_paths.time_path` then plans
the law again with that limit cut by the overshoot found. The verifier measures the
distance of the DK poses from the path (`Check.PATH`).
Units: lengths in the robot's unit, time in s.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from kinematics import Mode, Robot

from planner.model import jerk_profile
from planner.model.path import Path, PathKind
from planner.model.segment import SegmentResult

KNOTS = 80
"""Intervals of the time law's NLP."""
LIMIT_FACTOR = 0.98
"""The NLP plans within this fraction of each limit (the constraints hold at its knots and
midpoints; between them, and after the output grid's tracking, the rest is room)."""
MIN_INTERVALS = 4
"""Fewest grid intervals of a path's segment (the spline's end conditions need 4)."""
MAX_ITERATIONS = 300
"""IPOPT's iteration cap for the time law (a law that does not converge falls back to the baseline)."""
SMOOTH_WEIGHT = 1e-4
"""Weight of the time law's jerk term sum h (s'''/s'''_0)^2 against its duration (a tie-break:
among nearly equally fast laws the smoothest)."""


def _poly(tau: np.ndarray):
    """The rest-to-rest polynomial s(tau) on [0, 1] and its first three derivatives."""
    t = np.asarray(tau, float)
    s = 35 * t**4 - 84 * t**5 + 70 * t**6 - 20 * t**7
    d1 = 140 * t**3 - 420 * t**4 + 420 * t**5 - 140 * t**6
    d2 = 420 * t**2 - 1680 * t**3 + 2100 * t**4 - 840 * t**5
    d3 = 840 * t - 5040 * t**2 + 8400 * t**3 - 4200 * t**4
    return s, d1, d2, d3


@dataclass(frozen=True)
class PathFunctions:
    """rho(s) along a path and its derivatives: `derivatives` a CasADi Function (s, P) -> (rho,
    r1, r2, r3), each (3,), for every path of the mode and kind (P: `Path.parameters()`, here
    `params`); `numeric(s)` the same at s (m,), each (m, 3)."""

    path: Path
    derivatives: object
    params: np.ndarray
    sigma: tuple[int, int, int]
    robot: Robot

    def numeric(self, s: np.ndarray) -> tuple[np.ndarray, ...]:
        s = np.atleast_1d(np.asarray(s, float))
        with _BUILD_LOCK:  # a new CasADi Function (the map), built by one thread at a time
            f = self.derivatives.map(s.size)
        P = np.repeat(self.params[:, None], s.size, axis=1)
        return tuple(np.asarray(x).T for x in f(s[None, :], P))


_BUILD_LOCK = threading.RLock()
"""Held while CasADi builds a Function here (the caches' entries, a map): one thread at a time."""


def _rho_function(robot: Robot, mode: Mode, kind: PathKind, sigma: tuple[int, int, int], n_params: int):
    """`_rho_function_built` under the build lock."""
    with _BUILD_LOCK:
        return _rho_function_built(robot, mode, kind, sigma, n_params)


@lru_cache(maxsize=64)
def _rho_function_built(robot: Robot, mode: Mode, kind: PathKind, sigma: tuple[int, int, int], n_params: int):
    """(s, P) -> (rho, r1, r2, r3): the IK of `Path.pose_of` and its derivatives in s, built
    once per robot, mode, kind and working mode."""
    import casadi as ca  # noqa: PLC0415

    s = ca.SX.sym("s")
    P = ca.SX.sym("P", n_params)
    X = Path.pose_of(mode, kind, s, ca.vertsplit(P), ca)
    rho = robot.casadi(mode)["ik"](X, ca.DM(np.asarray(sigma, float)))
    r1 = ca.jacobian(rho, s)
    r2 = ca.jacobian(r1, s)
    r3 = ca.jacobian(r2, s)
    return ca.Function("rho_path", [s, P], [rho, r1, r2, r3])


def path_functions(robot: Robot, path: Path, sigma) -> PathFunctions:
    """`PathFunctions` of `path` for `robot` in working mode sigma (3,)."""
    params = path.parameters()
    sig = tuple(int(x) for x in np.asarray(sigma, float))
    return PathFunctions(path, _rho_function(robot, path.mode, path.kind, sig, params.size), params, sig, robot)


def _rates(fn: PathFunctions, s, sd, sdd, sddd):
    """rho's velocity, acceleration and jerk (m, 3) along the law (s, s', s'', s''') (m,)."""
    _, r1, r2, r3 = fn.numeric(s)
    sd, sdd, sddd = (np.asarray(x, float)[:, None] for x in (sd, sdd, sddd))
    return r1 * sd, r1 * sdd + r2 * sd**2, r1 * sddd + 3 * r2 * sd * sdd + r3 * sd**3


def baseline_law(fn: PathFunctions, limits, samples: int = 2001) -> float:
    """The baseline's duration T (s): s(t) = poly(t / T) (module doc) with the least T at which
    |rho'| <= v_max, |rho''| <= a_max, |rho'''| <= j_max at `samples` points (a time scaling:
    velocity / T, acceleration / T^2, jerk / T^3)."""
    tau = np.linspace(0.0, 1.0, samples)
    s, d1, d2, d3 = _poly(tau)
    v, a, j = _rates(fn, s, d1, d2, d3)
    V, A, J = (np.asarray(x, float) for x in (limits.max_velocity, limits.max_acceleration, limits.max_jerk))
    return float(max(np.max(np.abs(v) / V), math.sqrt(np.max(np.abs(a) / A)), np.cbrt(np.max(np.abs(j) / J))))


def va_bound(fn: PathFunctions, limits, samples: int = 2001) -> float:
    """Duration (s) of the time-optimal law along the path under the velocity and acceleration
    limits only (no jerk limit): the classical phase-plane passes over b = s'^2 on a grid of s
    (the maximum velocity curve, a forward pass at the largest s'' and a backward pass at the
    smallest); a lower bound of every jerk-limited law (to the grid's resolution)."""
    s = np.linspace(0.0, 1.0, samples)
    ds = s[1] - s[0]
    _, r1, r2, _ = fn.numeric(s)
    V = np.asarray(limits.max_velocity, float)
    A = np.asarray(limits.max_acceleration, float)

    def u_range(k, b):
        lo, hi = -np.inf, np.inf
        for i in range(3):
            a1, a2 = r1[k, i], r2[k, i]
            if abs(a1) < 1e-12:
                continue
            x, y = (-A[i] - a2 * b) / a1, (A[i] - a2 * b) / a1
            lo, hi = max(lo, min(x, y)), min(hi, max(x, y))
        return lo, hi

    with np.errstate(divide="ignore"):
        mvc = np.min(np.where(np.abs(r1) > 1e-12, V**2 / r1**2, np.inf), axis=1)
    for k in range(samples):  # the acceleration's own limit on b: the largest b with a u range
        lo_b, hi_b = 0.0, mvc[k] if np.isfinite(mvc[k]) else 1e6
        if u_range(k, hi_b)[0] <= u_range(k, hi_b)[1]:
            continue
        for _ in range(60):
            mid = 0.5 * (lo_b + hi_b)
            lo, hi = u_range(k, mid)
            lo_b, hi_b = (mid, hi_b) if lo <= hi else (lo_b, mid)
        mvc[k] = lo_b
    fwd = np.zeros(samples)
    for k in range(samples - 1):
        u = u_range(k, fwd[k])[1]
        fwd[k + 1] = min(mvc[k + 1], max(fwd[k] + 2 * ds * u, 0.0))
    b = np.zeros(samples)
    for k in range(samples - 2, -1, -1):
        u = u_range(k + 1, b[k + 1])[0]
        b[k] = min(fwd[k], max(b[k + 1] - 2 * ds * u, 0.0))
    v = np.sqrt(np.maximum(b, 0.0))
    return float(np.sum(2 * ds / np.maximum(v[:-1] + v[1:], 1e-300)))


@dataclass(frozen=True)
class TimeLaw:
    """s(t) piecewise-constant jerk: knot times t (N + 1,), knot states s, s', s'' (N + 1,),
    jerks (N,); duration T (s); `solver`: how it was found ('ipopt' or 'baseline')."""

    t: np.ndarray
    s: np.ndarray
    sd: np.ndarray
    sdd: np.ndarray
    sddd: np.ndarray
    solver: str

    @property
    def T(self) -> float:
        return float(self.t[-1])

    def at(self, t: np.ndarray):
        """(s, s', s'', s''') at times t (m,) in [0, T]."""
        col = lambda x: np.repeat(np.asarray(x, float)[:, None], 3, 1)  # noqa: E731 (jerk_profile is 3-wide)
        out = jerk_profile.evaluate(self.t, col(self.s), col(self.sd), col(self.sdd), col(self.sddd),
                                    np.clip(t, 0.0, self.T))
        return tuple(x[:, 0] for x in out)

    def stretched(self, T: float) -> "TimeLaw":
        """The same law played in duration T >= self.T (slower: s'/k, s''/k^2, s'''/k^3)."""
        k = T / self.T
        return TimeLaw(self.t * k, self.s, self.sd / k, self.sdd / k**2, self.sddd / k**3, self.solver)


def _baseline_knots(T: float, n: int) -> TimeLaw:
    t = np.linspace(0.0, T, n + 1)
    s, d1, d2, _ = _poly(t / T)
    law = TimeLaw(t, s, d1 / T, d2 / T**2, np.zeros(n), "baseline")
    # the knot jerks that carry the states from knot to knot best: the mean of s''' over each interval
    sddd = np.diff(law.sdd) / np.diff(t)
    p, v, a = jerk_profile.integrate(np.zeros(3), np.zeros(3), np.zeros(3), np.repeat(sddd[:, None], 3, 1),
                                     np.diff(t))
    return TimeLaw(t, p[:, 0], v[:, 0], a[:, 0], sddd, "baseline")


def _law_solver(robot: Robot, mode: Mode, kind: PathKind, sigma: tuple[int, int, int], n_params: int, n: int):
    """`_law_solver_built` under the build lock."""
    with _BUILD_LOCK:
        return _law_solver_built(robot, mode, kind, sigma, n_params, n)


@lru_cache(maxsize=32)
def _law_solver_built(robot: Robot, mode: Mode, kind: PathKind, sigma: tuple[int, int, int], n_params: int, n: int):
    """The time law's NLP (module doc) for every path of a mode and kind, n intervals: an
    IPOPT nlpsol whose parameters are the path's (`Path.parameters`), the scaled limits
    (V T0, A T0^2, J T0^3, each (3,)) and the jerk scale u0 of the smoothing term. Variables
    (T / T0; s, ds/dt T0, d2s/dt2 T0^2 (n + 1 each); d3s/dt3 T0^3 (n)): time scaled by the
    baseline's T0, so every one is O(1). Built once per process and structure (0.5 s)."""
    import casadi as ca  # noqa: PLC0415

    fn = _rho_function(robot, mode, kind, sigma, n_params)
    par = ca.SX.sym("par", n_params + 10)
    P, V, A, J, u0 = par[:n_params], par[n_params:n_params + 3], par[n_params + 3:n_params + 6], \
        par[n_params + 6:n_params + 9], par[n_params + 9]
    Ts = ca.SX.sym("T")
    S, D, D2, U = ca.SX.sym("s", n + 1), ca.SX.sym("sd", n + 1), ca.SX.sym("sdd", n + 1), ca.SX.sym("u", n)
    h = Ts / n
    g, lbg, ubg = [], [], []

    def add(expr, lo, hi):
        g.append(expr)
        lbg.extend([lo] * expr.numel())
        ubg.extend([hi] * expr.numel())

    def limits_at(s, sd, sdd, u):
        _, r1, r2, r3 = fn(s, P)
        add((r1 * sd) / V, -1.0, 1.0)
        add((r1 * sdd + r2 * sd**2) / A, -1.0, 1.0)
        add((r1 * u + 3 * r2 * sd * sdd + r3 * sd**3) / J, -1.0, 1.0)

    for k in range(n):
        # the exact integration of a constant third derivative of s over the interval
        add(S[k + 1] - (S[k] + h * D[k] + h**2 / 2 * D2[k] + h**3 / 6 * U[k]), 0.0, 0.0)
        add(D[k + 1] - (D[k] + h * D2[k] + h**2 / 2 * U[k]), 0.0, 0.0)
        add(D2[k + 1] - (D2[k] + h * U[k]), 0.0, 0.0)
        limits_at(S[k], D[k], D2[k], U[k])
        limits_at(S[k + 1], D[k + 1], D2[k + 1], U[k])
        hm = h / 2
        limits_at(S[k] + hm * D[k] + hm**2 / 2 * D2[k] + hm**3 / 6 * U[k],
                  D[k] + hm * D2[k] + hm**2 / 2 * U[k], D2[k] + hm * U[k], U[k])
    x = ca.vertcat(Ts, S, D, D2, U)
    f = Ts + SMOOTH_WEIGHT * ca.sumsqr(U / u0) * h
    solver = ca.nlpsol("path_law", "ipopt", {"x": x, "p": par, "f": f, "g": ca.vertcat(*g)},
                       {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-9,
                        "ipopt.max_iter": MAX_ITERATIONS, "ipopt.hessian_approximation": "limited-memory"})
    return solver, np.array(lbg), np.array(ubg)


def optimal_law(fn: PathFunctions, limits, *, knots: int = KNOTS, factor=LIMIT_FACTOR) -> TimeLaw:
    """The jerk-limited time-optimal law (module doc), within `factor` x the limits (a number,
    or 3: the velocity's, the acceleration's and the jerk's); the baseline (time-scaled to the
    same factors) when IPOPT fails."""
    fv, fa, fj = np.broadcast_to(np.asarray(factor, float), (3,))
    V, A, J = (np.asarray(x, float) * f for x, f in ((limits.max_velocity, fv), (limits.max_acceleration, fa),
                                                      (limits.max_jerk, fj)))
    T0 = baseline_law(fn, type("L", (), {"max_velocity": V, "max_acceleration": A, "max_jerk": J})())
    n = knots
    guess = _baseline_knots(T0, n)
    path = fn.path
    solver, lbg, ubg = _law_solver(fn.robot, path.mode, path.kind, fn.sigma, fn.params.size, n)
    u0 = max(float(np.abs(guess.sddd).max()) * T0**3, 1.0)
    par = np.concatenate([fn.params, V * T0, A * T0**2, J * T0**3, [u0]])
    lbx = np.concatenate([[0.05], np.zeros(n + 1), np.zeros(n + 1), np.full(n + 1, -np.inf), np.full(n, -np.inf)])
    ubx = np.concatenate([[10.0], np.ones(n + 1), np.full(n + 1, np.inf), np.full(n + 1, np.inf), np.full(n, np.inf)])
    lbx[1] = ubx[1] = 0.0  # s at the ends
    lbx[1 + n] = ubx[1 + n] = 1.0
    for base in (1 + (n + 1), 1 + 2 * (n + 1)):  # s', s'' = 0 at both ends
        for k in (0, n):
            lbx[base + k] = ubx[base + k] = 0.0
    x0 = np.concatenate([[1.0], guess.s, guess.sd * T0, guess.sdd * T0**2, guess.sddd * T0**3])
    from planner.optimiser.nlp import IPOPT_LOCK  # noqa: PLC0415
    with IPOPT_LOCK:  # one solver per structure, shared by threads; its stats() are its last call's; MUMPS
        sol = solver(x0=x0, p=par, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
        ok = solver.stats()["success"]
    if not ok:
        return guess
    z = np.asarray(sol["x"]).ravel()
    T = float(z[0]) * T0
    t = np.linspace(0.0, T, n + 1)
    sddd = z[1 + 3 * (n + 1):] / T0**3
    # the states again from the jerks (the solver's equalities hold to its tolerance)
    p, v, a = jerk_profile.integrate(np.zeros(3), np.zeros(3), np.zeros(3), np.repeat(sddd[:, None], 3, 1),
                                     np.diff(t))
    return TimeLaw(t, p[:, 0], v[:, 0], a[:, 0], sddd, "ipopt")


def segment_on_path(fn: PathFunctions, law: TimeLaw, robot: Robot, *, dt: float) -> SegmentResult:
    """The actuators' motion along the path with the law stretched to whole intervals of dt,
    as piecewise-constant jerk on that grid (module doc): knots k dt, X the path's poses at
    the knots (the DK reference), at rest at both ends, rho at the ends the path's IK."""
    n = max(MIN_INTERVALS, math.ceil(law.T / dt - 1e-9))
    law = law.stretched(n * dt)
    tg = np.arange(n + 1) * dt
    s = law.at(tg)[0]
    s[0], s[-1] = 0.0, 1.0
    rho_d = fn.numeric(s)[0]
    jerks = np.diff(_spline_moments(rho_d, dt), axis=0) / dt
    # meet the end state exactly: the least-norm change of the jerks (p, v, a at the end are
    # linear in them), twice (the second takes the first's rounding)
    m = (n - 1 - np.arange(n)) * dt  # time from the end of interval q to the end
    E = np.vstack([dt**3 / 6 + dt * dt / 2 * m + dt * m * m / 2, dt * dt / 2 + dt * m, np.full(n, dt)])
    for _ in range(2):
        p, v, a = jerk_profile.integrate(rho_d[0], np.zeros(3), np.zeros(3), jerks, np.full(n, dt))
        miss = np.stack([rho_d[-1] - p[-1], -v[-1], -a[-1]])  # (3 states, 3 actuators)
        jerks += E.T @ np.linalg.solve(E @ E.T, miss)
    p, v, a = jerk_profile.integrate(rho_d[0], np.zeros(3), np.zeros(3), jerks, np.full(n, dt))
    p[-1], v[-1], a[-1] = rho_d[-1], 0.0, 0.0
    return SegmentResult(fn.path.mode, tg, fn.path.pose(s), p, v, a, jerks, time_optimal=False)


def tracking_error(fn: PathFunctions, seg: SegmentResult) -> float:
    """Largest |rho - rho(s(t))| at the knots (robot's unit), against the path's IK at the
    knots' path parameters recovered from X (a diagnostic for tests and the benchmark)."""
    s, _ = fn.path.nearest(seg.X, np.ones(3))
    return float(np.abs(fn.numeric(s)[0] - seg.rho).max())


def _spline_moments(rho: np.ndarray, h: float) -> np.ndarray:
    """The accelerations M (n + 1, 3) at the knots of the C2 piecewise cubic (piecewise-constant
    jerk) on the uniform grid of step h that starts and ends at rest (v = a = 0) at rho[0] and
    rho[-1] and passes rho[k] at every knot but the second and the second-last (whose positions
    the two end conditions v = 0 decide instead): the spline equations
    h/6 M[k-1] + 2h/3 M[k] + h/6 M[k+1] = (rho[k+1] - 2 rho[k] + rho[k-1]) / h, with M[0] = M[n] = 0
    and rho[1] = rho[0] + h^2 M[1] / 6 (v = 0 at the start; likewise at the end) substituted,
    a tridiagonal system solved by the Thomas algorithm. rho (n + 1, 3), n >= 4."""
    n = len(rho) - 1
    m = n - 1  # unknowns M[1] .. M[n-1]
    sub = np.full(m, h / 6)
    dia = np.full(m, 2 * h / 3)
    sup = np.full(m, h / 6)
    rhs = (rho[2:] - 2 * rho[1:-1] + rho[:-2]) / h  # rows k = 1 .. n-1
    # rho[1] and rho[n-1] are unknowns: row 1 and row n-1 change, rows 2 and n-2 lose M[1], M[n-1]
    rhs[0] = (rho[2] - rho[0]) / h
    dia[0] = h
    rhs[1] = (rho[3] - 2 * rho[2] + rho[0]) / h
    sub[1] = 0.0
    rhs[-1] = (rho[n - 2] - rho[n]) / h
    dia[-1] = h
    rhs[-2] = (rho[n] - 2 * rho[n - 2] + rho[n - 3]) / h
    sup[-2] = 0.0
    c, d = np.empty(m), np.empty((m, 3))
    c[0], d[0] = sup[0] / dia[0], rhs[0] / dia[0]
    for k in range(1, m):
        w = dia[k] - sub[k] * c[k - 1]
        c[k] = sup[k] / w
        d[k] = (rhs[k] - sub[k] * d[k - 1]) / w
    M = np.zeros((n + 1, 3))
    M[m] = d[m - 1]
    for k in range(m - 2, -1, -1):
        d[k] -= c[k] * d[k + 1]
    M[1:n] = d
    return M
