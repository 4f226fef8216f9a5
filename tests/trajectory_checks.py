"""Independent checks of a sampled motion, used by the planner tests.

They use only the kinematics API and the samples: nothing from the optimiser or from
planner.verification, so that a bug there cannot hide itself.
"""

from __future__ import annotations

import numpy as np

from kinematics import Robot, manifold, wrap

RTOL = 1e-9


def check_trajectory(robot: Robot, request, traj, goal_tol: float = 1e-8) -> None:
    """Assert every property a planned motion promises, on every sample of `traj`."""
    lim = request.limits
    sigma = np.asarray(request.working_mode)
    assert np.all(np.diff(traj.t) > 0), "time must increase"
    for name, arr, bound in (("velocity", traj.v, lim.max_velocity),
                             ("acceleration", traj.a, lim.max_acceleration),
                             ("jerk", traj.j, lim.max_jerk)):
        ratio = np.abs(arr) / bound
        assert ratio.max() <= 1 + RTOL, f"{name} limit exceeded: {ratio.max():.12f}"
    if lim.stroke is not None:
        lo, hi = lim.stroke_bounds()  # (3,) each
        assert np.all(traj.rho.min(axis=0) >= lo - RTOL) and np.all(traj.rho.max(axis=0) <= hi + RTOL)
    # rho is continuous: no step larger than the velocity limit allows.
    step = np.abs(np.diff(traj.rho, axis=0)).max(axis=0)
    assert np.all(step <= lim.max_velocity * np.diff(traj.t).max() * (1 + 1e-6) + 1e-12)
    for mode in np.unique(traj.mode):
        sel = traj.mode == mode
        pose = robot.from_full(int(mode), traj.pose[sel])
        rho = traj.rho[sel]
        F = robot.constraints(int(mode), pose, rho)
        assert np.abs(F).max() <= 1e-9, f"mode {mode}: |F| = {np.abs(F).max():.3g}"
        det_a = robot.det_a(int(mode), pose, rho)
        det_b = robot.det_b(int(mode), pose, rho)
        assert np.allclose(det_a, traj.det_a[sel], atol=1e-12)
        assert np.abs(det_a).min() >= request.margins.det_a[int(mode)] * (1 - RTOL)
        assert np.abs(det_b).min() >= request.margins.det_b[int(mode)] * (1 - RTOL)
        assert np.all(robot.working_mode(int(mode), pose, rho) == sigma), "working mode changed"
    for s in np.unique(traj.segment):
        sel = traj.segment == s
        m = int(traj.mode[sel][0])
        pose = robot.from_full(m, traj.pose[sel])
        signs = robot.aspect_signs(m, pose, traj.rho[sel])
        assert np.all(signs == signs[0]), f"segment {s} leaves its aspect"
    # Mode changes happen at rest on the transition manifold.
    change = np.nonzero(np.diff(traj.mode) != 0)[0]
    for k in change:
        # The last sample in the old mode is at rest; the first in the new one has started
        # from rest at most one sample period before.
        dt = traj.t[k + 1] - traj.t[k]
        assert np.abs(traj.v[k]).max() < 1e-9 and np.abs(traj.a[k]).max() < 1e-9
        assert np.all(np.abs(traj.v[k + 1]) <= lim.max_jerk * dt**2 / 2 * (1 + 1e-6))
        mf = manifold(int(traj.mode[k]), int(traj.mode[k + 1]))
        assert mf.contains(traj.pose[k], 1e-8), f"switch off the manifold at t = {traj.t[k]}"
        assert np.all(np.abs(traj.rho[k] - traj.rho[k + 1]) <= lim.max_jerk * dt**3 / 6 * (1 + 1e-6) + 1e-12)
    _assert_at(robot, request.start, traj.pose[0], goal_tol, "start")
    _assert_at(robot, request.goal, traj.pose[-1], goal_tol, "goal")
    assert np.abs(traj.v[[0, -1]]).max() < 1e-9 and np.abs(traj.a[[0, -1]]).max() < 1e-9


def _assert_at(robot: Robot, wp, full_pose, tol, name) -> None:
    pose = robot.from_full(wp.mode, full_pose)
    d = pose - wp.pose
    ai = robot.model(wp.mode).spec.angle_index
    if ai is not None:
        d[ai] = wrap(d[ai])
    assert np.abs(d).max() <= tol, f"{name} missed by {np.abs(d).max():.3g}"
