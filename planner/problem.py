"""The statement of a planning problem, independent of how it is solved.

Units: lengths in the robot's unit, time in s, angles in rad.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from kinematics import FULL_COORDS, Mode, as_mode
from kinematics.modes import as_working_mode

DEFAULT_DET_A_MARGIN: dict[Mode, float] = {
    Mode.TRANSLATION: 0.05,
    Mode.PLANAR_XY: 0.002,
    Mode.PPR_X: 0.004,
    Mode.PLANAR_YZ: 0.02,
}
"""Default |det A| margins. det A's scale differs a lot between modes (at the home pose of
working mode (1, 1, 1): 1.90, 0.071, 0.142, 0.626 in modes 1-4), so each default is about
3 % of that value."""

DEFAULT_DET_B_MARGIN: dict[Mode, float] = {m: 0.05 for m in Mode}
"""Default |det B| margins (det B is 4.69 at the home pose in every mode: about 1 %)."""


def _per_actuator(name: str, value) -> np.ndarray:
    arr = np.broadcast_to(np.asarray(value, dtype=float), (3,)).copy() if np.ndim(value) == 0 \
        else np.asarray(value, dtype=float)
    if arr.shape != (3,):
        raise ValueError(f"{name}: give a scalar or 3 values (one per actuator), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name}: must be positive and finite, got {arr.tolist()}")
    return arr


@dataclass(frozen=True)
class Limits:
    """Actuator limits, each (3,) (a scalar is broadcast); `stroke` = (min, max) for every rho_i
    or None."""

    max_velocity: np.ndarray
    max_acceleration: np.ndarray
    max_jerk: np.ndarray
    stroke: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        for name in ("max_velocity", "max_acceleration", "max_jerk"):
            object.__setattr__(self, name, _per_actuator(name, getattr(self, name)))
        if self.stroke is not None:
            lo, hi = (float(v) for v in self.stroke)
            if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
                raise ValueError(f"stroke: need finite min < max, got {list(self.stroke)}")
            object.__setattr__(self, "stroke", (lo, hi))

    def scaled(self, factor: float) -> "Limits":
        """The same limits times `factor` (stroke unchanged): the optimiser plans inside them."""
        return Limits(self.max_velocity * factor, self.max_acceleration * factor,
                      self.max_jerk * factor, self.stroke)


@dataclass(frozen=True)
class Margins:
    """Singularity margins per mode: |det A| >= det_a[mode] and |det B| >= det_b[mode]."""

    det_a: dict[Mode, float] = field(default_factory=lambda: dict(DEFAULT_DET_A_MARGIN))
    det_b: dict[Mode, float] = field(default_factory=lambda: dict(DEFAULT_DET_B_MARGIN))

    def __post_init__(self) -> None:
        for name in ("det_a", "det_b"):
            table = {as_mode(k): float(v) for k, v in getattr(self, name).items()}
            default = DEFAULT_DET_A_MARGIN if name == "det_a" else DEFAULT_DET_B_MARGIN
            for m in Mode:
                table.setdefault(m, default[m])
                if not np.isfinite(table[m]) or table[m] < 0:
                    raise ValueError(f"margins.{name}: must be >= 0 and finite, got {table[m]} for mode {int(m)}")
            object.__setattr__(self, name, table)

    @classmethod
    def uniform(cls, det_a: float, det_b: float) -> "Margins":
        return cls({m: det_a for m in Mode}, {m: det_b for m in Mode})


@dataclass(frozen=True)
class Waypoint:
    """A pose at rest in a mode: `pose` (3,) in the mode's coordinate order."""

    mode: Mode
    pose: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "mode", as_mode(self.mode))
        pose = np.asarray(self.pose, dtype=float)
        if pose.shape != (3,) or not np.all(np.isfinite(pose)):
            raise ValueError(f"pose: expected 3 finite numbers, got {np.asarray(self.pose).tolist()}")
        object.__setattr__(self, "pose", pose)


@dataclass(frozen=True)
class Transitions:
    """How modes are switched: `policy` 'home' (through x = z = alpha = 0) or 'manifold' (any
    pose of the transition manifold); `dwell` s at rest at each switch."""

    policy: Literal["home", "manifold"] = "home"
    dwell: float = 0.5

    def __post_init__(self) -> None:
        if self.policy not in ("home", "manifold"):
            raise ValueError(f"transitions.policy: must be 'home' or 'manifold', got {self.policy!r}")
        if not np.isfinite(self.dwell) or self.dwell < 0:
            raise ValueError(f"transitions.dwell: must be >= 0, got {self.dwell}")


@dataclass(frozen=True)
class PlanRequest:
    """A whole planning problem: start, ordered waypoints, goal, all in one working mode."""

    start: Waypoint
    goal: Waypoint
    limits: Limits
    waypoints: tuple[Waypoint, ...] = ()
    working_mode: tuple[int, int, int] = (1, 1, 1)
    margins: Margins = field(default_factory=Margins)
    transitions: Transitions = field(default_factory=Transitions)
    objective: Literal["time", "smooth"] = "time"
    pose_bounds: dict[str, tuple[float, float]] | None = None
    """Optional bounds on full-pose coordinates ('x', 'y', 'z', 'alpha'), kept in every mode."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "working_mode", tuple(int(s) for s in as_working_mode(self.working_mode)))
        if self.pose_bounds is not None:
            bounds = {}
            for c, b in self.pose_bounds.items():
                if c not in FULL_COORDS:
                    raise ValueError(f"pose_bounds: unknown coordinate {c!r} (use x, y, z, alpha)")
                lo, hi = (float(v) for v in b)
                if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
                    raise ValueError(f"pose_bounds.{c}: need finite min < max, got {list(b)}")
                bounds[c] = (lo, hi)
            object.__setattr__(self, "pose_bounds", bounds)
        object.__setattr__(self, "waypoints", tuple(self.waypoints))
        if self.objective not in ("time", "smooth"):
            raise ValueError(f"objective: must be 'time' or 'smooth', got {self.objective!r}")

    @property
    def stops(self) -> tuple[Waypoint, ...]:
        return (self.start, *self.waypoints, self.goal)
