"""Vectorised numpy evaluation of a CasADi SX Function.

The SX Function's instruction list is translated, once, into a Python function whose every
instruction is one numpy operation on whole arrays. Numpy therefore evaluates the very
expression graph CasADi differentiates, with any leading batch shape: inputs of shape
(..., n_in) give outputs of shape (..., *out_shape).

Speed: the batch is evaluated in chunks of `CHUNK` entries so that the temporaries stay in
cache; CasADi's register allocation is kept (an instruction whose output register held a
temporary array writes into it with `out=`, so a chunk allocates only a few arrays);
constant sub-expressions are folded at translation time; floating-point warnings are
silenced once per call (NaN results, e.g. sqrt of a negative, are the caller's business).
Where the compiled point kernels are built, an evaluator runs its program as C instead, with
the same bits (`kernels.point_kernel`, `kinematics.point_c`; MMPR_KERNELS=numpy forces this
module's code, the reference).
"""

from __future__ import annotations

import functools
import math
from typing import Callable

import numpy as np

from ._deferred import casadi as ca

# The tables of the operations, keyed by the names of CasADi's operation codes (`_table`:
# keyed by the codes, once CasADi is loaded: a process whose models are cached never loads it).
_BINARY = {
    "OP_ADD": "({0} + {1})",
    "OP_SUB": "({0} - {1})",
    "OP_MUL": "({0} * {1})",
    "OP_DIV": "({0} / {1})",
    "OP_POW": "np.power({0}, {1})",
    "OP_CONSTPOW": "np.power({0}, {1})",
    "OP_ATAN2": "np.arctan2({0}, {1})",
    "OP_FMIN": "np.minimum({0}, {1})",
    "OP_FMAX": "np.maximum({0}, {1})",
    "OP_LT": "np.less({0}, {1}).astype(float)",
    "OP_LE": "np.less_equal({0}, {1}).astype(float)",
    "OP_EQ": "np.equal({0}, {1}).astype(float)",
    "OP_NE": "np.not_equal({0}, {1}).astype(float)",
    "OP_COPYSIGN": "np.copysign({0}, {1})",
    "OP_IF_ELSE_ZERO": "np.where({0} != 0, {1}, 0.0)",
}
_UNARY = {
    "OP_ASSIGN": "{0}",
    "OP_NEG": "(-{0})",
    "OP_SQ": "({0} * {0})",
    "OP_TWICE": "(2.0 * {0})",
    "OP_INV": "(1.0 / {0})",
    "OP_SQRT": "np.sqrt({0})",
    "OP_EXP": "np.exp({0})",
    "OP_LOG": "np.log({0})",
    "OP_SIN": "np.sin({0})",
    "OP_COS": "np.cos({0})",
    "OP_TAN": "np.tan({0})",
    "OP_ASIN": "np.arcsin({0})",
    "OP_ACOS": "np.arccos({0})",
    "OP_ATAN": "np.arctan({0})",
    "OP_FABS": "np.abs({0})",
    "OP_SIGN": "np.sign({0})",
    "OP_FLOOR": "np.floor({0})",
    "OP_CEIL": "np.ceil({0})",
    "OP_SINH": "np.sinh({0})",
    "OP_COSH": "np.cosh({0})",
    "OP_TANH": "np.tanh({0})",
}


CHUNK = 4096
"""Batch entries evaluated per pass over the instruction list."""

# ufuncs for the operations that can write into an existing array (out=)
_UFUNC_BINARY = {
    "OP_ADD": "np.add", "OP_SUB": "np.subtract", "OP_MUL": "np.multiply",
    "OP_DIV": "np.divide", "OP_POW": "np.power", "OP_CONSTPOW": "np.power",
    "OP_ATAN2": "np.arctan2", "OP_FMIN": "np.minimum", "OP_FMAX": "np.maximum",
    "OP_COPYSIGN": "np.copysign",
}
_UFUNC_UNARY = {
    "OP_NEG": "np.negative", "OP_SQ": "np.square", "OP_SQRT": "np.sqrt", "OP_EXP": "np.exp",
    "OP_LOG": "np.log", "OP_SIN": "np.sin", "OP_COS": "np.cos", "OP_TAN": "np.tan",
    "OP_ASIN": "np.arcsin", "OP_ACOS": "np.arccos", "OP_ATAN": "np.arctan",
    "OP_FABS": "np.abs", "OP_SIGN": "np.sign", "OP_FLOOR": "np.floor", "OP_CEIL": "np.ceil",
    "OP_SINH": "np.sinh", "OP_COSH": "np.cosh", "OP_TANH": "np.tanh",
}


@functools.lru_cache(maxsize=None)
def _table(name: str) -> dict[int, str]:
    """The table `name` (_BINARY, _UNARY, _UFUNC_BINARY, _UFUNC_UNARY, _POINT_OPS) keyed by
    CasADi's operation codes (CasADi is loaded by the first translation)."""
    return {getattr(ca, op): value for op, value in globals()[name].items()}


def is_unary(op: int) -> bool:
    """Whether the CasADi operation `op` has one operand (else two)."""
    return op in _table("_UNARY") or op in _table("_UFUNC_UNARY")


def fold(op: int, values: list[float]) -> float:
    """The CasADi operation `op` on constant operands, as `to_numpy` folds it at translation
    time (its numpy template on Python floats); NotImplementedError if it has none."""
    tmpl = _table("_UNARY").get(op) or _table("_BINARY").get(op)
    if tmpl is None:
        raise NotImplementedError(f"CasADi operation {op} has no numpy translation")
    env = {f"w{k}": v for k, v in enumerate(values)}
    with np.errstate(all="ignore"):
        return float(eval(tmpl.format(*env), {"np": np}, env))  # noqa: S307


def _translate(fun: ca.Function) -> list[str]:
    """Body lines evaluating `fun` on one chunk: inputs `c{i}_{k}` (arrays of the chunk's
    length, or views), outputs written to `o{j}[:, nz]`."""
    lines: list[str] = []
    # kind of each register: "const" (a python float known here), "view" (an input column or
    # an alias), "own" (a temporary array this chunk allocated: may be overwritten)
    kind: dict[int, str] = {}
    value: dict[int, float] = {}
    out_nz = [fun.sparsity_out(k).find() for k in range(fun.n_out())]

    def ref(r: int) -> str:
        return repr(value[r]) if kind[r] == "const" else f"w{r}"

    for k in range(fun.n_instructions()):
        op = fun.instruction_id(k)
        i_in = fun.instruction_input(k)
        i_out = fun.instruction_output(k)
        if op == ca.OP_INPUT:
            r = i_out[0]
            lines.append(f"w{r} = c{i_in[0]}_{fun.sparsity_in(i_in[0]).find()[i_in[1]]}")
            kind[r] = "view"
            continue
        if op == ca.OP_OUTPUT:
            r = i_in[0]
            lines.append(f"o{i_out[0]}[lo:hi, {out_nz[i_out[0]][i_out[1]]}] = {ref(r)}")
            continue
        r = i_out[0]
        if op == ca.OP_CONST:
            kind[r], value[r] = "const", float(fun.instruction_constant(k))
            continue
        args = [i_in[0]] if is_unary(op) else [i_in[0], i_in[1]]
        if all(kind[a] == "const" for a in args):  # fold constants now
            kind[r], value[r] = "const", fold(op, [value[a] for a in args])
            continue
        if op == ca.OP_ASSIGN:
            a = args[0]
            lines.append(f"w{r} = w{a}")
            kind[r] = "view"
            if kind[a] == "own":
                kind[a] = "view"  # now shared: neither may be written into
            continue
        # the output register's old array (if it is a temporary) is dead: write into it
        target = r if kind.get(r) == "own" else None
        operands = [ref(a) for a in args]
        if op == ca.OP_TWICE:
            ufunc, operands = "np.multiply", [operands[0], "2.0"]
        elif op == ca.OP_INV:
            ufunc, operands = "np.divide", ["1.0", operands[0]]
        else:
            ufunc = _table("_UFUNC_BINARY").get(op) or _table("_UFUNC_UNARY").get(op)
        if ufunc is not None:
            out = f", out=w{r}" if target is not None else ""
            lines.append(f"w{r} = {ufunc}({', '.join(operands)}{out})")
        elif op in _table("_BINARY"):
            lines.append(f"w{r} = " + _table("_BINARY")[op].format(*operands))
        elif op in _table("_UNARY"):
            lines.append(f"w{r} = " + _table("_UNARY")[op].format(*operands))
        else:
            raise NotImplementedError(f"CasADi operation {op} has no numpy translation")
        kind[r] = "own"
    return lines


def chunk_source(fun: ca.Function) -> str:
    """The Python source of `def _chunk(in0, ..., o0, ..., lo, hi)`, which evaluates the SX
    Function `fun` on rows lo:hi of its inputs (n, n_i) into its outputs (n, nnz_j) (the
    body of `to_numpy`; `kinematics.model_cache` stores it on disk)."""
    if not fun.is_a("SXFunction"):
        raise TypeError("to_numpy needs an SX Function")
    n_in, n_out = fun.n_in(), fun.n_out()
    sizes_in = [fun.sparsity_in(i).numel() for i in range(n_in)]
    body = _translate(fun)
    args = ", ".join(f"in{i}" for i in range(n_in))
    outs = ", ".join(f"o{j}" for j in range(n_out))
    lines = [f"def _chunk({args}, {outs}, lo, hi):"]
    for i in range(n_in):
        for k in range(sizes_in[i]):
            lines.append(f"    c{i}_{k} = in{i}[lo:hi, {k}]")
    lines += ["    " + line for line in body] or ["    pass"]
    return "\n".join(lines)


def to_numpy(fun: ca.Function) -> Callable[..., tuple[np.ndarray, ...]]:
    """Translate an SX Function with dense vector inputs into a batched numpy function.

    Every input i is an array (..., n_i) (n_i = numel of input i); leading shapes broadcast.
    Returns a tuple with one array per output, of shape (..., rows, cols) with unit column
    dimensions dropped (a column vector output gives (..., rows); a scalar gives (...)).
    """
    source = chunk_source(fun)
    namespace: dict = {"np": np}
    exec(compile(source, f"<numpy:{fun.name()}>", "exec"), namespace)  # noqa: S102
    return from_chunk(fun, namespace["_chunk"], source)


def from_chunk(fun: ca.Function, chunk: Callable, source: str, plan=None) -> Callable[..., tuple[np.ndarray, ...]]:
    """The batched numpy function of `to_numpy` around `chunk`, the compiled
    `chunk_source(fun)` (`source`, kept as the evaluator's `.source`). It runs the compiled
    point kernel of `fun` instead where there is one (`kernels.point_kernel`: the same bits),
    unless MMPR_KERNELS=numpy; `plan`: its `point_c.PointPlan` if known, False if it has none,
    None: made on the first call."""
    n_in, n_out = fun.n_in(), fun.n_out()
    sizes_in = [fun.sparsity_in(i).numel() for i in range(n_in)]
    out_shapes = [(fun.sparsity_out(j).size1(), fun.sparsity_out(j).size2()) for j in range(n_out)]
    out_sizes = [rows * cols for rows, cols in out_shapes]
    dense = [fun.sparsity_out(j).nnz() == out_sizes[j] for j in range(n_out)]
    compiled: list = []  # [the point kernel or None], found on the first call (kernels.point_kernel)

    makers = [np.empty if d else np.zeros for d in dense]

    def evaluate(*inputs):
        if len(inputs) != n_in:
            raise TypeError(f"{fun.name()}: expected {n_in} inputs, got {len(inputs)}")
        arrays = [np.asarray(v, dtype=float) for v in inputs]
        shape = arrays[0].shape[:-1]
        if not all(a.shape[:-1] == shape for a in arrays):
            shape = np.broadcast_shapes(*[a.shape[:-1] for a in arrays])
        n = math.prod(shape)
        flat = []
        for a, size in zip(arrays, sizes_in):
            if a.shape[-1:] != (size,):
                raise ValueError(f"{fun.name()}: input of shape {a.shape}, expected (..., {size})")
            if a.shape[:-1] != shape:
                a = np.broadcast_to(a, shape + (size,))
            flat.append(a.reshape(n, size) if a.ndim != 2 else a)
        results = [make((n, size)) for size, make in zip(out_sizes, makers)]
        run = (compiled[0] if compiled and _kernels.requested() != "numpy" else _point_kernel(fun, compiled, plan)) \
            if n else None
        if run is not None:
            run(n, [a if a.flags.c_contiguous else np.ascontiguousarray(a) for a in flat], results)
        else:
            with np.errstate(all="ignore"):
                for lo in range(0, n, CHUNK):
                    chunk(*flat, *results, lo, min(lo + CHUNK, n))
        rets = []
        for res, (rows, cols) in zip(results, out_shapes):
            if cols == 1:
                rets.append(res.reshape(shape + (rows,)) if rows > 1 else res.reshape(shape))
            else:  # CasADi stores column-major: element (r, c) is at index r + c * rows
                rets.append(res.reshape(shape + (cols, rows)).swapaxes(-1, -2))
        return tuple(rets)

    evaluate.__name__ = f"numpy_{fun.name()}"
    evaluate.source = source  # type: ignore[attr-defined]
    return evaluate


_kernels = None
"""kinematics.kernels, once `_point_kernel` first runs (it imports this module's users)."""


def _point_kernel(fun: ca.Function, found: list, plan) -> Callable | None:
    """The compiled point kernel that evaluates `fun` as this module's numpy code does (the
    same bits: kinematics.point_c), unless MMPR_KERNELS=numpy; None where numpy is to be used.
    `found` holds the kernel (or None) once looked up, for the evaluator it belongs to; `plan`:
    as `from_chunk`'s."""
    global _kernels
    if _kernels is None:
        from . import kernels  # noqa: PLC0415 (kernels imports symbolic, which imports this module)

        _kernels = kernels
    if _kernels.requested() == "numpy":
        return None
    if not found:
        found.append(_kernels.point_kernel(fun, plan))
    return found[0]


# -- the point program of the compiled kernels ---------------------------------------------------
_POINT_OPS = {
    "OP_ADD": "add", "OP_SUB": "sub", "OP_MUL": "mul", "OP_DIV": "div", "OP_NEG": "neg",
    "OP_SQ": "sq", "OP_TWICE": "twice", "OP_INV": "inv", "OP_SQRT": "sqrt", "OP_SIN": "sin",
    "OP_COS": "cos", "OP_FABS": "fabs",
}
POINT_NUMPY = {
    "add": "({0} + {1})", "sub": "({0} - {1})", "mul": "({0} * {1})", "div": "({0} / {1})",
    "neg": "(-{0})", "sq": "({0} * {0})", "twice": "(2.0 * {0})", "inv": "(1.0 / {0})",
    "sqrt": "np.sqrt({0})", "sin": "libm_sin({0})", "cos": "libm_cos({0})", "fabs": "np.abs({0})",
}
"""Each point operation as numpy source (sin and cos: the C library's, as the C kernels call)."""


def point_program(fun: ca.Function) -> list[tuple]:
    """The point operations that evaluate `fun` (the compiled kernels' form, `interval_c`):
    ("input", r, i, k), ("output", j, nz, operand), ("copy", r, s), ("op", r, name, operands)
    with name a key of POINT_NUMPY and an operand ("r", register) or ("c", value) (constants
    folded in IEEE doubles, sin and cos by libm). `to_numpy` (np.sin, numpy's own) serves the
    point evaluation of the models and is not this."""
    from .interval import libm_cos, libm_sin

    program: list[tuple] = []
    const: dict[int, float] = {}
    out_nz = [fun.sparsity_out(k).find() for k in range(fun.n_out())]
    env = {"np": np, "libm_sin": libm_sin, "libm_cos": libm_cos}
    for k in range(fun.n_instructions()):
        op = fun.instruction_id(k)
        i_in = fun.instruction_input(k)
        i_out = fun.instruction_output(k)
        if op == ca.OP_INPUT:
            program.append(("input", i_out[0], i_in[0], fun.sparsity_in(i_in[0]).find()[i_in[1]]))
            const.pop(i_out[0], None)
            continue
        if op == ca.OP_OUTPUT:
            a = i_in[0]
            program.append(("output", i_out[0], out_nz[i_out[0]][i_out[1]], ("c", const[a]) if a in const else ("r", a)))
            continue
        r = i_out[0]
        if op == ca.OP_CONST:
            const[r] = float(fun.instruction_constant(k))
            continue
        if op == ca.OP_ASSIGN:
            if i_in[0] in const:
                const[r] = const[i_in[0]]
            else:
                program.append(("copy", r, i_in[0]))
                const.pop(r, None)
            continue
        if op not in _table("_POINT_OPS"):
            raise NotImplementedError(f"{fun.name()}: CasADi operation {op} has no compiled point form")
        name = _table("_POINT_OPS")[op]
        args = [i_in[0]] if name in ("neg", "sq", "twice", "inv", "sqrt", "sin", "cos", "fabs") else [i_in[0], i_in[1]]
        if all(a in const for a in args):
            with np.errstate(all="ignore"):
                values = [f"np.float64({const[a]!r})" if np.isfinite(const[a]) else f"np.float64('{const[a]}')"
                          for a in args]
                const[r] = float(eval(POINT_NUMPY[name].format(*values), env))  # noqa: S307
            continue
        program.append(("op", r, name, [("c", const[a]) if a in const else ("r", a) for a in args]))
        const.pop(r, None)
    return program


def point_program_of(fun: ca.Function):
    """`point_program(fun)` with the Function's names and shapes, as an `interval.Program`."""
    from .interval import Program, _frozen

    return Program(fun.name(), tuple(fun.name_in(i) for i in range(fun.n_in())),
                   tuple(fun.sparsity_in(i).numel() for i in range(fun.n_in())),
                   tuple((fun.sparsity_out(j).size1(), fun.sparsity_out(j).size2()) for j in range(fun.n_out())),
                   tuple(_frozen(step) for step in point_program(fun)))


def point_function(fun) -> Callable[..., tuple[np.ndarray, ...]]:
    """`point_program(fun)` run by numpy on batches: inputs (n, n_i) each, outputs (n, nnz_j)
    (zeros where not structural), the reference of the compiled point kernels. `fun`: an SX
    Function, or an `interval.Program` whose steps are its `point_program` (`point_program_of`,
    what `kinematics.model_cache` stores)."""
    from .interval import Program, libm_cos, libm_sin

    prog = fun if isinstance(fun, Program) else point_program_of(fun)
    n_in, n_out = len(prog.sizes_in), len(prog.out_shapes)
    lines = [f"def _run({', '.join(f'in{i}' for i in range(n_in))}, {', '.join(f'o{j}' for j in range(n_out))}):"]

    def ref(a) -> str:
        return repr(a[1]) if a[0] == "c" and np.isfinite(a[1]) else (f"np.float64('{a[1]}')" if a[0] == "c" else f"w{a[1]}")

    for step in prog.steps:
        if step[0] == "input":
            lines.append(f"    w{step[1]} = in{step[2]}[:, {step[3]}]")
        elif step[0] == "output":
            lines.append(f"    o{step[1]}[:, {step[2]}] = {ref(step[3])}")
        elif step[0] == "copy":
            lines.append(f"    w{step[1]} = w{step[2]}")
        else:
            lines.append(f"    w{step[1]} = " + POINT_NUMPY[step[2]].format(*[ref(a) for a in step[3]]))
    namespace: dict = {"np": np, "libm_sin": libm_sin, "libm_cos": libm_cos}
    exec(compile("\n".join(lines + ["    pass"]), f"<point:{prog.name}>", "exec"), namespace)  # noqa: S102
    run = namespace["_run"]
    sizes = [rows * cols for rows, cols in prog.out_shapes]

    def evaluate(*inputs: np.ndarray) -> tuple[np.ndarray, ...]:
        n = inputs[0].shape[0]
        outs = [np.zeros((n, s)) for s in sizes]
        with np.errstate(all="ignore"):
            run(*inputs, *outs)
        return tuple(outs)

    return evaluate
