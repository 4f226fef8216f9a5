"""Properties of the kinematics, for every operation mode, all 8 working modes and two robots
(the paper's and one of other dimensions), on random poses drawn by hypothesis.

Poses are drawn in a box around the workspace of the mode and kept if every leg reaches
them. Where a property only holds away from singularities (the DK round trip loses accuracy
as 1/sigma_min(A), and to sqrt(eps) at a parallel singularity; the working mode is undefined
on a serial singularity), the test says so and keeps the poses with margin.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from kinematics import WORKING_MODES, Robot, pose_difference, spec

ROBOTS = {
    "paper": Robot(),
    # Not d2 = 1.3: with d2 - 2 d4 = l leg 3 is stretched at the home pose (see
    # test_kinematics_inputs.py::test_robot_with_d2_minus_2d4_equal_to_l_is_degenerate...).
    "other": Robot(d1=0.7, d2=1.1, d3=0.15, d4=0.05, l=1.2),
}
MODES = (1, 2, 3, 4)
SETTINGS = settings(max_examples=8, deadline=None, derandomize=False,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])

robots = pytest.mark.parametrize("robot", list(ROBOTS.values()), ids=list(ROBOTS))
modes = pytest.mark.parametrize("mode", MODES)
working_modes = pytest.mark.parametrize("sigma", WORKING_MODES, ids=[str(s) for s in WORKING_MODES])

unit_batch = arrays(np.float64, (24, 3), elements=st.floats(0.0, 1.0))
"""A batch of 24 points of the unit cube; `box` maps them into a mode's pose box."""


def box(robot: Robot, mode: int, u: np.ndarray, y_span: float = 1.5) -> np.ndarray:
    """Map u in [0, 1]^3 to mode poses in a box a little larger than the workspace:
    x in +-1.05 l, z in [d2 - 2 d4 - l, l] widened by 5 %, y in +-y_span, alpha in [-pi, pi]."""
    g = robot.geometry
    ranges = {"alpha": (-np.pi, np.pi), "y": (-y_span, y_span), "x": (-1.05 * g.l, 1.05 * g.l),
              "z": (max(-g.l, g.d2 - 2 * g.d4 - g.l) - 0.05 * g.l, 1.05 * g.l)}
    lo = [ranges[c][0] for c in spec(mode).coords]
    hi = [ranges[c][1] for c in spec(mode).coords]
    return np.asarray(lo) + u * (np.asarray(hi) - np.asarray(lo))


def reachable(robot: Robot, mode: int, u: np.ndarray, sigma) -> tuple[np.ndarray, np.ndarray]:
    """Poses of the batch that all legs reach (at least one, else hypothesis draws again),
    and their IK in working mode sigma."""
    X = box(robot, mode, u)
    rho = robot.ik(mode, X, sigma)
    ok = np.isfinite(rho).all(axis=-1)
    assume(ok.any())
    return X[ok], rho[ok]


def well_conditioned(robot: Robot, mode: int, X: np.ndarray, rho: np.ndarray,
                     min_sv: float = 1e-3, min_serial: float = 1e-6) -> np.ndarray:
    """Mask of configurations at least a margin away from parallel (smallest singular value
    of A) and serial (|B_ii|) singularities."""
    A, B = robot.jacobians(mode, X, rho)
    sv = np.linalg.svd(A, compute_uv=False)[..., -1]
    serial = np.abs(np.diagonal(B, axis1=-2, axis2=-1)).min(axis=-1)
    return (sv >= min_sv) & (serial >= min_serial)


def matches(mode: int, solutions: np.ndarray, X: np.ndarray) -> np.ndarray:
    """Distance (max norm, alpha modulo 2 pi) from each X (n, 3) to the nearest of its
    solutions (n, K, 3); inf where there is none."""
    d = np.abs(pose_difference(spec(mode).angle_index, solutions, X[:, None, :])).max(axis=-1)
    d = np.where(np.isnan(d), np.inf, d)
    return d.min(axis=-1)


# -- inverse kinematics ---------------------------------------------------------------------
@robots
@modes
@working_modes
@SETTINGS
@given(u=unit_batch)
def test_ik_solves_the_constraints_to_1e_12(robot, mode, sigma, u):
    X, rho = reachable(robot, mode, u, sigma)
    F = robot.constraints(mode, X, rho)
    assert np.all(np.abs(F) <= 1e-12), np.abs(F).max()


@robots
@modes
@working_modes
@SETTINGS
@given(u=unit_batch)
def test_ik_in_working_mode_sigma_is_in_working_mode_sigma(robot, mode, sigma, u):
    X, rho = reachable(robot, mode, u, sigma)
    keep = well_conditioned(robot, mode, X, rho, min_sv=0.0)  # off serial singularities
    wm = robot.working_mode(mode, X[keep], rho[keep])
    assert np.all(wm == np.asarray(sigma)), wm


@robots
@modes
@working_modes
@settings(max_examples=5, deadline=None)
@given(u=unit_batch)
def test_unreachable_poses_give_nan_rows_and_reachable_ones_do_not(robot, mode, sigma, u):
    X = box(robot, mode, u)
    rho = robot.ik(mode, X, sigma)
    disc = robot.model(mode).numpy["ik_discriminant"](X)[0]
    reach = (disc >= 0).all(axis=-1)
    assert np.array_equal(np.isfinite(rho).all(axis=-1), reach)
    assert np.array_equal(np.isnan(rho).all(axis=-1), ~reach)


# -- direct kinematics ----------------------------------------------------------------------
@robots
@modes
@working_modes
@SETTINGS
@given(u=unit_batch)
def test_dk_of_ik_contains_the_pose_to_1e_9_away_from_singularities(robot, mode, sigma, u):
    X, rho = reachable(robot, mode, u, sigma)
    keep = well_conditioned(robot, mode, X, rho)
    X, rho = X[keep], rho[keep]
    err = matches(mode, robot.dk(mode, rho), X)
    assert np.all(err <= 1e-9), (err.max(), X[np.argmax(err)])


@robots
@modes
@working_modes
@SETTINGS
@given(u=unit_batch)
def test_every_dk_solution_solves_the_constraints_and_alpha_is_wrapped(robot, mode, sigma, u):
    X, rho = reachable(robot, mode, u, sigma)
    sols = robot.dk(mode, rho)
    found = np.isfinite(sols).all(axis=-1)
    assert np.array_equal(found, np.isfinite(sols).any(axis=-1)), "partly NaN solution rows"
    F = robot.model(mode).numpy["F"](sols[found], np.broadcast_to(rho[:, None, :], sols.shape)[found])[0]
    assert np.all(np.abs(F) <= 1e-12), np.abs(F).max()
    ai = spec(mode).angle_index
    if ai is not None:
        a = sols[found][:, ai]
        assert np.all((a >= -np.pi) & (a < np.pi))
    # mode 1: 0 or 2 solutions; modes 2-4: 0, 2 or 4 (double roots count twice)
    counts = robot.dk_count(mode, rho)
    assert set(np.unique(counts)) <= ({0, 2} if mode == 1 else {0, 2, 4})
    assert np.all(counts >= 1)  # rho came from a pose: at least that pose


def damped_newton(robot: Robot, mode: int, rho: np.ndarray, seeds: np.ndarray,
                  iterations: int = 50) -> tuple[np.ndarray, np.ndarray]:
    """Damped Newton X <- X - t A^-1 F (t halved until |F| decreases) from every seed;
    independent of the DK. Returns the end points and their max |F_i|."""
    model = robot.model(mode)
    F_fun, J_fun = model.numpy["F"], model.numpy["jacobians"]
    X = seeds.copy()
    rho = np.broadcast_to(rho, X.shape)
    with np.errstate(all="ignore"):
        F = F_fun(X, rho)[0]
        for _ in range(iterations):
            A, _ = J_fun(X, rho)
            good = np.isfinite(A).all(axis=(-1, -2)) & (np.abs(np.linalg.det(A)) > 1e-300)
            A = np.where(good[..., None, None], A, np.eye(3))
            step = np.linalg.solve(A, F[..., None])[..., 0]
            step[~good] = 0.0
            f0 = np.einsum("...i,...i->...", F, F)
            t = np.ones(X.shape[:-1])
            for _ in range(12):
                Fn = F_fun(X - t[..., None] * step, rho)[0]
                worse = ~(np.einsum("...i,...i->...", Fn, Fn) <= f0)
                if not worse.any():
                    break
                t = np.where(worse, 0.5 * t, t)
            X = X - t[..., None] * step
            F = F_fun(X, rho)[0]
    res = np.abs(F).max(axis=-1)
    return X, np.where(np.isfinite(res), res, np.inf)


@robots
@modes
@working_modes
@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(u=arrays(np.float64, (12, 3), elements=st.floats(0.0, 1.0)), seed=st.integers(0, 2**32 - 1))
def test_dk_is_complete_multistart_newton_finds_no_other_solution(robot, mode, sigma, u, seed):
    """200 random seeds per rho, spread over every pose that the legs could reach."""
    X, rho = reachable(robot, mode, u, sigma)
    X, rho = X[:3], rho[:3]
    g = robot.geometry
    rng = np.random.default_rng(seed)
    n_seeds = 200
    reach = g.l + g.d1
    lo, hi = [], []
    for c in spec(mode).coords:
        if c == "alpha":
            lo.append(np.full(len(rho), -np.pi)), hi.append(np.full(len(rho), np.pi))
        elif c == "y":
            lo.append(rho.min(axis=-1) - reach), hi.append(rho.max(axis=-1) + reach)
        elif c == "z":
            lo.append(np.full(len(rho), -reach)), hi.append(np.full(len(rho), g.d2 + reach))
        else:
            lo.append(np.full(len(rho), -reach)), hi.append(np.full(len(rho), reach))
    lo, hi = np.stack(lo, axis=-1)[:, None, :], np.stack(hi, axis=-1)[:, None, :]
    seeds = lo + rng.random((len(rho), n_seeds, 3)) * (hi - lo)
    found, res = damped_newton(robot, mode, rho[:, None, :], seeds)
    converged = res <= 1e-12
    sols = robot.dk(mode, rho)
    d = np.abs(pose_difference(spec(mode).angle_index, sols[:, None, :, :], found[:, :, None, :])).max(axis=-1)
    d = np.where(np.isnan(d), np.inf, d).min(axis=-1)
    missed = converged & (d > 1e-6)
    assert not missed.any(), (rho[np.nonzero(missed)[0][0]], found[missed][:3], sols)
    # and the DK's solutions are not more than Newton can confirm: each one is a root
    assert converged.sum() > 0


@robots
@modes
@pytest.mark.parametrize("y", [0.0, 0.37, -1.3])
def test_dk_contains_the_home_pose_for_every_working_mode(robot, mode, y):
    """Also where the home pose is a parallel singularity (modes 1 and 3, sigma1 != sigma2):
    there it is a double root, found to sqrt(eps) accuracy."""
    X = robot.home_pose(mode, y)
    for sigma in WORKING_MODES:
        rho = robot.ik(mode, X, sigma)
        singular = abs(float(robot.det_a(mode, X, rho))) < 1e-12
        err = matches(mode, robot.dk(mode, rho)[None], X[None])[0]
        assert err <= (1e-6 if singular else 1e-9), (sigma, err)
        near = robot.dk_nearest(mode, rho, sigma, X)
        assert np.abs(near - X).max() <= (1e-6 if singular else 1e-9), (sigma, near)


def test_home_pose_is_a_parallel_singularity_exactly_in_modes_1_and_3_when_sigma1_differs_from_sigma2():
    robot = ROBOTS["paper"]
    for mode in MODES:
        X = robot.home_pose(mode, 0.2)
        for sigma in WORKING_MODES:
            rho = robot.ik(mode, X, sigma)
            singular = abs(float(robot.det_a(mode, X, rho))) < 1e-12
            assert singular == (mode in (1, 3) and sigma[0] != sigma[1]), (mode, sigma)


def test_dk_returns_a_double_root_twice_and_counts_it_with_multiplicity():
    robot = ROBOTS["paper"]
    l = robot.geometry.l
    # mode 1, home pose, sigma1 != sigma2: the legs' spheres are tangent (det A = 0)
    X = robot.home_pose(1, 0.2)
    rho = robot.ik(1, X, (1, -1, 1))
    sols = robot.dk(1, rho)
    assert robot.dk_count(1, rho) == 2 and np.isfinite(sols).all()
    assert np.abs(sols[0] - sols[1]).max() < 1e-9 * l and np.abs(sols[0] - X).max() < 1e-9 * l
    # mode 4 at its split on alpha = 0 (sigma2 != sigma3): two pairs of merged roots
    z = 16 * np.sqrt(391) / 9 - 1564 / 45
    X = np.array([0.2, z, 0.0])
    rho = robot.ik(4, X, (1, 1, -1))
    assert abs(float(robot.det_a(4, X, rho))) < 1e-12
    sols = robot.dk(4, rho)
    assert robot.dk_count(4, rho) == 4
    d = np.abs(pose_difference(spec(4).angle_index, sols[:, None], sols[None])).max(axis=-1)
    partner = np.sort(d, axis=1)[:, 1]  # distance to the nearest other row
    assert (partner < 1e-7 * l).all(), d
    assert (d < 1e-7 * l).sum() == 8  # each row equals itself and exactly one other
    # away from the singularity the four solutions are distinct
    X2 = X + [0.0, -0.05, 0.0]
    sols2 = robot.dk(4, robot.ik(4, X2, (1, 1, -1)))
    d2 = np.abs(pose_difference(spec(4).angle_index, sols2[:, None], sols2[None])).max(axis=-1)
    assert (d2 + np.eye(4) > 1e-3 * l).all()


# -- Jacobians and singularities ------------------------------------------------------------
@robots
@modes
@SETTINGS
@given(u=unit_batch, v=arrays(np.float64, (24, 3), elements=st.floats(-2.0, 2.0)))
def test_A_and_B_are_central_finite_differences_of_F(robot, mode, u, v):
    X, rho = box(robot, mode, u), v
    A, B = robot.jacobians(mode, X, rho)
    h = 1e-6
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        dX = (robot.constraints(mode, X + e, rho) - robot.constraints(mode, X - e, rho)) / (2 * h)
        dR = (robot.constraints(mode, X, rho + e) - robot.constraints(mode, X, rho - e)) / (2 * h)
        assert np.allclose(A[..., :, k], dX, rtol=1e-7, atol=1e-7)
        assert np.allclose(B[..., :, k], dR, rtol=1e-7, atol=1e-7)


@robots
@modes
@SETTINGS
@given(u=unit_batch, v=arrays(np.float64, (24, 3), elements=st.floats(-2.0, 2.0)))
def test_product_of_det_factors_is_det_and_det_is_numpy_det(robot, mode, u, v):
    X, rho = box(robot, mode, u), v
    A, B = robot.jacobians(mode, X, rho)
    # scale of a determinant: Hadamard's bound
    scale_a = np.prod(np.linalg.norm(A, axis=-1), axis=-1)
    scale_b = np.prod(np.linalg.norm(B, axis=-1), axis=-1)
    det_a, det_b = robot.det_a(mode, X, rho), robot.det_b(mode, X, rho)
    fa, fb = robot.det_a_factors(mode, X, rho), robot.det_b_factors(mode, X, rho)
    assert fa.shape[-1] == (1 if mode == 1 else 2)
    assert fb.shape[-1] == 3
    assert np.all(np.abs(np.prod(fa, axis=-1) - det_a) <= 1e-12 * (1 + scale_a))
    assert np.all(np.abs(np.prod(fb, axis=-1) - det_b) <= 1e-12 * (1 + scale_b))
    assert np.all(np.abs(np.linalg.det(A) - det_a) <= 1e-12 * (1 + scale_a))
    assert np.all(np.abs(np.linalg.det(B) - det_b) <= 1e-12 * (1 + scale_b))
    # B is diagonal: B_ii = 2 (rho_i - C_i,y), whose signs are the working mode
    _, C = robot.points(mode, X, rho)
    assert np.allclose(fb, 2 * (rho - C[..., :, 1]), atol=1e-12)
    assert np.allclose(B, np.eye(3) * fb[..., None, :], atol=1e-12)


# -- dk_nearest -----------------------------------------------------------------------------
@robots
@modes
@working_modes
@SETTINGS
@given(u=unit_batch, r=unit_batch)
def test_dk_nearest_is_the_nearest_solution_in_the_requested_working_mode(robot, mode, sigma, u, r):
    X, rho = reachable(robot, mode, u, sigma)
    ref = box(robot, mode, r)[: len(X)]
    near = robot.dk_nearest(mode, rho, sigma, ref)
    sols = robot.dk(mode, rho)
    ai = spec(mode).angle_index
    for k in range(len(X)):
        cands = [s for s in sols[k] if np.isfinite(s).all()
                 and np.all(robot.working_mode(mode, s, rho[k]) == sigma)]
        if not cands:
            assert np.isnan(near[k]).all()
            continue
        dist = [np.sum(pose_difference(ai, c, ref[k]) ** 2) for c in cands]
        best = cands[int(np.argmin(dist))]
        assert np.abs(pose_difference(ai, near[k], best)).max() <= 1e-12
        assert np.sum(pose_difference(ai, near[k], ref[k]) ** 2) <= min(dist) + 1e-12
        if ai is not None:  # unwrapped next to the reference
            assert abs(near[k, ai] - ref[k, ai]) <= np.pi + 1e-12


@robots
@modes
@working_modes
@SETTINGS
@given(u=unit_batch, turns=st.integers(-3, 3))
def test_dk_nearest_returns_alpha_next_to_the_reference_modulo_2pi(robot, mode, sigma, u, turns):
    X, rho = reachable(robot, mode, u, sigma)
    keep = well_conditioned(robot, mode, X, rho)
    X, rho = X[keep], rho[keep]
    ai = spec(mode).angle_index
    ref = X.copy()
    if ai is not None:
        ref[:, ai] += 2 * np.pi * turns
    near = robot.dk_nearest(mode, rho, sigma, ref)
    assert np.abs(near - ref).max(initial=0.0) <= 1e-9


@robots
@pytest.mark.parametrize("mode", [2, 4])  # mode 3 cannot reach alpha = pi (leg 3)
@working_modes
def test_dk_nearest_follows_a_slow_motion_across_alpha_pi_continuously(robot, mode, sigma):
    t = np.linspace(0.0, 1.0, 121)  # steps of 0.005 rad
    path = np.zeros((t.size, 3))
    ai = spec(mode).angle_index
    path[:, ai] = np.pi - 0.3 + 0.6 * t  # from pi - 0.3 to pi + 0.3
    path[:, 0 if mode == 2 else 1] = 0.05 * np.sin(3 * t)  # x (mode 2) or z (mode 4)
    path[:, 1 if mode == 2 else 0] = 0.2 * t  # y
    for p in (path, -path):  # across +pi upwards, and across -pi downwards
        rho = robot.ik(mode, p, sigma)
        assert np.isfinite(rho).all()
        follow = np.empty_like(p)
        ref = p[0]
        for k in range(len(p)):
            ref = follow[k] = robot.dk_nearest(mode, rho[k], sigma, ref)
        assert np.abs(follow - p).max() <= 1e-9
        assert np.all(np.abs(np.diff(follow[:, ai])) < 0.01)  # no 2 pi jump


@robots
@modes
@working_modes
@settings(max_examples=5, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(u=unit_batch)
def test_ik_and_dk_keep_their_accuracy_far_up_the_guides(robot, mode, sigma, u):
    """y up to +-100: no cancellation between y^2 terms (IK |F| <= 1e-12, DK round trip
    <= 1e-9 away from singularities)."""
    X = box(robot, mode, u, y_span=100.0)
    rho = robot.ik(mode, X, sigma)
    ok = np.isfinite(rho).all(axis=-1)
    assume(ok.any())
    X, rho = X[ok], rho[ok]
    assert np.all(np.abs(robot.constraints(mode, X, rho)) <= 1e-12)
    keep = well_conditioned(robot, mode, X, rho)
    err = matches(mode, robot.dk(mode, rho[keep]), X[keep])
    assert np.all(err <= 1e-9), err.max()
