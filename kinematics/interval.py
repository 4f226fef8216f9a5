"""Interval arithmetic with outward rounding, and an interval evaluator of CasADi SX Functions.

An interval is a pair of float arrays (lo, hi) of one shape (a batch). Every operation
rounds its result outward with `np.nextafter`: one ulp after +, -, *, / (IEEE results are
correctly rounded, so one ulp is an enclosure) and two ulps after sin, cos and sqrt (sqrt is
correctly rounded; sin and cos are the C library's `sin`, `cos`, called by the compiled
kernels and here through np.sin where it gives libm's bits, else `math.sin`, so both paths
round alike: glibc documents them accurate to 1 ulp, not correctly rounded, and the second
ulp is the margin). The enclosure
therefore holds in real arithmetic: for every real point in the input boxes, the exact
value of the expression lies in the output interval. NaN never appears in an output: an
undefined or unbounded result (division by an interval containing 0, sqrt of a negative
number, overflow) is [-inf, inf], which no bound can pass.

`interval_function(fun)` translates an SX Function's instruction list once, like
`numpy_eval.to_numpy`, into Python code in which each instruction is one vectorised interval
operation; a register used twice in one multiplication is squared (x*x >= 0), and CasADi's
OP_SQ is the square rule too. The translation goes through `interval_program(fun)`, a list
of interval operations on registers (constants folded), which `kinematics.interval_c` emits
as C: the two evaluators run one program, operation for operation, and give the same bits.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ._deferred import casadi as ca

Interval = tuple[np.ndarray, np.ndarray]

_INF = np.inf
TWO_PI = 2.0 * math.pi
_TRIG_SLACK = 1e-12
"""Relative widening of the test "does [lo, hi] contain an extremum of sin/cos": a test that
errs towards yes only widens the enclosure (the extremum is +-1)."""
INV_PI = 1.0 / math.pi
PHASE_MAX = {"sin": 0.5 * math.pi, "cos": 0.0}
"""Where sin and cos have a maximum (the doubles the C kernels use too)."""


def down(x):
    """The next float below x (elementwise)."""
    return np.nextafter(x, -_INF)


def up(x):
    """The next float above x (elementwise)."""
    return np.nextafter(x, _INF)


def point(x) -> Interval:
    """The degenerate interval [x, x]."""
    x = np.asarray(x, dtype=float)
    return x, x


def add(al, ah, bl, bh) -> Interval:
    return down(al + bl), up(ah + bh)


def sub(al, ah, bl, bh) -> Interval:
    return down(al - bh), up(ah - bl)


def neg(al, ah) -> Interval:
    return -ah, -al


def twice(al, ah) -> Interval:
    # 2x is exact in binary floating point (overflow gives inf, which stays an enclosure)
    return 2.0 * al, 2.0 * ah


def mul(al, ah, bl, bh) -> Interval:
    p1, p2, p3, p4 = al * bl, al * bh, ah * bl, ah * bh
    lo = np.minimum(np.minimum(p1, p2), np.minimum(p3, p4))
    hi = np.maximum(np.maximum(p1, p2), np.maximum(p3, p4))
    return down(lo), up(hi)


def scale(c: float, al, ah) -> Interval:
    """c x for a point c (a constant known when the code is generated)."""
    return (down(c * al), up(c * ah)) if c >= 0 else (down(c * ah), up(c * al))


def pmul(y, al, ah) -> Interval:
    """y x for a point array y and an interval x (broadcast)."""
    p1, p2 = y * al, y * ah
    return down(np.minimum(p1, p2)), up(np.maximum(p1, p2))


def sq(al, ah) -> Interval:
    """x^2: the square rule (>= 0; the minimum is 0 when the interval contains 0)."""
    l2, h2 = al * al, ah * ah
    lo = np.where((al > 0) | (ah < 0), np.minimum(l2, h2), 0.0)
    return np.maximum(down(lo), 0.0), up(np.maximum(l2, h2))


def div(al, ah, bl, bh) -> Interval:
    """a / b; [-inf, inf] where b contains 0."""
    with np.errstate(all="ignore"):  # overflow gives inf: still an enclosure
        q1, q2, q3, q4 = al / bl, al / bh, ah / bl, ah / bh
    lo = down(np.minimum(np.minimum(q1, q2), np.minimum(q3, q4)))
    hi = up(np.maximum(np.maximum(q1, q2), np.maximum(q3, q4)))
    zero = (bl <= 0.0) & (bh >= 0.0)
    return np.where(zero, -_INF, lo), np.where(zero, _INF, hi)


def inv(al, ah) -> Interval:
    return div(1.0, 1.0, al, ah)


def fabs(al, ah) -> Interval:
    lo = np.where(al >= 0, al, np.where(ah <= 0, -ah, 0.0))
    return lo, np.maximum(np.abs(al), np.abs(ah))


def sqrt(al, ah) -> Interval:
    """sqrt; undefined (-> [-inf, inf]) where the interval reaches below 0."""
    with np.errstate(invalid="ignore"):
        lo = np.maximum(down(down(np.sqrt(al))), 0.0)
        hi = up(up(np.sqrt(ah)))
    bad = al < 0
    return np.where(bad, -_INF, lo), np.where(bad, _INF, hi)


def _trig(al, ah, f, phase_max: float) -> Interval:
    """Exact enclosure of a 2 pi-periodic f (sin or cos) with maxima at phase_max + 2 pi k
    and minima half a period later: the endpoint values, and +-1 where an extremum is in."""
    al = np.asarray(al, dtype=float)
    ah = np.asarray(ah, dtype=float)
    fl, fh = f(al), f(ah)
    lo = down(down(np.minimum(fl, fh)))
    hi = up(up(np.maximum(fl, fh)))
    # extrema at u = (x - phase_max) / pi integer: maxima even, minima odd
    ul = (al - phase_max) * INV_PI
    uh = (ah - phase_max) * INV_PI
    slack = _TRIG_SLACK * (1.0 + np.abs(ul) + np.abs(uh))
    first = np.ceil(ul - slack)  # the first integer that may be inside
    last = np.floor(uh + slack)
    count = last - first + 1.0  # errs towards more extrema inside, which only widens
    first_even = np.mod(first, 2.0) == 0.0
    finite = np.isfinite(al) & np.isfinite(ah)
    has_max = ~finite | (count >= 2.0) | ((count >= 1.0) & first_even)
    has_min = ~finite | (count >= 2.0) | ((count >= 1.0) & ~first_even)
    lo = np.where(has_min, -1.0, np.maximum(lo, -1.0))
    hi = np.where(has_max, 1.0, np.minimum(hi, 1.0))
    return lo, hi


@functools.lru_cache(maxsize=1)
def numpy_trig_is_libm() -> bool:
    """Whether np.sin and np.cos give libm's bits (math.sin, math.cos) on a probe of 4 000
    arguments (small, large, near multiples of pi/2): then they are used, else libm is
    called element by element (numpy may have SIMD code of its own, which rounds otherwise).
    The arguments are a fixed low-discrepancy sequence (not numpy.random: importing it costs
    more than the probe, and the point kernels' first use waits for this)."""

    def uniform(lo: float, hi: float, n: int, seed: float) -> np.ndarray:
        return lo + (hi - lo) * ((seed + np.arange(n) * 0.6180339887498949) % 1.0)  # Weyl sequence

    x = np.concatenate([uniform(-7.0, 7.0, 2000, 0.1), uniform(-1e4, 1e4, 1000, 0.2),
                        np.arange(-250, 250) * (0.5 * math.pi) + uniform(-1e-6, 1e-6, 500, 0.3),
                        10.0 ** uniform(-12, 0, 500, 0.4)])
    return (np.array_equal(np.sin(x), [math.sin(v) for v in x])
            and np.array_equal(np.cos(x), [math.cos(v) for v in x]))


def _libm(f, numpy_f) -> Callable[[np.ndarray], np.ndarray]:
    """f (math.sin or math.cos: the C library's function) elementwise on a float array; NaN
    at +-inf and NaN, as C's sin and cos give (math raises there). The compiled kernels call
    libm, so the numpy evaluator does too (one function, the same bits): through numpy_f
    where `numpy_trig_is_libm`, else one math call per element (slower)."""
    ufunc = np.frompyfunc(lambda v: f(v) if math.isfinite(v) else math.nan, 1, 1)

    def evaluate(x):
        if numpy_trig_is_libm():
            with np.errstate(invalid="ignore"):
                return numpy_f(np.asarray(x, dtype=float))
        return np.asarray(ufunc(x), dtype=float)

    return evaluate


libm_sin = _libm(math.sin, np.sin)
libm_cos = _libm(math.cos, np.cos)


def sin(al, ah) -> Interval:
    with np.errstate(invalid="ignore"):
        return _trig(al, ah, libm_sin, PHASE_MAX["sin"])


def cos(al, ah) -> Interval:
    with np.errstate(invalid="ignore"):
        return _trig(al, ah, libm_cos, PHASE_MAX["cos"])


def hull(al, ah, bl, bh) -> Interval:
    return np.minimum(al, bl), np.maximum(ah, bh)


def sum_axis(lo: np.ndarray, hi: np.ndarray, axis: int = -1) -> Interval:
    """Sum along an axis, rounding outward after each addition."""
    lo = np.moveaxis(lo, axis, 0)
    hi = np.moveaxis(hi, axis, 0)
    sl, sh = lo[0], hi[0]
    for k in range(1, lo.shape[0]):
        sl, sh = add(sl, sh, lo[k], hi[k])
    return sl, sh


def point_matvec(Y: np.ndarray, xl: np.ndarray, xh: np.ndarray) -> Interval:
    """Y x for a point matrix Y (..., m, n) and an interval vector x (..., n) -> (..., m)."""
    pl, ph = pmul(Y, xl[..., None, :], xh[..., None, :])
    return sum_axis(pl, ph, -1)


def point_matmat(Y: np.ndarray, Ml: np.ndarray, Mh: np.ndarray) -> Interval:
    """Y M for a point matrix Y (..., m, n) and an interval matrix M (..., n, p) -> (..., m, p)."""
    pl, ph = pmul(Y[..., :, :, None], Ml[..., None, :, :], Mh[..., None, :, :])
    return sum_axis(pl, ph, -2)


def matvec(Ml, Mh, xl, xh) -> Interval:
    """M x for an interval matrix (..., m, n) and an interval vector (..., n) -> (..., m)."""
    pl, ph = mul(Ml, Mh, xl[..., None, :], xh[..., None, :])
    return sum_axis(pl, ph, -1)


def sanitize(lo: np.ndarray, hi: np.ndarray) -> Interval:
    """Replace undefined (NaN) bounds by the whole real line."""
    bad = np.isnan(lo) | np.isnan(hi)
    return np.where(bad, -_INF, lo), np.where(bad, _INF, hi)


_BINARY_NAMES = {"OP_ADD": "add", "OP_SUB": "sub", "OP_MUL": "mul", "OP_DIV": "div"}
_UNARY_NAMES = {"OP_NEG": "neg", "OP_TWICE": "twice", "OP_SQ": "sq", "OP_SQRT": "sqrt",
                "OP_SIN": "sin", "OP_COS": "cos", "OP_INV": "inv", "OP_FABS": "fabs"}
"""The interval rule of each CasADi operation, by the name of its code (`_rules`: by the code)."""


@functools.lru_cache(maxsize=1)
def _rules() -> tuple[dict[int, str], dict[int, str], dict[int, str]]:
    """(binary rules, unary rules, every operation's name) keyed by CasADi's operation codes:
    made at the first translation (CasADi is loaded then, not when this module is)."""
    return ({getattr(ca, op): rule for op, rule in _BINARY_NAMES.items()},
            {getattr(ca, op): rule for op, rule in _UNARY_NAMES.items()},
            {getattr(ca, n): n for n in dir(ca) if n.startswith("OP_")})


def _literal(x: float) -> str:
    """Python source for the double x (repr round-trips; inf and nan have no literal)."""
    return repr(x) if math.isfinite(x) else f"np.float64({str(x)!r})"


Operand = tuple  # ("r", register) or ("c", lo, hi): a register, or a folded constant interval
"""An operand of a program's operation."""


def interval_program(fun: ca.Function) -> list[tuple]:
    """The interval operations that evaluate `fun`, in its instruction order, constants folded:
    ("input", r, i, k): register r = element k of input i; ("output", j, nz, operand):
    non-zero nz of output j; ("copy", r, s); ("scale", r, c, s): r = c s for a point constant
    c; ("op", r, name, operands): r = name(operands), name one of this module's interval
    functions (add, sub, mul, div, neg, twice, sq, sqrt, sin, cos, inv, fabs). A register is
    an interval (lo, hi). `interval_function` runs the program with numpy and
    `kinematics.interval_c` emits it as C: the one translation of both."""
    _BINARY, _UNARY, _OP_NAMES = _rules()
    program: list[tuple] = []
    const: dict[int, tuple[float, float]] = {}  # registers known here (folded, enclosed)
    out_nz = [fun.sparsity_out(k).find() for k in range(fun.n_out())]
    ns = globals()

    def ref(r: int) -> Operand:
        return ("c", *const[r]) if r in const else ("r", r)

    for k in range(fun.n_instructions()):
        op = fun.instruction_id(k)
        i_in = fun.instruction_input(k)
        i_out = fun.instruction_output(k)
        if op == ca.OP_INPUT:
            r = i_out[0]
            program.append(("input", r, i_in[0], fun.sparsity_in(i_in[0]).find()[i_in[1]]))
            const.pop(r, None)
            continue
        if op == ca.OP_OUTPUT:
            program.append(("output", i_out[0], out_nz[i_out[0]][i_out[1]], ref(i_in[0])))
            continue
        r = i_out[0]
        if op == ca.OP_CONST:
            c = float(fun.instruction_constant(k))
            const[r] = (c, c)  # CasADi's constant is this double: a point interval
            continue
        if op == ca.OP_ASSIGN:
            if i_in[0] in const:
                const[r] = const[i_in[0]]
            else:
                program.append(("copy", r, i_in[0]))
                const.pop(r, None)
            continue
        if op in _UNARY:
            name, args = _UNARY[op], [i_in[0]]
        elif op in _BINARY:
            name, args = _BINARY[op], [i_in[0], i_in[1]]
            if op == ca.OP_MUL and i_in[0] == i_in[1]:
                name, args = "sq", [i_in[0]]  # x*x: the square rule, not [lo*hi, ...]
        else:
            raise NotImplementedError(
                f"{fun.name()}: CasADi operation {_OP_NAMES.get(op, op)} has no interval rule")
        if op == ca.OP_MUL and sum(a in const for a in args) == 1:
            c, other = (args[0], args[1]) if args[0] in const else (args[1], args[0])
            if const[c][0] == const[c][1]:  # a point constant: one product per bound
                program.append(("scale", r, const[c][0], other))
                const.pop(r, None)
                continue
        if all(a in const for a in args):  # fold: the enclosure of the constant expression
            lo, hi = ns[name](*[np.float64(const[a][0] if i % 2 == 0 else const[a][1])
                                 for a in args for i in range(2)])
            const[r] = (float(lo), float(hi))
            continue
        program.append(("op", r, name, [ref(a) for a in args]))
        const.pop(r, None)
    return program


def _translate_steps(steps) -> list[str]:
    """Body lines running the program `steps` (`interval_program`'s) on intervals: input element
    k of input i is (c{i}_{k}l, c{i}_{k}h), register r is (l{r}, h{r}); outputs go to
    (o{j}l[:, nz], o{j}h[:, nz])."""
    def ref(a: Operand) -> tuple[str, str]:
        return (_literal(a[1]), _literal(a[2])) if a[0] == "c" else (f"l{a[1]}", f"h{a[1]}")

    lines: list[str] = []
    for step in steps:
        kind = step[0]
        if kind == "input":
            _, r, i, k = step
            lines.append(f"l{r}, h{r} = c{i}_{k}l, c{i}_{k}h")
        elif kind == "output":
            _, j, nz, a = step
            lo, hi = ref(a)
            lines.append(f"o{j}l[:, {nz}] = {lo}; o{j}h[:, {nz}] = {hi}")
        elif kind == "copy":
            _, r, src = step
            lines.append(f"l{r}, h{r} = l{src}, h{src}")
        elif kind == "scale":
            _, r, c, src = step
            lines.append(f"l{r}, h{r} = scale({_literal(c)}, l{src}, h{src})")
        else:
            _, r, name, operands = step
            lines.append(f"l{r}, h{r} = {name}({', '.join(x for a in operands for x in ref(a))})")
    return lines


def shape_outputs(out_shapes: list[tuple[int, int]], shape: tuple, pairs) -> list[Interval]:
    """The outputs (lo, hi) (n, rows * cols each, CasADi's column-major order) in the shape of
    `to_numpy`'s: (*shape, rows, cols), unit column dimensions dropped."""
    rets = []
    for (rows, cols), lohi in zip(out_shapes, pairs):
        pair = []
        for res in lohi:
            if cols == 1:
                pair.append(res.reshape(shape + (rows,)) if rows > 1 else res.reshape(shape))
            else:  # column-major, as in to_numpy
                pair.append(res.reshape(shape + (cols, rows)).swapaxes(-1, -2))
        rets.append((pair[0], pair[1]))
    return rets


Compiled = Callable[[int, np.ndarray, np.ndarray, np.ndarray, np.ndarray], None]
"""A compiled program (kinematics.kernels): run(n, in_lo, in_hi, out_lo, out_hi) on the inputs
packed as (n, sum of input sizes) and the outputs as (n, sum of output sizes), C order."""


@dataclass(frozen=True)
class Program:
    """An SX Function's interval program (`interval_program`) and what its evaluators need of
    the Function besides (names and shapes): what `kinematics.model_cache` stores on disk, so
    that a process whose models are cached neither derives the parametric Functions nor
    translates them again. `out_shapes`: (rows, cols) per output; `sizes_in`: the number of
    elements of each (dense) input."""

    name: str
    names_in: tuple[str, ...]
    sizes_in: tuple[int, ...]
    out_shapes: tuple[tuple[int, int], ...]
    steps: tuple[tuple, ...]

    def data(self) -> dict:
        """The fields as plain Python values (tuples, strings, ints, floats): `from_data` reads
        them back equal (floats exactly, -0.0 and infinities included)."""
        return {"name": self.name, "names_in": self.names_in, "sizes_in": self.sizes_in,
                "out_shapes": self.out_shapes, "steps": self.steps}

    @classmethod
    def from_data(cls, data: dict) -> "Program":
        return cls(str(data["name"]), tuple(data["names_in"]), tuple(int(n) for n in data["sizes_in"]),
                   tuple((int(r), int(c)) for r, c in data["out_shapes"]), tuple(data["steps"]))


def _frozen(step):
    """A program step with its lists as tuples (hashable, and what a cached one reads back)."""
    return tuple(_frozen(x) if isinstance(x, (list, tuple)) else x for x in step)


def program_of(fun: ca.Function) -> Program:
    """The `Program` of an SX Function with dense vector inputs."""
    if not fun.is_a("SXFunction"):
        raise TypeError("interval_function needs an SX Function")
    return Program(fun.name(), tuple(fun.name_in(i) for i in range(fun.n_in())),
                   tuple(fun.sparsity_in(i).numel() for i in range(fun.n_in())),
                   tuple((fun.sparsity_out(j).size1(), fun.sparsity_out(j).size2()) for j in range(fun.n_out())),
                   tuple(_frozen(step) for step in interval_program(fun)))


def interval_function(fun: ca.Function | Program, compiled: Compiled | None = None) -> Callable[..., list[Interval]]:
    """Translate an SX Function with dense vector inputs (or its `Program`, e.g. a cached one)
    into a batched interval function.

    The result takes, for every input i, two arrays lo_i, hi_i of shape (..., n_i) (leading
    shapes broadcast), and returns one (lo, hi) per output, shaped like `to_numpy`'s outputs:
    (..., rows, cols) with unit column dimensions dropped. Each output interval encloses the
    exact (real) value of the output over the input boxes. `compiled`: the same program as
    compiled code (`kinematics.interval_c`), run instead of the numpy translation (the checks
    of the arguments and the shapes of the results are this function's either way; the numpy
    translation is then not made)."""
    prog = fun if isinstance(fun, Program) else program_of(fun)
    fname = prog.name
    n_in, n_out = len(prog.sizes_in), len(prog.out_shapes)
    sizes_in = list(prog.sizes_in)
    run = None
    source = ""
    if compiled is None:  # the numpy translation is made and run only without a compiled program
        args = ", ".join(f"in{i}l, in{i}h" for i in range(n_in))
        outs = ", ".join(f"o{j}l, o{j}h" for j in range(n_out))
        lines = [f"def _run({args}, {outs}):"]
        for i in range(n_in):
            for k in range(sizes_in[i]):
                lines.append(f"    c{i}_{k}l = in{i}l[:, {k}]; c{i}_{k}h = in{i}h[:, {k}]")
        lines += ["    " + line for line in _translate_steps(prog.steps)] or ["    pass"]
        source = "\n".join(lines)
        namespace: dict = dict(globals())
        exec(compile(source, f"<interval:{fname}>", "exec"), namespace)  # noqa: S102
        run = namespace["_run"]
    out_shapes = list(prog.out_shapes)
    out_cuts = np.cumsum([rows * cols for rows, cols in out_shapes])[:-1]
    total_out = sum(rows * cols for rows, cols in out_shapes)

    def evaluate(*bounds: np.ndarray) -> list[Interval]:
        if len(bounds) != 2 * n_in:
            raise TypeError(f"{fname}: expected {2 * n_in} arrays (lo, hi per input), "
                            f"got {len(bounds)}")
        arrays = [np.asarray(b, dtype=float) for b in bounds]
        for i, size in enumerate(sizes_in):
            for a, side in ((arrays[2 * i], "lo"), (arrays[2 * i + 1], "hi")):
                if a.ndim == 0 or a.shape[-1] != size:
                    raise ValueError(f"{fname}: input {prog.names_in[i]} {side} has shape "
                                     f"{a.shape}, expected (..., {size})")
        shape = np.broadcast_shapes(*[a.shape[:-1] for a in arrays])
        n = int(np.prod(shape, dtype=np.int64))
        flat = [np.broadcast_to(a, shape + a.shape[-1:]).reshape(n, a.shape[-1]) for a in arrays]
        for i in range(n_in):
            lo, hi = flat[2 * i], flat[2 * i + 1]
            if np.any(lo > hi):
                raise ValueError(f"{fname}: input {prog.names_in[i]} has lo > hi")
        if compiled is not None:
            packed_lo = np.concatenate(flat[0::2], axis=1) if n_in > 1 else np.ascontiguousarray(flat[0])
            packed_hi = np.concatenate(flat[1::2], axis=1) if n_in > 1 else np.ascontiguousarray(flat[1])
            out_lo, out_hi = np.zeros((n, total_out)), np.zeros((n, total_out))
            compiled(n, packed_lo, packed_hi, out_lo, out_hi)  # NaN already replaced (sanitize)
            pairs = list(zip(np.split(out_lo, out_cuts, axis=1), np.split(out_hi, out_cuts, axis=1)))
        else:
            results = []
            for rows, cols in out_shapes:
                results += [np.zeros((n, rows * cols)), np.zeros((n, rows * cols))]
            with np.errstate(all="ignore"):
                run(*flat, *results)
            pairs = [sanitize(results[2 * j], results[2 * j + 1]) for j in range(n_out)]
        return shape_outputs(out_shapes, shape, pairs)

    evaluate.__name__ = f"interval_{fname}"
    evaluate.source = source  # type: ignore[attr-defined]  # "" with a compiled program
    evaluate.compiled = compiled is not None  # type: ignore[attr-defined]
    return evaluate
