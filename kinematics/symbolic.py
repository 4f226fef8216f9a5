"""Symbolic derivation, once per (geometry, mode), of everything the robot needs.

From the points B_i(rho) and C_i(X) of a mode (built from `Geometry` and `ModeSpec`) this
module derives, with CasADi SX:
- the constraints F_i = ||B_i - C_i||^2 - l^2,
- A = dF/dX, B = dF/drho, their determinants and the factors of those determinants
  (found from the structural zeros of the matrices, not typed in),
- the inverse kinematics of each leg from F_i, which is quadratic in rho_i,
- the coefficients the closed-form direct kinematics needs.
Each result is a CasADi Function and a numpy function evaluating the same expression graph.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Callable

import numpy as np

from ._deferred import casadi as ca
from .geometry import ACTUATOR_AXIS, LENGTHS, Geometry, base_rows, platform_rows
from .modes import FULL_COORDS, Mode, ModeSpec, spec
from .numpy_eval import to_numpy


def _rotate(vec: np.ndarray, axis: tuple[float, float, float], alpha: ca.SX) -> ca.SX:
    """Rodrigues' rotation of a constant 3-vector about a unit axis by alpha (symbolic)."""
    n = np.asarray(axis, dtype=float)
    v = np.asarray(vec, dtype=float)
    parallel = n * float(n @ v)
    perpendicular = v - parallel
    cross = np.cross(n, v)
    return ca.DM(parallel) + ca.DM(perpendicular) * ca.cos(alpha) + ca.DM(cross) * ca.sin(alpha)


def full_pose_sx(mode_spec: ModeSpec, X: ca.SX) -> list[ca.SX]:
    """Full pose [x, y, z, alpha] of a mode pose X (locked coordinates are 0)."""
    full: list[ca.SX] = [ca.SX(0.0)] * len(FULL_COORDS)
    for k, idx in enumerate(mode_spec.index):
        full[idx] = X[k]
    return full


def points_sx(geometry: Geometry, mode_spec: ModeSpec, X: ca.SX, rho: ca.SX) -> tuple[list, list]:
    """Base points B_i(rho) and platform points C_i(X), each a list of three SX 3-vectors."""
    x, y, z, alpha = full_pose_sx(mode_spec, X)
    P = ca.vertcat(x, y, z)
    b = geometry.base_points()
    c = geometry.platform_offsets()
    B = [ca.DM(b[i]) + rho[i] * ca.DM(ACTUATOR_AXIS) for i in range(3)]
    if mode_spec.axis is None:
        C = [P + ca.DM(c[i]) for i in range(3)]
    else:
        C = [P + _rotate(c[i], mode_spec.axis, alpha) for i in range(3)]
    return B, C


def _closure(B: list, C: list, l_squared, X: ca.SX, rho: ca.SX) -> tuple:
    """F_i = ||B_i - C_i||^2 - l^2, A = dF/dX, B = dF/drho and the closure's Functions'
    outputs {name: (outputs, output names)} (CLOSURE_FUNCTIONS), for numeric or parametric
    points (the one derivation of both)."""
    F = ca.vertcat(*[ca.sumsqr(B[i] - C[i]) - l_squared for i in range(3)])
    A = ca.jacobian(F, X)
    Bm = ca.jacobian(F, rho)
    a_factors = determinant_factors(A)
    b_factors = determinant_factors(Bm)
    outputs = {
        "F": ([F], ["F"]),
        "jacobians": ([ca.densify(A), ca.densify(Bm)], ["A", "B"]),
        "det_a": ([ca.det(A)], ["det_a"]),
        "det_b": ([ca.det(Bm)], ["det_b"]),
        "det_a_factors": ([ca.vertcat(*a_factors)], ["factors"]),
        "det_b_factors": ([ca.vertcat(*b_factors)], ["factors"]),
        "points": ([ca.horzcat(*B).T, ca.horzcat(*C).T], ["B", "C"]),
    }
    return F, A, Bm, outputs


CLOSURE_FUNCTIONS = ("F", "jacobians", "det_a", "det_b", "det_a_factors", "det_b_factors", "points")
"""The Functions of the closure (inputs X, rho), which the parametric models have too."""
PARAMETRIC_FUNCTIONS = CLOSURE_FUNCTIONS + ("F_lengths",)
"""The parametric models' Functions: the closure's, and F_lengths = dF/dg (3 x 5), the
closure's sensitivity to the lengths (Krawczyk's mean-value form over a box of lengths)."""


def _rotate_sx(vec: ca.SX, axis: tuple[float, float, float], alpha: ca.SX) -> ca.SX:
    """Rodrigues' rotation of a symbolic 3-vector about a constant unit axis by alpha: the
    formula of `_rotate`, with the vector's entries SX (CasADi drops the terms that a
    structural zero of the axis or the vector multiplies)."""
    n = ca.DM(axis)
    parallel = n * ca.dot(n, vec)
    return parallel + (vec - parallel) * ca.cos(alpha) + ca.cross(n, vec) * ca.sin(alpha)


def parametric_points_sx(mode_spec: ModeSpec, X: ca.SX, rho: ca.SX, lengths: ca.SX) -> tuple[list, list]:
    """`points_sx` with the lengths (d1, d2, d3, d4, l: `geometry.LENGTHS`) symbols of the SX
    vector `lengths` instead of numbers (the same rows: `geometry.base_rows`, `platform_rows`)."""
    d1, d2, d3, d4, _ = ca.vertsplit(lengths)
    x, y, z, alpha = full_pose_sx(mode_spec, X)
    P = ca.vertcat(x, y, z)
    b = base_rows(d1, d2, d3, d4)
    c = platform_rows(d3, d4)
    B = [ca.vertcat(*b[i]) + rho[i] * ca.DM(ACTUATOR_AXIS) for i in range(3)]
    if mode_spec.axis is None:
        C = [P + ca.vertcat(*c[i]) for i in range(3)]
    else:
        C = [P + _rotate_sx(ca.vertcat(*c[i]), mode_spec.axis, alpha) for i in range(3)]
    return B, C


@lru_cache(maxsize=8)
def parametric_model(mode: Mode) -> dict[str, ca.Function]:
    """The closure's Functions of `mode` (PARAMETRIC_FUNCTIONS: CLOSURE_FUNCTIONS and F_lengths) with the robot's lengths as a
    third input: name -> Function(X (3), rho (3), g (5): d1, d2, d3, d4, l). One derivation
    serves every geometry; the interval kernels (kinematics.kernels, the generated C of
    kinematics.interval_c) evaluate these, so that the lengths can be intervals."""
    ms = spec(mode)
    X = ca.SX.sym("X", 3)
    rho = ca.SX.sym("rho", 3)
    g = ca.SX.sym("g", len(LENGTHS))
    B, C = parametric_points_sx(ms, X, rho, g)
    F, _, _, outputs = _closure(B, C, g[len(LENGTHS) - 1] ** 2, X, rho)
    outputs["F_lengths"] = ([ca.densify(ca.jacobian(F, g))], ["F_g"])
    return {name: ca.Function(f"m{int(mode)}_{name}_g", [X, rho, g], outs, ["X", "rho", "g"], out_names)
            for name, (outs, out_names) in outputs.items()}


def determinant_factors(M: ca.SX) -> list[ca.SX]:
    """Factors of det(M) found by cofactor expansion along rows/columns with a single
    structural non-zero; their product is det(M) exactly (the cofactor sign is folded into
    the factor it belongs to)."""
    n = M.size1()
    if n == 1:
        return [M[0, 0]]
    for j in range(n):
        rows = [i for i in range(n) if not M[i, j].is_zero()]
        if len(rows) == 1:
            return _expand(M, rows[0], j)
    for i in range(n):
        cols = [j for j in range(n) if not M[i, j].is_zero()]
        if len(cols) == 1:
            return _expand(M, i, cols[0])
    return [ca.det(M)]


def _expand(M: ca.SX, i: int, j: int) -> list[ca.SX]:
    keep_r = [r for r in range(M.size1()) if r != i]
    keep_c = [c for c in range(M.size2()) if c != j]
    sign = -1.0 if (i + j) % 2 else 1.0
    return [sign * M[i, j]] + determinant_factors(M[keep_r, keep_c])


@dataclass
class ModeModel:
    """Everything derived for one mode of one robot.

    `functions` holds CasADi Functions (inputs X (3), rho (3) or sigma (3)); `numpy` holds
    the numpy translations of the same Functions, taking arrays (..., 3).
    Names: F, jacobians (A, B), det_a, det_b, det_a_factors, det_b_factors, ik, ik_discriminant,
    dk_circles, dk_trig, points.
    """

    geometry: Geometry
    spec: ModeSpec
    functions: dict[str, ca.Function] = field(default_factory=dict)
    numpy: dict[str, Callable[..., tuple[np.ndarray, ...]]] = field(default_factory=dict)
    angle_free_legs: tuple[int, ...] = ()
    angle_leg: int | None = None
    translation_index: tuple[int, ...] = ()
    n_det_a_factors: int = 1

    def add(self, name: str, inputs: list, outputs: list, in_names: list[str], out_names: list[str]) -> None:
        fun = ca.Function(f"m{int(self.spec.mode)}_{name}", inputs, outputs, in_names, out_names)
        self.functions[name] = fun
        self.numpy[name] = to_numpy(fun)


@lru_cache(maxsize=64)
def build_mode_model(geometry: Geometry, mode: Mode) -> ModeModel:
    """The model of `mode` for `geometry`, once per process (geometry is a frozen value): read
    from the disk cache when it holds this geometry, mode and code (`kinematics.model_cache`),
    else derived (`derive_mode_model`) and stored there. Only the modes asked for are built."""
    from .model_cache import load_or_derive  # noqa: PLC0415 (model_cache imports this module)

    return load_or_derive(geometry, mode)


def derive_mode_model(geometry: Geometry, mode: Mode) -> ModeModel:
    """Derive the model of `mode` for `geometry` from the points of its legs (module doc)."""
    ms = spec(mode)
    X = ca.SX.sym("X", 3)
    rho = ca.SX.sym("rho", 3)
    sigma = ca.SX.sym("sigma", 3)
    B, C = points_sx(geometry, ms, X, rho)
    F, A, Bm, outputs = _closure(B, C, geometry.l**2, X, rho)
    model = ModeModel(geometry=geometry, spec=ms, n_det_a_factors=outputs["det_a_factors"][0][0].numel())
    for name, (outs, out_names) in outputs.items():
        model.add(name, [X, rho], outs, ["X", "rho"], out_names)

    # Inverse kinematics: F_i is a quadratic a rho_i^2 + b rho_i + c (B_i moves along a line),
    # so rho_i = (-b + sigma_i sqrt(b^2 - 4ac)) / 2a, and dF_i/drho_i = sigma_i sqrt(disc):
    # the working-mode sign is the sign of B_ii by construction. Evaluated in vertex form,
    # rho_v = -b / 2a and b^2 - 4ac = -4a F_i(rho_v): F_i at the vertex is |B_i - C_i|^2 - l^2
    # with no y-component left, so there is no cancellation between b^2 and 4ac (which are
    # ~ 4 y^2 far up the guides) and fewer operations.
    zero = ca.SX.zeros(3)
    rho_solution, discriminant = [], []
    for i in range(3):
        Fi = F[i]
        a = 0.5 * ca.substitute(ca.hessian(Fi, rho[i])[0], rho, zero)
        b = ca.substitute(ca.gradient(Fi, rho[i]), rho, zero)
        vertex = -b / (2.0 * a)
        disc = -4.0 * a * ca.substitute(Fi, rho[i], vertex)
        discriminant.append(disc)
        rho_solution.append(vertex + sigma[i] * ca.sqrt(disc) / (2.0 * a))
    model.add("ik", [X, sigma], [ca.vertcat(*rho_solution)], ["X", "sigma"], ["rho"])
    model.add("ik_discriminant", [X], [ca.vertcat(*discriminant)], ["X"], ["disc"])

    _derive_dk(model, F, X, rho)
    return model


def _derive_dk(model: ModeModel, F: ca.SX, X: ca.SX, rho: ca.SX) -> None:
    """Coefficients for the closed-form DK.

    Legs whose F_i does not depend on alpha are spheres/circles in the translation
    coordinates w: F_i = |w|^2 + g_i . w + h_i (checked here, not assumed); the remaining leg
    is F = k0 + kc cos(alpha) + ks sin(alpha) at fixed w.
    """
    ms = model.spec
    ai = ms.angle_index
    trans = tuple(k for k in range(3) if k != ai)
    free = tuple(i for i in range(3) if ai is None or not ca.depends_on(F[i], X[ai]))
    angle_legs = tuple(i for i in range(3) if i not in free)
    if len(free) != len(trans) or len(angle_legs) > 1:
        raise NotImplementedError(
            f"mode {int(ms.mode)}: DK needs one alpha-free leg per translation coordinate"
        )
    w = ca.vertcat(*[X[k] for k in trans])
    zero_w = ca.SX.zeros(w.numel())
    h, g = [], []
    for i in free:
        H = ca.hessian(F[i], w)[0]
        if not (ca.is_equal(ca.simplify(H - 2.0 * ca.SX.eye(w.numel())), ca.SX.zeros(H.shape), 1)
                or float(ca.norm_fro(ca.evalf(H - 2.0 * ca.SX.eye(w.numel())))) < 1e-14):
            raise NotImplementedError(f"mode {int(ms.mode)}, leg {i + 1}: not a sphere in w")
        h.append(ca.substitute(F[i], w, zero_w))
        g.append(ca.substitute(ca.gradient(F[i], w), w, zero_w).T)
    model.angle_free_legs = free
    model.translation_index = trans
    model.add("dk_circles", [rho], [ca.vertcat(*h), ca.densify(ca.vertcat(*g))], ["rho"], ["h", "g"])
    if angle_legs:
        i = angle_legs[0]
        model.angle_leg = i
        at = [ca.substitute(F[i], X[ai], ca.SX(v)) for v in (0.0, math.pi / 2.0, math.pi)]
        k0 = 0.5 * (at[0] + at[2])
        kc = 0.5 * (at[0] - at[2])
        ks = at[1] - k0
        Xw = ca.SX.sym("Xw", 3)  # the pose with any alpha: k's do not depend on it
        kk = ca.substitute(ca.vertcat(k0, kc, ks), X, Xw)
        model.add("dk_trig", [Xw, rho], [kk], ["X", "rho"], ["k"])
    _derive_dk_solve(model, F, X, rho, h, g)


TANGENCY_TOL = 1e-12
"""Relative size of a negative discriminant (or of |cos| - 1 for the angle) that the DK takes
as rounding of a tangency: a double root, which is where the robot is in a parallel
singularity (e.g. the home pose in modes 1 and 3 when sigma1 != sigma2)."""


def _dot(u: list, v: list) -> ca.SX:
    return sum((p * q for p, q in zip(u, v)), ca.SX(0.0))


def _derive_dk_solve(model: ModeModel, F: ca.SX, X: ca.SX, rho: ca.SX, h: list, g: list) -> None:
    """The whole closed-form DK as one SX Function `dk_solve`: rho -> (poses, residuals),
    both (K*3,) solution-major (K = 2 in mode 1, 4 otherwise), with F at every solution.

    y enters F only through y - rho_i (B_i slides along y, the platform translates along y:
    checked below), so the solution is computed for rho - mean(rho) and shifted back, which
    keeps the sphere coefficients small whatever the height. The alpha-free legs give
    spheres |w|^2 + g_i.w + h_i = 0; their radical planes meet in a line p0 + t d, which meets
    sphere 0 at t = (-b +- sqrt(b^2 - 4ac)) / 2a; a discriminant negative by rounding only is a
    tangency (set to 0). In modes 2-4 the angle leg k0 + kc cos + ks sin = 0 then gives
    alpha = atan2(ks, kc) -+ acos(-k0 / hypot(kc, ks)), wrapped to [-pi, pi).
    """
    ms = model.spec
    yi = ms.coords.index("y")
    t_sym = ca.SX.sym("t")
    shifted = ca.substitute(F, ca.vertcat(X[yi], rho), ca.vertcat(X[yi] + t_sym, rho + t_sym))
    check = ca.Function("check", [X, rho, t_sym], [shifted - F])
    probe = np.random.default_rng(0).uniform(-2.0, 2.0, (5, 7))
    if max(float(ca.norm_inf(check(p[:3], p[3:6], p[6]))) for p in probe) > 1e-9:
        raise NotImplementedError(f"mode {int(ms.mode)}: F is not invariant along y")
    shift = (rho[0] + rho[1] + rho[2]) / 3.0
    rs = rho - shift
    hs = [ca.substitute(e, rho, rs) for e in h]
    gs = [[ca.substitute(e, rho, rs) for e in ca.vertsplit(row.T)] for row in g]
    k = len(gs[0])
    n = [[gs[j][q] - gs[0][q] for q in range(k)] for j in range(1, k)]
    c = [-(hs[j] - hs[0]) for j in range(1, k)]
    if k == 2:
        n1 = n[0]
        d = [-n1[1], n1[0]]
        s = c[0] / _dot(n1, n1)
        p0 = [n1[0] * s, n1[1] * s]
    else:
        n1, n2 = n
        d = [n1[1] * n2[2] - n1[2] * n2[1], n1[2] * n2[0] - n1[0] * n2[2], n1[0] * n2[1] - n1[1] * n2[0]]
        n11, n22, n12 = _dot(n1, n1), _dot(n2, n2), _dot(n1, n2)
        det = n11 * n22 - n12 * n12
        a1 = (c[0] * n22 - c[1] * n12) / det
        a2 = (c[1] * n11 - c[0] * n12) / det
        p0 = [n1[q] * a1 + n2[q] * a2 for q in range(3)]
    g0, h0 = gs[0], hs[0]
    qa = _dot(d, d)
    qb = 2.0 * _dot(p0, d) + _dot(g0, d)
    qc = _dot(p0, p0) + _dot(g0, p0) + h0
    disc = qb * qb - 4.0 * qa * qc
    # rounding scale of disc; h0 = |g0|^2/4 - radius^2 is computed from terms of size |g0|^2/4
    pp, gg = _dot(p0, p0), _dot(g0, g0)
    scale = qb * qb + 4.0 * ca.fabs(qa) * (pp + ca.sqrt(pp * gg) + 0.25 * gg + ca.fabs(h0))
    disc = disc - (disc < 0) * (disc >= -TANGENCY_TOL * scale) * disc
    root = ca.sqrt(disc)
    ws = [[p0[q] + t * d[q] for q in range(k)] for t in ((-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa))]
    trans = model.translation_index
    ai = ms.angle_index
    poses = []
    for w in ws:
        pose = [None, None, None]
        for q, idx in enumerate(trans):
            pose[idx] = w[q]
        if ai is None:
            poses.append(pose)
            continue
        Xw = ca.vertcat(*[pose[q] if q != ai else ca.SX(0.0) for q in range(3)])
        k0, kc, ks = ca.vertsplit(model.functions["dk_trig"](Xw, rs))
        phi = ca.atan2(ks, kc)
        ratio = -k0 / ca.sqrt(kc * kc + ks * ks)
        mag = ca.fabs(ratio)
        ratio = ratio + (mag > 1.0) * (mag <= 1.0 + TANGENCY_TOL) * (ca.sign(ratio) - ratio)
        delta = ca.acos(ratio)
        for alpha in (phi - delta, phi + delta):
            alpha = alpha + 2.0 * math.pi * (alpha < -math.pi) - 2.0 * math.pi * (alpha >= math.pi)
            poses.append([alpha if q == ai else pose[q] for q in range(3)])
    out_pose, out_res = [], []
    for pose in poses:
        pose = [pose[q] + shift if q == yi else pose[q] for q in range(3)]
        out_pose += pose
        out_res += ca.vertsplit(model.functions["F"](ca.vertcat(*pose), rho))
    model.add("dk_solve", [rho], [ca.vertcat(*out_pose), ca.vertcat(*out_res)], ["rho"], ["poses", "F"])
