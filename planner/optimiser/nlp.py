"""The trajectory-optimisation NLP (CasADi SX) for a chain of segments: IPOPT solves it as built,
fatrop its stage-ordered form (planner.optimiser.stages).

Problem statement, once per (robot, route signature, knots): each segment s moves the robot
in one mode from rest to rest on N_s intervals of piecewise-constant jerk with free duration
T_s. The closed chain is enforced at every knot by F(X_k, rho_k) = 0 with the platform pose
X_k as decision variables (docs/design.md says why). Margins are sign-consistent:
  s_A det A >= eps_A, s_f f >= 0 for every det A factor f, sigma_i B_ii >= 0, s_B det B >= eps_B,
where s_A, s_f are the signs at the segment's start (its aspect) and sigma the working mode;
|det A| is never used (it would let a solution jump a singularity between two knots).
Segments are joined at nodes: stops (fixed poses, parameters) or switch poses on a transition
manifold whose free coordinates are decision variables, shared by the two segments, both at
rest; or pass-through waypoints (`NodeKind.PASS`): the pose fixed (a parameter, as a stop's:
the verifier's pass tolerance, 1e-7 l, is a numerical one), the actuators' velocity and
acceleration there free but the same at the end of one segment and the start of the next (the
rows `node{n}_pass`; the position is the same by the closure F = 0 at the one pose and the
working mode, so that no redundant row makes the constraints' Jacobian rank-deficient).
Everything that changes between requests (stops, limits, margins, signs, weights) is a
parameter or a variable bound, so a problem is built once and cached. A built problem is
immutable: it keeps no solution (a warm start is the caller's `WarmStart`, passed in and
returned), `with_constraint` / `with_cost` return a new problem, and the solvers it builds
lazily are built once under a lock and called under one (see `ChainProblem.call`).
Velocity, acceleration and jerk are variables scaled by their limits, so the limits are
simple bounds (-1, 1) that IPOPT handles without constraint rows.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from kinematics import FULL_COORDS, Mode, Robot, spec

from planner.model.motion import NodeKind
from planner.model.properties import KINEMATIC_BOUNDS, Bound, Sign

IPOPT_OPTIONS = {
    "print_time": False,
    "record_time": True,  # t_wall_total etc. in the solver's stats, which plans report
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "ipopt.max_iter": 300,
    "ipopt.tol": 1e-9,
    "ipopt.constr_viol_tol": 1e-10,
    "ipopt.mu_strategy": "adaptive",
    "ipopt.fast_step_computation": "yes",
}


WARM_START_OPTIONS = {
    "ipopt.warm_start_init_point": "yes",
    "ipopt.mu_init": 1e-6,
    "ipopt.warm_start_bound_push": 1e-9,
    "ipopt.warm_start_bound_frac": 1e-9,
    "ipopt.warm_start_slack_bound_push": 1e-9,
    "ipopt.warm_start_slack_bound_frac": 1e-9,
    "ipopt.warm_start_mult_bound_push": 1e-9,
}
"""IPOPT options for re-solving from the previous solution (replanning a nearby request)."""

IPOPT_LOCK = threading.Lock()
"""Held around every IPOPT solve in the process: its linear solver MUMPS is not thread-safe,
not even across solver instances (coin-or/Ipopt#733; casadi/casadi#3456: IPOPT nlpsol in
CasADi's thread map crashes in MUMPS)."""

MAX_ANGLE_STEP = np.pi / 4
"""Largest change of alpha between two knots, rad."""


@dataclass(frozen=True)
class Signature:
    """What a built problem depends on: modes of the segments, the kind of each inner node
    (`NodeKind`: STOP, SWITCH or PASS), knots per segment, and the zero coordinates of each
    switch node."""

    modes: tuple[Mode, ...]
    nodes: tuple[NodeKind, ...]  # inner nodes, len = len(modes) - 1
    knots: tuple[int, ...]
    switch_zero: tuple[tuple[str, ...], ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "nodes", tuple(NodeKind(k) for k in self.nodes))  # a misspelt kind fails


class _Packer:
    """Collects symbols (decision variables or parameters) into one vector."""

    def __init__(self, prefix: str):
        self.prefix = prefix
        self.parts: list[ca.SX] = []
        self.slices: dict[str, slice] = {}
        self.size = 0

    def new(self, name: str, rows: int, cols: int = 1) -> ca.SX:
        sym = ca.SX.sym(f"{self.prefix}{name}", rows, cols)
        self.slices[name] = slice(self.size, self.size + rows * cols)
        self.size += rows * cols
        self.parts.append(ca.vec(sym))
        return sym

    def vector(self) -> ca.SX:
        return ca.vertcat(*self.parts)


@dataclass
class SegmentVars:
    """Symbols of one segment: X, rho, v, a (3, N+1), jerk (3, N), T; `key` names their slots."""

    mode: Mode
    N: int
    key: str
    X: ca.SX
    rho: ca.SX
    v: ca.SX
    a: ca.SX
    j: ca.SX
    T: ca.SX


@dataclass(frozen=True)
class WarmStart:
    """A solution of a `ChainProblem` to re-solve from: primal x and the multipliers of every
    row of g (lam_g) and of the bounds (lam_x), read-only arrays. It belongs to whoever solved
    (the problem keeps none), so that a result never depends on what was solved before."""

    x: np.ndarray
    lam_g: np.ndarray
    lam_x: np.ndarray

    def __post_init__(self):
        for name in ("x", "lam_g", "lam_x"):
            a = np.array(getattr(self, name), float).ravel()  # a copy: the caller's array stays the caller's
            a.setflags(write=False)
            object.__setattr__(self, name, a)


class LazyCache:
    """CasADi objects derived from an immutable problem, each built once on first use under a
    lock (two threads asking at once get the same object), with a lock of its own for calls.
    `max_items` (None: no limit) bounds how many are kept: the oldest built is dropped first (a
    caller holding it keeps using it)."""

    def __init__(self, max_items: int | None = None):
        self._lock = threading.RLock()
        self._items: dict = {}
        self._max = max_items

    def get(self, key, make):
        with self._lock:
            if key not in self._items:
                if self._max is not None and len(self._items) >= self._max:
                    del self._items[next(iter(self._items))]
                self._items[key] = make()
            return self._items[key]


def locked_call(function: ca.Function, lock, **args) -> tuple[dict, dict]:
    """(outputs, stats) of one call of an nlpsol Function, both under `lock`: CasADi evaluates
    a Function from several threads in separate memory objects, but `stats()` reads memory 0,
    whichever call that was, and a solver's own state need not be thread-safe (one fatrop
    instance from several threads gives inconsistent results, meco-group/fatrop#21)."""
    with lock:
        out = function(**args)
        return out, function.stats()


@dataclass(frozen=True, eq=False)
class ChainProblem:
    """A built NLP for one `Signature` (see module docstring); solved by `planner.optimiser.solve`.
    Immutable (module docstring): cached problems are shared by every plan and thread."""

    robot: Robot
    signature: Signature
    segments: tuple[SegmentVars, ...]
    x: _Packer
    p: _Packer
    g: tuple[ca.SX, ...]
    lbg: tuple[np.ndarray, ...]
    ubg: tuple[np.ndarray, ...]
    objective: ca.SX
    switch_free: tuple[tuple[str, ...], ...]
    g_slices: dict[str, slice] = field(default_factory=dict)  # named rows of g
    extra_cost: ca.SX = field(default_factory=lambda: ca.SX(0.0))
    n_built: int = -1  # blocks of g from `build` (the rest are a user's `with_constraint`)
    # Solvers and other solvers' data (planner.optimiser.stages), built lazily; a new problem
    # (`with_constraint`, `with_cost`) starts with an empty one.
    cache: LazyCache = field(default_factory=LazyCache, init=False, repr=False, compare=False)

    def with_constraint(self, expr: ca.SX, lb: float = 0.0, ub: float = np.inf) -> ChainProblem:
        """A new problem with lb <= expr <= ub (element-wise) added, expr built from this
        problem's symbols (this one is unchanged)."""
        expr = ca.vec(ca.SX(expr))
        lo = np.broadcast_to(np.asarray(lb, float), (expr.numel(),)).copy()
        hi = np.broadcast_to(np.asarray(ub, float), (expr.numel(),)).copy()
        return replace(self, g=(*self.g, expr), lbg=(*self.lbg, lo), ubg=(*self.ubg, hi))

    def with_cost(self, expr: ca.SX) -> ChainProblem:
        """A new problem with a scalar term added to the objective (this one is unchanged)."""
        return replace(self, extra_cost=self.extra_cost + expr)

    @property
    def customised(self) -> bool:
        """Whether a user added constraints or costs to the built problem."""
        return len(self.g) != self.n_built or not (self.extra_cost.is_constant()
                                                   and float(self.extra_cost) == 0.0)

    def rows(self, *, stroke: bool) -> np.ndarray:
        """Indices of the rows of g a solver gets: without a stroke the rho_mid rows (bounds
        -inf, inf) are dropped."""
        n = sum(e.numel() for e in self.g)
        keep = np.ones(n, bool)
        if not stroke:
            for name, sl in self.g_slices.items():
                if name.endswith("rho_mid"):
                    keep[sl] = False
        return np.flatnonzero(keep)

    def has_stroke(self, lbg: np.ndarray, ubg: np.ndarray) -> bool:
        """Whether the rho_mid rows have a finite bound (a stroke) in these bounds of g."""
        return any(np.isfinite(lbg[sl]).any() or np.isfinite(ubg[sl]).any()
                   for name, sl in self.g_slices.items() if name.endswith("rho_mid"))

    def solver(self, *, warm: bool = False, stroke: bool = True, max_iter: int | None = None,
               max_wall_time: float | None = None) -> ca.Function:
        """IPOPT for this NLP (rows `rows(stroke=stroke)`); `warm` starts from given primal and dual
        values (the previous solution) with a small barrier parameter instead of IPOPT's cold
        initialisation; `max_iter` replaces IPOPT_OPTIONS' iteration cap, `max_wall_time` (s)
        bounds a solve's wall time (None: no bound). Built once per (warm, stroke, max_iter,
        max_wall_time); call it through `call`."""
        cap = None if max_iter is None or int(max_iter) == IPOPT_OPTIONS["ipopt.max_iter"] else int(max_iter)
        wall = None if max_wall_time is None else float(max_wall_time)

        def make():
            g = ca.vertcat(*self.g)
            nlp = {"x": self.x.vector(), "p": self.p.vector(),
                   "f": self.objective + self.extra_cost, "g": g[self.rows(stroke=stroke).tolist()]}
            opts = dict(IPOPT_OPTIONS, **(WARM_START_OPTIONS if warm else {}))
            if cap is not None:
                opts["ipopt.max_iter"] = cap
            if wall is not None:
                opts["ipopt.max_wall_time"] = wall
            name = (f"mmpr_{'_'.join(str(int(m)) for m in self.signature.modes)}_"
                    f"{'warm' if warm else 'cold'}{'' if stroke else '_nostroke'}")
            return ca.nlpsol(name, "ipopt", nlp, opts)

        return self.cache.get(("ipopt", warm, stroke) + (() if cap is None and wall is None else (cap, wall)),
                              make)

    def call(self, *, warm: bool, stroke: bool, max_iter: int | None = None, max_wall_time: float | None = None,
             **args) -> tuple[dict, dict]:
        """(outputs, stats) of IPOPT (`solver(warm=..., stroke=..., max_iter=..., max_wall_time=...)`)
        on the nlpsol inputs `args`, under `IPOPT_LOCK` (see there and `locked_call`)."""
        return locked_call(self.solver(warm=warm, stroke=stroke, max_iter=max_iter, max_wall_time=max_wall_time),
                           IPOPT_LOCK, **args)

    @property
    def bounds_g(self) -> tuple[np.ndarray, np.ndarray]:
        return np.concatenate(self.lbg), np.concatenate(self.ubg)


def _node_pose(full: list, mode: Mode) -> ca.SX:
    return ca.vertcat(*[full[i] for i in spec(mode).index])


def build(robot: Robot, sig: Signature) -> ChainProblem:
    """Build the NLP of a route signature (not solved; see `planner.optimiser.solve.solve`)."""
    x, p = _Packer("x_"), _Packer("p_")
    g: list[ca.SX] = []
    lbg: list[np.ndarray] = []
    ubg: list[np.ndarray] = []

    g_slices: dict[str, slice] = {}

    def constrain(expr, lb, ub, name: str | None = None):
        expr = ca.vec(expr)
        if name is not None:
            start = sum(e.numel() for e in g)
            g_slices[name] = slice(start, start + expr.numel())
        g.append(expr)
        lbg.append(np.full(expr.numel(), lb))
        ubg.append(np.full(expr.numel(), ub))

    vmax, amax, jmax = p.new("vmax", 3), p.new("amax", 3), p.new("jmax", 3)
    sigma = p.new("sigma", 3)
    weight = p.new("weight", 1)
    segments = []
    for s, (mode, N) in enumerate(zip(sig.modes, sig.knots)):
        segments.append(_segment(robot, mode, N, f"s{s}_", x, p, constrain, vmax, amax, jmax, sigma))

    switch_free: list[tuple[str, ...]] = []
    kinds = (NodeKind.STOP, *sig.nodes, NodeKind.STOP)
    zero_iter = iter(sig.switch_zero)
    n_stop = n_pass = 0
    for n, kind in enumerate(kinds):
        before = segments[n - 1] if n > 0 else None
        after = segments[n] if n < len(segments) else None
        if kind is NodeKind.STOP:
            pose = p.new(f"stop{n_stop}", 3)
            n_stop += 1
            if before is not None:
                constrain(before.X[:, -1] - pose, 0.0, 0.0, f"node{n}_before")
            if after is not None:
                constrain(after.X[:, 0] - pose, 0.0, 0.0, f"node{n}_after")
        elif kind is NodeKind.PASS:
            if before.mode != after.mode:
                raise ValueError(f"node {n}: a pass-through node joins segments of one mode, not "
                                 f"{int(before.mode)} and {int(after.mode)}")
            pose = p.new(f"pass{n_pass}", 3)
            n_pass += 1
            constrain(before.X[:, -1] - pose, 0.0, 0.0, f"node{n}_before")
            constrain(after.X[:, 0] - pose, 0.0, 0.0, f"node{n}_after")
            # v and a in units of their limits (rows of order 1)
            constrain(ca.vertcat((after.v[:, 0] - before.v[:, -1]) / vmax,
                                 (after.a[:, 0] - before.a[:, -1]) / amax), 0.0, 0.0, f"node{n}_pass")
        else:
            zero = next(zero_iter)
            free = tuple(c for c in FULL_COORDS if c not in zero)
            q = x.new(f"switch{len(switch_free)}", len(free))
            switch_free.append(free)
            full = [ca.SX(0.0)] * len(FULL_COORDS)
            for i, c in enumerate(free):
                full[FULL_COORDS.index(c)] = q[i]
            constrain(before.X[:, -1] - _node_pose(full, before.mode), 0.0, 0.0, f"node{n}_before")
            constrain(after.X[:, 0] - _node_pose(full, after.mode), 0.0, 0.0, f"node{n}_after")

    total_time = sum(s.T for s in segments)
    smooth = sum(s.T / s.N * ca.sumsqr(s.j / ca.repmat(jmax, 1, s.N)) / 3.0 for s in segments)
    objective = total_time + weight * smooth
    return ChainProblem(robot, sig, tuple(segments), x, p, tuple(g), tuple(lbg), tuple(ubg), objective,
                        tuple(switch_free), g_slices, n_built=len(g))


def _segment(robot: Robot, mode: Mode, N: int, key: str, x: _Packer, p: _Packer, constrain,
             vmax, amax, jmax, sigma) -> SegmentVars:
    model = robot.model(mode)
    k = model.n_det_a_factors
    X = x.new(key + "X", 3, N + 1)
    rho = x.new(key + "rho", 3, N + 1)
    vs = x.new(key + "v", 3, N + 1)  # scaled by vmax: bounds (-1, 1)
    as_ = x.new(key + "a", 3, N + 1)
    js = x.new(key + "j", 3, N)
    T = x.new(key + "T", 1)
    V = vs * ca.repmat(vmax, 1, N + 1)
    A = as_ * ca.repmat(amax, 1, N + 1)
    J = js * ca.repmat(jmax, 1, N)
    h = T / N
    constrain(rho[:, 1:] - (rho[:, :-1] + h * V[:, :-1] + h**2 / 2 * A[:, :-1] + h**3 / 6 * J), 0.0, 0.0,
              key + "rho_dyn")
    constrain(V[:, 1:] - (V[:, :-1] + h * A[:, :-1] + h**2 / 2 * J), 0.0, 0.0, key + "v_dyn")
    constrain(A[:, 1:] - (A[:, :-1] + h * J), 0.0, 0.0, key + "a_dyn")
    # rho half-way through each interval: the stroke is imposed there too (bounds set per
    # request), since a cubic can overshoot between knots.
    rho_mid = rho[:, :-1] + h / 2 * V[:, :-1] + h**2 / 8 * A[:, :-1] + h**3 / 48 * J
    constrain(rho_mid, -np.inf, np.inf, name=key + "rho_mid")

    ai = model.spec.angle_index
    if ai is not None:
        # F is 2 pi-periodic in alpha: without this, alpha could jump by 2 pi between knots
        # and the chosen way round (short or long) would mean nothing.
        constrain(X[ai, 1:] - X[ai, :-1], -MAX_ANGLE_STEP, MAX_ANGLE_STEP, key + "angle_step")
    fn = model.functions
    constrain(fn["F"].map(N + 1)(X, rho), 0.0, 0.0, key + "F")
    sign_a, sign_f = p.new(key + "sign_a", 1), p.new(key + "sign_f", k)
    eps_a, eps_b = p.new(key + "eps_a", 1), p.new(key + "eps_b", 1)
    _kinematic_rows(fn, N, key, X, rho, constrain, signs={Sign.ASPECT: (sign_f, sign_a), Sign.WORKING_MODE: (
        sigma, sigma[0] * sigma[1] * sigma[2])}, margins={Bound.DET_A: eps_a, Bound.DET_B: eps_b}, n_factors={
        Sign.ASPECT: k, Sign.WORKING_MODE: 3})
    return SegmentVars(mode, N, key, X, rho, V, A, J, T)


def _kinematic_rows(fn: dict, N: int, key: str, X, rho, constrain, *, signs: dict, margins: dict,
                    n_factors: dict) -> None:
    """The rows of `KINEMATIC_BOUNDS` on the N + 1 knots: sign * quantity (- margin) >= 0, named
    key + quantity. signs: per `Sign`, (the per-factor signs (n,), their product)."""
    for row in KINEMATIC_BOUNDS:
        if row.per_factor and n_factors[row.sign] == 1 and any(b.factors is row.check for b in KINEMATIC_BOUNDS):
            continue  # one factor: the product's row holds it
        value = fn[row.quantity].map(N + 1)(X, rho)
        per, product = signs[row.sign]
        expr = (ca.repmat(per, 1, N + 1) if row.per_factor else product) * value
        if row.bound is not Bound.POSITIVE:
            expr = expr - margins[row.bound]
        constrain(expr, 0.0, np.inf, key + row.quantity)
