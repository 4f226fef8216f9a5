"""Independent checks of a motion's rows (the controller contract of docs/scenarios.md), used
by the planner tests.

They use only the kinematics API, the request and the rows: nothing from the optimiser or from
planner.checks.verification, so that a bug there cannot hide itself. The contract, as checked here:

- the rows are on a uniform grid t_k = k dt from 0; `segment` starts at 0 and steps by 0 or 1;
  `mode` in 1-4; `lock_change` 0 or 1;
- on the interval from row k to row k + 1 the jerk is row k's j: row k + 1's rho, v, a are
  where that cubic leads from row k (written out by hand below);
- the limits hold on the rows and between them (|v| peaks where a crosses 0 inside an
  interval, rho's extrema where v does), and the stroke;
- a mode changes only on the first row of a run of lock_change rows; the run is at rest at
  one state on the transition manifold of the two modes, with j = 0 but on its last row, and
  lasts at least transitions.dwell; `segment` steps on that first row, or on a row at rest in
  the same mode (a stop), and nowhere else;
- the last row is at rest with j = 0; the locked coordinates are exactly 0; det_a and det_b
  are the robot's; the pose is the DK of rho, on the branch followed from row to row;
- closure, margins, working mode, aspect constant per segment, pose bounds, start, waypoints
  and goal.
"""

from __future__ import annotations

import numpy as np

from kinematics import FULL_COORDS, Robot, manifold, spec, wrap

RTOL = 1e-9
BRANCH_STEPS = 16
"""Steps per row interval when the DK branch is followed from one row to the next."""
"""Relative slack on the limits and margins."""
CHAIN_RTOL = 1e-10
"""How far row k + 1 may be from where row k's cubic leads: v by CHAIN_RTOL v_max, a by
CHAIN_RTOL a_max, rho by CHAIN_RTOL (l + v_max dt) (the written rows agree to rounding)."""
REST_RTOL = 1e-12
"""At rest: |v| <= REST_RTOL v_max and |a| <= REST_RTOL a_max."""


def check_trajectory(robot: Robot, request, traj, goal_tol: float = 1e-8) -> None:
    """Assert every property the rows of a planned motion promise (module doc)."""
    lim = request.limits
    l = robot.geometry.l
    n = len(traj.t)
    assert n >= 1, "no rows"
    assert np.all(np.isfinite(traj.table())), "non-finite cell"
    t = traj.t
    vmax, amax, jmax = (np.asarray(x, float) for x in (lim.max_velocity, lim.max_acceleration, lim.max_jerk))
    rest = (np.all(np.abs(traj.v) <= REST_RTOL * vmax, axis=1)
            & np.all(np.abs(traj.a) <= REST_RTOL * amax, axis=1))

    # -- the grid and the integer columns
    assert t[0] == 0.0, f"the first row is at t = {t[0]}, not 0"
    if n > 1:
        dt = t[1] - t[0]
        assert dt > 0, "time must increase"
        off = np.abs(t - np.arange(n) * dt)
        k = int(np.argmax(off))
        assert off.max() <= 1e-9 * dt, f"row {k} at t = {float(t[k])!r} s is off the grid of dt = {float(dt)!r} s"
    for name, allowed in (("segment", None), ("mode", (1, 2, 3, 4)), ("lock_change", (0, 1))):
        col = np.asarray(getattr(traj, name))
        assert np.all(col == np.round(col)), f"{name} must be an integer"
        if allowed is not None:
            assert np.all(np.isin(col, allowed)), f"{name} not in {allowed}: {sorted(set(col.tolist()))}"
    seg = np.asarray(traj.segment, int)
    mode = np.asarray(traj.mode, int)
    lock = np.asarray(traj.lock_change, int)
    steps = np.diff(seg)
    assert seg[0] == 0 and np.all((steps == 0) | (steps == 1)), "segment must start at 0 and step by 0 or 1"

    # -- the chain: row k + 1 is where row k's cubic leads
    if n > 1:
        h = np.diff(t)[:, None]
        r, v, a, j = traj.rho[:-1], traj.v[:-1], traj.a[:-1], traj.j[:-1]
        ones = np.ones_like(h)
        pairs = (("rho", r + v * h + a * h**2 / 2 + j * h**3 / 6, traj.rho[1:], CHAIN_RTOL * (l + vmax * h)),
                 ("v", v + a * h + j * h**2 / 2, traj.v[1:], CHAIN_RTOL * vmax * ones),
                 ("a", a + j * h, traj.a[1:], CHAIN_RTOL * amax * ones))
        for name, lead, got, tol in pairs:
            err = np.abs(lead - got) / tol
            k = int(np.argmax(err.max(axis=1)))
            assert err.max() <= 1.0, (f"row {k + 1} (t = {t[k + 1]:.6f} s): {name} is not where row {k}'s cubic "
                                      f"leads: off by {np.abs(lead - got)[k].max():.3g} (tolerance "
                                      f"{tol[k].min():.3g})")

    # -- limits, on the rows and between them
    for name, arr, bound in (("velocity", traj.v, vmax), ("acceleration", traj.a, amax), ("jerk", traj.j, jmax)):
        ratio = np.abs(arr) / bound
        k = int(np.argmax(ratio.max(axis=1)))
        assert ratio.max() <= 1 + RTOL, f"{name} limit exceeded on row {k} (t = {t[k]:.6f} s): {ratio.max():.12f}"
    rho_lo, rho_hi = traj.rho.min(axis=0), traj.rho.max(axis=0)
    if n > 1:
        h = np.diff(t)[:, None]
        v, a, j = traj.v[:-1], traj.a[:-1], traj.j[:-1]
        with np.errstate(divide="ignore", invalid="ignore"):
            tau = np.where(j != 0, -a / j, np.nan)  # a = 0 inside the interval: |v| peaks
        inside = np.isfinite(tau) & (tau > 0) & (tau < h)
        tau = np.where(inside, tau, 0.0)
        peak = np.where(inside, np.abs(v + a * tau + j * tau**2 / 2), 0.0) / vmax
        k = int(np.argmax(peak.max(axis=1)))
        assert peak.max() <= 1 + RTOL, (f"velocity limit exceeded between rows {k} and {k + 1} "
                                        f"(t = {t[k]:.6f} s): {peak.max():.12f}")
        # rho's extrema inside an interval: the roots of v + a tau + j tau^2 / 2
        with np.errstate(divide="ignore", invalid="ignore"):
            disc = a * a - 2 * j * v
            sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
            roots = (np.where(j != 0, (-a + sq) / j, np.where(a != 0, -v / a, np.nan)),
                     np.where(j != 0, (-a - sq) / j, np.nan))
        for root in roots:
            ok = np.isfinite(root) & (root > 0) & (root < h)
            root = np.where(ok, root, 0.0)
            p = traj.rho[:-1] + root * (v + root * (a / 2 + root * j / 6))
            rho_lo = np.minimum(rho_lo, np.where(ok, p, np.inf).min(axis=0))
            rho_hi = np.maximum(rho_hi, np.where(ok, p, -np.inf).max(axis=0))
    if lim.stroke is not None:
        lo, hi = lim.stroke_bounds()  # (3,) each
        assert np.all(rho_lo >= lo - RTOL) and np.all(rho_hi <= hi + RTOL), \
            f"stroke exceeded: rho in {rho_lo} .. {rho_hi}, stroke {lo} .. {hi}"

    # -- mode changes: only on the first row of a lock_change run (a run of lock_change rows in
    # one mode: two switches in a row meet without a row between), at rest on the manifold
    new_run = (lock == 1) & np.concatenate([[True], (lock[:-1] == 0) | (np.diff(mode) != 0)])
    last = (lock == 1) & np.concatenate([(lock[1:] == 0) | (np.diff(mode) != 0), [True]])
    starts = np.flatnonzero(new_run)  # first row of each run
    ends = np.flatnonzero(last)       # last row of each run
    change = np.flatnonzero(np.diff(mode) != 0) + 1
    assert lock[0] == 0, "the first row cannot be a lock change"
    assert set(change.tolist()) == set(starts.tolist()), (
        f"mode changes on rows {change.tolist()}, lock_change runs start on rows {starts.tolist()}: a mode "
        "changes exactly on the first row of a lock_change run")
    for r0, r1 in zip(starts, ends):
        a_mode, b_mode = int(mode[r0 - 1]), int(mode[r0])
        what = f"switch {a_mode} -> {b_mode} at t = {t[r0]:.6f} s (rows {r0}..{r1})"
        assert rest[r0:r1 + 1].all(), f"{what}: not at rest on the lock_change rows"
        assert np.abs(traj.rho[r0:r1 + 1] - traj.rho[r0]).max() <= 1e-12 * l, f"{what}: rho moves during the dwell"
        assert np.abs(traj.pose[r0:r1 + 1] - traj.pose[r0]).max() <= 1e-12 * l, f"{what}: the pose moves"
        assert np.all(traj.j[r0:r1] == 0.0), f"{what}: j != 0 on a lock_change row before the last"
        # the switch pose is the optimiser's, on its manifold to the verifier's position tolerance
        assert manifold(a_mode, b_mode).contains(traj.pose[r0], 1e-7 * l), \
            f"{what}: off the transition manifold at {traj.pose[r0]}"
        dwell = float(request.transitions.dwell)
        assert t[r1] - t[r0] >= dwell * (1 - RTOL) - 1e-12, \
            f"{what}: the dwell lasts {t[r1] - t[r0]:.6f} s < transitions.dwell {dwell} s"
        assert seg[r0] == seg[r0 - 1] + 1, f"{what}: segment does not step on the first lock_change row"
    # segment steps: on the first row of a switch, or on a row at rest in the same mode (a stop)
    for k in np.flatnonzero(steps) + 1:
        assert rest[k], f"segment {seg[k]} begins at t = {t[k]:.6f} s while moving"
        assert lock[k] == int(mode[k] != mode[k - 1]), f"row {k}: segment step without its lock_change"
    assert rest[-1] and np.all(traj.j[-1] == 0.0), \
        f"the last row is not at rest with j = 0: v {traj.v[-1]}, a {traj.a[-1]}, j {traj.j[-1]}"

    # -- the pose and the kinematics, per mode
    sigma = np.asarray(request.working_mode)
    margins = request.margins.resolve(robot)
    for m in np.unique(mode):
        sel = mode == m
        locked = [q for q, c in enumerate(FULL_COORDS) if c not in spec(int(m)).coords]
        assert np.all(traj.pose[np.ix_(sel, locked)] == 0.0), \
            f"mode {m}: a locked coordinate ({[FULL_COORDS[q] for q in locked]}) is not exactly 0"
        pose = robot.from_full(int(m), traj.pose[sel], tol=0.0)
        rho = traj.rho[sel]
        F = robot.constraints(int(m), pose, rho)
        assert np.abs(F).max() <= 1e-9 * l * l, f"mode {m}: |F| = {np.abs(F).max():.3g}"
        det_a = robot.det_a(int(m), pose, rho)
        det_b = robot.det_b(int(m), pose, rho)
        assert np.allclose(traj.det_a[sel], det_a, rtol=1e-12, atol=1e-12), f"mode {m}: det_a is not the robot's"
        assert np.allclose(traj.det_b[sel], det_b, rtol=1e-12, atol=1e-12), f"mode {m}: det_b is not the robot's"
        ea, eb = margins.det_a[int(m)], margins.det_b[int(m)]
        assert np.abs(det_a).min() >= ea * (1 - RTOL), f"mode {m}: |det A| {np.abs(det_a).min():.6g} < margin {ea}"
        assert np.abs(det_b).min() >= eb * (1 - RTOL), f"mode {m}: |det B| {np.abs(det_b).min():.6g} < margin {eb}"
        assert np.all(robot.working_mode(int(m), pose, rho) == sigma), f"mode {m}: the working mode changes"
    for s in np.unique(seg):
        rows = np.flatnonzero(seg == s)
        m = int(mode[rows[0]])
        pose = robot.from_full(m, traj.pose[rows])
        signs = robot.aspect_signs(m, pose, traj.rho[rows])
        assert np.all(signs == signs[0]), f"segment {s} leaves its aspect"
        if len(rows) > 1:  # the DK branch, followed from each row to the next along its cubic
            r0, v0, a0, j0 = (x[rows[:-1]] for x in (traj.rho, traj.v, traj.a, traj.j))
            h = np.diff(t[rows])[:, None]
            follow = pose[:-1]
            for q in range(1, BRANCH_STEPS + 1):  # small steps: two branches near a fold stay apart
                tau = h * q / BRANCH_STEPS
                follow = robot.dk_nearest(m, r0 + v0 * tau + a0 * tau**2 / 2 + j0 * tau**3 / 6, sigma, follow)
            err = np.abs(follow - pose[1:]).max(axis=1)
            k = int(np.argmax(np.nan_to_num(err, nan=np.inf)))
            assert np.nan_to_num(err, nan=np.inf).max() <= 1e-8 * l, \
                f"segment {s}: the pose at t = {t[rows[k + 1]]:.6f} s is not the DK branch followed from the row before"
    for c, (lo, hi) in (request.pose_bounds or {}).items():
        col = traj.pose[:, FULL_COORDS.index(c)]
        if c == "alpha" and hi - lo < 2 * np.pi:
            rel = (col - lo) % (2 * np.pi)
            out = np.minimum(rel - (hi - lo), 2 * np.pi - rel)
        else:
            out = np.maximum(lo - col, col - hi)
        assert out.max() <= 1e-9 * (1.0 if c == "alpha" else l), \
            f"{c} leaves its bounds [{lo}, {hi}] by {out.max():.3g}"

    # -- start, waypoints, goal
    start = request.start
    assert mode[0] == int(start.mode) and mode[-1] == int(request.goal.mode), \
        f"modes {mode[0]} .. {mode[-1]}, the request's {int(start.mode)} .. {int(request.goal.mode)}"
    _assert_at(robot, start, traj.pose[0], goal_tol, "start")
    if getattr(start, "moving", False):
        for name, got, want in zip(("rho", "v", "a"), (traj.rho[0], traj.v[0], traj.a[0]), start.state):
            assert np.abs(got - want).max() <= 1e-9 * max(l, float(np.abs(want).max())), \
                f"the first row is not in the start's state: {name} {got} != {want}"
    else:
        assert rest[0], f"not at rest at the start: v {traj.v[0]}, a {traj.a[0]}"
    stops = [int(k) for k in np.flatnonzero(steps) + 1 if mode[k] == mode[k - 1]]
    waypoints = [w for w in request.waypoints if w is not None]
    at_rest = [w for w in waypoints if getattr(w, "stop", True)]
    assert len(stops) == len(at_rest), \
        f"{len(stops)} stops at t = {[round(float(t[k]), 6) for k in stops]} s for {len(at_rest)} waypoints at rest"
    # every waypoint in order: one at rest at its stop's row, one passed at speed at a row after
    # the waypoint before and before the next stop (a pass is a row: planner.profile.grid)
    after, stop_rows = 0, iter(stops)
    for i, wp in enumerate(waypoints):
        if getattr(wp, "stop", True):
            k = next(stop_rows)
            _assert_at(robot, wp, traj.pose[k], goal_tol, f"waypoint {i}")
        else:
            upto = next((s_ for s_ in stops if s_ > after), len(t) - 1)
            near = [k for k in range(after, upto + 1) if mode[k] == int(wp.mode)
                    and _distance(robot, wp, traj.pose[k], goal_tol) <= goal_tol]
            assert near, f"waypoint {i} (stop: false) is not passed between t = {t[after]:.6f} and {t[upto]:.6f} s"
            k = near[0]
        after = k
    _assert_at(robot, request.goal, traj.pose[-1], goal_tol, "goal")


def _distance(robot: Robot, wp, full_pose, tol) -> float:
    """The largest coordinate difference between the waypoint and a full pose (angles wrapped);
    inf where the pose is not one of the waypoint's mode."""
    try:
        return _error(robot, wp, full_pose, tol)
    except ValueError:
        return np.inf


def _error(robot: Robot, wp, full_pose, tol) -> float:
    """The largest coordinate difference between the waypoint and a full pose of its mode
    (angles wrapped); raises if a coordinate the mode locks is not 0."""
    d = robot.from_full(wp.mode, full_pose, tol=tol) - wp.pose
    ai = robot.model(wp.mode).spec.angle_index
    if ai is not None:
        d[ai] = wrap(d[ai])
    return float(np.abs(d).max())


def _assert_at(robot: Robot, wp, full_pose, tol, name) -> None:
    err = _error(robot, wp, full_pose, tol)
    assert err <= tol, f"{name} missed by {err:.3g}"
