"""The output grid's linear programs (`planner.profile.grid`) solved by HiGHS, the solver of
`scipy.optimize.linprog(method="highs")`, without importing `scipy.optimize`.

Importing `scipy.optimize` takes 0.15-0.25 s (it loads scipy.linalg, scipy.special, scipy.fft
and the array-API layer), a third of a whole cold `mmpr-plan`, for HiGHS, whose extension
modules (shipped inside scipy: `scipy.optimize._highspy._core`, `._highs_options`) load in a
few milliseconds. `linprog` here loads them by file and hands HiGHS what
`scipy.optimize.linprog(c, A_ub, b_ub, A_eq, b_eq, bounds=(0, None), method="highs",
options=...)` hands it (scipy's `_linprog_highs` and `_highs_wrapper`, as of scipy 1.17): the rows
A_ub then A_eq, column-wise with the zeros dropped; row bounds (-inf, b_ub) and (b_eq, b_eq);
column bounds (0, inf); the same options, set and checked the same way (presolve on, the dual
simplex, the tolerances given); then scipy's check of the result (`_check_result`: status 4
when a bound or a row is missed by more than 10 sqrt(1e-9)). The solutions are therefore
scipy's bit for bit (tests/planner/profile/test_lp.py compares them with the installed scipy's).
Where the modules cannot be loaded so, or their bindings differ (another scipy), `scipy.optimize.linprog`
itself is called.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys
import threading
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from types import ModuleType

import numpy as np

_PACKAGE = "scipy.optimize._highspy"
_LOCK = threading.Lock()
_MODULES: list = []  # [(core, options module)] once loaded, [None] when they cannot be


@dataclass(frozen=True)
class LPResult:
    """status: scipy.optimize.linprog's (0 solved; 1 limit; 2 infeasible; 3 unbounded; 4
    other); x (n,): the solution when status is 0, else None."""

    status: int
    x: np.ndarray | None


def _extension(name: str, directory: Path) -> ModuleType:
    """The extension module `scipy.optimize._highspy.<name>`: the one already imported, else
    loaded from its file and registered under its name (so a later `import scipy.optimize`
    takes it, not a second copy of the same library)."""
    full = f"{_PACKAGE}.{name}"
    if full in sys.modules:
        return sys.modules[full]
    suffixes = importlib.machinery.EXTENSION_SUFFIXES
    path = next(p for s in suffixes for p in [directory / f"{name}{s}"] if p.is_file())
    loader = importlib.machinery.ExtensionFileLoader(full, str(path))
    spec = importlib.util.spec_from_file_location(full, str(path), loader=loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    sys.modules[full] = module
    return module


def _highs() -> tuple[ModuleType, ModuleType] | None:
    """(core, options) extension modules of scipy's HiGHS, or None when they cannot be loaded."""
    with _LOCK:
        if not _MODULES:
            try:
                spec = importlib.util.find_spec("scipy")  # finds, does not import, scipy
                directory = Path(spec.origin).parent / "optimize" / "_highspy"
                core = _extension("_core", directory)
                options = _extension("_highs_options", directory)
                _MODULES.append((core, options))
            except Exception:  # noqa: BLE001 - any other layout: scipy.optimize.linprog instead
                _MODULES.append(None)
        return _MODULES[0]


def linprog(c: np.ndarray, A_ub: np.ndarray, b_ub: np.ndarray, A_eq: np.ndarray, b_eq: np.ndarray, *,
            primal_feasibility_tolerance: float, dual_feasibility_tolerance: float) -> LPResult:
    """min c.x subject to A_ub x <= b_ub, A_eq x = b_eq, x >= 0 (dense arrays: c (n,), A_ub
    (m_ub, n), A_eq (m_eq, n)), as `scipy.optimize.linprog(..., bounds=(0, None),
    method="highs", options=dict(primal_feasibility_tolerance=..., dual_feasibility_tolerance=...))`
    solves it (module doc)."""
    options = dict(primal_feasibility_tolerance=primal_feasibility_tolerance,
                   dual_feasibility_tolerance=dual_feasibility_tolerance)
    modules = _highs()
    if modules is not None:
        try:
            return _solve(*modules, c, A_ub, b_ub, A_eq, b_eq, options)
        except (AttributeError, TypeError):  # another scipy's HiGHS bindings: scipy's linprog from now on
            with _LOCK:
                _MODULES[0] = None
    from scipy.optimize import linprog as scipy_linprog  # noqa: PLC0415 (the fallback)
    res = scipy_linprog(c, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq, bounds=(0.0, None), method="highs",
                        options=options)
    return LPResult(int(res.status), None if res.status != 0 else np.asarray(res.x))


def _solve(h: ModuleType, hopt: ModuleType, c, A_ub, b_ub, A_eq, b_eq, user: dict) -> LPResult:
    """scipy's _linprog_highs + _highs_wrapper + _check_result for this LP (module doc)."""
    c = np.array(c, dtype=float).reshape(-1)
    A_ub, A_eq = np.array(A_ub, dtype=float), np.array(A_eq, dtype=float)
    b_ub, b_eq = np.array(b_ub, dtype=float).reshape(-1), np.array(b_eq, dtype=float).reshape(-1)
    n, n_ub = c.size, b_ub.size
    lb, ub = np.zeros(n), np.full(n, h.kHighsInf)
    lhs = np.concatenate((np.full(n_ub, -h.kHighsInf), b_eq))
    rhs = np.concatenate((b_ub, b_eq))
    for x in (lhs, rhs):  # scipy's _replace_inf
        infs = np.isinf(x)
        x[infs] = np.sign(x[infs]) * h.kHighsInf
    # column-wise, zeros dropped, row indices ascending in each column: scipy's csc_array(A)
    At = np.vstack((A_ub, A_eq)).T
    nz = At != 0
    indptr = np.concatenate(([0], np.cumsum(nz.sum(axis=1)))).astype(np.int32)
    indices = np.nonzero(nz)[1].astype(np.int32)
    data = At[nz]

    lp = h.HighsLp()
    lp.num_col_ = n
    lp.num_row_ = rhs.size
    lp.a_matrix_.num_col_ = n
    lp.a_matrix_.num_row_ = rhs.size
    lp.a_matrix_.format_ = h.MatrixFormat.kColwise
    lp.col_cost_ = c
    lp.col_lower_ = lb
    lp.col_upper_ = ub
    lp.row_lower_ = lhs
    lp.row_upper_ = rhs
    lp.a_matrix_.start_ = indptr
    lp.a_matrix_.index_ = indices
    lp.a_matrix_.value_ = data

    highs = h._Highs()
    highs_options = _options(h, hopt, user["primal_feasibility_tolerance"], user["dual_feasibility_tolerance"])
    if (highs.passOptions(highs_options) == h.HighsStatus.kError or highs.passModel(lp) == h.HighsStatus.kError
            or highs.run() == h.HighsStatus.kError):
        return LPResult(4, None)
    if highs.getModelStatus() != h.HighsModelStatus.kOptimal:
        status = {h.HighsModelStatus.kModelError: 2, h.HighsModelStatus.kTimeLimit: 1,
                  h.HighsModelStatus.kIterationLimit: 1, h.HighsModelStatus.kInfeasible: 2,
                  h.HighsModelStatus.kUnbounded: 3}.get(highs.getModelStatus(), 4)
        return LPResult(status, None)
    solution = highs.getSolution()
    x = np.array(solution.col_value)
    slack_all = rhs - solution.row_value
    slack, con = np.array(slack_all[:n_ub]), np.array(slack_all[n_ub:])
    fun = highs.getInfo().objective_function_value
    # _check_result
    tol = np.sqrt(1e-9) * 10
    if np.isnan(x).any() or np.isnan(fun) or np.isnan(slack).any() or np.isnan(con).any():
        return LPResult(4, None)
    valid = np.all((x >= lb - tol) & (x <= np.full(n, np.inf) + tol))
    if not valid or (slack < -tol).any() or (np.abs(con) > tol).any():
        return LPResult(4, None)
    return LPResult(0, x)


@lru_cache(maxsize=8)
def _options(h: ModuleType, hopt: ModuleType, primal: float, dual: float):
    """The HighsOptions that scipy's _highs_wrapper builds for these tolerances, built once
    (HiGHS copies them in passOptions; nobody changes them after)."""
    highs = h._Highs()  # only to check the options, as scipy does
    highs_options = h.HighsOptions()
    manager = hopt.HighsOptionsManager()
    options = {  # _linprog_highs's, in its order; None: not set
        "presolve": True, "sense": None, "solver": None, "time_limit": None,
        "highs_debug_level": h.HighsDebugLevel.kHighsDebugLevelNone,
        "dual_feasibility_tolerance": dual, "ipm_optimality_tolerance": None,
        "log_to_console": False, "mip_max_nodes": None, "output_flag": False,
        "primal_feasibility_tolerance": primal,
        "simplex_dual_edge_weight_strategy": None,
        "simplex_strategy": h.simplex_constants.SimplexStrategy.kSimplexStrategyDual,
        "ipm_iteration_limit": None, "simplex_iteration_limit": None, "mip_rel_gap": None,
    }
    for key, val in options.items():  # _highs_wrapper's loop (what it warns of is skipped)
        if val is None or key == "sense":
            continue
        opt_type = manager.get_option_type(key)
        if opt_type == -1:
            continue
        if key in ("presolve", "parallel"):
            val = "on" if val else "off"
        opt_type = h.HighsOptionType(opt_type)
        if opt_type == h.HighsOptionType.kBool and not isinstance(val, bool):
            continue
        if _check_option(h, manager, highs, key, val) == 0:
            setattr(highs_options, key, val)
    return highs_options


def _check_option(h: ModuleType, manager, highs, option: str, value) -> int:
    """scipy's _highs_wrapper.check_option: 0 when `value` is valid for `option`."""
    status, option_type = highs.getOptionType(option)
    if status != h.HighsStatus.kOk:
        return -1
    expected = {h.HighsOptionType.kBool: bool, h.HighsOptionType.kInt: int,
                h.HighsOptionType.kDouble: float, h.HighsOptionType.kString: str}.get(option_type)
    if expected is str and not manager.check_string_option(option, value):
        return -1
    if expected is float and not manager.check_double_option(option, value):
        return -1
    if expected is int and not manager.check_int_option(option, value):
        return -1
    if expected is None:
        return 3
    status, _ = highs.getOptionValue(option)
    return 0 if status == h.HighsStatus.kOk else 4
