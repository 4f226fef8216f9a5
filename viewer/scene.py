"""The robot's drawable geometry along a trajectory: numpy only, no plotting.

Every array is in the robot's length unit, in world coordinates (x, y, z); the actuators
slide along y. `Scene.from_trajectory` evaluates `Robot.points` row by row in the row's mode
and checks that the CSV belongs to this robot (each leg |B_i C_i| = l).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics import Robot, spec
from planner.model.trajectory import Trajectory

LEG_TOL = 1e-6
"""Largest accepted | |B_i C_i| - l | / l: a CSV of another robot fails this by far."""

REST_TOL = 1e-9
"""A row is at rest when |v| and |a| are below this times their largest value."""


@dataclass(frozen=True)
class Scene:
    """Drawable geometry of a trajectory with n rows.

    t (n,) s; segment, mode (n,) int; B, C (n, 3, 3): slider points B_i and platform points
    C_i (rows are legs); guide_x, guide_z (3,): where the fixed guides run along y;
    guide_y (2,): their drawn extent; dwells: (t_begin, t_end) of each rest interval; passes:
    the times (s) at which pass-through waypoints are passed at speed (marked in the page)."""

    t: np.ndarray
    segment: np.ndarray
    mode: np.ndarray
    B: np.ndarray
    C: np.ndarray
    det_a: np.ndarray
    det_b: np.ndarray
    guide_x: np.ndarray
    guide_z: np.ndarray
    guide_y: tuple[float, float]
    dwells: tuple[tuple[float, float], ...]
    length: float
    passes: tuple[float, ...] = ()
    paths: tuple[np.ndarray, ...] = ()
    """The stops' task-space paths, each as points (m, 3) of the platform's point P (x, y, z)."""

    @classmethod
    def from_trajectory(cls, traj: Trajectory, robot: Robot, passes=(), paths=()) -> "Scene":
        """Evaluate the points of every row; ValueError if a row's mode is unknown, its pose
        has a locked coordinate off 0, or its legs do not have the robot's length. `passes`:
        times (s) of pass-through waypoints (`planner.report.waypoint_passes`); `paths`: the
        stops' task-space paths (`planner.model.path.Path`, `PlanRequest.paths`)."""
        n = len(traj)
        if n == 0:
            raise ValueError("trajectory: no samples")
        B = np.full((n, 3, 3), np.nan)
        C = np.full((n, 3, 3), np.nan)
        for m in np.unique(traj.mode):
            if int(m) not in (1, 2, 3, 4):
                row = int(np.flatnonzero(traj.mode == m)[0])
                raise ValueError(f"trajectory: mode {int(m)} at row {row} is not one of 1-4")
            rows = traj.mode == m
            s = spec(int(m))
            locked = [i for i, c in enumerate(("x", "y", "z", "alpha")) if c in s.locked]
            off = np.abs(traj.pose[rows][:, locked]).max(axis=1)
            if off.max() > LEG_TOL * robot.geometry.l:
                row = int(np.flatnonzero(rows)[np.argmax(off)])
                raise ValueError(f"trajectory: row {row} (t = {float(traj.t[row])!r}) is in mode {int(m)} "
                                 f"but its {'/'.join(s.locked)} is {off.max():.3g}, not 0")
            pose = traj.pose[rows][:, list(s.index)]
            B[rows], C[rows] = robot.points(int(m), pose, traj.rho[rows])
        l = robot.geometry.l
        err = np.abs(np.linalg.norm(B - C, axis=-1) - l).max(axis=1)
        if err.max() > LEG_TOL * l:
            row = int(np.argmax(err))
            raise ValueError(f"trajectory: at row {row} (t = {float(traj.t[row])!r}) a leg is "
                             f"{err[row]:.3g} off the length l = {l:g} of {robot!r}: the CSV was "
                             f"planned for another robot (give its scenario with --scenario)")
        base = robot.geometry.base_points()
        lo, hi = float(traj.rho.min()), float(traj.rho.max())
        pad = 0.25 * l
        return cls(t=np.asarray(traj.t, float), segment=np.asarray(traj.segment, int),
                   mode=np.asarray(traj.mode, int), B=B, C=C, det_a=np.asarray(traj.det_a, float),
                   det_b=np.asarray(traj.det_b, float), guide_x=base[:, 0].copy(),
                   guide_z=base[:, 2].copy(), guide_y=(lo - pad, hi + pad),
                   dwells=dwell_intervals(traj), length=l, passes=tuple(float(x) for x in passes),
                   paths=tuple(robot.to_full(p.mode, p.pose(np.linspace(0.0, 1.0, 201)))[:, :3] for p in paths))

    def __len__(self) -> int:
        return len(self.t)

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    def bounds(self) -> np.ndarray:
        """(3, 2) world box [min, max] per axis holding guides, sliders and platform, padded
        by 0.1 l and at least 0.2 l wide."""
        pts = np.concatenate([self.B.reshape(-1, 3), self.C.reshape(-1, 3),
                              np.column_stack([self.guide_x, np.full(3, self.guide_y[0]), self.guide_z]),
                              np.column_stack([self.guide_x, np.full(3, self.guide_y[1]), self.guide_z])])
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        mid, half = (lo + hi) / 2, np.maximum((hi - lo) / 2, 0.1 * self.length) + 0.1 * self.length
        return np.column_stack([mid - half, mid + half])

    def platform_centre(self, rows: np.ndarray | int | None = None) -> np.ndarray:
        """Centroid of the platform triangle C1 C2 C3, (k, 3) (or (3,) for one row)."""
        C = self.C if rows is None else self.C[rows]
        return C.mean(axis=-2)


def dwell_intervals(traj: Trajectory) -> tuple[tuple[float, float], ...]:
    """(t_begin, t_end) of each run of rows at rest (|v|, |a| ~ 0) that lasts > 0 s: the
    dwells at mode switches and any other stop that is held."""
    v = np.abs(traj.v).max(axis=1)
    a = np.abs(traj.a).max(axis=1)
    rest = (v <= REST_TOL * max(float(v.max()), 1.0)) & (a <= REST_TOL * max(float(a.max()), 1.0))
    out = []
    idx = np.flatnonzero(rest)
    if idx.size == 0:
        return ()
    for run in np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1):
        t0, t1 = float(traj.t[run[0]]), float(traj.t[run[-1]])
        if t1 > t0:
            out.append((t0, t1))
    return tuple(out)


def frame_rows(t: np.ndarray, max_frames: int = 300, fps: float = 25.0) -> np.ndarray:
    """Indices of the rows shown as animation frames: the rows nearest to equally spaced
    times, at most `max_frames` and at most `fps` per second of motion (played in real time),
    first and last row included, strictly increasing."""
    t = np.asarray(t, float)
    if t.size == 0:
        raise ValueError("trajectory: no samples")
    n = int(min(max_frames, max(2, np.ceil((t[-1] - t[0]) * fps) + 1), t.size))
    targets = np.linspace(t[0], t[-1], n)
    rows = nearest_rows(t, targets)
    return np.unique(rows)


def nearest_rows(t: np.ndarray, targets) -> np.ndarray:
    """Index of the sample of sorted times t (n,) nearest to each target (ties: the earlier)."""
    t = np.asarray(t, float)
    targets = np.atleast_1d(np.asarray(targets, float))
    k = np.clip(np.searchsorted(t, targets), 1, max(t.size - 1, 1))
    if t.size == 1:
        return np.zeros(targets.shape, dtype=int)
    left = t[k - 1]
    right = t[k]
    return np.where(targets - left <= right - targets, k - 1, k).astype(int)
