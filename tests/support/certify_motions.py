"""Motions with known defects for the certificate's tests (tests/planner/checks/test_certify.py).

Each is an exact piecewise-cubic actuator motion (a C2 cubic spline through the IK of a pose
path, so each piece has a constant jerk) plus the poses at its knots. The defect is measured
on the motion itself, densely, with the pose followed by Newton's method from the path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from kinematics import Robot
from kinematics.krawczyk import newton

# lines along which a det A factor changes sign once (found by a scan), with a working mode
SINGULAR_LINES = {
    1: ((1, 1, -1), [-0.127, 0.292, 0.167], [0.253, -0.209, 0.889]),
    2: ((1, 1, 1), [-0.307, -0.085, -0.147], [0.005, 0.243, 1.145]),
    3: ((1, 1, 1), [-0.091, 0.27, -0.611], [-0.344, -0.26, 0.985]),
    4: ((1, -1, 1), [-0.076, -0.145, 0.665], [-0.096, 0.751, -0.755]),
}
INNER_POSES = {1: [0.1, 0.05, 0.3], 2: [0.1, 0.05, 0.2], 3: [0.1, 0.05, 0.2], 4: [0.05, 0.3, 0.2]}


@dataclass
class Motion:
    """Knot times t (M+1,), states rho, v, a (M+1, 3), jerk j (M, 3), knot poses X (M+1, 3)."""

    mode: int
    sigma: np.ndarray
    t: np.ndarray
    rho: np.ndarray
    v: np.ndarray
    a: np.ndarray
    j: np.ndarray
    X: np.ndarray
    spline: CubicSpline

    def sign_f(self, robot: Robot) -> np.ndarray:
        return np.sign(robot.det_a_factors(self.mode, self.X[0], self.rho[0]))

    def dense(self, robot: Robot, n: int = 4001) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(t, rho, pose) on n samples: the pose followed continuously from X[0]."""
        tt = np.linspace(self.t[0], self.t[-1], n)
        rr = self.spline(tt)
        guess = np.stack([np.interp(tt, self.t, self.X[:, k]) for k in range(3)], axis=1)
        x = newton(robot, self.mode, guess, rr, 12)
        assert np.abs(robot.constraints(self.mode, x, rr)).max() < 1e-10
        assert np.abs(x - guess).max() < 0.05  # the branch of the knot poses
        assert np.abs(np.diff(x, axis=0)).max() < 0.01  # one continuous branch
        return tt, rr, x


def spline_motion(robot: Robot, mode: int, sigma, path, t: np.ndarray) -> Motion:
    """The C2 cubic spline through rho = IK(path(t)) at the knots t (natural ends)."""
    X = path(t)
    rho = robot.ik(mode, X, sigma)
    assert np.isfinite(rho).all(), "a knot pose is out of reach"
    S = CubicSpline(t, rho, axis=0, bc_type="natural")
    return Motion(mode, np.asarray(sigma, float), t, S(t), S(t, 1), S(t, 2), S(t[:-1], 3), X, S)


def singular_pose(robot: Robot, mode: int) -> tuple[tuple[int, int, int], np.ndarray]:
    """A pose on det A = 0 (a factor's root on SINGULAR_LINES[mode]) and its working mode."""
    sigma, p0, p1 = SINGULAR_LINES[mode]
    p0, p1 = np.asarray(p0), np.asarray(p1)

    def g(s):
        p = p0 + s * (p1 - p0)
        return robot.det_a(mode, p, robot.ik(mode, p, sigma))

    a, b = 0.0, 1.0
    assert g(a) * g(b) < 0
    for _ in range(60):
        c = 0.5 * (a + b)
        a, b = (c, b) if g(a) * g(c) > 0 else (a, c)
    return sigma, p0 + a * (p1 - p0)


def crossing(robot: Robot, mode: int) -> Motion:
    """A straight pose line through a parallel singularity at t = 0.5 s, knots 0.1 s apart and
    none within 0.05 s of the crossing."""
    sigma, xs = singular_pose(robot, mode)
    p0 = np.asarray(SINGULAR_LINES[mode][1])
    t = np.array([0.0, 0.1, 0.2, 0.3, 0.45, 0.55, 0.65, 0.8])
    return spline_motion(robot, mode, sigma, lambda tt: p0 + (tt[:, None] / 0.5) * (xs - p0), t)


def dip(robot: Robot, mode: int, depth: float = 2e-3, samples: int = 21, duration: float = 1.05,
        refine: int = 10) -> Motion:
    """A pose curve that approaches det A = 0 and turns away: sign_a det A has its minimum
    (about `depth`) at t = duration / 2, midway between two of `samples` equal intervals, and
    is about 2.5 x larger at the samples on either side. The spline's knots are `refine`
    times finer (a coarse spline would cut through the fold of the DK near the minimum):
    motion.X[::refine] etc. are the samples."""
    pieces = samples
    sigma, xs = singular_pose(robot, mode)
    rho = robot.ik(mode, xs, sigma)
    e = 1e-6
    grad = np.array([(robot.det_a(mode, xs + e * d, robot.ik(mode, xs + e * d, sigma))
                      - robot.det_a(mode, xs - e * d, robot.ik(mode, xs - e * d, sigma))) / (2 * e)
                     for d in np.eye(3)])
    side = np.sign(robot.det_a(mode, np.asarray(SINGULAR_LINES[mode][1]),
                               robot.ik(mode, np.asarray(SINGULAR_LINES[mode][1]), sigma)))
    n = side * grad / np.linalg.norm(grad)
    u = np.eye(3)[int(np.argmin(np.abs(n)))]
    u = u - (u @ n) * n
    u /= np.linalg.norm(u)
    delta = depth / np.linalg.norm(grad)
    span = 0.15
    half = 0.5 * span / pieces  # the knots nearest to the minimum are at s = +-half
    assert np.isfinite(rho).all()

    def path(tt):
        s = span * (tt / duration - 0.5)
        q = (s / half) ** 2
        offset = delta * (1.0 + 1.5 * q / (1.0 + q / 9.0))  # quadratic near 0, then levels off
        return xs + n * offset[:, None] + u * s[:, None]

    return spline_motion(robot, mode, sigma, path, np.linspace(0.0, duration, refine * pieces + 1))


def working_mode_flip(robot: Robot, mode: int, leg: int = 2, duration: float = 1.0,
                      pieces: int = 11, speed: float = 0.2) -> Motion:
    """A pose path that touches the serial singularity of leg `leg` (its IK discriminant has a
    double root at t = duration / 2, midway between two knots) while rho_leg goes on through
    it, onto the other IK root: B_ii changes sign, the motion is smooth."""
    model = robot.model(mode)
    disc = lambda X: model.numpy["ik_discriminant"](X)[0][..., leg]  # noqa: E731
    x0 = np.asarray(INNER_POSES[mode], float)
    e = 1e-6

    def grad(X):
        return np.array([(disc(X + e * d) - disc(X - e * d)) / (2 * e) for d in np.eye(3)])

    d = -grad(x0) / np.linalg.norm(grad(x0))
    lo, hi = 0.0, 0.05
    while disc(x0 + hi * d) > 0:
        hi *= 2.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if disc(x0 + mid * d) > 0 else (lo, mid)
    xb = x0 + lo * d  # on the boundary of leg `leg`'s reach
    n = grad(xb) / np.linalg.norm(grad(xb))  # inwards
    u = np.eye(3)[int(np.argmin(np.abs(n)))]
    u = u - (u @ n) * n
    u /= np.linalg.norm(u)
    tc = 0.5 * duration
    kappa = 1.0
    s_probe = np.linspace(-0.5, 0.5, 201) * duration * speed
    while np.any(disc(xb + np.outer(s_probe, u) + np.outer(kappa * s_probe**2, n))[s_probe != 0] <= 0):
        kappa *= 2.0  # bend inwards until the path leaves the boundary on both sides

    def path(tt):
        s = (np.asarray(tt) - tc) * speed
        return xb + np.outer(s, u) + np.outer(kappa * s**2, n)

    t = np.linspace(0.0, duration, pieces + 1)
    fine = np.linspace(0.0, duration, 40 * pieces + 1)
    sigma = np.ones(3)
    before = robot.ik(mode, path(fine), sigma)
    flipped = sigma.copy()
    flipped[leg] = -1.0
    after = robot.ik(mode, path(fine), flipped)
    rho = np.where((fine < tc)[:, None], before, after)
    assert np.isfinite(rho).all(), "the path leaves the workspace"
    S = CubicSpline(fine, rho, axis=0, bc_type="natural")
    X = path(t)
    return Motion(mode, sigma, t, S(t), S(t, 1), S(t, 2), S(t[:-1], 3), X, S)
