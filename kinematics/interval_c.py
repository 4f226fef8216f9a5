"""C source of the interval kernels: the programs of `interval.interval_program`, emitted as C.

For every mode and every Function (`symbolic.PARAMETRIC_FUNCTIONS`) of the parametric
models (`symbolic.parametric_model`: inputs X (3), rho (3), g (5) = d1, d2, d3, d4, l), this
module writes one C function that runs the same interval program as `interval_function`'s
numpy translation, box after box, operation for operation: each helper below is the scalar
form of the numpy function of the same name in `kinematics.interval` (np.minimum and
np.maximum propagate NaN and return their second argument on ties, which fmin/fmax do not:
`npmin`, `npmax` mimic them; nextafter, sqrt, fabs, floor, ceil are IEEE-exact; sin and cos
are libm's on both sides). Compiled with -O2 -fno-fast-math -ffp-contract=off (no fused
multiply-add, no reassociation: setup.py), the two evaluators give the same bits, which
tests/kinematics/test_interval_kernels.py asserts.

    python -m kinematics.interval_c           # rewrite kinematics/_interval_kernels.c
    python -m kinematics.interval_c --check   # exit 1 if the committed file is stale

The committed C file is this module's output (deterministic: the constants are written as
hexadecimal floats); a test regenerates it and compares. Each kernel carries a digest of its
source, which `kinematics.kernels` compares with the source generated from the models it
derives, so a library built from an older file is not used.
"""

from __future__ import annotations

import functools
import hashlib
import math
import string
import sys
from pathlib import Path

from ._deferred import casadi as ca
from . import interval as iv
from .modes import ALL_MODES, Mode
from .numpy_eval import point_program
from .symbolic import PARAMETRIC_FUNCTIONS, parametric_model

C_FILE = Path(__file__).with_name("_interval_kernels.c")
MODULE = "_interval_kernels"
"""The extension module's name (kinematics._interval_kernels, built by setup.py)."""

PRELUDE = r"""#include <math.h>
#include <stdint.h>
#include <string.h>

/* numpy's np.minimum / np.maximum: NaN if either is NaN, else the smaller / larger, the
   second argument on ties (so the sign of a zero is numpy's too). */
static inline double npmin(double a, double b) { return (a < b || isnan(a)) ? a : b; }
static inline double npmax(double a, double b) { return (a > b || isnan(a)) ? a : b; }
/* nextafter(x, +-INFINITY) (np.nextafter), inline: the next double in the representation's
   order; NaN stays NaN, +-inf towards itself stays, zero of either sign steps to the
   smallest subnormal, the largest finite double steps to inf. */
static inline double step_bits(double x, int64_t by) {
    int64_t bits; memcpy(&bits, &x, sizeof bits); bits += by; memcpy(&x, &bits, sizeof x); return x;
}
static inline double up(double x) {
    if (isnan(x) || x == INFINITY) return x;
    if (x == 0.0) return 4.9406564584124654e-324;
    return step_bits(x, x > 0.0 ? 1 : -1);
}
static inline double dn(double x) {
    if (isnan(x) || x == -INFINITY) return x;
    if (x == 0.0) return -4.9406564584124654e-324;
    return step_bits(x, x > 0.0 ? -1 : 1);
}

static inline void iv_add(double al, double ah, double bl, double bh, double *rl, double *rh) {
    *rl = dn(al + bl); *rh = up(ah + bh);
}
static inline void iv_sub(double al, double ah, double bl, double bh, double *rl, double *rh) {
    *rl = dn(al - bh); *rh = up(ah - bl);
}
static inline void iv_neg(double al, double ah, double *rl, double *rh) { *rl = -ah; *rh = -al; }
static inline void iv_twice(double al, double ah, double *rl, double *rh) {
    *rl = 2.0 * al; *rh = 2.0 * ah;
}
static inline void iv_mul(double al, double ah, double bl, double bh, double *rl, double *rh) {
    double p1 = al * bl, p2 = al * bh, p3 = ah * bl, p4 = ah * bh;
    double lo = npmin(npmin(p1, p2), npmin(p3, p4));
    double hi = npmax(npmax(p1, p2), npmax(p3, p4));
    *rl = dn(lo); *rh = up(hi);
}
static inline void iv_scale(double c, double al, double ah, double *rl, double *rh) {
    if (c >= 0) { *rl = dn(c * al); *rh = up(c * ah); }
    else { double l = dn(c * ah), h = up(c * al); *rl = l; *rh = h; }
}
static inline void iv_sq(double al, double ah, double *rl, double *rh) {
    double l2 = al * al, h2 = ah * ah;
    double lo = (al > 0 || ah < 0) ? npmin(l2, h2) : 0.0;
    *rl = npmax(dn(lo), 0.0); *rh = up(npmax(l2, h2));
}
static inline void iv_div(double al, double ah, double bl, double bh, double *rl, double *rh) {
    double q1 = al / bl, q2 = al / bh, q3 = ah / bl, q4 = ah / bh;
    double lo = dn(npmin(npmin(q1, q2), npmin(q3, q4)));
    double hi = up(npmax(npmax(q1, q2), npmax(q3, q4)));
    int zero = (bl <= 0.0) && (bh >= 0.0);
    *rl = zero ? -INFINITY : lo; *rh = zero ? INFINITY : hi;
}
static inline void iv_inv(double al, double ah, double *rl, double *rh) {
    iv_div(1.0, 1.0, al, ah, rl, rh);
}
static inline void iv_fabs(double al, double ah, double *rl, double *rh) {
    double lo = (al >= 0) ? al : ((ah <= 0) ? -ah : 0.0);
    double hi = npmax(fabs(al), fabs(ah));
    *rl = lo; *rh = hi;
}
static inline void iv_sqrt(double al, double ah, double *rl, double *rh) {
    double lo = npmax(dn(dn(sqrt(al))), 0.0), hi = up(up(sqrt(ah)));
    int bad = al < 0;
    *rl = bad ? -INFINITY : lo; *rh = bad ? INFINITY : hi;
}
/* libm's sin and cos, called as functions: through these pointers the compiler cannot
   merge a sin and a cos of one argument into sincos, or use a vector variant, whose last
   bits may differ from sin's and cos's (math.sin and math.cos call sin and cos). */
static double (*volatile libm_sin)(double) = sin;
static double (*volatile libm_cos)(double) = cos;

/* interval._trig: the endpoint values, and +-1 where an extremum may be inside */
static inline void iv_trig(double al, double ah, int is_sin, double phase_max, double *rl, double *rh) {
    double (*f)(double) = is_sin ? libm_sin : libm_cos;
    double fl = f(al), fh = f(ah);
    double lo = dn(dn(npmin(fl, fh))), hi = up(up(npmax(fl, fh)));
    double ul = (al - phase_max) * INV_PI, uh = (ah - phase_max) * INV_PI;
    double slack = TRIG_SLACK * ((1.0 + fabs(ul)) + fabs(uh));
    double first = ceil(ul - slack), last = floor(uh + slack);
    double count = (last - first) + 1.0;
    int first_even = fmod(first, 2.0) == 0.0; /* np.mod(first, 2.0) == 0.0 for every double */
    int finite = isfinite(al) && isfinite(ah);
    int has_max = !finite || (count >= 2.0) || ((count >= 1.0) && first_even);
    int has_min = !finite || (count >= 2.0) || ((count >= 1.0) && !first_even);
    *rl = has_min ? -1.0 : npmax(lo, -1.0);
    *rh = has_max ? 1.0 : npmin(hi, 1.0);
}
static inline void iv_sin(double al, double ah, double *rl, double *rh) {
    iv_trig(al, ah, 1, PHASE_SIN, rl, rh);
}
static inline void iv_cos(double al, double ah, double *rl, double *rh) {
    iv_trig(al, ah, 0, PHASE_COS, rl, rh);
}
"""


def c_literal(x: float) -> str:
    """C source for the double x, exactly (a hexadecimal float; inf and nan by name)."""
    if math.isnan(x):
        return "NAN"
    if math.isinf(x):
        return "INFINITY" if x > 0 else "(-INFINITY)"
    return f"({float(x).hex()})" if x < 0 or (x == 0 and math.copysign(1.0, x) < 0) else float(x).hex()


def _constants() -> str:
    """The doubles of `interval` the helpers use, as exact literals."""
    return "\n".join([
        f"#define INV_PI {c_literal(iv.INV_PI)}",
        f"#define TRIG_SLACK {c_literal(iv._TRIG_SLACK)}",
        f"#define PHASE_SIN {c_literal(iv.PHASE_MAX['sin'])}",
        f"#define PHASE_COS {c_literal(iv.PHASE_MAX['cos'])}",
    ])


def prelude() -> str:
    """The helpers every kernel uses (their text is part of each kernel's digest)."""
    return _constants() + "\n" + PRELUDE


def symbol(mode: Mode | int, name: str) -> str:
    """The C name of the kernel of `name` in `mode`."""
    return f"mmpr_m{int(mode)}_{name}"


def kernel_source(fun: ca.Function, name: str) -> str:
    """One C function `void name(long long n, const double *in_lo, const double *in_hi,
    double *out_lo, double *out_hi)` running `interval_program(fun)` on n boxes: inputs packed
    row by row (n, sum of input sizes), outputs likewise (n, sum of output sizes; entries
    that are not structural non-zeros are left as they are); NaN bounds become [-inf, inf]
    (`interval.sanitize`)."""
    program = iv.interval_program(fun)
    in_off = [0]
    for i in range(fun.n_in()):
        in_off.append(in_off[-1] + fun.sparsity_in(i).numel())
    out_off = [0]
    for j in range(fun.n_out()):
        out_off.append(out_off[-1] + fun.sparsity_out(j).numel())
    regs = sorted({step[1] for step in program if step[0] in ("input", "copy", "scale", "op")})

    def ref(a) -> tuple[str, str]:
        return (c_literal(a[1]), c_literal(a[2])) if a[0] == "c" else (f"l{a[1]}", f"h{a[1]}")

    body: list[str] = []
    for step in program:
        kind = step[0]
        if kind == "input":
            _, r, i, k = step
            body.append(f"l{r} = il[{in_off[i] + k}]; h{r} = ih[{in_off[i] + k}];")
        elif kind == "output":
            _, j, nz, a = step
            lo, hi = ref(a)
            body.append(f"ol[{out_off[j] + nz}] = {lo}; oh[{out_off[j] + nz}] = {hi};")
        elif kind == "copy":
            _, r, src = step
            body.append(f"l{r} = l{src}; h{r} = h{src};")
        elif kind == "scale":
            _, r, c, src = step
            body.append(f"iv_scale({c_literal(c)}, l{src}, h{src}, &l{r}, &h{r});")
        else:
            _, r, op, operands = step
            args = ", ".join(x for a in operands for x in ref(a))
            body.append(f"iv_{op}({args}, &l{r}, &h{r});")
    decl = (f"    double {', '.join(f'l{r}, h{r}' for r in regs)};" if regs else "")
    lines = [
        f"/* {fun.name()}: {', '.join(fun.name_in())} -> {', '.join(fun.name_out())}, one box */",
        f"static inline void {name}_box(const double *il, const double *ih, double *ol, double *oh) {{",
    ]
    if decl:
        lines.append(decl)
    lines += ["    " + line for line in body]
    lines += [
        f"    for (int q = 0; q < {out_off[-1]}; ++q)",
        "        if (isnan(ol[q]) || isnan(oh[q])) { ol[q] = -INFINITY; oh[q] = INFINITY; }",
        "}",
        f"void {name}(long long n, const double *in_lo, const double *in_hi, double *out_lo, double *out_hi) {{",
        "    for (long long b = 0; b < n; ++b)",
        f"        {name}_box(in_lo + b * {in_off[-1]}, in_hi + b * {in_off[-1]}, out_lo + b * {out_off[-1]}, "
        f"out_hi + b * {out_off[-1]});",
        "}",
    ]
    return "\n".join(lines) + "\n"


POINT_C = {
    "add": "({0} + {1})", "sub": "({0} - {1})", "mul": "({0} * {1})", "div": "({0} / {1})",
    "neg": "(-{0})", "sq": "({0} * {0})", "twice": "(2.0 * {0})", "inv": "(1.0 / {0})",
    "sqrt": "sqrt({0})", "sin": "libm_sin({0})", "cos": "libm_cos({0})", "fabs": "fabs({0})",
}
"""numpy_eval.POINT_NUMPY in C (the same IEEE operations; sin and cos through libm)."""


def point_source(fun: ca.Function, name: str) -> str:
    """`static inline void name_box(const double *in, double *out)`: `numpy_eval.point_program(fun)`
    on one point, inputs packed (sum of input sizes), outputs packed (sum of output sizes;
    entries that are not structural non-zeros left as they are)."""
    program = point_program(fun)
    in_off = [0]
    for i in range(fun.n_in()):
        in_off.append(in_off[-1] + fun.sparsity_in(i).numel())
    out_off = [0]
    for j in range(fun.n_out()):
        out_off.append(out_off[-1] + fun.sparsity_out(j).numel())
    regs = sorted({step[1] for step in program if step[0] in ("input", "copy", "op")})

    def ref(a) -> str:
        return c_literal(a[1]) if a[0] == "c" else f"w{a[1]}"

    lines = [f"/* {fun.name()}, point values (numpy_eval.point_program), one point */",
             f"static inline void {name}_box(const double *in, double *out) {{"]
    if regs:
        lines.append(f"    double {', '.join(f'w{r}' for r in regs)};")
    for step in program:
        if step[0] == "input":
            lines.append(f"    w{step[1]} = in[{in_off[step[2]] + step[3]}];")
        elif step[0] == "output":
            lines.append(f"    out[{out_off[step[1]] + step[2]}] = {ref(step[3])};")
        elif step[0] == "copy":
            lines.append(f"    w{step[1]} = w{step[2]};")
        else:
            lines.append(f"    w{step[1]} = " + POINT_C[step[2]].format(*[ref(a) for a in step[3]]) + ";")
    lines.append("}")
    return "\n".join(lines) + "\n"


NEWTON = string.Template(r"""/* kinematics/krawczyk.py `newton` (the point path), box by box: x -= inv3(A(x, rho)) F(x, rho),
   inv3 by the adjugate as krawczyk.inv3, the product summed in index order. */
void ${NAME}(long long n, long long iterations, double *x, const double *rho, const double *g) {
    for (long long b = 0; b < n; ++b) {
        double in[11], J[18] = {0}, F[3] = {0}, *xb = x + 3 * b;
        for (int k = 0; k < 3; ++k) in[3 + k] = rho[3 * b + k];
        for (int k = 0; k < 5; ++k) in[6 + k] = g[k];
        for (long long it = 0; it < iterations; ++it) {
            for (int k = 0; k < 3; ++k) in[k] = xb[k];
            ${JAC}_box(in, J);
            ${F}_box(in, F);
            /* A[i][j] = J[i + 3 j] (column-major) */
            double a = J[0], bb = J[3], c = J[6], d = J[1], e = J[4], f = J[7], gg = J[2], h = J[5], k = J[8];
            double adj[9] = {e * k - f * h, c * h - bb * k, bb * f - c * e,
                             f * gg - d * k, a * k - c * gg, c * d - a * f,
                             d * h - e * gg, bb * gg - a * h, a * e - bb * d};
            double det = a * adj[0] + bb * adj[3] + c * adj[6];
            double step[3];
            for (int i = 0; i < 3; ++i) {
                double y0 = adj[3 * i] / det, y1 = adj[3 * i + 1] / det, y2 = adj[3 * i + 2] / det;
                step[i] = y0 * F[0] + y1 * F[1] + y2 * F[2];
            }
            for (int q = 0; q < 3; ++q) xb[q] = xb[q] - step[q];
        }
    }
}
""")
"""krawczyk.newton of one mode on the point kernels of F and jacobians; instantiated per mode."""

POSE = string.Template(r"""/* kinematics/krawczyk.py `jacobian_inverse` and `pose_spread`, point by point: the same
   products and sums, in index order. */
static inline void ${NAME}_inv3(const double *J, double *Y) {
    double a = J[0], bb = J[3], c = J[6], d = J[1], e = J[4], f = J[7], gg = J[2], h = J[5], k = J[8];
    double adj[9] = {e * k - f * h, c * h - bb * k, bb * f - c * e,
                     f * gg - d * k, a * k - c * gg, c * d - a * f,
                     d * h - e * gg, bb * gg - a * h, a * e - bb * d};
    double det = a * adj[0] + bb * adj[3] + c * adj[6];
    for (int q = 0; q < 9; ++q) Y[q] = adj[q] / det;
}
void ${NAME}_inverse(long long n, const double *x, const double *rho, const double *g, double *Y) {
    for (long long b = 0; b < n; ++b) {
        double in[11], J[18] = {0}, *y = Y + 9 * b;
        for (int k = 0; k < 3; ++k) { in[k] = x[3 * b + k]; in[3 + k] = rho[3 * b + k]; }
        for (int k = 0; k < 5; ++k) in[6 + k] = g[k];
        ${JAC}_box(in, J);
        ${NAME}_inv3(J, y);
        int finite = 1;
        for (int q = 0; q < 9; ++q) finite &= isfinite(y[q]) != 0;
        if (!finite) for (int q = 0; q < 9; ++q) y[q] = NAN;
    }
}
void ${NAME}_spread(long long n, long long has_vel, const double *x, const double *rho, const double *mid_lo,
                    const double *mid_hi, const double *vel_lo, const double *vel_hi, const double *half,
                    const double *g, double *out) {
    for (long long b = 0; b < n; ++b) {
        double in[11], J[18] = {0}, F[3] = {0}, Y[9], YB[9], s[3];
        for (int k = 0; k < 3; ++k) { in[k] = x[3 * b + k]; in[3 + k] = rho[3 * b + k]; }
        for (int k = 0; k < 5; ++k) in[6 + k] = g[k];
        ${JAC}_box(in, J);
        ${F}_box(in, F);
        ${NAME}_inv3(J, Y);
        /* B[i][k] = J[9 + i + 3 k] */
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k)
                YB[3 * i + k] = Y[3 * i] * J[9 + 3 * k] + Y[3 * i + 1] * J[10 + 3 * k] + Y[3 * i + 2] * J[11 + 3 * k];
        const double *ml = mid_lo + 3 * b, *mh = mid_hi + 3 * b;
        double mr[3] = {0.5 * (mh[0] - ml[0]), 0.5 * (mh[1] - ml[1]), 0.5 * (mh[2] - ml[2])};
        for (int i = 0; i < 3; ++i) {
            s[i] = fabs(YB[3 * i]) * mr[0] + fabs(YB[3 * i + 1]) * mr[1] + fabs(YB[3 * i + 2]) * mr[2];
            s[i] = s[i] + fabs(Y[3 * i] * F[0] + Y[3 * i + 1] * F[1] + Y[3 * i + 2] * F[2]);
        }
        if (has_vel) {
            const double *vl = vel_lo + 3 * b, *vh = vel_hi + 3 * b;
            double vm[3], vr[3], h = half[b];
            for (int k = 0; k < 3; ++k) { vm[k] = 0.5 * (vl[k] + vh[k]); vr[k] = 0.5 * (vh[k] - vl[k]); }
            for (int i = 0; i < 3; ++i) {
                s[i] = s[i] + h * fabs(YB[3 * i] * vm[0] + YB[3 * i + 1] * vm[1] + YB[3 * i + 2] * vm[2]);
                s[i] = s[i] + h * (fabs(YB[3 * i]) * vr[0] + fabs(YB[3 * i + 1]) * vr[1] + fabs(YB[3 * i + 2]) * vr[2]);
            }
        }
        for (int i = 0; i < 3; ++i) out[3 * b + i] = s[i];
    }
}
""")
"""The point matrix Y = A^-1 and the linearised pose spread of one mode; instantiated per mode."""


@functools.lru_cache(maxsize=None)
def newton_kernel(mode: Mode | int) -> tuple[str, str]:
    """(C source, digest) of the Newton kernel of `mode`, with the point kernels it calls."""
    models = parametric_model(Mode(int(mode)))
    points = (point_source(models["F"], symbol(mode, "F_point"))
              + point_source(models["jacobians"], symbol(mode, "jacobians_point")))
    source = points + NEWTON.substitute(NAME=symbol(mode, "newton"), F=symbol(mode, "F_point"),
                                        JAC=symbol(mode, "jacobians_point"))
    return source, digest(source)


@functools.lru_cache(maxsize=None)
def pose_kernel(mode: Mode | int) -> tuple[str, str]:
    """(C source, digest) of the Y and spread kernels of `mode` (POSE; after `newton_kernel`'s
    point kernels in the file, which its digest covers)."""
    source = POSE.substitute(NAME=symbol(mode, "pose"), F=symbol(mode, "F_point"), JAC=symbol(mode, "jacobians_point"))
    return source, digest(newton_kernel(mode)[0] + source)


KRAWCZYK = string.Template(r"""/* kinematics/krawczyk.py `_iterations`, box by box, on the kernels $F and $JAC: the same
   operations in the same order (point_matvec, point_matmat, matvec: products, then sums in
   index order, each rounded outward). Y (n, 3, 3) row-major; A and B come from $JAC's
   output in CasADi's column-major order. */
static inline void ${NAME}_pmatvec(const double *y, const double *xl, const double *xh, double *rl, double *rh) {
    for (int i = 0; i < 3; ++i) {
        double sl = 0.0, sh = 0.0;
        for (int j = 0; j < 3; ++j) {
            double p1 = y[3 * i + j] * xl[j], p2 = y[3 * i + j] * xh[j];
            double pl = dn(npmin(p1, p2)), ph = up(npmax(p1, p2));
            if (j == 0) { sl = pl; sh = ph; } else iv_add(sl, sh, pl, ph, &sl, &sh);
        }
        rl[i] = sl; rh[i] = sh;
    }
}
/* The lengths' term of the mean-value form over their box: (Y F_g(X, R, G)) (G - g0), the
   product Y F_g taken first (the rows of F share the lengths) and summed in index order. */
static inline void ${NAME}_lengths(const double *YGl, const double *YGh, const double *dgl, const double *dgh,
                                   double *Tl, double *Th) {
    for (int i = 0; i < 3; ++i) {
        double sl = 0.0, sh = 0.0;
        for (int k = 0; k < 5; ++k) {
            double pl, ph;
            iv_mul(YGl[5 * i + k], YGh[5 * i + k], dgl[k], dgh[k], &pl, &ph);
            if (k == 0) { sl = pl; sh = ph; } else iv_add(sl, sh, pl, ph, &sl, &sh);
        }
        Tl[i] = sl; Th[i] = sh;
    }
}
static inline void ${NAME}_yf(int path, const double *y, const double *xt, const double *rl, const double *rh,
                              const double *ml, const double *mh, const double *vl, const double *vh, double half,
                              const double *gl, const double *gh, int unc, const double *g0, const double *YGl,
                              const double *YGh, const double *dgl, const double *dgh, double *YFl, double *YFh) {
    double il[11], ih[11], Fl[9] = {0}, Fh[9] = {0}, Tl[3], Th[3];
    for (int k = 0; k < 3; ++k) { il[k] = xt[k]; ih[k] = xt[k]; }
    /* over a box of lengths: F at the point g0, plus the lengths' term (mean-value form) */
    for (int k = 0; k < 5; ++k) { il[6 + k] = unc ? g0[k] : gl[k]; ih[6 + k] = unc ? g0[k] : gh[k]; }
    if (unc) ${NAME}_lengths(YGl, YGh, dgl, dgh, Tl, Th);
    if (!path) {
        for (int k = 0; k < 3; ++k) { il[3 + k] = rl[k]; ih[3 + k] = rh[k]; }
        ${F}_box(il, ih, Fl, Fh);
        ${NAME}_pmatvec(y, Fl, Fh, YFl, YFh);
        if (unc) for (int i = 0; i < 3; ++i) iv_add(YFl[i], YFh[i], Tl[i], Th[i], &YFl[i], &YFh[i]);
        return;
    }
    double Jl[18] = {0}, Jh[18] = {0}, BVl[3], BVh[3], Gl[3], Gh[3], Pl[3], Ph[3];
    for (int k = 0; k < 3; ++k) { il[3 + k] = ml[k]; ih[3 + k] = mh[k]; }
    ${F}_box(il, ih, Fl, Fh);
    for (int k = 0; k < 3; ++k) { il[3 + k] = rl[k]; ih[3 + k] = rh[k]; }
    for (int k = 0; k < 5; ++k) { il[6 + k] = gl[k]; ih[6 + k] = gh[k]; }
    ${JAC}_box(il, ih, Jl, Jh);
    for (int i = 0; i < 3; ++i) {  /* matvec(B, velocity) */
        double sl = 0.0, sh = 0.0;
        for (int j = 0; j < 3; ++j) {
            double pl, ph;
            iv_mul(Jl[9 + i + 3 * j], Jh[9 + i + 3 * j], vl[j], vh[j], &pl, &ph);
            if (j == 0) { sl = pl; sh = ph; } else iv_add(sl, sh, pl, ph, &sl, &sh);
        }
        BVl[i] = sl; BVh[i] = sh;
    }
    ${NAME}_pmatvec(y, BVl, BVh, Gl, Gh);
    for (int i = 0; i < 3; ++i) iv_mul(Gl[i], Gh[i], -half, half, &Gl[i], &Gh[i]);
    ${NAME}_pmatvec(y, Fl, Fh, Pl, Ph);
    for (int i = 0; i < 3; ++i) iv_add(Pl[i], Ph[i], Gl[i], Gh[i], &YFl[i], &YFh[i]);
    if (unc) for (int i = 0; i < 3; ++i) iv_add(YFl[i], YFh[i], Tl[i], Th[i], &YFl[i], &YFh[i]);
}
void ${NAME}(long long n, long long iterations, long long path, const double *rho_lo, const double *rho_hi,
             const double *xc, const double *X_lo, const double *X_hi, const double *Y,
             const double *mid_lo, const double *mid_hi, const double *vel_lo, const double *vel_hi,
             const double *half, const double *g_lo, const double *g_hi,
             unsigned char *proved_out, double *X_lo_out, double *X_hi_out, double *K_lo_out, double *K_hi_out) {
    for (long long b = 0; b < n; ++b) {
        const double *y = Y + 9 * b, *rl = rho_lo + 3 * b, *rh = rho_hi + 3 * b, *c = xc + 3 * b;
        const double *ml = path ? mid_lo + 3 * b : 0, *mh = path ? mid_hi + 3 * b : 0;
        const double *vl = path ? vel_lo + 3 * b : 0, *vh = path ? vel_hi + 3 * b : 0;
        double hb = path ? half[b] : 0.0;
        double xt[3], Xl[3], Xh[3], YFl[3], YFh[3];
        for (int k = 0; k < 3; ++k) { xt[k] = c[k]; Xl[k] = X_lo[3 * b + k]; Xh[k] = X_hi[3 * b + k]; }
        int unc = 0;
        double g0[5], dgl[5], dgh[5], YGl[15] = {0}, YGh[15] = {0};
        for (int k = 0; k < 5; ++k) unc |= g_lo[k] != g_hi[k];
        if (unc) {  /* F_g over the first box (x~ stays in it), point_matmat(Y, F_g) */
            double il[11], ih[11], Gl[15] = {0}, Gh[15] = {0};
            for (int k = 0; k < 5; ++k) {
                g0[k] = 0.5 * (g_lo[k] + g_hi[k]);
                iv_sub(g_lo[k], g_hi[k], g0[k], g0[k], &dgl[k], &dgh[k]);
                il[6 + k] = g_lo[k]; ih[6 + k] = g_hi[k];
            }
            for (int k = 0; k < 3; ++k) { il[k] = Xl[k]; ih[k] = Xh[k]; il[3 + k] = rl[k]; ih[3 + k] = rh[k]; }
            ${FG}_box(il, ih, Gl, Gh);
            for (int i = 0; i < 3; ++i)
                for (int q = 0; q < 5; ++q) {
                    double sl = 0.0, sh = 0.0;
                    for (int k = 0; k < 3; ++k) {
                        double p1 = y[3 * i + k] * Gl[k + 3 * q], p2 = y[3 * i + k] * Gh[k + 3 * q];
                        double pl = dn(npmin(p1, p2)), ph = up(npmax(p1, p2));
                        if (k == 0) { sl = pl; sh = ph; } else iv_add(sl, sh, pl, ph, &sl, &sh);
                    }
                    YGl[5 * i + q] = sl; YGh[5 * i + q] = sh;
                }
        }
        ${NAME}_yf((int)path, y, xt, rl, rh, ml, mh, vl, vh, hb, g_lo, g_hi, unc, g0, YGl, YGh, dgl, dgh, YFl, YFh);
        int proved = 0, empty = 0;
        for (long long it = 0; it < iterations; ++it) {
            double il[11], ih[11], Jl[18] = {0}, Jh[18] = {0}, Ml[9], Mh[9], Kl[3], Kh[3];
            for (int k = 0; k < 3; ++k) { il[k] = Xl[k]; ih[k] = Xh[k]; il[3 + k] = rl[k]; ih[3 + k] = rh[k]; }
            for (int k = 0; k < 5; ++k) { il[6 + k] = g_lo[k]; ih[6 + k] = g_hi[k]; }
            ${JAC}_box(il, ih, Jl, Jh);
            for (int i = 0; i < 3; ++i)  /* I - point_matmat(Y, A) */
                for (int q = 0; q < 3; ++q) {
                    double sl = 0.0, sh = 0.0;
                    for (int k = 0; k < 3; ++k) {
                        double p1 = y[3 * i + k] * Jl[k + 3 * q], p2 = y[3 * i + k] * Jh[k + 3 * q];
                        double pl = dn(npmin(p1, p2)), ph = up(npmax(p1, p2));
                        if (k == 0) { sl = pl; sh = ph; } else iv_add(sl, sh, pl, ph, &sl, &sh);
                    }
                    double e = (i == q) ? 1.0 : 0.0;
                    iv_sub(e, e, sl, sh, &Ml[3 * i + q], &Mh[3 * i + q]);
                }
            for (int i = 0; i < 3; ++i) {  /* K = (xt - YF) + M (X - xt) */
                double sl = 0.0, sh = 0.0;
                for (int j = 0; j < 3; ++j) {
                    double dl, dh, pl, ph;
                    iv_sub(Xl[j], Xh[j], xt[j], xt[j], &dl, &dh);
                    iv_mul(Ml[3 * i + j], Mh[3 * i + j], dl, dh, &pl, &ph);
                    if (j == 0) { sl = pl; sh = ph; } else iv_add(sl, sh, pl, ph, &sl, &sh);
                }
                double tl, th;
                iv_sub(xt[i], xt[i], YFl[i], YFh[i], &tl, &th);
                iv_add(tl, th, sl, sh, &Kl[i], &Kh[i]);
            }
            if (it == 0)
                for (int k = 0; k < 3; ++k) { K_lo_out[3 * b + k] = Kl[k]; K_hi_out[3 * b + k] = Kh[k]; }
            int inside = 1;
            for (int k = 0; k < 3; ++k) inside &= (Kl[k] > Xl[k]) && (Kh[k] < Xh[k]);
            if (inside && !empty) proved = 1;
            for (int k = 0; k < 3; ++k) {
                Xl[k] = isnan(Kl[k]) ? Xl[k] : npmax(Xl[k], Kl[k]);
                Xh[k] = isnan(Kh[k]) ? Xh[k] : npmin(Xh[k], Kh[k]);
            }
            for (int k = 0; k < 3; ++k) if (Xl[k] > Xh[k]) empty = 1;
            if (empty) for (int k = 0; k < 3; ++k) { Xl[k] = c[k]; Xh[k] = c[k]; }
            if (it + 1 < iterations) {
                int out = 0;
                for (int k = 0; k < 3; ++k) out |= (xt[k] < Xl[k]) || (xt[k] > Xh[k]);
                if (out) {
                    for (int k = 0; k < 3; ++k) xt[k] = 0.5 * (Xl[k] + Xh[k]);
                    ${NAME}_yf((int)path, y, xt, rl, rh, ml, mh, vl, vh, hb, g_lo, g_hi, unc, g0, YGl, YGh, dgl, dgh,
                               YFl, YFh);
                }
            }
        }
        proved_out[b] = (unsigned char)(proved && !empty);
        for (int k = 0; k < 3; ++k) { X_lo_out[3 * b + k] = Xl[k]; X_hi_out[3 * b + k] = Xh[k]; }
    }
}
""")
"""The Krawczyk iterations of one mode (kinematics.krawczyk `_iterations`), on its F and
jacobians kernels; instantiated per mode."""


def krawczyk_source(mode: Mode | int) -> str:
    """The C function `symbol(mode, "krawczyk")` (see KRAWCZYK)."""
    return KRAWCZYK.substitute(NAME=symbol(mode, "krawczyk"), F=symbol(mode, "F"), JAC=symbol(mode, "jacobians"),
                               FG=symbol(mode, "F_lengths"))


@functools.lru_cache(maxsize=None)
def krawczyk_kernel(mode: Mode | int) -> tuple[str, str]:
    """(C source, digest) of the Krawczyk kernel of `mode`: its digest covers the F and
    jacobians kernels it calls."""
    source = krawczyk_source(mode)
    return source, digest(kernel(mode, "F")[0] + kernel(mode, "jacobians")[0] + kernel(mode, "F_lengths")[0] + source)


CUBIC = r"""/* kinematics/cubic.py (`_rho_range`, `_velocity_range`, `_rho_at`), element by element: the
   same interval operations in the same order. Arrays (n, 3) row-major, times (n,). */
static inline void cb_half(double x, double *l, double *h) { *l = dn(0.5 * x); *h = up(0.5 * x); }
static inline void cb_poly(double r, double v, double a, double j6l, double j6h, double tl, double th,
                           double *rl, double *rh) {
    double ql, qh, hl, hh;
    iv_mul(tl, th, j6l, j6h, &ql, &qh);
    cb_half(a, &hl, &hh);
    iv_add(ql, qh, hl, hh, &ql, &qh);
    iv_mul(tl, th, ql, qh, &ql, &qh);
    iv_add(ql, qh, v, v, &ql, &qh);
    iv_mul(tl, th, ql, qh, &ql, &qh);
    iv_add(ql, qh, r, r, rl, rh);
}
static inline void cb_dpoly(double v, double a, double j, double tau, double *rl, double *rh) {
    double ql, qh, hl, hh;
    cb_half(j, &hl, &hh);
    iv_mul(tau, tau, hl, hh, &ql, &qh);
    iv_add(ql, qh, a, a, &ql, &qh);
    iv_mul(tau, tau, ql, qh, &ql, &qh);
    iv_add(ql, qh, v, v, rl, rh);
}
void mmpr_cubic_range(long long n, const double *R, const double *V, const double *A, const double *JL,
                      const double *JH, const double *S0, const double *S1, double *lo_out, double *hi_out) {
    for (long long e = 0; e < 3 * n; ++e) {
        double r = R[e], v = V[e], a = A[e], jlo = JL[e], jhi = JH[e];
        double s0 = S0[e / 3] * 1.0, s1 = S1[e / 3] * 1.0;
        double l0, h0, l1, h1;
        cb_poly(r, v, a, 0.0, 0.0, s0, s0, &l0, &h0);
        cb_poly(r, v, a, 0.0, 0.0, s1, s1, &l1, &h1);
        double lo = npmin(l0, l1), hi = npmax(h0, h1);
        double tv = -v / a;
        double slack = EIGHT_EPS * (fabs(tv) + s1);
        int has_vertex = (a != 0) && isfinite(tv) && (tv >= s0 - slack) && (tv <= s1 + slack);
        double ql, qh, vl, vh;
        iv_sq(v, v, &ql, &qh);
        iv_div(ql, qh, 2.0 * a, 2.0 * a, &ql, &qh);
        iv_sub(r, r, ql, qh, &vl, &vh);
        if (has_vertex) { lo = npmin(lo, vl); hi = npmax(hi, vh); }
        double t3l = dn(dn(s0 * s0) * s0), t3h = up(up(s1 * s1) * s1);
        double j6l = dn(jlo / 6.0), j6h = up(jhi / 6.0);
        iv_mul(t3l, t3h, j6l, j6h, &ql, &qh);
        iv_add(lo, hi, ql, qh, &lo, &hi);
        int exact = (jlo == jhi) && (jlo != 0);
        if (exact) {
            double j = jlo, el, eh, dl, dh, ml, mh;
            cb_poly(r, v, a, j6l, j6h, s0, s0, &l0, &h0);
            cb_poly(r, v, a, j6l, j6h, s1, s1, &l1, &h1);
            el = npmin(l0, l1); eh = npmax(h0, h1);
            iv_sq(a, a, &ql, &qh);
            iv_mul(2.0 * j, 2.0 * j, v, v, &ml, &mh);
            iv_sub(ql, qh, ml, mh, &dl, &dh);
            int monotone = dh < 0;
            double root = sqrt(npmax(a * a - 2.0 * j * v, 0.0));
            double roots[2] = {(-a - root) / j, (-a + root) / j};
            double delta = 1e-9 * (s1 - s0) + SIXTEEN_EPS * ((fabs(roots[0]) + fabs(roots[1])) + s1);
            int verified = fabs(roots[1] - roots[0]) > 2.0 * delta;
            for (int q = 0; q < 2; ++q) {
                double tr = roots[q], pl, ph, xl, xh;
                cb_dpoly(v, a, j, tr - delta, &pl, &ph);
                cb_dpoly(v, a, j, tr + delta, &ql, &qh);
                verified = verified && (((ph < 0) && (ql > 0)) || ((pl > 0) && (qh < 0)));
                double bl = npmax(tr - delta, s0), bh = npmin(tr + delta, s1);
                int meets = (bl <= bh) && !monotone;
                cb_poly(r, v, a, j6l, j6h, meets ? bl : s0, meets ? bh : s0, &xl, &xh);
                if (meets) { el = npmin(el, xl); eh = npmax(eh, xh); }
            }
            if (monotone || verified) { lo = npmax(lo, el); hi = npmin(hi, eh); }
        }
        lo_out[e] = lo; hi_out[e] = hi;
    }
}
void mmpr_cubic_velocity(long long n, const double *V, const double *A, const double *JL, const double *JH,
                         const double *S0, const double *S1, double *lo_out, double *hi_out) {
    for (long long e = 0; e < 3 * n; ++e) {
        double s0 = S0[e / 3] * 1.0, s1 = S1[e / 3] * 1.0, ql, qh;
        iv_mul(s0, s1, dn(0.5 * JL[e]), up(0.5 * JH[e]), &ql, &qh);
        iv_add(ql, qh, A[e], A[e], &ql, &qh);
        iv_mul(s0, s1, ql, qh, &ql, &qh);
        iv_add(ql, qh, V[e], V[e], &lo_out[e], &hi_out[e]);
    }
}
void mmpr_cubic_at(long long n, const double *R, const double *V, const double *A, const double *JL,
                   const double *JH, const double *S, double *lo_out, double *hi_out) {
    for (long long e = 0; e < 3 * n; ++e) {
        double s = S[e / 3] * 1.0;
        cb_poly(R[e], V[e], A[e], dn(JL[e] / 6.0), up(JH[e] / 6.0), s, s, &lo_out[e], &hi_out[e]);
    }
}
"""
"""kinematics.cubic's enclosures in C (written once, by hand: not a CasADi Function)."""


@functools.lru_cache(maxsize=None)
def cubic_kernel() -> tuple[str, str]:
    """(C source, digest) of the cubic pieces' kernels (mmpr_cubic_range, _velocity, _at)."""
    eps = float(__import__("numpy").finfo(float).eps)
    source = (f"#define EIGHT_EPS {c_literal(8.0 * eps)}\n#define SIXTEEN_EPS {c_literal(16.0 * eps)}\n" + CUBIC)
    return source, digest(source)


def digest(source: str) -> str:
    """The digest a kernel carries: of the helpers and its own source."""
    return hashlib.sha256((prelude() + source).encode()).hexdigest()[:32]


@functools.lru_cache(maxsize=None)
def kernel(mode: Mode | int, name: str) -> tuple[str, str]:
    """(C source, digest) of the kernel of `name` in `mode`, from the parametric model."""
    source = kernel_source(parametric_model(Mode(int(mode)))[name], symbol(mode, name))
    return source, digest(source)


def generate() -> str:
    """The whole C file: the helpers, every kernel with its digest, and the (empty) Python
    module that lets setuptools build it as an extension (the kernels are loaded with ctypes)."""
    parts = [
        "/* Generated by kinematics/interval_c.py from the parametric models of kinematics/symbolic.py:\n"
        "   do not edit; regenerate with `python -m kinematics.interval_c`. */\n"
        "#define PY_SSIZE_T_CLEAN\n#include <Python.h>\n",
        prelude(),
    ]
    for mode in ALL_MODES:
        for name in PARAMETRIC_FUNCTIONS:
            source, dig = kernel(mode, name)
            parts.append(source)
            parts.append(f'const char {symbol(mode, name)}_digest[] = "{dig}";\n')
        source, dig = krawczyk_kernel(mode)
        parts.append(source)
        parts.append(f'const char {symbol(mode, "krawczyk")}_digest[] = "{dig}";\n')
        source, dig = newton_kernel(mode)
        parts.append(source)
        parts.append(f'const char {symbol(mode, "newton")}_digest[] = "{dig}";\n')
        source, dig = pose_kernel(mode)
        parts.append(source)
        parts.append(f'const char {symbol(mode, "pose")}_digest[] = "{dig}";\n')
    source, dig = cubic_kernel()
    parts.append(source)
    parts.append(f'const char mmpr_cubic_digest[] = "{dig}";\n')
    parts.append(
        f"static struct PyModuleDef module = {{PyModuleDef_HEAD_INIT, \"{MODULE}\",\n"
        "    \"Interval kernels of the closure Functions (ctypes entry points; see kinematics/kernels.py).\",\n"
        "    -1, NULL};\n"
        f"PyMODINIT_FUNC PyInit_{MODULE}(void) {{ return PyModule_Create(&module); }}\n")
    return "\n".join(parts)


def main(argv: list[str] | None = None) -> int:
    from .generated import generator_main  # noqa: PLC0415

    return generator_main(C_FILE, generate, "kinematics.interval_c", "the parametric models", argv)


if __name__ == "__main__":
    sys.exit(main())
