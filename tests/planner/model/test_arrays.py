"""planner.model.arrays.unique: np.unique's values, without importing numpy.ma."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from planner.model.arrays import unique

CASES = [
    np.array([]),
    np.array([3.0]),
    np.array([2.0, 1.0, 2.0, 0.5, 1.0]),
    np.array([1, 4, 4, 2, 1, 3]),  # ints: the dtype is kept
    np.array([[0.3, 0.1], [0.1, 0.3]]),  # flattened, as np.unique does
    np.array([np.nan, 1.0, np.nan, -np.inf, np.inf, 1.0]),  # NaNs collapse into one, last
    np.random.default_rng(0).integers(0, 50, 400) * 0.125,  # many repeats
    np.random.default_rng(1).uniform(-1, 1, 1000),  # all distinct
]


@pytest.mark.parametrize("values", CASES)
def test_unique_is_np_unique(values):
    got, want = unique(values), np.unique(values)
    assert got.dtype == want.dtype and got.shape == want.shape
    np.testing.assert_array_equal(got, want)  # NaN at the same place counts as equal
    assert got.tobytes() == want.tobytes()  # bit for bit


def test_unique_does_not_change_its_argument():
    a = np.array([3.0, 1.0, 3.0])
    unique(a)
    assert a.tolist() == [3.0, 1.0, 3.0]


@pytest.mark.subprocess
def test_unique_does_not_import_numpy_ma():
    code = ("import sys, numpy as np\nfrom planner.model.arrays import unique\n"
            "unique(np.array([2.0, 1.0, 2.0]))\nprint('numpy.ma' in sys.modules)")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "False"
