"""What every motion from a moving state must reach, and an interval proof that no pose there
keeps the margins: the fast verdict "this state cannot be stopped" (before any NLP).

**The reach box.** Take actuator i in the state (rho0, v0, a0) with limits |v| <= V, |a| <= A,
|j| <= J. For every motion within them (and a motion that has ended, extended at rest, is one)
a(s) >= a_lo(s) = max(a0 - J s, -A) and v(s) >= v_lo(s) = max(v0 + int_0^s a_lo, -V), pointwise,
so rho(t) >= L(t) = rho0 + int_0^t v_lo; likewise rho(t) <= U(t) with the signs flipped. The
actuators are independent, so at every time t the motion's rho(t) lies in the box
B(t) = prod_i [L_i(t), U_i(t)] (`reach_box`). And since rho_i(t) >= L_i(t) for all t, the
motion's largest rho_i is at least max_t L_i(t), reached where v_lo first falls to 0 going
down (`least_excursion`); that is the "shortest stop" of actuator i. Ruckig's brake is not it:
braking to v = a = 0 goes further than decelerating as hard as possible through v = 0 and
turning back (for v0 = 0.9, A = 5, J = 50: 0.126 against 0.124).

**The proof.** If at some t no pose x has F(x, rho) = 0 for a rho in B(t) with the working mode
(sigma_i B_ii > 0), |det B| >= eps_b, the start's aspect (sign_f * f > 0 for each det A factor:
a continuous motion with |det A| >= eps_a > 0 cannot change a factor's sign) and
|det A| >= eps_a, then no motion from the state keeps the margins at t: the state cannot be
stopped (nor moved anywhere). `exclude` proves that by branch and bound over (pose, rho) boxes
in interval arithmetic (kinematics.interval, outward rounded): every box is dropped because one
of those conditions fails over the whole box. The pose starts from a box every pose lies in
(each leg has length l) and alpha from [-pi, pi] (every quantity is 2 pi periodic in alpha).
When the boxes run out of budget the proof fails (nothing is claimed).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics import Mode, Robot, spec

from planner.model.problem import Limits

LIMIT_SLACK = 1e-6
"""Relative widening of the limits for the reach box (the verifier passes a motion up to
1e-9 past its limits; wider limits give a larger box and a shorter excursion: still sound)."""
BOX_SLACK = 1e-9
"""Widening of the reach box and of the excursion, x l (the rounding of the closed form)."""
MARGIN_SLACK = 1e-6
"""A box is dropped for a margin only when its bound is below margin x (1 - MARGIN_SLACK) (the
verifier passes values down to margin x (1 - 1e-9))."""
MAX_BOXES = 40_000
"""Boxes evaluated in all by one `exclude` before it gives up (its cost: about 10 us a box)."""
GRID = 1.0
"""Width (x l; rad) of the first pose boxes of `exclude`."""
MAX_ROUNDS = 80
"""Bisection rounds of one `exclude` before it gives up."""
REASONS = ("no closure (F = 0) in the box", "working mode", "det B margin", "aspect (det A factor sign)",
           "det A margin", "stroke")
"""Why boxes were dropped, in the order `exclude` tests them (its `dropped` counts)."""


# -- the reach box -------------------------------------------------------------------------------
def _lower(rho0: float, v0: float, a0: float, V: float, A: float, J: float, t: float) -> float:
    """L(t) = rho0 + int_0^t v_lo (module doc) for one actuator, t >= 0 (s)."""
    s1 = max((a0 + A) / J, 0.0)  # a_lo reaches -A
    # v_lo without the velocity clip: v0 + a0 s - J s^2 / 2 up to s1, then slope -A
    v1 = v0 + a0 * s1 - 0.5 * J * s1 * s1

    def pos(s: float) -> float:  # int_0^s of the unclipped v_lo
        if s <= s1:
            return v0 * s + 0.5 * a0 * s * s - J * s**3 / 6.0
        u = s - s1
        return v0 * s1 + 0.5 * a0 * s1 * s1 - J * s1**3 / 6.0 + v1 * u - 0.5 * A * u * u

    # the unclipped v_lo is concave: it falls to -V once, at s_c, and stays at -V after
    if v1 >= -V:
        s_c = s1 + (v1 + V) / A
    else:  # within the first phase: v0 + a0 s - J s^2 / 2 = -V
        s_c = (a0 + np.sqrt(a0 * a0 + 2.0 * J * (v0 + V))) / J
    if t <= s_c:
        return rho0 + pos(t)
    return rho0 + pos(s_c) - V * (t - s_c)


def _falls_to_zero(v0: float, a0: float, A: float, J: float) -> float | None:
    """The time (s) at which the unclipped v_lo (concave) falls through 0 going down, or None
    when it is <= 0 from the start on and never rises (then the excursion is 0)."""
    s1 = max((a0 + A) / J, 0.0)
    disc = a0 * a0 + 2.0 * J * v0
    if disc >= 0.0:
        s = (a0 + np.sqrt(disc)) / J  # the larger root of v0 + a0 s - J s^2 / 2
        if 0.0 <= s <= s1:
            return s
    v1 = v0 + a0 * s1 - 0.5 * J * s1 * s1
    if v1 > 0.0:
        return s1 + v1 / A
    return None


def _scaled(limits: Limits) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    k = 1.0 + LIMIT_SLACK
    return limits.max_velocity * k, limits.max_acceleration * k, limits.max_jerk * k


def reach_box(state: tuple[np.ndarray, np.ndarray, np.ndarray], limits: Limits, t: float,
              scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """(lo (3,), hi (3,)): the box B(t) holding rho(t) of every motion within `limits` from
    `state` = (rho, v, a) (3,) each, at time t >= 0 (s) (module doc); `scale`: the robot's
    length l (for the rounding slack)."""
    rho, v, a = (np.asarray(x, float) for x in state)
    V, A, J = _scaled(limits)
    lo = np.array([_lower(rho[i], v[i], a[i], V[i], A[i], J[i], t) for i in range(3)])
    hi = -np.array([_lower(-rho[i], -v[i], -a[i], V[i], A[i], J[i], t) for i in range(3)])
    pad = BOX_SLACK * scale + 4 * np.finfo(float).eps * np.abs(rho)
    return lo - pad, hi + pad


def least_excursion(state: tuple[np.ndarray, np.ndarray, np.ndarray],
                    limits: Limits) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(up (3,), t_up (3,), down (3,), t_down (3,)): every motion from `state` within `limits`
    reaches rho_i >= up_i (at t_up_i s, at the latest) and rho_i <= down_i (module doc); up_i is
    rho_i itself when nothing forces actuator i up (t 0), likewise down_i."""
    rho, v, a = (np.asarray(x, float) for x in state)
    V, A, J = _scaled(limits)
    out = []
    for sign in (1.0, -1.0):
        ext, when = rho.copy(), np.zeros(3)
        for i in range(3):
            s = _falls_to_zero(sign * v[i], sign * a[i], A[i], J[i])
            if s is not None:
                e = sign * _lower(sign * rho[i], sign * v[i], sign * a[i], V[i], A[i], J[i], s)
                if sign * (e - rho[i]) > 0:
                    ext[i], when[i] = e, s
        out += [ext, when]
    return out[0], out[1], out[2], out[3]


# -- the exclusion proof ---------------------------------------------------------------------------
@dataclass(frozen=True)
class Exclusion:
    """What `exclude` found: `proved` (no pose keeps the conditions for any rho of the box),
    the boxes evaluated, and per reason in REASONS how many boxes it dropped."""

    proved: bool
    boxes: int
    dropped: tuple[int, ...]

    def reasons(self) -> str:
        """The reasons that dropped boxes, most boxes first."""
        order = sorted(range(len(REASONS)), key=lambda k: -self.dropped[k])
        return ", ".join(f"{REASONS[k]} ({self.dropped[k]} boxes)" for k in order if self.dropped[k])


def pose_box(robot: Robot, mode: Mode, rho_lo: np.ndarray, rho_hi: np.ndarray,
             pose_bounds: dict[int, tuple[float, float]] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """A box (lo (3,), hi (3,)) holding every pose of `mode` with a DK solution for a rho in
    [rho_lo, rho_hi]: the platform's points are within a leg's length l of their guides, so
    its translation is within R = l + d1 + d2 + d3 + d4 of (0, rho, 0); alpha in [-pi, pi].
    `pose_bounds` (by coordinate index; alpha's ignored: it is periodic) narrow it."""
    g = robot.geometry
    R = g.l + g.d1 + g.d2 + g.d3 + g.d4
    lo, hi = np.empty(3), np.empty(3)
    for k, c in enumerate(spec(mode).coords):
        if c == "alpha":
            lo[k], hi[k] = -np.pi, np.pi
            continue
        lo[k], hi[k] = (float(rho_lo.min()) - R, float(rho_hi.max()) + R) if c == "y" else (-R, R)
        if pose_bounds and k in pose_bounds:
            lo[k], hi[k] = max(lo[k], pose_bounds[k][0]), min(hi[k], pose_bounds[k][1])
    return lo, hi


def witness(robot: Robot, mode: Mode, sigma: np.ndarray, sign_f: np.ndarray, eps_a: float, eps_b: float,
            rho_lo: np.ndarray, rho_hi: np.ndarray, *, stroke: tuple[np.ndarray, np.ndarray] | None = None,
            pose_bounds: dict[int, tuple[float, float]] | None = None) -> np.ndarray | None:
    """A rho (3,) of the box [rho_lo, rho_hi] (its corners and centre) with a DK solution that
    keeps every condition of `exclude`, or None: with one, `exclude` cannot succeed on the box,
    so the proof need not try (a cheap early answer: 9 DK solves)."""
    corners = np.array([[(rho_hi if (k >> i) & 1 else rho_lo)[i] for i in range(3)] for k in range(8)])
    rho = np.vstack([0.5 * (rho_lo + rho_hi), corners])
    if stroke is not None:
        rho = rho[np.all((rho >= stroke[0]) & (rho <= stroke[1]), axis=1)]
    if not len(rho):
        return None
    sols = robot.dk(mode, rho)  # (m, K, 3)
    m, K = sols.shape[:2]
    X = sols.reshape(-1, 3)
    R = np.repeat(rho, K, axis=0)
    ok = np.isfinite(X).all(axis=1)
    X, R, idx = X[ok], R[ok], np.repeat(np.arange(m), K)[ok]
    if not len(X):
        return None
    fb = robot.det_b_factors(mode, X, R) * np.asarray(sigma, float)
    fa = robot.det_a_factors(mode, X, R)
    good = np.all(fb > 0, axis=1) & (np.abs(np.prod(fb, axis=1)) >= eps_b) & (np.abs(np.prod(fa, axis=1)) >= eps_a)
    if eps_a > 0 and np.all(np.asarray(sign_f) != 0):
        good &= np.all(fa * np.asarray(sign_f, float) > 0, axis=1)
    for k, (lo, hi) in (pose_bounds or {}).items():
        if spec(mode).coords[k] != "alpha":
            good &= (X[:, k] >= lo) & (X[:, k] <= hi)
    return rho[idx[np.argmax(good)]] if good.any() else None


def exclude(robot: Robot, mode: Mode, sigma: np.ndarray, sign_f: np.ndarray, eps_a: float, eps_b: float,
            rho_lo: np.ndarray, rho_hi: np.ndarray, *, stroke: tuple[np.ndarray, np.ndarray] | None = None,
            pose_bounds: dict[int, tuple[float, float]] | None = None,
            max_boxes: int = MAX_BOXES) -> Exclusion:
    """Prove that for no rho in [rho_lo, rho_hi] (3,) a pose of `mode` has F = 0 in working mode
    `sigma` (3,), |det B| >= eps_b, the det A factor signs `sign_f` (k,) (only when eps_a > 0:
    module doc) and |det A| >= eps_a, inside `stroke` (lo, hi) and `pose_bounds` (by pose
    index): branch and bound, every box dropped by one failing condition (module doc)."""
    sigma = np.asarray(sigma, float)
    sign_f = np.asarray(sign_f, float)
    l2 = robot.geometry.l ** 2
    closure_tol = 1e-9 * l2  # the verifier's |F| tolerance: a pose within it would pass
    dropped = [0] * len(REASONS)
    if stroke is not None:
        if np.any(rho_hi < stroke[0]) or np.any(rho_lo > stroke[1]):
            dropped[5] = 1
            return Exclusion(True, 1, tuple(dropped))
        rho_lo, rho_hi = np.maximum(rho_lo, stroke[0]), np.minimum(rho_hi, stroke[1])  # rho stays inside
    x_lo, x_hi = pose_box(robot, mode, rho_lo, rho_hi, pose_bounds)
    if np.any(x_lo > x_hi):
        return Exclusion(True, 1, tuple(dropped))
    # bisection scale per dimension: lengths in l, the angle in rad
    g = robot.geometry
    scale = np.array([1.0 if c == "alpha" else g.l for c in spec(mode).coords] + [g.l] * 3)
    # start from a grid of pose boxes about 1 (scaled) wide: the large first box would take
    # a dozen rounds of bisection, each costing the interval calls' fixed overhead
    cells = [np.linspace(x_lo[k], x_hi[k], max(1, int(np.ceil((x_hi[k] - x_lo[k]) / (GRID * scale[k])))) + 1)
             for k in range(3)]
    corners = np.stack(np.meshgrid(*[c[:-1] for c in cells], indexing="ij"), -1).reshape(-1, 3)
    ends = np.stack(np.meshgrid(*[c[1:] for c in cells], indexing="ij"), -1).reshape(-1, 3)
    lo = np.concatenate([corners, np.broadcast_to(rho_lo, corners.shape)], axis=1)
    hi = np.concatenate([ends, np.broadcast_to(rho_hi, ends.shape)], axis=1)
    F_iv, fa_iv, fb_iv = (robot.interval(mode, n) for n in ("F", "det_a_factors", "det_b_factors"))
    use_aspect = eps_a > 0 and bool(np.all(sign_f != 0))
    boxes = 0
    for _ in range(MAX_ROUNDS):
        if not len(lo):
            return Exclusion(True, boxes, tuple(dropped))
        boxes += len(lo)
        if boxes > max_boxes:
            break
        Xl, Xh, Rl, Rh = lo[:, :3], hi[:, :3], lo[:, 3:], hi[:, 3:]
        Fl, Fh = F_iv(Xl, Xh, Rl, Rh)[0]
        keep = ~np.any((Fl > closure_tol) | (Fh < -closure_tol), axis=1)
        dropped[0] += int((~keep).sum())
        Xl, Xh, Rl, Rh, lo, hi = Xl[keep], Xh[keep], Rl[keep], Rh[keep], lo[keep], hi[keep]
        # the B_ii times sigma_i > 0 (working mode), their product >= eps_b (det B margin)
        bl, bh = fb_iv(Xl, Xh, Rl, Rh)[0]
        bl, bh = np.where(sigma > 0, bl, -bh), np.where(sigma > 0, bh, -bl)
        wm = np.any(bh <= 0, axis=1)
        dropped[1] += int(wm.sum())
        # upper bound of the product of |B_ii| (each B_ii sigma_i in [bl, bh], clipped at 0)
        db_hi = np.prod(np.maximum(np.abs(bl), np.abs(bh)), axis=1)
        db = ~wm & (db_hi < eps_b * (1 - MARGIN_SLACK))
        dropped[2] += int(db.sum())
        gone = wm | db
        if eps_a > 0:
            fl, fh = fa_iv(Xl, Xh, Rl, Rh)[0]
            if use_aspect:
                fl, fh = np.where(sign_f > 0, fl, -fh), np.where(sign_f > 0, fh, -fl)
                asp = ~gone & np.any(fh <= 0, axis=1)
                dropped[3] += int(asp.sum())
                gone |= asp
            da_hi = np.prod(np.maximum(np.abs(fl), np.abs(fh)), axis=1)
            da = ~gone & (da_hi < eps_a * (1 - MARGIN_SLACK))
            dropped[4] += int(da.sum())
            gone |= da
        lo, hi = lo[~gone], hi[~gone]
        if not len(lo):
            return Exclusion(True, boxes, tuple(dropped))
        # bisect every survivor along its widest (scaled) dimension
        w = (hi - lo) / scale
        k = np.argmax(w, axis=1)
        if not np.all(np.isfinite(w)) or w.max() < 1e-12:
            break
        mid = 0.5 * (lo[np.arange(len(lo)), k] + hi[np.arange(len(lo)), k])
        lo2, hi2 = lo.copy(), hi.copy()
        hi[np.arange(len(lo)), k] = mid
        lo2[np.arange(len(lo)), k] = mid
        lo, hi = np.concatenate([lo, lo2]), np.concatenate([hi, hi2])
    return Exclusion(False, boxes, tuple(dropped))
