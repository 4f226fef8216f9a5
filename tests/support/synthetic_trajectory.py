"""Motions built from the kinematics alone (no planner), written as mmpr writes them.

`build_trajectory` is the one builder of hand-made motions for the tests: per leg a
rest-to-rest joint-space move r0 -> r1 (r = the IK of the leg's end poses) with the jerk
+J, -J, -J, +J on four equal quarters of the leg time T (v and a then return exactly to 0 and
each actuator travels D = 2 J (T/4)^3, so J = D / (2 (T/4)^3)), every quarter a whole number of
grid intervals; the knot states by exact integration, the poses by the DK on the branch (the
solution nearest to the IK path), the legs joined by stops or by mode switches with their
dwell (`planner.model.motion.Motion`), and the rows taken by `Motion.rows`, the project's own
writer of rows. The result is a valid CSV of the controller contract (docs/scenarios.md).

`synthetic_trajectory` (the viewer's and the analysis' fixture): segment 0 in mode 1 from
(0.1, 0, 0.1) to the home pose at y = 0.05 in 0.6 s, a `DWELL` s switch there, segment 1 in
mode 2 from home to (0.1, 0.2, 0.3) in 0.8 s; working mode (1, 1, 1), on the grid of `dt`.
`SYNTHETIC_YAML` is a scenario whose request it satisfies.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from kinematics import FULL_COORDS, Mode, Robot, spec
from planner.model import jerk_profile
from planner.model.segment import SegmentResult
from planner.model.motion import Motion, Node, aligned_starts
from planner.model.trajectory import Trajectory

DWELL = 0.3

SYNTHETIC_YAML = """\
name: synthetic
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {dwell: 0.3}
start: {mode: 1, pose: {x: 0.1, y: 0.0, z: 0.1}}
goal:  {mode: 2, pose: {x: 0.1, y: 0.2, alpha: 0.3}}
"""
"""A scenario whose request `synthetic_trajectory()` satisfies (verify_trajectory: ok)."""


def _progress(nq: int, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """The normalised leg 0 -> 1 on 4 nq intervals of dt: its jerks (4 nq,) (+1, -1, -1, +1
    times 1 / (2 q^3) on the quarters of q = nq dt) and its positions at the knots (4 nq + 1,)."""
    q = nq * dt
    jerk = np.repeat([1.0, -1.0, -1.0, 1.0], nq) / (2 * q**3)
    s, _, _ = jerk_profile.integrate(np.zeros(3), np.zeros(3), np.zeros(3), np.repeat(jerk[:, None], 3, 1),
                                     np.full(4 * nq, dt))
    return jerk, s[:, 0]


def leg_segment(robot: Robot, mode: Mode, p0, p1, T: float, dt: float, wm=(1, 1, 1)) -> SegmentResult:
    """A rest-to-rest leg from mode pose p0 to p1 (module doc) on the grid of dt: T rounded up
    so that T/4 is a whole number of intervals; knots every dt."""
    nq = max(1, math.ceil(T / 4 / dt - 1e-9))
    n = 4 * nq
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    r0, r1 = robot.ik(mode, p0, wm, strict=True), robot.ik(mode, p1, wm, strict=True)
    jn, s = _progress(nq, dt)
    jerk = jn[:, None] * (r1 - r0)[None, :]  # J_i = D_i / (2 q^3) with the pattern's signs
    rho, v, a = jerk_profile.integrate(r0, np.zeros(3), np.zeros(3), jerk, np.full(n, dt))
    rho[-1], v[-1], a[-1] = r1, 0.0, 0.0  # where the integration leads, to rounding
    ref = p0 + s[:, None] * (p1 - p0)  # the IK path: the branch to follow
    X = robot.dk_nearest(mode, rho, wm, ref)
    if not np.isfinite(X).all():
        raise ValueError(f"leg {p0} -> {p1} in mode {int(mode)} leaves working mode {tuple(wm)}")
    return SegmentResult(Mode(mode), np.arange(n + 1) * dt, X, rho, v, a, jerk)


def build_trajectory(robot: Robot, legs: Sequence[tuple], *, dt: float, dwell: float,
                     wm=(1, 1, 1)) -> Trajectory:
    """The rows (`Motion.rows`) of legs (mode, p0, p1, T) joined at rest: a stop where two
    legs share a mode, a mode switch with `dwell` s (rounded up to the grid) where they do not."""
    segs = [leg_segment(robot, Mode(m), p0, p1, T, dt, wm) for m, p0, p1, T in legs]
    nodes = [Node("stop", robot.to_full(segs[0].mode, segs[0].X[0]), (None, segs[0].mode))]
    for a, b in zip(segs[:-1], segs[1:]):
        full = robot.to_full(b.mode, b.X[0])
        if a.mode == b.mode:
            nodes.append(Node("stop", full, (a.mode, b.mode)))
        else:
            zero = tuple(c for c in FULL_COORDS if c in spec(a.mode).locked or c in spec(b.mode).locked)
            nodes.append(Node("switch", full, (a.mode, b.mode), zero))
    nodes.append(Node("stop", robot.to_full(segs[-1].mode, segs[-1].X[-1]), (segs[-1].mode, None)))
    rests = [dwell if n.kind == "switch" else 0.0 for n in nodes[1:-1]]
    starts = aligned_starts([s.T for s in segs], rests, dt)
    return Motion(tuple(segs), tuple(nodes), starts).rows(robot)


def synthetic_trajectory(robot: Robot | None = None, dt: float = 1e-3) -> Trajectory:
    """The two-mode motion of the module doc (SYNTHETIC_YAML's request)."""
    robot = robot or Robot()
    home = np.array([0.0, 0.05, 0.0])
    legs = [(Mode.TRANSLATION, np.array([0.1, 0.0, 0.1]), home, 0.6),
            (Mode.PLANAR_XY, home, np.array([0.1, 0.2, 0.3]), 0.8)]
    return build_trajectory(robot, legs, dt=dt, dwell=DWELL)
