"""The trajectory-optimisation NLP (CasADi Opti + IPOPT) for a chain of segments.

Problem statement, once per (robot, route signature, knots): each segment s moves the robot
in one mode from rest to rest on N_s intervals of piecewise-constant jerk with free duration
T_s. The closed chain is enforced at every knot by F(X_k, rho_k) = 0 with the platform pose
X_k as decision variables (docs/design.md says why). Margins are sign-consistent:
  s_A det A >= eps_A, s_f f >= 0 for every det A factor f, sigma_i B_ii >= 0, s_B det B >= eps_B,
where s_A, s_f are the signs at the segment's start (its aspect) and sigma the working mode;
|det A| is never used (it would let a solution jump a singularity between two knots).
Segments are joined at nodes: stops (fixed poses, parameters) or switch poses on a transition
manifold whose free coordinates are decision variables, shared by the two segments.
Everything that changes between requests (stops, limits, margins, signs, weights) is a
parameter, so a problem is built once, cached, and warm-started.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from kinematics import FULL_COORDS, Mode, Robot, manifold, spec

STROKE_NONE = 1e3
"""Stroke bound used when the request has none (a parameter cannot be infinite)."""

IPOPT_OPTIONS = {
    "expand": True,
    "print_time": False,
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "ipopt.max_iter": 400,
    "ipopt.tol": 1e-9,
    "ipopt.constr_viol_tol": 1e-10,
    "ipopt.mu_strategy": "adaptive",
}


@dataclass(frozen=True)
class Signature:
    """What a built problem depends on: modes of the segments, the kind of each inner node
    ('stop' or 'switch'), knots per segment, and whether a stroke limit is imposed."""

    modes: tuple[Mode, ...]
    nodes: tuple[str, ...]  # inner nodes, len = len(modes) - 1
    knots: tuple[int, ...]
    switch_zero: tuple[tuple[str, ...], ...] = ()  # zero coords of each switch node, in order


@dataclass
class SegmentVars:
    """Decision variables of one segment (Opti MX): X, rho, v, a (3, N+1), jerk (3, N), T."""

    mode: Mode
    N: int
    X: ca.MX
    rho: ca.MX
    v: ca.MX
    a: ca.MX
    j: ca.MX
    T: ca.MX
    v_scaled: ca.MX = None  # the variables behind v, a, j: v = vmax * v_scaled, ...
    a_scaled: ca.MX = None
    j_scaled: ca.MX = None
    # Parameters of the segment's aspect and margins.
    sign_a: ca.MX = None
    sign_f: ca.MX = None
    eps_a: ca.MX = None
    eps_b: ca.MX = None


@dataclass
class ChainProblem:
    """A built NLP for one `Signature` (see module docstring)."""

    robot: Robot
    signature: Signature
    opti: ca.Opti
    segments: list[SegmentVars]
    stop_params: list[ca.MX]  # (3,) pose parameter of each stop node, in that node's mode
    switch_vars: list[ca.MX]  # free coordinates of each switch node
    switch_free: list[tuple[str, ...]]
    vmax: ca.MX
    amax: ca.MX
    jmax: ca.MX
    stroke: ca.MX
    sigma: ca.MX
    weight: ca.MX
    objective: ca.MX
    extra: dict = field(default_factory=dict)


def _node_pose(node_full: list, mode: Mode) -> ca.MX:
    return ca.vertcat(*[node_full[i] for i in spec(mode).index])


def build(robot: Robot, sig: Signature) -> ChainProblem:
    """Build the NLP of a route signature (not solved; see `solve`)."""
    opti = ca.Opti()
    vmax, amax, jmax = (opti.parameter(3) for _ in range(3))
    stroke = opti.parameter(2)
    sigma = opti.parameter(3)
    weight = opti.parameter()
    segments: list[SegmentVars] = []
    for mode, N in zip(sig.modes, sig.knots):
        segments.append(_segment(opti, robot, mode, N, vmax, amax, jmax, stroke, sigma))

    # Nodes: 0 = start stop, inner nodes, last = goal stop.
    stop_params: list[ca.MX] = []
    switch_vars: list[ca.MX] = []
    switch_free: list[tuple[str, ...]] = []
    kinds = ("stop", *sig.nodes, "stop")
    zero_iter = iter(sig.switch_zero)
    for n, kind in enumerate(kinds):
        before = segments[n - 1] if n > 0 else None
        after = segments[n] if n < len(segments) else None
        if kind == "stop":
            p = opti.parameter(3)
            stop_params.append(p)
            if before is not None:
                opti.subject_to(before.X[:, -1] == p)
            if after is not None:
                opti.subject_to(after.X[:, 0] == p)
        else:
            zero = next(zero_iter)
            free = tuple(c for c in FULL_COORDS if c not in zero)
            q = opti.variable(len(free))
            switch_vars.append(q)
            switch_free.append(free)
            full = [ca.MX(0.0)] * len(FULL_COORDS)
            for i, c in enumerate(free):
                full[FULL_COORDS.index(c)] = q[i]
            opti.subject_to(before.X[:, -1] == _node_pose(full, before.mode))
            opti.subject_to(after.X[:, 0] == _node_pose(full, after.mode))

    total_time = sum(s.T for s in segments)
    smooth = sum(s.T / s.N * ca.sumsqr(s.j) / 3.0 for s in segments)
    objective = total_time + weight * smooth
    opti.minimize(objective)
    opti.solver("ipopt", dict(IPOPT_OPTIONS))
    return ChainProblem(robot, sig, opti, segments, stop_params, switch_vars, switch_free,
                        vmax, amax, jmax, stroke, sigma, weight, objective)


def _segment(opti: ca.Opti, robot: Robot, mode: Mode, N: int, vmax, amax, jmax, stroke,
             sigma) -> SegmentVars:
    model = robot.model(mode)
    k = model.n_det_a_factors
    X = opti.variable(3, N + 1)
    rho = opti.variable(3, N + 1)
    # Velocity, acceleration and jerk are scaled by their limits: variables of order 1.
    vs = opti.variable(3, N + 1)
    as_ = opti.variable(3, N + 1)
    js = opti.variable(3, N)
    T = opti.variable()
    V = vs * ca.repmat(vmax, 1, N + 1)
    A = as_ * ca.repmat(amax, 1, N + 1)
    J = js * ca.repmat(jmax, 1, N)
    h = T / N
    p1 = rho[:, :-1] + h * V[:, :-1] + h**2 / 2 * A[:, :-1] + h**3 / 6 * J
    v1 = V[:, :-1] + h * A[:, :-1] + h**2 / 2 * J
    a1 = A[:, :-1] + h * J
    opti.subject_to(rho[:, 1:] == p1)
    opti.subject_to(vs[:, 1:] * ca.repmat(vmax, 1, N) == v1)
    opti.subject_to(as_[:, 1:] * ca.repmat(amax, 1, N) == a1)
    # Rest at both ends.
    opti.subject_to(vs[:, 0] == 0)
    opti.subject_to(as_[:, 0] == 0)
    opti.subject_to(vs[:, -1] == 0)
    opti.subject_to(as_[:, -1] == 0)
    opti.subject_to(opti.bounded(-1, vs, 1))
    opti.subject_to(opti.bounded(-1, as_, 1))
    opti.subject_to(opti.bounded(-1, js, 1))
    opti.subject_to(opti.bounded(stroke[0], ca.vec(rho), stroke[1]))
    opti.subject_to(opti.bounded(1e-3, T, 1e3))

    fn = model.functions
    F = fn["F"].map(N + 1)(X, rho)
    opti.subject_to(ca.vec(F) == 0)
    sign_a = opti.parameter()
    sign_f = opti.parameter(k)
    eps_a = opti.parameter()
    eps_b = opti.parameter()
    det_a = fn["det_a"].map(N + 1)(X, rho)
    det_b = fn["det_b"].map(N + 1)(X, rho)
    fa = fn["det_a_factors"].map(N + 1)(X, rho)
    fb = fn["det_b_factors"].map(N + 1)(X, rho)
    opti.subject_to(sign_a * det_a >= eps_a)
    if k > 1:
        opti.subject_to(ca.vec(ca.repmat(sign_f, 1, N + 1) * fa) >= 0)
    opti.subject_to(ca.vec(ca.repmat(sigma, 1, N + 1) * fb) >= 0)
    opti.subject_to(sigma[0] * sigma[1] * sigma[2] * det_b >= eps_b)
    return SegmentVars(mode, N, X, rho, V, A, J, T, vs, as_, js, sign_a, sign_f, eps_a, eps_b)
