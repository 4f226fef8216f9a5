"""Small array helpers shared by the planner's rooms.

`unique`: np.unique's values of an array, without np.unique's cost at a command's start: in
numpy 2.x every call of np.unique asks `np.ma.is_masked`, which imports numpy.ma (about
13 ms, once per process) though no masked array is ever made here.
"""

from __future__ import annotations

import numpy as np

__all__ = ["unique"]


def unique(values) -> np.ndarray:
    """The sorted distinct values of `values` (any shape, flattened) as a 1-D array: the
    values of `np.unique(values)` (NaNs, sorted last, collapse into one, as np.unique's
    default equal_nan=True does). Not for masked arrays."""
    s = np.sort(np.asarray(values).ravel())
    if s.size < 2:
        return s
    keep = np.empty(s.shape, dtype=bool)
    keep[0] = True
    np.not_equal(s[1:], s[:-1], out=keep[1:])
    if s.dtype.kind in "fc" and np.isnan(s[-1]):  # NaN != NaN: keep only the first
        keep[1:] &= ~np.isnan(s[:-1])
    return s[keep]
