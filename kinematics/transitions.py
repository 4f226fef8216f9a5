"""Where operation modes meet: the home pose and the transition manifolds.

A mode switch locks and releases joints with the robot at rest, so the platform points of
both modes must coincide there. Mode m's configurations are the full poses whose locked
coordinates are 0; two modes therefore share the full poses where the locked coordinates of
both are 0. Between two rotating modes (2, 3, 4) the rotation axis changes, which the paper
does only at the home pose (x = z = alpha = 0): those pairs meet only there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import NotOnManifoldError
from .modes import FULL_COORDS, Mode, as_mode, spec

HOME_COORDS = ("x", "z", "alpha")
"""Full-pose coordinates that are 0 at the home pose (y is free)."""


@dataclass(frozen=True)
class Manifold:
    """The full poses where `modes` can be switched: `zero` coordinates are 0, `free` move."""

    modes: tuple[Mode, Mode]
    zero: tuple[str, ...]

    @property
    def free(self) -> tuple[str, ...]:
        return tuple(c for c in FULL_COORDS if c not in self.zero)

    def distance(self, full_pose: np.ndarray) -> np.ndarray:
        """Largest |coordinate| that should be 0, for full poses (..., 4)."""
        idx = [FULL_COORDS.index(c) for c in self.zero]
        return np.abs(np.asarray(full_pose, float)[..., idx]).max(axis=-1)

    def contains(self, full_pose: np.ndarray, tol: float = 1e-9) -> np.ndarray:
        return self.distance(full_pose) <= tol

    def project(self, full_pose: np.ndarray) -> np.ndarray:
        """The nearest full pose on the manifold (the zero coordinates set to 0)."""
        out = np.array(full_pose, dtype=float)
        out[..., [FULL_COORDS.index(c) for c in self.zero]] = 0.0
        return out


def manifold(a: int | Mode, b: int | Mode) -> Manifold:
    """Transition manifold between modes a and b (a != b)."""
    ma, mb = as_mode(a), as_mode(b)
    if ma == mb:
        raise ValueError(f"modes: a transition needs two different modes, got {int(ma)} twice")
    sa, sb = spec(ma), spec(mb)
    if sa.rotates and sb.rotates:
        zero = HOME_COORDS
    else:
        zero = tuple(c for c in FULL_COORDS if c in sa.locked or c in sb.locked)
    return Manifold(modes=(ma, mb), zero=zero)


def to_full(mode: int | Mode, pose: np.ndarray) -> np.ndarray:
    """Full pose (..., 4) = (x, y, z, alpha) of mode poses (..., 3); locked coordinates 0."""
    ms = spec(mode)
    pose = np.asarray(pose, dtype=float)
    full = np.zeros(pose.shape[:-1] + (len(FULL_COORDS),))
    full[..., list(ms.index)] = pose
    return full


def from_full(mode: int | Mode, full_pose: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """Mode pose (..., 3) of full poses (..., 4); a locked coordinate away from 0 is an error."""
    ms = spec(mode)
    full_pose = np.asarray(full_pose, dtype=float)
    if full_pose.shape[-1:] != (len(FULL_COORDS),):
        raise ValueError(f"full_pose: expected shape (..., 4), got {full_pose.shape}")
    for c in ms.locked:
        off = np.abs(full_pose[..., FULL_COORDS.index(c)])
        if np.any(off > tol):
            raise NotOnManifoldError(
                f"full_pose: {c} = {float(np.max(off)):.3g} but mode {int(ms.mode)} locks {c} at 0"
            )
    return full_pose[..., list(ms.index)].copy()


def home_pose(mode: int | Mode, y: float | np.ndarray = 0.0) -> np.ndarray:
    """Mode pose of the home pose (x = z = alpha = 0) at height y; shape (..., 3)."""
    y = np.asarray(y, dtype=float)
    full = np.zeros(y.shape + (len(FULL_COORDS),))
    full[..., FULL_COORDS.index("y")] = y
    return from_full(mode, full)


def switch_pose(from_mode: int | Mode, to_mode: int | Mode, pose: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """The same platform configuration written in `to_mode`'s coordinates.

    Raises NotOnManifoldError (naming the coordinate) when `pose` is not on the manifold."""
    m = manifold(from_mode, to_mode)
    full = to_full(from_mode, pose)
    dist = m.distance(full)
    if np.any(dist > tol):
        bad = [c for c in m.zero if np.any(np.abs(full[..., FULL_COORDS.index(c)]) > tol)]
        raise NotOnManifoldError(
            f"pose: not on the mode {int(m.modes[0])}<->{int(m.modes[1])} transition manifold "
            f"({', '.join(bad)} must be 0; off by {float(np.max(dist)):.3g})"
        )
    return from_full(to_mode, m.project(full))
