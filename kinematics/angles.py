"""Angles are periodic: compare and interpolate them modulo 2 pi."""

from __future__ import annotations

import numpy as np


def wrap(angle: np.ndarray | float) -> np.ndarray:
    """Angle(s) mapped to [-pi, pi)."""
    out = (np.asarray(angle, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi
    # the modulo of a tiny negative number rounds to 2 pi, which would give +pi
    return np.where(out >= np.pi, out - 2.0 * np.pi, out)[()]


def pose_difference(mode_angle_index: int | None, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a - b for poses (..., 3), with the angle coordinate (if any) wrapped to [-pi, pi)."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    if mode_angle_index is not None:
        d = d.copy()
        d[..., mode_angle_index] = wrap(d[..., mode_angle_index])
    return d
