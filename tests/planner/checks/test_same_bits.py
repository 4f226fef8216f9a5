"""The verifier's and the kinematics' cheaper forms (issue 20: the proof at the speed of the
plan) give the very values of the forms they replaced: each is compared here, bit for bit,
with the straightforward form it stands for, on random data that includes the awkward cases
(missing DK solutions, zero jerk, NaN, sums that overflow)."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from kinematics import Mode, Robot, pose_difference
from kinematics import kernels
from kinematics import transitions
from kinematics.symbolic import build_mode_model
from planner.checks import certify
from planner.checks.verification import _nearest, dk_candidates, piece_extrema
from planner.model.segment import SegmentResult
from planner.pipeline import _lines_leave_aspect
from planner.profile import ruckig_stage
from planner.model.problem import Limits


def _same(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


# -- the references: the forms before issue 20's overhead cuts ------------------------------------
def _piece_extrema_reference(seg):
    t, p, v, a, j = seg.t, seg.rho, seg.v, seg.a, seg.j
    h = np.diff(t)[:, None]
    kt = np.broadcast_to(t[:-1, None], j.shape)
    ke = np.broadcast_to(t[1:, None], j.shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        tau_v = np.where(j != 0, -a[:-1] / j, np.nan)
    inside = (tau_v > 0) & (tau_v < h)
    tau_v = np.where(inside, tau_v, 0.0)
    v_pk = np.where(inside, v[:-1] + tau_v * (a[:-1] + tau_v * j / 2), v[:-1])
    vt = np.stack([kt, ke, kt + tau_v]); vv = np.abs(np.stack([v[:-1], v[1:], v_pk]))
    at = np.stack([kt, ke]); av = np.abs(np.stack([a[:-1], a[1:]]))
    qa, qb, qc = j / 2, a[:-1], v[:-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = qb * qb - 4 * qa * qc
        sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
        roots = [np.where(qa != 0, (-qb + sq) / (2 * qa), np.where(qb != 0, -qc / qb, np.nan)),
                 np.where(qa != 0, (-qb - sq) / (2 * qa), np.nan)]
    rt, rv = [kt, ke], [p[:-1], p[1:]]
    for r in roots:
        ok = np.isfinite(r) & (r > 0) & (r < h)
        r = np.where(ok, r, 0.0)
        rt.append(kt + r)
        rv.append(np.where(ok, p[:-1] + r * (v[:-1] + r * (a[:-1] / 2 + r * j / 6)), p[:-1]))
    rt, rv = np.stack(rt), np.stack(rv)

    def arg(vals, times, fn):
        flat = vals.reshape(-1, 3)
        k = fn(np.where(np.isnan(flat), -np.inf if fn is np.argmax else np.inf, flat), axis=0)
        return flat[k, np.arange(3)], times.reshape(-1, 3)[k, np.arange(3)]

    vmax, tv = arg(vv, vt, np.argmax)
    amax, ta = arg(av, at, np.argmax)
    jabs = np.abs(j)
    kj = np.argmax(np.where(np.isnan(jabs), np.inf, jabs), axis=0)
    rmin, tmin = arg(rv, rt, np.argmin)
    rmax, tmax = arg(rv, rt, np.argmax)
    return vmax, amax, jabs[kj, np.arange(3)], rmin, rmax, {"velocity": tv, "acceleration": ta, "jerk": t[kj],
                                                            "rho_min": tmin, "rho_max": tmax}


def _dk_candidates_reference(robot, mode, rho, sigma):
    sols = robot.dk(mode, rho)
    rho_b = np.broadcast_to(rho[:, None, :], sols.shape)
    with np.errstate(invalid="ignore"):
        signs = np.sign(robot.det_b_factors(mode, np.nan_to_num(sols), rho_b))
    ok = np.all(signs == np.asarray(sigma), axis=-1) & np.isfinite(sols).all(axis=-1)
    return np.where(ok[..., None], sols, np.nan)


def _nearest_reference(ai, cands, ref):
    diff = pose_difference(ai, cands, ref[:, None, :])
    dist = np.where(np.isfinite(diff).all(axis=-1), np.einsum("mki,mki->mk", diff, diff), np.inf)
    best = np.argmin(dist, axis=-1)
    off = np.take_along_axis(diff, best[:, None, None], axis=1)[:, 0, :]
    off[~np.isfinite(np.take_along_axis(dist, best[:, None], axis=1)[:, 0])] = np.nan
    return best, off


def _random_segment(rng, n: int, zero_jerk: bool) -> SegmentResult:
    t = np.concatenate([[0.0], np.cumsum(rng.uniform(0.001, 0.2, n))])
    j = rng.normal(0.0, 5.0, (n, 3))
    if zero_jerk:
        j[rng.random((n, 3)) < 0.3] = 0.0
    rho, v, a = (rng.normal(0.0, s, (n + 1, 3)) for s in (0.3, 0.5, 2.0))
    return SegmentResult(Mode.PLANAR_XY, t, np.zeros((n + 1, 3)), rho, v, a, j)


@pytest.mark.parametrize("seed", range(6))
def test_piece_extrema_is_the_stacked_tables_argmax(seed):
    rng = np.random.default_rng(seed)
    seg = _random_segment(rng, int(rng.integers(1, 40)), zero_jerk=seed % 2 == 0)
    got, want = piece_extrema(seg), _piece_extrema_reference(seg)
    for g, w in zip(got[:5], want[:5]):
        assert _same(g, w)
    assert got[5].keys() == want[5].keys()
    for k in want[5]:
        assert _same(got[5][k], want[5][k]), k


@pytest.fixture(params=["auto", "numpy"])
def evaluator(request, monkeypatch):
    """Each test on the compiled kernels (where built) and on the numpy reference."""
    monkeypatch.setenv(kernels.ENV, request.param)
    return request.param


@pytest.mark.parametrize("mode", list(Mode))
def test_dk_candidates_at_the_real_solutions_only_are_all_candidates(mode, evaluator):
    robot = Robot()
    rng = np.random.default_rng(int(mode))
    home = robot.ik(mode, robot.home_pose(mode, 1.0))
    rho = home + rng.normal(0.0, 0.6, (300, 3))  # some far out of reach: no solution there
    got = dk_candidates(robot, mode, rho, (1, 1, 1))
    want = _dk_candidates_reference(robot, mode, rho, (1, 1, 1))
    assert np.isnan(want).all(axis=-1).any() and np.isfinite(want).all(axis=-1).any()  # both kinds met
    assert _same(got, want)
    with pytest.raises(ValueError, match="rho"):  # a NaN rho is still refused
        dk_candidates(robot, mode, np.vstack([rho[:2], [np.nan, 0.0, 0.0]]), (1, 1, 1))


@pytest.mark.parametrize("ai", [None, 2])
def test_nearest_candidate_is_take_along_axis_of_the_wrapped_difference(ai):
    rng = np.random.default_rng(3)
    cands = rng.normal(0.0, 3.0, (200, 4, 3))
    cands[rng.random((200, 4)) < 0.4] = np.nan
    cands[5] = np.nan  # a sample with no candidate at all
    cands[7, 1] = [np.inf, 0.0, 0.0]
    ref = rng.normal(0.0, 3.0, (200, 3))
    (gb, go), (wb, wo) = _nearest(ai, cands, ref), _nearest_reference(ai, cands, ref)
    assert _same(gb, wb) and _same(go, wo)
    assert np.isnan(go[5]).all()


def test_the_robots_models_are_the_derived_ones_and_survive_pickling():
    robot = Robot(0.6, 1.1, 0.1, 0.12, 1.0)
    for mode in Mode:
        assert robot.model(mode) is build_mode_model(robot.geometry, mode)
        assert robot.model(int(mode)) is robot.model(mode)
    for bad in (True, 2.5, 0, 5):
        with pytest.raises(ValueError, match="mode"):
            robot.model(bad)
    assert robot.model(2.0) is robot.model(2) is robot.model("2")  # as as_mode reads them
    again = pickle.loads(pickle.dumps(robot))
    assert again == robot and again.__dict__.keys() == robot.__dict__.keys()
    pose = robot.home_pose(Mode.PLANAR_XY, 1.0)
    assert _same(again.ik(2, pose), robot.ik(2, pose))


def test_to_full_and_the_batch_check_are_the_transitions_ones():
    robot = Robot()
    rng = np.random.default_rng(0)
    for mode in Mode:
        for shape in ((3,), (5, 3), (2, 4, 3)):
            pose = rng.normal(size=shape)
            assert _same(robot.to_full(mode, pose), transitions.to_full(mode, pose))
            assert _same(robot.to_full(int(mode), pose), transitions.to_full(mode, pose))
    with pytest.raises(ValueError, match="mode"):
        robot.to_full(7, [0.0, 0.0, 0.0])
    huge = np.full(3, 1e308)  # finite, though its sum is not
    assert _same(robot.to_full(1, huge)[:3], huge)
    for bad in (np.inf, -np.inf, np.nan):
        with pytest.raises(ValueError, match="NaN or infinite"):
            robot.to_full(1, [1e308, 1e308, bad])
    assert certify._finite(np.full((2, 3), 1e308)) and not certify._finite(np.array([1e308, 1e308, np.inf]))
    assert not certify._finite(np.array([0.0, np.nan])) and certify._finite(np.zeros(0))


def test_kernels_requested_sees_the_environment_at_once(monkeypatch):
    monkeypatch.delenv(kernels.ENV, raising=False)
    assert kernels.requested() == "auto"
    monkeypatch.setenv(kernels.ENV, "numpy")
    assert kernels.requested() == "numpy"
    monkeypatch.setenv(kernels.ENV, " C ")
    assert kernels.requested() == "c"
    monkeypatch.setenv(kernels.ENV, "fortran")
    with pytest.raises(ValueError, match=kernels.ENV):
        kernels.requested()
    monkeypatch.delenv(kernels.ENV)
    assert kernels.requested() == "auto"


def test_the_packed_interval_kernels_are_each_functions_own(evaluator):
    robot = Robot()
    model = robot.model(Mode.PLANAR_XY)
    x = robot.home_pose(Mode.PLANAR_XY, 1.0) + np.random.default_rng(1).normal(0.0, 0.05, (40, 3))
    rho = robot.ik(Mode.PLANAR_XY, x)
    names = ("det_a_factors", "det_b_factors", "det_a")
    for _ in range(2):  # made once, then reused: the same answers
        many = kernels.model_intervals(model, names)(x - 1e-4, x + 1e-4, rho - 1e-4, rho + 1e-4)
        for name in names:
            one = kernels.model_interval(model, name)(x - 1e-4, x + 1e-4, rho - 1e-4, rho + 1e-4)
            for (gl, gh), (wl, wh) in zip(many[name], one):
                assert _same(gl, wl) and _same(gh, wh)


def test_both_turns_lines_checked_at_once_are_each_lines_own():
    robot = Robot()
    mode = Mode.PLANAR_XY
    a = robot.home_pose(mode, 1.0)
    for b in (a + [0.3, 0.1, 2.5], a + [0.05, 0.0, -1.0], a + [3.0, 0.0, 0.5]):  # the last leaves the workspace
        turns = [float(b[2] - a[2]), float(b[2] - a[2] - 2 * np.pi)]
        both = _lines_leave_aspect(robot, mode, a, b, 2, turns, (1, 1, 1))
        assert both == [_lines_leave_aspect(robot, mode, a, b, 2, [turn], (1, 1, 1))[0] for turn in turns]
    assert _lines_leave_aspect(robot, mode, a, a + [3.0, 0.0, 0.5], 2, [0.5], (1, 1, 1)) == [True]


def test_ruckig_segment_knots_and_jerks_are_the_separate_evaluations():
    limits = Limits(np.full(3, 0.5), np.full(3, 2.0), np.full(3, 20.0))
    ph = ruckig_stage.rest_to_rest(Mode.PLANAR_XY, np.array([0.1, 0.5, 0.9]), np.array([0.4, 0.2, 1.3]), limits)
    seg = ph.as_segment(np.zeros((2, 3)), np.array([0.0, ph.T]), time_optimal=True)
    rho, v, a, _ = ph.evaluate(seg.t)
    v[[0, -1]] = 0.0
    a[[0, -1]] = 0.0
    assert _same(seg.rho, rho) and _same(seg.v, v) and _same(seg.a, a)
    assert _same(seg.j, ph.evaluate(0.5 * (seg.t[:-1] + seg.t[1:]))[3])


def test_cached_factor_signs_and_labels_are_the_direct_evaluation():
    from planner.search.route import factor_signs, ik_point, label

    robot = Robot()
    rng = np.random.default_rng(5)
    for mode in Mode:
        for _ in range(5):
            pose = robot.home_pose(mode, 1.0) + rng.normal(0.0, 0.05, 3)
            rho = robot.ik(mode, pose)
            want = np.sign(robot.det_a_factors(mode, pose, rho))
            got = factor_signs(robot, mode, pose, (1, 1, 1))
            got[...] = 7.0  # a copy: the cache is not the caller's to change
            assert _same(factor_signs(robot, mode, pose, np.ones(3)), want)
            assert _same(ik_point(robot, mode, pose, (1, 1, 1)), rho)
            assert label(robot, mode, pose, (1, 1, 1)) == tuple(int(s) for s in robot.aspect_signs(mode, pose, rho))
    with pytest.raises(ValueError, match="rho"):  # out of reach: no aspect, as before
        label(robot, Mode.TRANSLATION, np.array([5.0, 0.0, 0.0]), (1, 1, 1))


def test_lower_bound_is_the_per_actuator_closed_form():
    from planner.search.timing import lower_bound, one_dof_time

    rng = np.random.default_rng(2)
    for _ in range(50):
        limits = Limits(rng.uniform(0.1, 2.0, 3), rng.uniform(0.5, 10.0, 3), rng.uniform(5.0, 100.0, 3))
        a, b = rng.normal(0.0, 0.5, 3), rng.normal(0.0, 0.5, 3)
        d = b - a
        want = max(one_dof_time(float(d[i]), float(limits.max_velocity[i]), float(limits.max_acceleration[i]),
                                float(limits.max_jerk[i])) for i in range(3))
        assert lower_bound(a, b, limits) == want
