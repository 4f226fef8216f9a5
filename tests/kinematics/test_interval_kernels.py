"""The compiled interval kernels (kinematics.interval_c, kinematics.kernels) against the numpy
evaluator of the same parametric programs: the committed C file is the generator's output,
both give the same bounds bit for bit on random boxes of every mode and Function (lengths as
intervals, zeros of both signs, infinities, NaN), the certificate decides the same with
either, MMPR_KERNELS picks the evaluator, and a build from other source is refused.

The parametric models (the lengths an input) must be the numeric models' Functions: the same
values at points, the same number of det A factors, for two geometries.
"""

from __future__ import annotations

import numpy as np
import pytest

import certify_motions as cm
from kinematics import Mode, Robot, interval_c, kernels
from kinematics.symbolic import PARAMETRIC_FUNCTIONS, parametric_model
from planner.checks.certify import certify_result

ROBOT = Robot()
OTHER = Robot(0.6, 1.2, 0.15, 0.08, 1.3)
MODES = tuple(Mode)
BUILT = kernels._compiled(Mode.PLANAR_XY, "F")[0] is not None
needs_c = pytest.mark.skipif(not BUILT, reason="kinematics._interval_kernels is not built (no C compiler)")


@pytest.fixture(autouse=True)
def _auto(monkeypatch):
    """Each test starts from MMPR_KERNELS unset (auto) and sets what it compares."""
    monkeypatch.delenv(kernels.ENV, raising=False)


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=float).view(np.uint64)


def test_the_committed_c_file_is_the_generators_output():
    assert interval_c.C_FILE.read_text() == interval_c.generate(), \
        "kinematics/_interval_kernels.c is stale: run python -m kinematics.interval_c"


@pytest.mark.parametrize("robot", [ROBOT, OTHER], ids=["paper", "other"])
@pytest.mark.parametrize("mode", MODES)
def test_the_parametric_model_is_the_numeric_model(robot, mode):
    rng = np.random.default_rng(int(mode))
    numeric = robot.model(mode)
    g = np.asarray(robot.geometry.lengths())
    for name, fun in parametric_model(mode).items():
        for _ in range(3):
            X, rho = rng.uniform(-0.4, 0.4, 3), rng.uniform(-1.5, 1.5, 3)
            got = [np.asarray(v) for v in fun.call([X, rho, g])]
            if name == "F_lengths":  # parametric only: dF/dg, against central differences of F
                F = parametric_model(mode)["F"]
                h = 1e-6
                fd = np.column_stack([(np.asarray(F(X, rho, g + h * e)) - np.asarray(F(X, rho, g - h * e))).ravel()
                                      / (2 * h) for e in np.eye(5)])
                assert np.allclose(got[0], fd, rtol=1e-7, atol=1e-8), (mode, name)
                continue
            want = [np.asarray(v) for v in numeric.functions[name].call([X, rho])]
            for a, b in zip(got, want):
                assert np.allclose(a, b, rtol=1e-13, atol=1e-13), (mode, name)
    assert parametric_model(mode)["det_a_factors"].size1_out(0) == numeric.n_det_a_factors


def _boxes(rng, n: int, lengths: np.ndarray):
    """Random boxes (lo, hi) of X (n, 3), rho (n, 3) and the lengths (n, 5): widths from 0
    to ~3, some exact zeros of either sign, some infinite ends, a few NaN."""
    X, R = rng.uniform(-0.5, 0.5, (n, 3)), rng.uniform(-1.5, 1.5, (n, 3))
    w = 10.0 ** rng.uniform(-14, 0.5, (n, 12))
    w[: n // 10] = 0.0
    Xl, Xh, Rl, Rh = X - w[:, 0:3], X + w[:, 3:6], R - w[:, 6:9], R + w[:, 9:12]
    k = n // 10
    Xl[k:2 * k, 0], Xh[k:2 * k, 0] = -0.0, 0.0
    Xl[2 * k:3 * k, 2], Xh[2 * k:3 * k, 2] = 0.0, -0.0 + 1e-300
    Rl[3 * k:3 * k + 5, 1] = -np.inf
    Xh[3 * k + 5:3 * k + 10, 2] = np.inf
    Xl[3 * k + 10:3 * k + 12, 0] = np.nan
    gw = 1e-3 * rng.random((n, 5)) * (rng.random((n, 1)) < 0.5)
    return Xl, Xh, Rl, Rh, lengths - gw, lengths + gw


@needs_c
@pytest.mark.parametrize("mode", MODES)
def test_compiled_and_numpy_bounds_are_the_same_bits(mode):
    rng = np.random.default_rng(100 + int(mode))
    for robot in (ROBOT, OTHER):
        boxes = _boxes(rng, 600, np.asarray(robot.geometry.lengths()))
        for name in PARAMETRIC_FUNCTIONS:
            c = kernels._evaluator(mode, name, True)
            ref = kernels._evaluator(mode, name, False)
            assert c.compiled and not ref.compiled
            for (cl, ch), (nl, nh) in zip(c(*boxes), ref(*boxes)):
                assert np.array_equal(_bits(cl), _bits(nl)) and np.array_equal(_bits(ch), _bits(nh)), (mode, name)
                assert not np.isnan(cl).any() and not np.isnan(ch).any()


@needs_c
@pytest.mark.parametrize("mode", MODES)
def test_robot_interval_is_the_same_on_both_paths(mode, monkeypatch):
    rng = np.random.default_rng(int(mode))
    pose = np.asarray(cm.INNER_POSES[int(mode)]) + rng.uniform(-0.05, 0.05, (40, 3))
    rho = ROBOT.ik(mode, pose, (1, 1, 1))
    w = 10.0 ** rng.uniform(-9, -2, (40, 1))
    args = (pose - w, pose + w, rho - w, rho + w)
    got = {}
    for choice in ("c", "numpy"):
        monkeypatch.setenv(kernels.ENV, choice)
        assert kernels.backend(mode, "jacobians") == choice
        got[choice] = [ROBOT.interval(mode, name)(*args) for name in ("F", "jacobians", "det_a_factors")]
    for fc, fn in zip(got["c"], got["numpy"]):
        for (cl, ch), (nl, nh) in zip(fc, fn):
            assert cl.shape == nl.shape and np.array_equal(_bits(cl), _bits(nl)) and np.array_equal(_bits(ch), _bits(nh))


@needs_c
@pytest.mark.parametrize("mode", (2, 4))
def test_the_certificate_is_the_same_on_both_paths(mode, monkeypatch):
    motion = cm.spline_motion(ROBOT, mode, (1, 1, 1),
                              lambda tt: np.asarray(cm.INNER_POSES[mode]) + 0.2 * tt[:, None] * np.array([1.0, 0.5, -1.0]),
                              np.linspace(0.0, 1.0, 11))

    class Seg:
        t, rho, v, a, j, X = motion.t, motion.rho, motion.v, motion.a, motion.j, motion.X

    Seg.mode = mode
    certs = []
    for choice in ("c", "numpy"):
        monkeypatch.setenv(kernels.ENV, choice)
        certs.append(certify_result(ROBOT, Seg, sigma=(1, 1, 1), sign_f=motion.sign_f(ROBOT), eps_a=1e-3, eps_b=1e-3))
    c, n = certs
    assert c.certified and n.certified, (c.reason, n.reason)
    assert (c.min_det_a, c.min_det_b, c.boxes, c.reason) == (n.min_det_a, n.min_det_b, n.boxes, n.reason)
    assert np.array_equal(c.min_factor, n.min_factor)


def test_mmpr_kernels_numpy_forces_numpy_and_a_bad_value_names_the_variable(monkeypatch):
    monkeypatch.setenv(kernels.ENV, "numpy")
    assert kernels.backend() == "numpy"
    assert not kernels.model_interval(ROBOT.model(2), "F").compiled
    monkeypatch.setenv(kernels.ENV, "fortran")
    with pytest.raises(ValueError, match="MMPR_KERNELS"):
        ROBOT.interval(2, "F")


def test_without_the_library_auto_falls_back_and_c_is_an_error(monkeypatch):
    monkeypatch.setattr(kernels, "_library", lambda: (None, "kinematics._interval_kernels is not built"))
    kernels._compiled.cache_clear()
    try:
        monkeypatch.setenv(kernels.ENV, "auto")
        f = ROBOT.interval(2, "det_a")
        lo, hi = f([0.1, 0.0, 0.2], [0.1, 0.0, 0.2], [0.9, 0.9, 0.9], [0.9, 0.9, 0.9])[0]
        assert lo <= hi and kernels.backend() == "numpy"
        monkeypatch.setenv(kernels.ENV, "c")
        with pytest.raises(kernels.KernelsUnavailable, match="MMPR_KERNELS=c.*not built"):
            ROBOT.interval(2, "det_a")
    finally:
        kernels._compiled.cache_clear()


@pytest.fixture
def generated_digests(monkeypatch):
    """The stale-build check compares with the source generated now, not with the digests a
    parametric cache entry holds (`model_cache.parametric`): the tests below change the
    generator in-process, which in a real change of kinematics/ changes the entry's key."""
    from kinematics import model_cache

    monkeypatch.setenv("MMPR_NO_CACHE", "1")
    model_cache.parametric.cache_clear()
    yield
    model_cache.parametric.cache_clear()


@needs_c
def test_a_kernel_built_from_other_source_is_refused(monkeypatch, generated_digests):
    real = interval_c.kernel
    monkeypatch.setattr(interval_c, "kernel", lambda mode, name: (real(mode, name)[0], "0" * 32))
    kernels._compiled.cache_clear()
    try:
        run, why = kernels._compiled(Mode.PLANAR_XY, "F")
        assert run is None and "stale" in why
        monkeypatch.setenv(kernels.ENV, "auto")
        with pytest.warns(RuntimeWarning, match="stale"):
            assert not kernels.parametric_interval(Mode.PLANAR_XY, "F").compiled
    finally:
        kernels._compiled.cache_clear()
        kernels._WARNED.clear()


@needs_c
@pytest.mark.parametrize("which", ["krawczyk", "newton", "pose"])
def test_a_krawczyk_or_newton_kernel_built_from_other_source_is_refused(which, monkeypatch, generated_digests):
    source, compiled, cached = {"krawczyk": ("krawczyk_kernel", kernels.krawczyk_kernel, kernels._compiled_krawczyk),
                                "newton": ("newton_kernel", kernels.newton_kernel, kernels._compiled_newton),
                                "pose": ("pose_kernel", kernels.pose_kernels, kernels._compiled_pose)}[which]
    real = getattr(interval_c, source)
    monkeypatch.setattr(interval_c, source, lambda mode: (real(mode)[0], "0" * 32))
    cached.cache_clear()
    try:
        monkeypatch.setenv(kernels.ENV, "auto")
        assert compiled(ROBOT.model(3)) is None  # the numpy form then
        monkeypatch.setenv(kernels.ENV, "c")
        with pytest.raises(kernels.KernelsUnavailable, match="stale"):
            compiled(ROBOT.model(3))
    finally:
        cached.cache_clear()


@needs_c
@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("path", [False, True], ids=["box", "path"])
@pytest.mark.parametrize("lengths", [None, 1e-4], ids=["nominal", "length-box"])
def test_compiled_and_numpy_krawczyk_iterations_are_the_same_bits(mode, path, lengths, monkeypatch):
    from kinematics import interval as iv
    from kinematics.krawczyk import _iterations, inv3

    rng = np.random.default_rng(7 + int(mode))
    model = ROBOT.model(mode)
    n = 300
    pose = np.asarray(cm.INNER_POSES[int(mode)]) + rng.uniform(-0.1, 0.1, (n, 3))
    rho = ROBOT.ik(mode, pose, (1, 1, 1))
    keep = np.isfinite(rho).all(axis=1)
    pose, rho, n = pose[keep], rho[keep], int(keep.sum())
    w = 10.0 ** rng.uniform(-9, -1, (n, 1))  # from easily proved to hopeless boxes
    Rl, Rh = rho - w * rng.random((n, 3)), rho + w * rng.random((n, 3))
    xc = pose + 1e-3 * rng.standard_normal((n, 3)) * (rng.random((n, 1)) < 0.3)  # some guesses off
    radius = 10.0 ** rng.uniform(-8, -1, (n, 3))
    Xl, Xh = iv.down(xc - radius), iv.up(xc + radius)
    Y = inv3(model.numpy["jacobians"](xc, 0.5 * (Rl + Rh))[0])
    Y[:5] = np.nan  # a singular midpoint
    extra = (None, None, None)
    if path:
        extra = ((Rl + 0.25 * (Rh - Rl), Rh - 0.25 * (Rh - Rl)), (-w * rng.random((n, 3)), w * rng.random((n, 3))),
                 rng.uniform(0.0, 1e-2, n))
    if lengths is not None:  # a box of robots (kinematics.Uncertainty): the lengths as intervals
        from kinematics import Uncertainty

        lengths = Uncertainty.of(lengths).lengths(ROBOT.geometry)
    compiled = kernels.krawczyk_kernel(model, lengths)
    assert compiled is not None
    got = compiled(model, Rl, Rh, xc, Xl, Xh, Y, 3, *extra)
    monkeypatch.setenv(kernels.ENV, "numpy")  # the reference: numpy all through
    assert kernels.krawczyk_kernel(model, lengths) is None
    want = _iterations(model, Rl, Rh, xc, Xl, Xh, Y, 3, *extra, lengths=lengths)
    assert np.array_equal(got[0], want[0]) and 0 < got[0].sum() < n  # some proved, some not
    for a, b in [(got[1], want[1]), (got[2], want[2]), *zip(got[3], want[3])]:
        assert np.array_equal(_bits(a), _bits(b)), (mode, path)


@needs_c
@pytest.mark.parametrize("mode", MODES)
def test_compiled_and_numpy_newton_are_the_same_bits_and_converge(mode, monkeypatch):
    from kinematics.krawczyk import newton

    rng = np.random.default_rng(30 + int(mode))
    for robot in (ROBOT, OTHER):
        pose = np.asarray(cm.INNER_POSES[int(mode)]) + rng.uniform(-0.1, 0.1, (200, 3))
        rho = robot.ik(mode, pose, (1, 1, 1))
        keep = np.isfinite(rho).all(axis=1)
        pose, rho = pose[keep], rho[keep]
        guess = pose + 1e-2 * rng.standard_normal(pose.shape)
        guess[:3] = np.nan  # NaN stays NaN on both
        assert kernels.newton_kernel(robot.model(mode)) is not None
        got = newton(robot, mode, guess, rho, 6)
        monkeypatch.setenv(kernels.ENV, "numpy")
        assert kernels.newton_kernel(robot.model(mode)) is None
        want = newton(robot, mode, guess, rho, 6)
        monkeypatch.delenv(kernels.ENV)
        assert np.array_equal(np.isnan(got), np.isnan(want))
        fin = ~np.isnan(want)
        assert np.array_equal(_bits(got[fin]), _bits(want[fin])), mode
        assert np.abs(got[3:] - pose[3:]).max() < 1e-12
        assert np.abs(robot.constraints(mode, got[3:], rho[3:])).max() < 1e-13


@needs_c
def test_compiled_and_numpy_cubic_enclosures_are_the_same_bits(monkeypatch):
    from kinematics import cubic

    rng = np.random.default_rng(5)
    n = 4000
    r, v, a = rng.uniform(-1, 1, (n, 3)), rng.uniform(-1, 1, (n, 3)), rng.uniform(-5, 5, (n, 3))
    j = rng.uniform(-50, 50, (n, 3)) * 10.0 ** rng.integers(-12, 2, (n, 1))
    spread = np.where(rng.random((n, 3)) < 0.5, 0.0, rng.uniform(0, 20, (n, 3)))  # half exact
    j_lo, j_hi = j - spread, j + spread
    a[:200] = 0.0
    j_lo[200:400] = j_hi[200:400] = 0.0
    v[400:500] = 0.0
    s0 = rng.uniform(0, 0.05, n) * (rng.random(n) < 0.7)
    s1 = s0 + rng.uniform(0, 0.05, n) * (rng.random(n) < 0.9)
    # stationary points inside the boxes: v chosen so that rho' = 0 at a random tau
    tau = s0[600:1200, None] + (s1 - s0)[600:1200, None] * rng.random((600, 3))
    v[600:1200] = -(a[600:1200] * tau + 0.5 * j_lo[600:1200] * tau**2)
    j_hi[600:1200] = j_lo[600:1200]
    got = (cubic.rho_range(r, v, a, j_lo, j_hi, s0, s1), cubic.velocity_range(v, a, j_lo, j_hi, s0, s1),
           cubic.rho_at(r, v, a, j_lo, j_hi, s1))
    monkeypatch.setenv(kernels.ENV, "numpy")
    assert kernels.cubic_kernel("range") is None
    want = (cubic.rho_range(r, v, a, j_lo, j_hi, s0, s1), cubic.velocity_range(v, a, j_lo, j_hi, s0, s1),
            cubic.rho_at(r, v, a, j_lo, j_hi, s1))
    for (gl, gh), (wl, wh) in zip(got, want):
        assert np.array_equal(_bits(gl), _bits(wl)) and np.array_equal(_bits(gh), _bits(wh))
    # the exact cubic's branch ran: on rows with j_lo == j_hi != 0 the range is the cubic's,
    # inside the natural enclosure that the same J as an interval gives, and narrower somewhere
    lo, hi = want[0]
    exact = (j_lo == j_hi) & (j_lo != 0)
    nl, nh = cubic._rho_range(r, v, a, j_lo, np.nextafter(j_hi, np.inf), s0, s1)
    assert np.all((nl <= lo) & (hi <= nh)) and ((hi - lo) < (nh - nl))[exact].any()


@needs_c
@pytest.mark.parametrize("mode", MODES)
def test_compiled_and_numpy_pose_spread_and_y_are_the_same_bits(mode, monkeypatch):
    from kinematics.krawczyk import jacobian_inverse, pose_spread

    rng = np.random.default_rng(50 + int(mode))
    model = OTHER.model(mode)
    pose = np.asarray(cm.INNER_POSES[int(mode)]) + rng.uniform(-0.1, 0.1, (300, 3))
    rho = OTHER.ik(mode, pose, (1, 1, 1))
    keep = np.isfinite(rho).all(axis=1)
    pose, rho = pose[keep] + 1e-4 * rng.standard_normal((keep.sum(), 3)), rho[keep]
    n = len(pose)
    w = 10.0 ** rng.uniform(-9, -2, (n, 1))
    mid, vel, half = (rho - w, rho + w), (-rng.random((n, 3)), rng.random((n, 3))), rng.uniform(0, 1e-2, n)
    got = (jacobian_inverse(model, pose, rho), pose_spread(model, pose, rho, mid),
           pose_spread(model, pose, rho, mid, vel, half))
    monkeypatch.setenv(kernels.ENV, "numpy")
    assert kernels.pose_kernels(model) is None
    want = (jacobian_inverse(model, pose, rho), pose_spread(model, pose, rho, mid),
            pose_spread(model, pose, rho, mid, vel, half))
    for a, b in zip(got, want):
        assert a.shape == b.shape and np.array_equal(_bits(a), _bits(b)), mode
    A, _ = OTHER.jacobians(mode, pose, rho)
    assert np.allclose(np.einsum("nij,njk->nik", want[0], A), np.eye(3), atol=1e-9)  # it is A's inverse
    assert np.all(want[2] >= want[1]) and np.all(want[1] > 0)


def test_libm_sin_and_cos_are_one_function_on_both_routes(monkeypatch):
    """np.sin is used for libm's sin only where the probe found the same bits; the element-wise
    math.sin route (taken elsewhere) gives them too, NaN at inf and NaN."""
    from kinematics import interval as iv

    x = np.concatenate([np.random.default_rng(3).uniform(-1e3, 1e3, 3000), [np.inf, -np.inf, np.nan, 0.0, -0.0]])
    fast = (iv.libm_sin(x), iv.libm_cos(x))
    monkeypatch.setattr(iv, "numpy_trig_is_libm", lambda: False)
    slow = (iv.libm_sin(x), iv.libm_cos(x))
    for a, b in zip(fast, slow):
        assert np.array_equal(np.isnan(a), np.isnan(b)) and np.isnan(a[-5:-2]).all()
        assert np.array_equal(_bits(a[~np.isnan(a)]), _bits(b[~np.isnan(b)]))


def test_the_address_a_kernel_is_given_is_the_arrays_data():
    from kinematics.kernels import _ptr

    base = np.arange(30.0).reshape(10, 3)
    read_only = base.copy()
    read_only.flags.writeable = False
    arrays = [base, base[2:], base[:0], read_only, np.empty(0), np.broadcast_to(np.ones(3), (4, 3)),
              np.zeros((2, 3, 3)), np.zeros(5, np.uint8), base[:, 1], np.ascontiguousarray(base[::2])]
    for a in arrays:
        assert _ptr(a) == a.__array_interface__["data"][0], (a.shape, a.flags)
    assert base.flags.writeable and not read_only.flags.writeable  # nothing of the arrays changed
