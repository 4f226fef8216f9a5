"""Vectorised numpy evaluation of a CasADi SX Function.

The SX Function's instruction list is translated, once, into a Python function whose every
instruction is one numpy operation on whole arrays. Numpy therefore evaluates the very
expression graph CasADi differentiates, with any leading batch shape: inputs of shape
(..., n_in) give outputs of shape (..., *out_shape).
"""

from __future__ import annotations

from typing import Callable

import casadi as ca
import numpy as np

_BINARY = {
    ca.OP_ADD: "({0} + {1})",
    ca.OP_SUB: "({0} - {1})",
    ca.OP_MUL: "({0} * {1})",
    ca.OP_DIV: "({0} / {1})",
    ca.OP_POW: "np.power({0}, {1})",
    ca.OP_CONSTPOW: "np.power({0}, {1})",
    ca.OP_ATAN2: "np.arctan2({0}, {1})",
    ca.OP_FMIN: "np.minimum({0}, {1})",
    ca.OP_FMAX: "np.maximum({0}, {1})",
    ca.OP_LT: "np.less({0}, {1}).astype(float)",
    ca.OP_LE: "np.less_equal({0}, {1}).astype(float)",
    ca.OP_EQ: "np.equal({0}, {1}).astype(float)",
    ca.OP_NE: "np.not_equal({0}, {1}).astype(float)",
    ca.OP_COPYSIGN: "np.copysign({0}, {1})",
    ca.OP_IF_ELSE_ZERO: "np.where({0} != 0, {1}, 0.0)",
}
_UNARY = {
    ca.OP_ASSIGN: "{0}",
    ca.OP_NEG: "(-{0})",
    ca.OP_SQ: "({0} * {0})",
    ca.OP_TWICE: "(2.0 * {0})",
    ca.OP_INV: "(1.0 / {0})",
    ca.OP_SQRT: "np.sqrt({0})",
    ca.OP_EXP: "np.exp({0})",
    ca.OP_LOG: "np.log({0})",
    ca.OP_SIN: "np.sin({0})",
    ca.OP_COS: "np.cos({0})",
    ca.OP_TAN: "np.tan({0})",
    ca.OP_ASIN: "np.arcsin({0})",
    ca.OP_ACOS: "np.arccos({0})",
    ca.OP_ATAN: "np.arctan({0})",
    ca.OP_FABS: "np.abs({0})",
    ca.OP_SIGN: "np.sign({0})",
    ca.OP_FLOOR: "np.floor({0})",
    ca.OP_CEIL: "np.ceil({0})",
    ca.OP_SINH: "np.sinh({0})",
    ca.OP_COSH: "np.cosh({0})",
    ca.OP_TANH: "np.tanh({0})",
}


def to_numpy(fun: ca.Function) -> Callable[..., tuple[np.ndarray, ...]]:
    """Translate an SX Function with dense vector inputs into a batched numpy function.

    Every input i is an array (..., n_i) (n_i = numel of input i); leading shapes broadcast.
    Returns a tuple with one array per output, of shape (..., rows, cols) with unit column
    dimensions dropped (a column vector output gives (..., rows); a scalar gives (...)).
    """
    if not fun.is_a("SXFunction"):
        raise TypeError("to_numpy needs an SX Function")
    n_out = fun.n_out()
    lines = [f"def _f({', '.join(f'in{i}' for i in range(fun.n_in()))}):"]
    lines.append(
        "    _shape = np.broadcast_shapes("
        + "".join(f"np.shape(in{i})[:-1], " for i in range(fun.n_in()))
        + ")"
    )
    lines.append("    _zero = np.zeros(_shape)")
    out_sizes = [fun.sparsity_out(k).numel() for k in range(n_out)]
    for k in range(n_out):
        lines.append(f"    out{k} = [_zero] * {out_sizes[k]}")
    out_nz = [fun.sparsity_out(k).find() for k in range(n_out)]
    for k in range(fun.n_instructions()):
        op = fun.instruction_id(k)
        i_in = fun.instruction_input(k)
        i_out = fun.instruction_output(k)
        if op == ca.OP_INPUT:
            lines.append(f"    w{i_out[0]} = in{i_in[0]}[..., {fun.sparsity_in(i_in[0]).find()[i_in[1]]}]")
        elif op == ca.OP_OUTPUT:
            lines.append(f"    out{i_out[0]}[{out_nz[i_out[0]][i_out[1]]}] = _zero + w{i_in[0]}")
        elif op == ca.OP_CONST:
            lines.append(f"    w{i_out[0]} = {float(fun.instruction_constant(k))!r}")
        elif op in _BINARY:
            lines.append(f"    w{i_out[0]} = " + _BINARY[op].format(f"w{i_in[0]}", f"w{i_in[1]}"))
        elif op in _UNARY:
            lines.append(f"    w{i_out[0]} = " + _UNARY[op].format(f"w{i_in[0]}"))
        else:
            raise NotImplementedError(f"CasADi operation {op} has no numpy translation")
    rets = []
    for k in range(n_out):
        sp = fun.sparsity_out(k)
        rows, cols = sp.size1(), sp.size2()
        # CasADi stores column-major: element (r, c) is at index r + c*rows.
        if cols == 1:
            expr = f"np.stack(out{k}, axis=-1)" if rows > 1 else f"out{k}[0]"
        else:
            expr = f"np.stack(out{k}, axis=-1).reshape(_shape + ({cols}, {rows})).swapaxes(-1, -2)"
        rets.append(expr)
    lines.append("    return (" + "".join(f"{r}, " for r in rets) + ")")
    namespace: dict = {"np": np}
    exec(compile("\n".join(lines), f"<numpy:{fun.name()}>", "exec"), namespace)  # noqa: S102
    return namespace["_f"]
