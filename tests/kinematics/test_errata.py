"""Every formula printed in the paper (Chablat, Kong, Zhang, "Kinematics, Workspace and
Singularity Analysis of a Multi-mode Parallel Robot", Secs. 2-5), compared with our
derivation.

Each printed formula is written once below, in sympy, in the dictionaries labelled
AS PRINTED (typographic slips such as "rho 1" for rho_1 are read as meant). "Ours" is the
sympy translation of the kinematics package's CasADi Functions (the very expression graphs
the robot evaluates), built by `ours()` from their instruction lists. A formula that matches
gets a test asserting that it matches; one that does not gets a test asserting the exact
disagreement, and an entry (E1, E2, ...) in docs/errata.md.

A condition "g = 0" is compared up to a constant non-zero factor (g_printed / g_ours is the
same at random points); an equation "lhs = rhs" as lhs - rhs, which must equal our
F_i = ||B_i - C_i||^2 - l^2 (with l = 1).
"""

from __future__ import annotations

from fractions import Fraction

import casadi as ca
import numpy as np
import pytest
import sympy as sp

from kinematics import Robot

R = sp.Rational
x, y, z, a = sp.symbols("x y z alpha", real=True)
rho1, rho2, rho3 = RHO = sp.symbols("rho1 rho2 rho3", real=True)
s1, s2, s3 = SIGMA = sp.symbols("s1 s2 s3", real=True)  # the +- of the IK, sigma_i = +-1
d1, d2, d3, d4, l = sp.symbols("d1 d2 d3 d4 l", positive=True)
sin, cos, sqrt = sp.sin, sp.cos, sp.sqrt

PAPER = {d1: R(1, 2), d2: 1, d3: R(1, 10), d4: R(1, 10), l: 1}
POSE = {1: (x, y, z), 2: (x, y, a), 3: (x, y, a), 4: (y, z, a)}  # mode pose coordinates
ROBOT = Robot()
OTHER = Robot(d1=0.7, d2=1.1, d3=0.15, d4=0.05, l=1.2)
OTHER_VALUES = {d1: R(7, 10), d2: R(11, 10), d3: R(3, 20), d4: R(1, 20), l: R(6, 5)}

# ============================================================================================
# AS PRINTED. Section 2: points. B_i with rho_i; A_i = B_i at rho = 0. C_i and P per mode.
# ============================================================================================
PRINTED_A = [sp.Matrix([-d1 / 2, 0, 0]), sp.Matrix([d1 / 2 - d3, 0, 0]), sp.Matrix([0, 0, d2 - d4])]
PRINTED_B = [sp.Matrix([-d1 / 2, rho1, 0]), sp.Matrix([d1 / 2 - d3, rho2, 0]),
             sp.Matrix([0, rho3, d2 - d4])]
PRINTED_C = {  # mode: (C1, C2, C3, P)
    1: (sp.Matrix([x - d3, y, z]), sp.Matrix([x + d3, y, z]), sp.Matrix([x, y, z + d4]),
        sp.Matrix([x, y, z])),
    2: (sp.Matrix([x - d3 * cos(a), y - d3 * sin(a), 0]), sp.Matrix([x + d3 * cos(a), y + d3 * sin(a), 0]),
        sp.Matrix([x, y, d4]), sp.Matrix([x, y, 0])),
    3: (sp.Matrix([x - d3, y, 0]), sp.Matrix([x + d3, y, 0]),
        sp.Matrix([x, y + d4 * sin(a), d4 * cos(a)]), sp.Matrix([x, y, 0])),
    4: (sp.Matrix([-d3 * cos(a), y - d3 * sin(a), z]), sp.Matrix([d3 * cos(a), y + d3 * sin(a), z]),
        sp.Matrix([0, y, z + d4]), sp.Matrix([0, y, z])),
}
# Section 2: "||B_i - C_i|| = l^2 for i = 1, 2, 3"
PRINTED_DISTANCE = lambda Bi, Ci: sp.sqrt(((Bi - Ci).T * (Bi - Ci))[0]) - l**2  # noqa: E731

# Eqs. (c1)-(c4), each line as lhs - rhs.
PRINTED_CONSTRAINTS = {
    1: [(x + R(3, 20)) ** 2 + (y - rho1) ** 2 + z**2 - 1,
        (x - R(3, 20)) ** 2 + (y - rho2) ** 2 + z**2 - 1,
        x**2 + (y - rho3) ** 2 + (z - R(7, 10)) ** 2 - 1],
    2: [(x - cos(a) / 10 + R(1, 4)) ** 2 + (y - sin(a) / 10 - rho1) ** 2 - 1,
        (x - R(3, 20)) ** 2 + (y - rho2) ** 2 - 1,
        x**2 + (y - rho3) ** 2 - R(9, 25)],
    3: [(x + R(3, 20)) ** 2 + (y - rho1) ** 2 - 1,
        (x - R(3, 20)) ** 2 + (y - rho2) ** 2 - 1,
        x**2 + (y + sin(a) / 10 - rho3) ** 2 + (cos(a) / 10 - R(9, 10)) ** 2 - 1],
    4: [(-cos(a) / 10 + R(1, 4)) ** 2 + (y - sin(a) / 10 - rho1) ** 2 + z**2 - 1,
        (y - rho2) ** 2 + z**2 - R(391, 400),
        (y - rho3) ** 2 + (z - R(4, 5)) ** 2 - 1],
}

# Section 3.1: inverse kinematics; "+-" is s_i. Mode 3's rho_3 is printed with the +- on
# the sin term: "y +- sin(alpha)/10 + sqrt(...)/10".
PRINTED_IK = {
    1: [y + s1 * sqrt(-400 * x**2 - 400 * z**2 - 120 * x + 391) / 20,
        y + s2 * sqrt(-400 * x**2 - 400 * z**2 + 120 * x + 391) / 20,
        y + s3 * sqrt(-25 * x**2 - 25 * z**2 + 40 * z + 9) / 5],
    2: [y - sin(a) / 10 + s1 * sqrt(80 * x * cos(a) + 4 * sin(a) ** 2 - 400 * x**2 + 20 * cos(a)
                                    - 200 * x + 371) / 20,
        y + s2 * sqrt(-400 * x**2 + 120 * x + 391) / 20,
        y + s3 * sqrt(-25 * x**2 + 9) / 5],
    3: [y + s1 * sqrt(-400 * x**2 - 120 * x + 391) / 20,
        y + s2 * sqrt(-400 * x**2 + 120 * x + 391) / 20,
        y + s3 * sin(a) / 10 + sqrt(sin(a) ** 2 - 100 * x**2 + 18 * cos(a) + 18) / 10],
    4: [y - sin(a) / 10 + s1 * sqrt(sin(a) ** 2 - 100 * z**2 + 10 * cos(a) + 74) / 10,
        y + s2 * sqrt(-100 * z**2 + 99) / 10,
        y + s3 * sqrt(-400 * z**2 + 640 * z + 119) / 20],
}

# Section 4: serial singularities (one condition per leg, in the printed order) and
# parallel singularities (one condition per factor of det A).
PRINTED_SERIAL = {
    1: [rho3 - y, rho2 - y, rho1 - y],
    2: [rho3 - y, rho2 - y, -10 * y + sin(a) + 10 * rho1],
    3: [rho2 - y, rho1 - y, -10 * y - sin(a) + 10 * rho3],
    4: [rho3 - y, rho2 - y, -10 * y + sin(a) + 10 * rho1],
}
PRINTED_PARALLEL = {
    1: [140 * x * rho1 + 30 * rho1 * z - 140 * x * rho2 + 30 * rho2 * z - 60 * z * rho3
        - 21 * rho1 - 21 * rho2 + 42 * y],
    2: [20 * x * (rho2 - rho3) + 3 * (rho3 - 3 * y),
        -4 * x * sin(a) - 4 * cos(a) * rho1 + 4 * y * cos(a) - sin(a)],
    3: [20 * rho1 * x - 20 * rho2 * x - 3 * rho1 - 3 * rho2 + 6 * y,
        -10 * cos(a) * rho3 + 10 * y * cos(a) + 9 * sin(a)],
    4: [5 * rho2 * z - 5 * z * rho3 - 4 * rho2 + 4 * y,
        -4 * cos(a) * rho1 + 4 * y * cos(a) - sin(a)],
}

# Section 5: where the transitions from mode 1 cross a parallel singularity.
PRINTED_MODE2_ASPECT_BOUNDARY_X = -R(9, 40)  # "x < -9/40 and another with x > -9/40"
PRINTED_MODE4_ASPECT_BOUNDARY_Z = R(528, 35) - 8 * sqrt(165) / 7

# ============================================================================================
# AS CORRECTED (the right formulas where the printed ones are wrong; docs/errata.md).
# ============================================================================================
CORRECTED_C2 = {1: sp.Matrix([x, y, z]), 2: sp.Matrix([x, y, 0]), 3: sp.Matrix([x, y, 0]),
                4: sp.Matrix([0, y, z])}  # E1: C2 = P
CORRECTED_C1_LEG3 = x**2 + (y - rho3) ** 2 + (z - R(4, 5)) ** 2 - 1  # E2
CORRECTED_IK_MODE3_RHO3 = (y + sin(a) / 10
                           + s3 * sqrt(sin(a) ** 2 - 100 * x**2 + 18 * cos(a) + 18) / 10)  # E4
CORRECTED_IK_MODE4 = [  # E5
    y - sin(a) / 10 + s1 * sqrt(4 * sin(a) ** 2 - 400 * z**2 + 20 * cos(a) + 371) / 20,
    y + s2 * sqrt(391 - 400 * z**2) / 20,
    y + s3 * sqrt(-400 * z**2 + 640 * z + 144) / 20,
]
CORRECTED_PARALLEL_MODE1 = (80 * x * rho1 + 15 * rho1 * z - 12 * rho1 - 80 * x * rho2 + 15 * rho2 * z
                            - 12 * rho2 - 30 * rho3 * z + 24 * y)  # E6
CORRECTED_PARALLEL_MODE2 = 20 * x * (rho2 - rho3) + 3 * (rho3 - y)  # E7
CORRECTED_MODE4_ASPECT_BOUNDARY_Z = (80 * sqrt(391) - 1564) / 45  # E9


# ============================================================================================
# Ours: sympy translation of the CasADi Functions.
# ============================================================================================
def _const(v: float) -> sp.Expr:
    f = Fraction(v).limit_denominator(10**6)
    return sp.Rational(f.numerator, f.denominator) if abs(float(f) - v) <= 1e-15 * max(1.0, abs(v)) else sp.Float(v)


_BIN = {ca.OP_ADD: lambda p, q: p + q, ca.OP_SUB: lambda p, q: p - q, ca.OP_MUL: lambda p, q: p * q,
        ca.OP_DIV: lambda p, q: p / q, ca.OP_POW: lambda p, q: p**q, ca.OP_CONSTPOW: lambda p, q: p**q}
_UN = {ca.OP_ASSIGN: lambda p: p, ca.OP_NEG: lambda p: -p, ca.OP_SQ: lambda p: p**2,
       ca.OP_TWICE: lambda p: 2 * p, ca.OP_INV: lambda p: 1 / p, ca.OP_SQRT: sp.sqrt,
       ca.OP_SIN: sp.sin, ca.OP_COS: sp.cos}


def to_sympy(fun: ca.Function, *inputs) -> list[sp.Matrix]:
    """Outputs of an SX Function as sympy matrices, by replaying its instruction list."""
    outs = [sp.zeros(fun.size1_out(k), fun.size2_out(k)) for k in range(fun.n_out())]
    w: dict[int, sp.Expr] = {}
    for k in range(fun.n_instructions()):
        op, i, o = fun.instruction_id(k), fun.instruction_input(k), fun.instruction_output(k)
        if op == ca.OP_INPUT:
            w[o[0]] = inputs[i[0]][fun.sparsity_in(i[0]).find()[i[1]]]
        elif op == ca.OP_OUTPUT:
            nz, rows = fun.sparsity_out(o[0]).find()[o[1]], fun.size1_out(o[0])
            outs[o[0]][nz % rows, nz // rows] = w[i[0]]
        elif op == ca.OP_CONST:
            w[o[0]] = _const(float(fun.instruction_constant(k)))
        elif op in _BIN:
            w[o[0]] = _BIN[op](w[i[0]], w[i[1]])
        elif op in _UN:
            w[o[0]] = _UN[op](w[i[0]])
        else:
            raise NotImplementedError(f"CasADi op {op}")
    return outs


def ours(mode: int, name: str, robot: Robot = ROBOT) -> list[sp.Matrix]:
    fun = robot.casadi(mode)[name]
    second = SIGMA if name == "ik" else RHO
    return to_sympy(fun, POSE[mode], second)


def column(m: sp.Matrix) -> list[sp.Expr]:
    return list(m)


# ============================================================================================
# Comparisons
# ============================================================================================
SYMS = (x, y, z, a, rho1, rho2, rho3, s1, s2, s3)
RNG = np.random.default_rng(20240601)
N = 400
SAMPLE = {x: RNG.uniform(-0.6, 0.6, N), y: RNG.uniform(-1, 1, N), z: RNG.uniform(-0.2, 0.9, N),
          a: RNG.uniform(-np.pi, np.pi, N), rho1: RNG.uniform(-2, 2, N), rho2: RNG.uniform(-2, 2, N),
          rho3: RNG.uniform(-2, 2, N), s1: RNG.choice([-1.0, 1.0], N), s2: RNG.choice([-1.0, 1.0], N),
          s3: RNG.choice([-1.0, 1.0], N)}


def values(expr: sp.Expr, sample: dict = SAMPLE) -> np.ndarray:
    f = sp.lambdify(SYMS, expr, "numpy")
    with np.errstate(invalid="ignore"):
        return np.broadcast_to(np.asarray(f(*[sample[s] for s in SYMS]), dtype=float), (N,))


def equal(e1: sp.Expr, e2: sp.Expr, sample: dict = SAMPLE) -> bool:
    """Equal at all random points where both are real."""
    v1, v2 = values(e1, sample), values(e2, sample)
    ok = np.isfinite(v1) & np.isfinite(v2)
    assert ok.sum() > N // 10, "too few points where both are real"
    return bool(np.allclose(v1[ok], v2[ok], rtol=1e-12, atol=1e-12))


def proportional(e1: sp.Expr, e2: sp.Expr) -> bool:
    """e1 = c e2 with one constant c != 0 at all random points."""
    v1, v2 = values(e1), values(e2)
    ok = np.abs(v2) > 1e-6
    c = v1[ok] / v2[ok]
    return bool(abs(c[0]) > 1e-12 and np.allclose(c, c[0], rtol=1e-9, atol=0))


def exactly_zero(expr) -> bool:
    """Symbolically zero (an expression, or every entry of a matrix)."""
    if isinstance(expr, sp.MatrixBase):
        return all(exactly_zero(e) for e in expr)
    return sp.simplify(sp.expand(expr)) == 0


def paper(expr):
    return expr.subs(PAPER) if hasattr(expr, "subs") else expr


# ============================================================================================
# Section 2: points
# ============================================================================================
@pytest.mark.parametrize("robot, vals", [(ROBOT, PAPER), (OTHER, OTHER_VALUES)], ids=["paper", "other"])
@pytest.mark.parametrize("mode", [1, 2, 3, 4])
def test_printed_A_i_and_B_i_match_ours(robot, vals, mode):
    B_ours, _ = ours(mode, "points", robot)
    for i in range(3):
        assert exactly_zero(sp.Matrix(B_ours.row(i)).T - PRINTED_B[i].subs(vals))
        assert exactly_zero(sp.Matrix(B_ours.row(i)).T.subs({rho1: 0, rho2: 0, rho3: 0}) - PRINTED_A[i].subs(vals))


@pytest.mark.parametrize("robot, vals", [(ROBOT, PAPER), (OTHER, OTHER_VALUES)], ids=["paper", "other"])
@pytest.mark.parametrize("mode", [1, 2, 3, 4])
def test_printed_C1_C3_and_P_match_ours(robot, vals, mode):
    _, C_ours = ours(mode, "points", robot)
    C1, _, C3, P = (m.subs(vals) for m in PRINTED_C[mode])
    assert exactly_zero(sp.Matrix(C_ours.row(0)).T - C1)
    assert exactly_zero(sp.Matrix(C_ours.row(2)).T - C3)
    full = robot.to_full(mode, np.array([0.3, -0.2, 0.7]))  # P is the translation part
    P_at = P.subs(dict(zip(POSE[mode], [0.3, -0.2, 0.7])))
    assert np.allclose(np.array(P_at, dtype=float).ravel(), full[:3], atol=0)


@pytest.mark.parametrize("robot, vals", [(ROBOT, PAPER), (OTHER, OTHER_VALUES)], ids=["paper", "other"])
@pytest.mark.parametrize("mode", [1, 2, 3, 4])
def test_E1_printed_C2_is_P_plus_d3_along_the_platform_x_axis_but_C2_is_P(robot, vals, mode):
    _, C_ours = ours(mode, "points", robot)
    C1, C2, _, P = (m.subs(vals) for m in PRINTED_C[mode])
    ours_C2 = sp.Matrix(C_ours.row(1)).T
    assert exactly_zero(ours_C2 - CORRECTED_C2[mode].subs(vals))
    assert exactly_zero(ours_C2 - P)
    # the exact disagreement: printed C2 is C1 mirrored through P, i.e. P + d3 * R e_x
    assert exactly_zero(C2 - P + (C1 - P))
    assert not exactly_zero(C2 - ours_C2)


@pytest.mark.parametrize("mode", [1, 2, 3, 4])
def test_E1_printed_C2_with_printed_B2_contradicts_the_printed_leg_2_constraint(mode):
    """With the printed B2 = [d1/2 - d3, rho2, 0], the printed C2 gives (x - 1/20)^2 (modes 1,
    3) or an alpha-dependent leg 2 (modes 2, 4); Eqs. (c1)-(c4) print (x - 3/20)^2 (391/400
    in mode 4) without alpha, which is what C2 = P gives."""
    d = paper(PRINTED_B[1]) - paper(PRINTED_C[mode][1])
    from_printed_points = sp.expand((d.T * d)[0] - 1)
    printed_leg2 = PRINTED_CONSTRAINTS[mode][1]
    assert not equal(from_printed_points, printed_leg2)
    if mode in (1, 3):
        assert exactly_zero(from_printed_points - printed_leg2 - ((x - R(1, 20)) ** 2 - (x - R(3, 20)) ** 2))
    else:
        assert from_printed_points.has(a) and not printed_leg2.has(a)
    dc = paper(PRINTED_B[1]) - paper(CORRECTED_C2[mode])
    assert exactly_zero((dc.T * dc)[0] - 1 - printed_leg2)


def test_E3_printed_distance_equation_is_not_the_constraint_unless_l_is_1():
    """||B_i - C_i|| = l^2 must read ||B_i - C_i||^2 = l^2: with l = 1.2 the IK pose
    has ||B_i - C_i|| = l (our F = 0), not l^2."""
    robot = Robot(l=1.2)
    pose = np.array([0.05, 0.1, 0.02])
    rho = robot.ik(1, pose)
    B, C = robot.points(1, pose, rho)
    dist = np.linalg.norm(B - C, axis=-1)
    assert np.allclose(dist, 1.2, atol=1e-12)
    printed = np.array([float(PRINTED_DISTANCE(sp.Matrix(B[i]), sp.Matrix(C[i])).subs(l, 1.2)) for i in range(3)])
    assert np.allclose(printed, 1.2 - 1.44, atol=1e-12)  # not 0
    assert np.allclose(robot.constraints(1, pose, rho), 0, atol=1e-12)


def test_E8_mode_4_rotates_about_z_and_mode_3_about_minus_x():
    """Sec. 2.4's text says mode 4 rotates 'around the x-axis'; its points (and Table 1) turn
    about z: C1 keeps its z and moves in x, y with alpha. Mode 3's printed C3 = [x, y + d4 sin,
    d4 cos] is [0, 0, d4] turned about -x (a right-handed turn about +x gives y - d4 sin):
    a sign convention of alpha, not an error."""
    C1 = PRINTED_C[4][0]
    assert sp.diff(C1, a)[2] == 0 and sp.diff(C1, a)[0] != 0
    robot = ROBOT
    assert robot.model(4).spec.axis == (0.0, 0.0, 1.0)
    assert robot.model(3).spec.axis == (-1.0, 0.0, 0.0)
    Rx = sp.Matrix([[1, 0, 0], [0, cos(a), -sin(a)], [0, sin(a), cos(a)]])
    P = PRINTED_C[3][3]
    assert exactly_zero(PRINTED_C[3][2] - (P + Rx.T * sp.Matrix([0, 0, d4])))  # about -x
    assert not exactly_zero(PRINTED_C[3][2] - (P + Rx * sp.Matrix([0, 0, d4])))  # not about +x


# ============================================================================================
# Eqs. (c1)-(c4)
# ============================================================================================
MATCHING_CONSTRAINTS = [(m, i) for m in (1, 2, 3, 4) for i in range(3) if (m, i) != (1, 2)]


@pytest.mark.parametrize("mode, leg", MATCHING_CONSTRAINTS, ids=[f"c{m}-leg{i + 1}" for m, i in MATCHING_CONSTRAINTS])
def test_printed_constraint_equals_our_F(mode, leg):
    F = ours(mode, "F")[0][leg]
    assert equal(PRINTED_CONSTRAINTS[mode][leg], F)
    assert exactly_zero(sp.expand_trig(PRINTED_CONSTRAINTS[mode][leg] - F).subs(cos(a) ** 2, 1 - sin(a) ** 2))


def test_E2_printed_c1_leg_3_has_z_minus_7_10_instead_of_z_minus_4_5():
    F3 = ours(1, "F")[0][2]
    printed = PRINTED_CONSTRAINTS[1][2]
    assert exactly_zero(F3 - CORRECTED_C1_LEG3)
    assert exactly_zero(printed - F3 - ((z - R(7, 10)) ** 2 - (z - R(4, 5)) ** 2))  # = 3/20 - z/5
    # B3 - C3 = [0, ., d2 - d4 - z - d4]: z - 4/5
    d = paper(PRINTED_B[2] - PRINTED_C[1][2])
    assert exactly_zero((d.T * d)[0] - 1 - CORRECTED_C1_LEG3)
    # the printed mode-1 IK of leg 3 (40 z + 9) solves (z - 4/5), not (z - 7/10)
    rho3_printed_ik = PRINTED_IK[1][2]
    assert equal(CORRECTED_C1_LEG3.subs(rho3, rho3_printed_ik), sp.Integer(0))
    assert not equal(printed.subs(rho3, rho3_printed_ik), sp.Integer(0))
    # and the home pose: c2, c3, c4 give (rho3 - y)^2 = 9/25 at x = z = alpha = 0; (z - 4/5) too
    home = {x: 0, z: 0, a: 0}
    for m in (2, 3, 4):
        assert sp.solve(PRINTED_CONSTRAINTS[m][2].subs(home), rho3) == [y - R(3, 5), y + R(3, 5)]
    assert sp.solve(CORRECTED_C1_LEG3.subs(home), rho3) == [y - R(3, 5), y + R(3, 5)]
    assert sp.solve(printed.subs(home), rho3) != [y - R(3, 5), y + R(3, 5)]


# ============================================================================================
# Section 3.1: inverse kinematics
# ============================================================================================
MATCHING_IK = [(m, i) for m in (1, 2, 3) for i in range(3) if (m, i) != (3, 2)]


@pytest.mark.parametrize("mode, leg", MATCHING_IK, ids=[f"mode{m}-rho{i + 1}" for m, i in MATCHING_IK])
def test_printed_ik_equals_ours_for_both_signs(mode, leg):
    assert equal(PRINTED_IK[mode][leg], ours(mode, "ik")[0][leg])


def test_E4_printed_mode_3_rho3_puts_the_plus_minus_on_the_sin_term():
    ik = ours(3, "ik")[0][2]
    printed = PRINTED_IK[3][2]
    assert equal(ik, CORRECTED_IK_MODE3_RHO3)
    assert equal(printed.subs(s3, 1), ik.subs(s3, 1))  # the + branch agrees
    assert not equal(printed.subs(s3, -1), ik.subs(s3, -1))  # the - branch does not:
    root = sqrt(sin(a) ** 2 - 100 * x**2 + 18 * cos(a) + 18) / 10
    assert equal(printed.subs(s3, -1) - ik.subs(s3, -1), -sin(a) / 5 + 2 * root)
    # the printed - branch does not satisfy the (correctly printed) Eq. (c3)
    assert not equal(PRINTED_CONSTRAINTS[3][2].subs(rho3, printed.subs(s3, -1)), sp.Integer(0))
    assert equal(PRINTED_CONSTRAINTS[3][2].subs(rho3, CORRECTED_IK_MODE3_RHO3), sp.Integer(0))


@pytest.mark.parametrize("leg", [0, 1, 2])
def test_E5_printed_mode_4_ik_is_the_ik_of_the_plane_x_1_4_not_x_0(leg):
    ik = ours(4, "ik")[0][leg]
    printed = PRINTED_IK[4][leg]
    assert equal(ik, CORRECTED_IK_MODE4[leg])
    assert not equal(printed, ik)
    # our mode-4 geometry moved to x = 1/4 (platform points + e_x / 4) gives the printed IK
    B, C = ours(4, "points")
    d = sp.Matrix(B.row(leg)).T - sp.Matrix(C.row(leg)).T - sp.Matrix([R(1, 4), 0, 0])
    F_shifted = (d.T * d)[0] - 1
    assert equal(F_shifted.subs(RHO[leg], printed), sp.Integer(0))
    # and the printed IK does not solve the (correctly printed) Eq. (c4) at x = 0
    assert not equal(PRINTED_CONSTRAINTS[4][leg].subs(RHO[leg], printed), sp.Integer(0))
    assert equal(PRINTED_CONSTRAINTS[4][leg].subs(RHO[leg], CORRECTED_IK_MODE4[leg]), sp.Integer(0))


# ============================================================================================
# Section 4: singularities
# ============================================================================================
@pytest.mark.parametrize("mode", [1, 2, 3, 4])
def test_printed_serial_singularities_are_our_det_B_factors(mode):
    factors = column(ours(mode, "det_b_factors")[0])  # B_ii, legs 1, 2, 3
    printed = PRINTED_SERIAL[mode]
    legs = {1: [2, 1, 0], 2: [2, 1, 0], 3: [1, 0, 2], 4: [2, 1, 0]}[mode]  # printed order
    for g, leg in zip(printed, legs):
        assert proportional(g, factors[leg]), (g, factors[leg])


MATCHING_PARALLEL = [(2, 1), (3, 0), (3, 1), (4, 0), (4, 1)]


@pytest.mark.parametrize("mode, k", MATCHING_PARALLEL, ids=[f"mode{m}-factor{k + 1}" for m, k in MATCHING_PARALLEL])
def test_printed_parallel_singularity_is_one_of_our_det_A_factors(mode, k):
    factors = column(ours(mode, "det_a_factors")[0])
    assert len(factors) == 2
    assert sum(proportional(PRINTED_PARALLEL[mode][k], f) for f in factors) == 1


def test_E6_printed_mode_1_parallel_singularity_is_det_A_of_the_z_minus_7_10_constraints():
    (detA,) = column(ours(1, "det_a")[0])
    printed = PRINTED_PARALLEL[1][0]
    assert proportional(CORRECTED_PARALLEL_MODE1, detA)
    assert not proportional(printed, detA)
    # printed = det(d c1 / dX) of the printed Eq. (c1) (with its erratum E2), exactly
    A_printed = sp.Matrix(PRINTED_CONSTRAINTS[1]).jacobian([x, y, z])
    assert exactly_zero(A_printed.det() + printed / 25)
    # ... which is also our det A for a robot with d2 - 2 d4 = 7/10 (leg 3's (z - 7/10))
    (detA_variant,) = column(ours(1, "det_a", Robot(d2=0.9))[0])
    assert proportional(printed, detA_variant)
    # the exact disagreement between the two polynomials
    assert exactly_zero(printed - 7 * CORRECTED_PARALLEL_MODE1 / 4 - 15 * z * (rho1 + rho2 - 2 * rho3) / 4)


def test_E7_printed_mode_2_parallel_factor_has_3y_instead_of_y():
    factors = column(ours(2, "det_a_factors")[0])
    printed = PRINTED_PARALLEL[2][0]
    assert sum(proportional(CORRECTED_PARALLEL_MODE2, f) for f in factors) == 1
    assert not any(proportional(printed, f) for f in factors)
    assert exactly_zero(printed - CORRECTED_PARALLEL_MODE2 + 6 * y)
    # y appears in A only through rho_i - y: every factor is invariant under y, rho -> + t
    t = sp.Symbol("t")
    shift = {y: y + t, rho1: rho1 + t, rho2: rho2 + t, rho3: rho3 + t}
    assert exactly_zero(CORRECTED_PARALLEL_MODE2.subs(shift, simultaneous=True) - CORRECTED_PARALLEL_MODE2)
    assert not exactly_zero(printed.subs(shift, simultaneous=True) - printed)


# ============================================================================================
# Section 5: aspect boundaries met when switching from mode 1
# ============================================================================================
def test_printed_mode_2_aspect_boundary_x_minus_9_40_is_ours_for_sigma2_equal_sigma3():
    xb = float(PRINTED_MODE2_ASPECT_BOUNDARY_X)
    for sigma in [(1, 1, 1), (-1, 1, 1), (1, -1, -1), (-1, -1, -1)]:
        pose = np.array([xb, 0.3, 0.0])  # on the 1<->2 manifold: z = alpha = 0
        rho = ROBOT.ik(2, pose, sigma)
        f = ROBOT.det_a_factors(2, pose, rho)
        assert abs(f[1]) < 1e-14 and abs(f[0]) > 0.01  # the alpha-free factor vanishes
        signs = [np.sign(ROBOT.det_a_factors(2, p, ROBOT.ik(2, p, sigma))[1])
                 for p in (pose - [1e-3, 0, 0], pose + [1e-3, 0, 0])]
        assert signs[0] == -signs[1]  # and changes sign there


def test_E9_printed_mode_4_aspect_boundary_is_the_one_of_the_x_1_4_plane():
    """Sec. 5: from mode 1 at x = 0 the mode-4 aspects split at z = 528/35 - 8 sqrt(165)/7
    (0.4054), printed. Our boundary (the alpha-free factor of det A at alpha = 0, sigma2 !=
    sigma3) is z = (80 sqrt(391) - 1564)/45 (0.3977); the printed value is that boundary for
    the printed (x = 1/4, E5) mode-4 IK."""
    def boundary_factor(ik):  # the alpha-free factor 5 rho2 z - 5 z rho3 - 4 rho2 + 4 y
        return PRINTED_PARALLEL[4][0].subs({rho2: ik[1], rho3: ik[2]}).subs({s2: 1, s3: -1, a: 0})

    ours_ik = [e for e in ours(4, "ik")[0]]
    zb_ours = float(CORRECTED_MODE4_ASPECT_BOUNDARY_Z)
    zb_printed = float(PRINTED_MODE4_ASPECT_BOUNDARY_Z)
    assert abs(float(boundary_factor(ours_ik).subs({z: zb_ours, y: 0.3}))) < 1e-13
    assert abs(float(boundary_factor(ours_ik).subs({z: zb_printed, y: 0.3}))) > 1e-3
    assert abs(float(boundary_factor(PRINTED_IK[4]).subs({z: zb_printed, y: 0.3}))) < 1e-13
    # with the robot itself
    for sigma in [(1, 1, -1), (-1, -1, 1)]:
        pose = np.array([0.3, zb_ours, 0.0])
        f = ROBOT.det_a_factors(4, pose, ROBOT.ik(4, pose, sigma))
        assert abs(f[1]) < 1e-13 and abs(f[0]) > 0.01
