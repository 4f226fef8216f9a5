"""Chunked evaluation of vectorised functions with a progress bar on a terminal.

The bar is written to stderr only when stderr is a tty, so tests, pipes and CI logs stay clean.
"""

from __future__ import annotations

import sys
from typing import Callable

import numpy as np

CHUNK = 250_000
"""Points per chunk: large enough that numpy overhead is negligible, small enough to show progress."""


def _bar(done: int, total: int, desc: str) -> None:
    width = 30
    frac = done / max(total, 1)
    fill = int(round(width * frac))
    sys.stderr.write(f"\r{desc:<24} [{'#' * fill}{'.' * (width - fill)}] {100 * frac:5.1f}%")
    if done >= total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def chunked(fn: Callable[[np.ndarray], np.ndarray], points: np.ndarray, desc: str = "",
            chunk: int = CHUNK, progress: bool | None = None) -> np.ndarray:
    """fn applied to points (..., n) in chunks of `chunk` rows of the flattened batch.

    fn maps (m, n) to (m, ...); the result is reshaped to points.shape[:-1] + fn's trailing
    shape. progress=None shows a bar iff stderr is a tty (and the batch spans several chunks).
    """
    lead = points.shape[:-1]
    flat = points.reshape(-1, points.shape[-1])
    total = flat.shape[0]
    if progress is None:
        progress = bool(getattr(sys.stderr, "isatty", lambda: False)()) and total > chunk
    parts = []
    for start in range(0, total, chunk):
        parts.append(np.asarray(fn(flat[start:start + chunk])))
        if progress:
            _bar(min(start + chunk, total), total, desc)
    out = np.concatenate(parts, axis=0) if parts else np.asarray(fn(flat))
    return out.reshape(lead + out.shape[1:])
