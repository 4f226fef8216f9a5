"""C source of the interval kernels: the programs of `interval.interval_program`, emitted as C.

For every mode and every closure Function (`symbolic.CLOSURE_FUNCTIONS`) of the parametric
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

import argparse
import hashlib
import math
import sys
from pathlib import Path

import casadi as ca

from . import interval as iv
from .modes import ALL_MODES, Mode
from .symbolic import CLOSURE_FUNCTIONS, parametric_model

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
    decl = (f"        double {', '.join(f'l{r}, h{r}' for r in regs)};" if regs else "")
    lines = [
        f"/* {fun.name()}: {', '.join(fun.name_in())} -> {', '.join(fun.name_out())} */",
        f"void {name}(long long n, const double *in_lo, const double *in_hi, double *out_lo, double *out_hi) {{",
        "    for (long long b = 0; b < n; ++b) {",
        f"        const double *il = in_lo + b * {in_off[-1]}, *ih = in_hi + b * {in_off[-1]};",
        f"        double *ol = out_lo + b * {out_off[-1]}, *oh = out_hi + b * {out_off[-1]};",
    ]
    if decl:
        lines.append(decl)
    lines += ["        " + line for line in body]
    lines += [
        f"        for (int q = 0; q < {out_off[-1]}; ++q)",
        "            if (isnan(ol[q]) || isnan(oh[q])) { ol[q] = -INFINITY; oh[q] = INFINITY; }",
        "    }",
        "}",
    ]
    return "\n".join(lines) + "\n"


def digest(source: str) -> str:
    """The digest a kernel carries: of the helpers and its own source."""
    return hashlib.sha256((prelude() + source).encode()).hexdigest()[:32]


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
        for name in CLOSURE_FUNCTIONS:
            source, dig = kernel(mode, name)
            parts.append(source)
            parts.append(f'const char {symbol(mode, name)}_digest[] = "{dig}";\n')
    parts.append(
        f"static struct PyModuleDef module = {{PyModuleDef_HEAD_INIT, \"{MODULE}\",\n"
        "    \"Interval kernels of the closure Functions (ctypes entry points; see kinematics/kernels.py).\",\n"
        "    -1, NULL};\n"
        f"PyMODINIT_FUNC PyInit_{MODULE}(void) {{ return PyModule_Create(&module); }}\n")
    return "\n".join(parts)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Generate kinematics/_interval_kernels.c from the parametric models.")
    ap.add_argument("--check", action="store_true", help="exit 1 if the committed file differs from the generator's")
    args = ap.parse_args(argv)
    text = generate()
    if args.check:
        same = C_FILE.exists() and C_FILE.read_text() == text
        print(f"{C_FILE.name}: {'up to date' if same else 'STALE: run python -m kinematics.interval_c'}")
        return 0 if same else 1
    C_FILE.write_text(text)
    print(f"wrote {C_FILE} ({len(text.splitlines())} lines)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
