"""A small two-mode trajectory built from the kinematics alone (no planner), for viewer tests.

Segment 0 in mode 1 from (0.1, 0, 0.1) to the home pose at y = 0.05, a 0.3 s dwell there,
segment 1 in mode 2 from home to (0.1, 0.2, 0.3): smooth rest-to-rest motions sampled every
`dt` s; rho by the IK of working mode (1, 1, 1), derivatives by finite differences.
"""

from __future__ import annotations

import numpy as np

from kinematics import Robot
from planner.trajectory import Trajectory

DWELL = 0.3


def _smooth(tau: np.ndarray) -> np.ndarray:
    return 35 * tau**4 - 84 * tau**5 + 70 * tau**6 - 20 * tau**7


def synthetic_trajectory(robot: Robot | None = None, dt: float = 1e-3) -> Trajectory:
    robot = robot or Robot()
    pieces = []  # (mode, segment, mode poses (k, 3))
    a1, b1 = np.array([0.1, 0.0, 0.1]), np.array([0.0, 0.05, 0.0])
    T1, T2 = 0.6, 0.8
    tau = np.arange(0.0, T1 + dt / 2, dt) / T1
    pieces.append((1, 0, a1 + _smooth(tau)[:, None] * (b1 - a1)))
    n_dwell = int(round(DWELL / dt))
    pieces.append((1, 0, np.repeat(b1[None], n_dwell, axis=0)))
    a2, b2 = np.array([0.0, 0.05, 0.0]), np.array([0.1, 0.2, 0.3])
    tau = np.arange(dt, T2 + dt / 2, dt) / T2
    pieces.append((2, 1, a2 + _smooth(tau)[:, None] * (b2 - a2)))
    mode = np.concatenate([np.full(len(p), m) for m, _, p in pieces])
    segment = np.concatenate([np.full(len(p), s) for _, s, p in pieces])
    full = np.concatenate([robot.to_full(m, p) for m, _, p in pieces])
    rho = np.concatenate([robot.ik(m, p, (1, 1, 1), strict=True) for m, _, p in pieces])
    det_a = np.concatenate([robot.det_a(m, p, robot.ik(m, p, (1, 1, 1))) for m, _, p in pieces])
    det_b = np.concatenate([robot.det_b(m, p, robot.ik(m, p, (1, 1, 1))) for m, _, p in pieces])
    t = np.arange(len(rho)) * dt
    v = np.gradient(rho, dt, axis=0)
    a = np.gradient(v, dt, axis=0)
    j = np.gradient(a, dt, axis=0)
    still = np.zeros(len(rho), dtype=bool)
    still[len(pieces[0][2]) - 1: len(pieces[0][2]) + n_dwell] = True
    for arr in (v, a, j):
        arr[still] = 0.0
    return Trajectory(t=t, segment=segment, mode=mode, rho=rho, v=v, a=a, j=j, pose=full,
                      det_a=det_a, det_b=det_b)
