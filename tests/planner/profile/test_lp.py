"""planner.profile.lp: the output grid's LPs solved by scipy's HiGHS without importing
scipy.optimize give scipy.optimize.linprog's answers bit for bit, in either import order,
and fall back to scipy.optimize.linprog where its extension modules cannot be loaded."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linprog as scipy_linprog

from planner.profile import lp

ROOT = Path(__file__).resolve().parents[3]
TOL = dict(primal_feasibility_tolerance=1e-10, dual_feasibility_tolerance=1e-10)


def _problem(rng, n: int, m_ub: int, m_eq: int, feasible: bool = True):
    """An LP shaped like the grid's: min 1.x, x >= 0, sparse-ish rows, rows scaled to 1."""
    A_ub = rng.normal(size=(m_ub, n)) * (rng.uniform(size=(m_ub, n)) < 0.4)
    A_eq = rng.normal(size=(m_eq, n))
    x0 = rng.uniform(0, 1, n)
    b_ub = A_ub @ x0 + rng.uniform(0, 0.1, m_ub)
    b_eq = A_eq @ x0 if feasible else A_eq @ x0 + 1e3 * np.abs(A_eq).sum(axis=1) * -np.sign(A_eq @ x0 + 1)
    return np.ones(n), A_ub, b_ub, A_eq, b_eq


def _scipy(c, A_ub, b_ub, A_eq, b_eq):
    return scipy_linprog(c, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq, bounds=(0.0, None), method="highs",
                         options=TOL)


@pytest.mark.parametrize("seed", range(12))
def test_the_solution_is_scipys_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    n, m_ub, m_eq = int(rng.integers(2, 40)), int(rng.integers(0, 60)), int(rng.integers(1, 4))
    problem = _problem(rng, n, m_ub, m_eq, feasible=seed % 4 != 3)
    ref = _scipy(*problem)
    ours = lp.linprog(*problem, **TOL)
    assert ours.status == ref.status
    if ref.status == 0:
        assert ours.x.tobytes() == ref.x.tobytes()
    else:
        assert ours.x is None


def test_an_infeasible_problem_is_refused():
    c, A_ub, b_ub = np.ones(2), np.zeros((0, 2)), np.zeros(0)
    A_eq, b_eq = np.array([[1.0, 1.0]]), np.array([-1.0])  # x >= 0 cannot sum to -1
    ours = lp.linprog(c, A_ub, b_ub, A_eq, b_eq, **TOL)
    assert ours.status == _scipy(c, A_ub, b_ub, A_eq, b_eq).status == 2 and ours.x is None


def test_without_the_extension_modules_scipy_solves_it(monkeypatch):
    problem = _problem(np.random.default_rng(5), 10, 12, 2)
    monkeypatch.setattr(lp, "_MODULES", [None])
    ours = lp.linprog(*problem, **TOL)
    assert ours.status == 0 and ours.x.tobytes() == _scipy(*problem).x.tobytes()


PROBE = """
import sys, numpy as np
from planner.profile import lp
A_ub, b_ub = np.array([[1.0, -1.0], [0.5, 1.0]]), np.array([1.0, 3.0])
A_eq, b_eq = np.array([[1.0, 2.0]]), np.array([2.0])
tol = dict(primal_feasibility_tolerance=1e-10, dual_feasibility_tolerance=1e-10)
if sys.argv[1] == "scipy first":
    import scipy.optimize
ours = lp.linprog(np.ones(2), A_ub, b_ub, A_eq, b_eq, **tol)
loaded = "scipy.optimize" in sys.modules
from scipy.optimize import linprog
ref = linprog(np.ones(2), A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq, bounds=(0, None), method="highs", options=tol)
assert ours.status == ref.status == 0 and ours.x.tobytes() == ref.x.tobytes(), (ours, ref)
print(loaded, lp._MODULES[0] is not None)
"""


@pytest.mark.subprocess
@pytest.mark.parametrize("order", ["ours first", "scipy first"])
def test_in_a_fresh_process_scipy_optimize_is_not_imported_and_still_works_after(order):
    run = subprocess.run([sys.executable, "-c", PROBE, order], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == (["False", "True"] if order == "ours first" else ["True", "True"])


def test_other_bindings_fall_back_to_scipy(monkeypatch):
    """HiGHS bindings without what lp._solve uses (another scipy): scipy's linprog answers."""
    problem = _problem(np.random.default_rng(6), 8, 10, 2)
    monkeypatch.setattr(lp, "_MODULES", [(object(), object())])
    ours = lp.linprog(*problem, **TOL)
    assert ours.status == 0 and ours.x.tobytes() == _scipy(*problem).x.tobytes()
    assert lp._MODULES == [None]
