"""`Trajectory`: a sampled motion of the robot, the one source of truth for every writer.

A plan's rows (`Plan.trajectory(dt)`, from `Motion.rows`), a motion sampled at given times
(`Motion.sample`) and a CSV read back (`read_csv`, in `planner.edge`) are one. All
arrays share the first dimension n (samples); times in s, lengths in the robot's unit, rad.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


MAX_ROWS = 2_000_000
"""Most rows a trajectory may have (its duration / dt + 1): about 650 MB of CSV, sampled,
verified and written in about a minute, in a few GiB of memory. `Plan.output` and
`Plan.trajectory` refuse a finer dt (ValueError naming dt), the scenario layer before planning
is over (`planner.edge.scenario.check_rows`, naming output.dt)."""


@dataclass(frozen=True)
class Trajectory:
    """Samples of a motion.

    t:        (n,) time from the start, s, non-decreasing.
    segment:  (n,) int index of the plan segment the interval from this sample on belongs to
              (a switch's dwell belongs to the segment after it).
    mode:     (n,) int operation mode (1-4) whose locks hold from this sample on.
    rho, v, a, j: (n, 3) actuator positions and their 1st, 2nd, 3rd time derivatives.
    pose:     (n, 4) full platform pose (x, y, z, alpha); a mode's locked coordinates are 0.
    det_a, det_b: (n,) determinants of A and B at the sample (in the sample's mode).
    lock_change: (n,) int, 1 on the samples of a mode switch: at rest, from the arrival at
              the switch pose to the end of the dwell (the last one is where the new mode may
              move); 0 elsewhere. Default: all 0.
    """

    t: np.ndarray
    segment: np.ndarray
    mode: np.ndarray
    rho: np.ndarray
    v: np.ndarray
    a: np.ndarray
    j: np.ndarray
    pose: np.ndarray
    det_a: np.ndarray
    det_b: np.ndarray
    lock_change: np.ndarray | None = None

    def __post_init__(self) -> None:
        n = len(self.t)
        if self.lock_change is None:
            object.__setattr__(self, "lock_change", np.zeros(n, dtype=int))
        for name, cols in (("segment", None), ("mode", None), ("rho", 3), ("v", 3), ("a", 3),
                           ("j", 3), ("pose", 4), ("det_a", None), ("det_b", None), ("lock_change", None)):
            arr = getattr(self, name)
            want = (n,) if cols is None else (n, cols)
            if arr.shape != want:
                raise ValueError(f"Trajectory.{name}: expected shape {want}, got {arr.shape}")

    def __len__(self) -> int:
        return len(self.t)

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0]) if len(self.t) else 0.0

    CSV_COLUMNS = ("t", "segment", "mode", "lock_change", "rho1", "rho2", "rho3", "v1", "v2", "v3", "a1", "a2",
                   "a3", "j1", "j2", "j3", "x", "y", "z", "alpha", "det_a", "det_b")

    def table(self) -> np.ndarray:
        """(n, 22) float array in the order of CSV_COLUMNS."""
        return np.column_stack([self.t, self.segment, self.mode, self.lock_change, self.rho, self.v, self.a,
                                self.j, self.pose, self.det_a, self.det_b])
