"""C source of the point kernels: the numpy evaluators of the kinematic models, emitted as C.

`numpy_eval.to_numpy` turns a model's SX Function (`symbolic.ModeModel.functions`: F,
jacobians, the determinants, ik, dk_solve, ...) into numpy code, one vectorised operation per
instruction. Its cost on the verifier's small batches is the per-operation overhead of numpy,
not arithmetic; this module writes the same program as C, point after point, so that
`kinematics.kernels.point_kernel` can run it with one call. The models have the robot's
lengths baked in as constants; here every constant is read from an array K (`PointPlan.consts`,
in the order of the program) instead of written in the source, so the C source depends only on
the program's structure (its operations and operands) and one compiled kernel serves every
geometry whose models have that structure (CasADi simplifies x*1, x+0, 0*x while building the
graph, so a special length can change it: then the digest differs and numpy is used).

The results are numpy's, bit for bit (tests/kinematics/test_point_kernels.py asserts it on
random, large, zero and NaN inputs; NaNs compare as NaNs, their sign and payload are not
specified by either side):

- the operations written in C (`NATIVE`) are IEEE-exact or defined bit for bit by numpy
  (+, -, *, /, sqrt, fabs, sign, comparisons, if_else_zero), performed in the order of the
  instruction list, with -O2 -fno-fast-math -ffp-contract=off (setup.py: no fused
  multiply-add, no reassociation); the constants `to_numpy` folds are folded by the same code
  (`numpy_eval.fold`) and passed in K;
- sin and cos are libm's, called through volatile pointers (no sincos merge, no vector
  variant); np.sin and np.cos are libm's where `interval.numpy_trig_is_libm` says so, and
  only then does `kernels.point_kernel` use a kernel that calls them;
- every other operation (atan2, acos, pow, exp, ...: numpy has SIMD code of its own for some
  of them, e.g. AVX-512 arctan2 and arccos, which round otherwise than libm) stays numpy's:
  the program is cut into stages at these operations (`PointPlan.foreign`); between two C
  stages numpy applies them to whole rows of a workspace W (n_slots, n) that carries the
  values crossing a cut (numpy's elementwise results do not depend on the arrays' layout).

    python -m kinematics.point_c           # rewrite kinematics/_point_kernels.c
    python -m kinematics.point_c --check   # exit 1 if the committed file is stale

The committed file holds the kernels of the models of `GEOMETRIES` (one per distinct
structure), each under the name `mmpr_pt_<digest>` with its digest as a string; the digest is
the SHA-256 of the kernel's source (and the helpers'), which `kernels.point_kernel`
regenerates from the model it is given: a kernel is used only for a program whose source is
exactly the compiled one.
"""

from __future__ import annotations

import functools
import sys
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

from . import numpy_eval as ne
from .geometry import Geometry
from .modes import ALL_MODES, Mode

C_FILE = Path(__file__).with_name("_point_kernels.c")

GEOMETRIES = (Geometry(), Geometry(d1=0.6, d2=1.2, d3=0.12, d4=0.08, l=1.1))
"""The robots whose models' kernels are compiled: the paper's (the default) and the other
robot of the shipped scenarios (scenarios/other-robot.yaml). A robot whose lengths have no
coincidence that CasADi simplifies away (d1/2 = d3 puts leg 2's guide on the axis and drops
terms) has the latter's structure; one that has such a coincidence is evaluated by numpy."""

NATIVE = {
    ca.OP_ADD: "({0} + {1})", ca.OP_SUB: "({0} - {1})", ca.OP_MUL: "({0} * {1})", ca.OP_DIV: "({0} / {1})",
    ca.OP_NEG: "(-{0})", ca.OP_SQ: "({0} * {0})", ca.OP_TWICE: "({0} * 2.0)", ca.OP_INV: "(1.0 / {0})",
    ca.OP_SQRT: "sqrt({0})", ca.OP_FABS: "fabs({0})", ca.OP_SIGN: "pt_sign({0})",
    ca.OP_LT: "(({0} < {1}) ? 1.0 : 0.0)", ca.OP_LE: "(({0} <= {1}) ? 1.0 : 0.0)",
    ca.OP_EQ: "(({0} == {1}) ? 1.0 : 0.0)", ca.OP_NE: "(({0} != {1}) ? 1.0 : 0.0)",
    ca.OP_IF_ELSE_ZERO: "(({0} != 0.0) ? {1} : 0.0)",
    ca.OP_SIN: "pt_sin({0})", ca.OP_COS: "pt_cos({0})",
}
"""The operations written in C, as `numpy_eval.to_numpy` performs them (np.square(x) is x*x,
TWICE np.multiply(x, 2.0), INV np.divide(1.0, x), the comparisons np.less(a, b).astype(float),
IF_ELSE_ZERO np.where(a != 0, b, 0.0), np.sign 0.0 at +-0 and NaN at NaN)."""
TRIG = (ca.OP_SIN, ca.OP_COS)

FOREIGN = {op: name for op, name in {**ne._table("_UFUNC_BINARY"), **ne._table("_UFUNC_UNARY")}.items() if op not in NATIVE}
"""The operations numpy performs between C stages: CasADi operation -> numpy ufunc source
("np.arctan2", ...), the very ufunc `to_numpy` calls."""

MARKER = "mmpr_point_kernels"
"""A string in the library that says it was built with point kernels (`kernels.point_kernel`
tells a library older than them, to be rebuilt, from one without a kernel of a structure)."""

PRELUDE = r"""#include <math.h>

/* np.sign: +-1, 0.0 at +-0 (numpy's sign of -0.0 is +0.0), NaN at NaN */
static inline double pt_sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : (x == 0.0 ? 0.0 : x)); }
/* libm's sin and cos, called as functions: through these pointers the compiler cannot merge
   a sin and a cos of one argument into sincos, or use a vector variant. */
static double (*volatile pt_sin)(double) = sin;
static double (*volatile pt_cos)(double) = cos;
"""


@dataclass(frozen=True)
class PointPlan:
    """A model Function's program as the point kernels run it.

    `source`: the C of its stages (`symbol`_s0 ... _s<n_stages-1>, each
    `void (long long n, const double *K, double *W, const double *in0, ..., double *out0, ...)`:
    inputs (n, size_i) and outputs (n, numel_j) row-major, W (n_slots, n)); `consts`: K;
    `foreign`: per stage s >= 1, the numpy operations done before it, (slot, ufunc source,
    operands), an operand ("in", i, k) (input i's column k), ("k", index) (K[index]) or
    ("w", slot) (W[slot]); `trig`: whether the C calls sin or cos."""

    name: str
    digest: str
    symbol: str
    consts: tuple[float, ...]
    n_stages: int
    n_slots: int
    foreign: tuple[tuple[tuple[int, str, tuple], ...], ...]
    trig: bool
    source: str

    def data(self) -> tuple:
        """The plan without its C source, as literals (the constants as float.hex strings,
        exact): what `kinematics.model_cache` stores, read back by `from_data`."""
        return (self.name, self.digest, self.symbol, tuple(float(c).hex() for c in self.consts), self.n_stages,
                self.n_slots, self.foreign, self.trig)

    @classmethod
    def from_data(cls, data: tuple) -> "PointPlan":
        """The plan `data()` describes (its `source` empty: only the generator needs it)."""
        name, digest, symbol, consts, n_stages, n_slots, foreign, trig = data
        return cls(name=name, digest=digest, symbol=symbol, consts=tuple(float.fromhex(c) for c in consts),
                   n_stages=n_stages, n_slots=n_slots, foreign=foreign, trig=trig, source="")


_RECENT: dict[int, tuple[ca.Function, PointPlan | None]] = {}
"""`plan_or_none`'s last results by the Function's id (the Function kept with it, so that the
id is not reused): the model cache makes a derived model's plans to store them, and its
evaluators then look theirs up without making them again."""
_RECENT_MAX = 256


def plan_or_none(fun: ca.Function) -> PointPlan | None:
    """`plan(fun)`, or None where an operation has no point form (numpy evaluates it)."""
    hit = _RECENT.get(id(fun))
    if hit is not None and hit[0] is fun:
        return hit[1]
    try:
        p = plan(fun)
    except NotImplementedError:
        p = None
    if len(_RECENT) >= _RECENT_MAX:
        _RECENT.pop(next(iter(_RECENT)))  # the oldest (dicts keep insertion order)
    _RECENT[id(fun)] = (fun, p)
    return p


def _steps(fun: ca.Function):
    """The program of `fun` in single assignment: (steps, consts) with steps ("op", v, op,
    operands) (a NATIVE operation giving value v), ("foreign", v, op, operands), ("out", j, nz,
    operand); an operand ("in", i, k), ("k", index into consts) or ("v", value). Constants are
    folded as `numpy_eval._translate` folds them; a NATIVE operation repeated on the same
    values (no constant among them) is done once (it is pure: the same bits; the graph has a
    sin(alpha) per leg); NotImplementedError for an operation that is neither NATIVE nor
    FOREIGN."""
    steps: list[tuple] = []
    consts: list[float] = []
    reg: dict[int, tuple] = {}
    out_nz = [fun.sparsity_out(j).find() for j in range(fun.n_out())]
    n_values = 0
    seen: dict[tuple, tuple] = {}  # (op, operands) -> its value: CasADi repeats e.g. sin(alpha) per leg

    def use(ref: tuple) -> tuple:
        if ref[0] == "c":
            consts.append(ref[1])
            return ("k", len(consts) - 1)
        return ref

    for k in range(fun.n_instructions()):
        op = fun.instruction_id(k)
        i_in = fun.instruction_input(k)
        i_out = fun.instruction_output(k)
        if op == ca.OP_INPUT:
            reg[i_out[0]] = ("in", i_in[0], fun.sparsity_in(i_in[0]).find()[i_in[1]])
            continue
        if op == ca.OP_OUTPUT:
            steps.append(("out", i_out[0], out_nz[i_out[0]][i_out[1]], use(reg[i_in[0]])))
            continue
        r = i_out[0]
        if op == ca.OP_CONST:
            reg[r] = ("c", float(fun.instruction_constant(k)))
            continue
        args = [i_in[0]] if ne.is_unary(op) else [i_in[0], i_in[1]]
        if all(reg[a][0] == "c" for a in args):
            reg[r] = ("c", ne.fold(op, [reg[a][1] for a in args]))
            continue
        if op == ca.OP_ASSIGN:
            reg[r] = reg[args[0]]
            continue
        if op in NATIVE:
            kind = "op"
        elif op in FOREIGN:
            kind = "foreign"
        else:
            raise NotImplementedError(f"{fun.name()}: CasADi operation {op} has no point kernel form")
        key = (op, tuple(reg[a] for a in args))
        if kind == "op" and key in seen:  # the same operation on the same values: the same bits
            reg[r] = seen[key]
            continue
        steps.append((kind, n_values, op, [use(reg[a]) for a in args]))
        reg[r] = ("v", n_values)
        if kind == "op" and all(a[0] != "c" for a in key[1]):  # by structure only, not constants' values
            seen[key] = reg[r]
        n_values += 1
    return steps, consts


def _c_ref(a: tuple) -> str:
    """An operand in C: input i's element k of the point, K[index], or a value's variable."""
    if a[0] == "in":
        return f"i{a[1]}[{a[2]}]"
    return f"K[{a[1]}]" if a[0] == "k" else f"v{a[1]}"


def plan(fun: ca.Function) -> PointPlan:
    """The point-kernel plan of an SX Function with dense vector inputs (see PointPlan);
    NotImplementedError if an operation has no point form."""
    if not fun.is_a("SXFunction"):
        raise TypeError("point kernels need an SX Function")
    steps, consts = _steps(fun)
    stage: dict[int, int] = {}

    def stage_of(a: tuple) -> int:
        return stage[a[1]] if a[0] == "v" else 0

    step_stage = []
    for st in steps:
        operands = [st[3]] if st[0] == "out" else st[3]
        s = max((stage_of(a) for a in operands), default=0)
        if st[0] == "foreign":
            s += 1
        if st[0] != "out":
            stage[st[1]] = s
        step_stage.append(s)
    n_stages = max(step_stage, default=0) + 1
    foreign_values = {st[1] for st in steps if st[0] == "foreign"}
    kept = set(foreign_values)  # the values that live in W: across a cut, or a foreign one's
    for st, s in zip(steps, step_stage):
        operands = [st[3]] if st[0] == "out" else st[3]
        for a in operands:
            if a[0] == "v" and (st[0] == "foreign" or stage[a[1]] < s):
                kept.add(a[1])
    slot = {v: k for k, v in enumerate(sorted(kept))}

    def py_ref(a: tuple) -> tuple:
        return ("w", slot[a[1]]) if a[0] == "v" else a

    foreign: list[list] = [[] for _ in range(n_stages)]
    for st, s in zip(steps, step_stage):
        if st[0] == "foreign":
            foreign[s].append((slot[st[1]], FOREIGN[st[2]], tuple(py_ref(a) for a in st[3])))

    n_in, n_out = fun.n_in(), fun.n_out()
    size_in = [fun.sparsity_in(i).numel() for i in range(n_in)]
    size_out = [fun.sparsity_out(j).numel() for j in range(n_out)]
    params = ", ".join(["long long n", "const double *K", "double *W"]
                       + [f"const double *in{i}" for i in range(n_in)] + [f"double *out{j}" for j in range(n_out)])
    body: list[str] = [f"/* {fun.name()}: {', '.join(fun.name_in())} -> {', '.join(fun.name_out())}, point by point"
                       f" ({n_stages} stage{'s' if n_stages > 1 else ''}) */"]
    for s in range(n_stages):
        lines = []
        here = [(st, t) for st, t in zip(steps, step_stage) if t == s and st[0] != "foreign"]
        loads = sorted({a[1] for st, _ in here for a in ([st[3]] if st[0] == "out" else st[3])
                        if a[0] == "v" and (a[1] in foreign_values or stage[a[1]] < s)})
        lines += [f"double v{v} = W[{slot[v]} * n + p];" for v in loads]
        for st, _ in here:
            if st[0] == "op":
                lines.append(f"double v{st[1]} = " + NATIVE[st[2]].format(*[_c_ref(a) for a in st[3]]) + ";")
                if st[1] in slot:
                    lines.append(f"W[{slot[st[1]]} * n + p] = v{st[1]};")
            else:
                lines.append(f"o{st[1]}[{st[2]}] = {_c_ref(st[3])};")
        body.append(f"void SYMBOL_s{s}({params}) {{")
        body.append("    (void)K; (void)W;")
        body.append("    for (long long p = 0; p < n; ++p) {")
        body += [f"        const double *i{i} = in{i} + p * {size_in[i]}; (void)i{i};" for i in range(n_in)]
        body += [f"        double *o{j} = out{j} + p * {size_out[j]}; (void)o{j};" for j in range(n_out)]
        body += ["        " + line for line in lines]
        body += ["    }", "}"]
    generic = "\n".join(body) + "\n"
    import hashlib  # noqa: PLC0415 (here: the model cache imports this module for PointPlan's data only)

    digest = hashlib.sha256((PRELUDE + generic).encode()).hexdigest()[:32]
    symbol = f"mmpr_pt_{digest}"
    return PointPlan(name=fun.name(), digest=digest, symbol=symbol, consts=tuple(consts), n_stages=n_stages,
                     n_slots=len(slot), foreign=tuple(tuple(f) for f in foreign),
                     trig=any(st[0] == "op" and st[2] in TRIG for st in steps),
                     source=generic.replace("SYMBOL_", f"{symbol}_"))


@functools.lru_cache(maxsize=None)
def compiled_plans() -> tuple[PointPlan, ...]:
    """The plans of every model Function of every mode of `GEOMETRIES`, one per digest, in the
    order they are first met (the committed file's kernels)."""
    from .symbolic import derive_mode_model  # noqa: PLC0415 (symbolic imports numpy_eval, as this does)

    seen: dict[str, PointPlan] = {}
    for geometry in GEOMETRIES:
        for mode in ALL_MODES:
            model = derive_mode_model(geometry, Mode(int(mode)))
            for fun in model.functions.values():
                try:
                    p = plan(fun)
                except NotImplementedError:  # numpy evaluates it
                    continue
                seen.setdefault(p.digest, p)
    return tuple(seen.values())


def generate() -> str:
    """The whole C file: the helpers, then every kernel of `compiled_plans` with its digest
    (built into the extension kinematics._interval_kernels beside the interval kernels)."""
    parts = ["/* Generated by kinematics/point_c.py from the models of kinematics/symbolic.py (the geometries\n"
             "   of point_c.GEOMETRIES): do not edit; regenerate with `python -m kinematics.point_c`. */\n",
             PRELUDE,
             f'const char {MARKER}[] = "{len(compiled_plans())} point kernels";\n']
    for p in compiled_plans():
        parts.append(p.source)
        parts.append(f'const char {p.symbol}_digest[] = "{p.digest}";\n')
    return "\n".join(parts)


def main(argv: list[str] | None = None) -> int:
    from .generated import generator_main  # noqa: PLC0415

    return generator_main(C_FILE, generate, "kinematics.point_c", "the kinematic models", argv)


if __name__ == "__main__":
    sys.exit(main())
