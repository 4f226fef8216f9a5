"""The piecewise-jerk segment: the unit every room of the planner passes on."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from kinematics import Mode


@dataclass(frozen=True)
class SegmentResult:
    """One solved segment: knot times t (N+1,) from the segment's start (s), poses X, rho, v,
    a (N+1, 3), jerk (N, 3) (piecewise constant), duration T (s). At rest at both ends; inside
    it may pass waypoints at speed (`passes`)."""

    mode: Mode
    t: np.ndarray
    X: np.ndarray
    rho: np.ndarray
    v: np.ndarray
    a: np.ndarray
    j: np.ndarray
    time_optimal: bool = False  # Ruckig's rest-to-rest motion (ruckig_stage.rest_to_rest), not the NLP's
    passes: tuple[int, ...] = ()
    """Knot indices (0 < k < N) where the motion passes a pass-through waypoint at speed (its
    time t[k] on the output grid): `planner.profile.grid` keeps each on a grid row."""
    on_grid: object = field(default=None, compare=False, repr=False)
    """None, or a callable dt -> SegmentResult with a method `follows(segment)`: the same motion
    made on the output grid of dt (a task-space path's leg, `planner.compose.task_paths.PathLeg`: along
    the path on any grid), which `planner.profile.grid.motion_on_grid` takes instead of its own
    regridding while the segment is still the one it was made for (`follows`)."""

    @property
    def T(self) -> float:
        return float(self.t[-1])

    @property
    def N(self) -> int:
        return len(self.j)
