"""The time-optimal shortcut: where it is safe, replace a segment by Ruckig's rest-to-rest
motion of the actuators.

No motion between two poses at rest can be faster than the slowest actuator's jerk-limited
time-optimal rest-to-rest move (planner.timing.lower_bound). Ruckig's synchronised
rest-to-rest profile reaches that bound. When that profile keeps the closed chain on the
segment's DK branch, inside its aspect and clear of every margin and limit (the same dense
check as every segment), it is the best motion there is, and it replaces the optimiser's
segment. The optimiser plans inside the limits (PlannerOptions.limit_factor), so this saves
a few per cent of the duration. It also gives a profile with a handful of jerk switches
instead of one per knot.
"""

from __future__ import annotations

import numpy as np
from ruckig import InputParameter, Result, Ruckig, RuckigError, Synchronization
from ruckig import Trajectory as RuckigTrajectory

from kinematics import Robot

from .chain import SegmentResult, SegmentSetup
from .problem import Limits
from .verify import SegmentCheck, check_segment, follow_dk

MERGE_TOL = 1e-12
"""Phase boundaries of different actuators closer than this (s) are one knot."""


def rest_to_rest(seg: SegmentResult, limits: Limits) -> tuple[RuckigTrajectory, np.ndarray] | None:
    """Ruckig's synchronised rest-to-rest motion from seg.rho[0] to seg.rho[-1], with the knot
    times (M+1,) where any actuator's jerk changes; None if Ruckig finds none."""
    # Time synchronisation, as the Ruckig stage uses (it re-solves this very problem).
    for sync in (Synchronization.Time,):
        inp = InputParameter(3)
        inp.current_position = seg.rho[0].tolist()
        inp.target_position = seg.rho[-1].tolist()
        inp.max_velocity = limits.max_velocity.tolist()
        inp.max_acceleration = limits.max_acceleration.tolist()
        inp.max_jerk = limits.max_jerk.tolist()
        inp.synchronization = sync
        traj = RuckigTrajectory(3)
        try:
            if Ruckig(3).calculate(inp, traj) != Result.Working:
                continue
        except (RuckigError, ValueError):
            continue
        edges = [0.0, traj.duration]
        for prof in traj.profiles[0]:
            edges += list(np.cumsum(prof.t))
        edges = np.unique(np.clip(np.asarray(edges), 0.0, traj.duration))
        knots = edges[np.concatenate([[True], np.diff(edges) > MERGE_TOL])]
        knots[-1] = traj.duration
        return traj, knots
    return None


def as_segment(robot: Robot, seg: SegmentResult, traj: RuckigTrajectory, knots: np.ndarray,
               sigma) -> SegmentResult | None:
    """The Ruckig motion written as a SegmentResult: its knots, states and piecewise-constant
    jerks, and the poses at the knots from the DK followed from seg.X[0]. None when the DK
    branch cannot be followed."""
    states = np.array([np.concatenate(traj.at_time(float(t))) for t in knots])
    rho, v, a = states[:, 0:3], states[:, 3:6], states[:, 6:9]
    v[[0, -1]] = 0.0
    a[[0, -1]] = 0.0
    rho[0], rho[-1] = seg.rho[0], seg.rho[-1]
    jerk = np.diff(a, axis=0) / np.diff(knots)[:, None]
    # Poses by the DK, followed on a fine grid that contains the knots.
    fine = np.unique(np.concatenate([knots, np.linspace(0.0, knots[-1], 801)]))
    rho_f = np.array([traj.at_time(float(t))[0] for t in fine])
    rho_f[0], rho_f[-1] = seg.rho[0], seg.rho[-1]
    # Reference for the vectorised search: the optimiser's path at the same fraction of time.
    tau = fine / knots[-1] * seg.T
    ref = np.column_stack([np.interp(tau, seg.t, seg.X[:, i]) for i in range(3)])
    poses, problem = follow_dk(robot, seg.mode, rho_f, sigma, ref, seg.X[0])
    if problem:
        return None
    X = poses[np.searchsorted(fine, knots)]
    return SegmentResult(seg.mode, knots, X, rho, v, a, jerk, time_optimal=True)


def try_shortcut(robot: Robot, seg: SegmentResult, setup: SegmentSetup, sigma, eps_a: float,
                 eps_b: float, limits: Limits, x_goal: np.ndarray, samples: int,
                 pose_bounds=None) -> tuple[SegmentResult, SegmentCheck] | None:
    """The shortcut of `seg` and its dense check, if it is faster and passes; else None.

    eps_a, eps_b, limits: the request's own (not the optimiser's inflated or reduced ones);
    samples: about how many dense-check samples the segment gets."""
    found = rest_to_rest(seg, limits)
    if found is None or found[0].duration >= seg.T * (1 - 1e-9):
        return None
    candidate = as_segment(robot, seg, *found, sigma)
    if candidate is None:
        return None
    per_interval = max(16, int(np.ceil(samples / candidate.N)))
    check = check_segment(robot, seg.mode, candidate.t, candidate.X, candidate.rho, candidate.v,
                          candidate.a, candidate.j, sigma, setup.sign_a, setup.sign_f, eps_a, eps_b,
                          limits, seg.X[0], x_goal, per_interval, pose_bounds)
    if not check.ok:
        return None
    return candidate, check
