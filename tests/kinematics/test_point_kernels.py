"""The compiled point kernels (kinematics.point_c, kernels.point_kernel) against the numpy
evaluators of the models (numpy_eval.to_numpy), the reference: the committed C file is the
generator's output; every Function of every mode of the shipped robots and of a generic one
has a kernel, which gives numpy's bits on random inputs (large, zeros of both signs,
infinities, NaN: NaNs compare as NaNs) and on the robot's configurations; the kernels that
cut numpy's own operations (arctan2, arccos) out run them with numpy; MMPR_KERNELS=numpy
forces numpy; a kernel of another program (another structure, a changed digest), a missing
library or numpy's sin not being libm's means numpy; the planner's rows and the verifier's
findings are the same on both paths.
"""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import Mode, Robot, kernels, point_c
from kinematics.geometry import Geometry
from kinematics import interval as iv
from kinematics.numpy_eval import to_numpy
from kinematics.symbolic import derive_mode_model

ROBOTS = {"paper": Geometry(), "other": point_c.GEOMETRIES[1], "generic": Geometry(0.53, 1.07, 0.11, 0.09, 1.03)}
MODES = tuple(Mode)
BUILT = kernels._library()[0] is not None
needs_c = pytest.mark.skipif(not BUILT, reason="kinematics._interval_kernels is not built (no C compiler)")


@pytest.fixture(autouse=True)
def _auto(monkeypatch):
    """Each test starts from MMPR_KERNELS unset (auto) and sets what it compares."""
    monkeypatch.delenv(kernels.ENV, raising=False)


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal bit for bit, except that any NaN equals any NaN (neither side specifies a NaN's
    sign or payload)."""
    a, b = np.ascontiguousarray(a, dtype=float), np.ascontiguousarray(b, dtype=float)
    na, nb = np.isnan(a), np.isnan(b)
    return a.shape == b.shape and np.array_equal(na, nb) and np.array_equal(a[~na].view(np.uint64), b[~nb].view(np.uint64))


def _random_inputs(rng, fun, n: int) -> list[np.ndarray]:
    """Inputs (n, size) of `fun`: scales from 1e-3 to 3, with exact zeros of both signs, a
    few 1e200, infinities and NaN."""
    out = []
    for i in range(fun.n_in()):
        k = fun.sparsity_in(i).numel()
        a = rng.normal(size=(n, k)) * 10.0 ** rng.uniform(-3, 0.5, (n, k))
        u = rng.random((n, k))
        a[u < 0.03] = 0.0
        a[(u >= 0.03) & (u < 0.05)] = -0.0
        a[(u >= 0.05) & (u < 0.06)] = np.nan
        a[(u >= 0.06) & (u < 0.07)] = 1e200
        a[(u >= 0.07) & (u < 0.075)] = -np.inf
        a[(u >= 0.075) & (u < 0.08)] = np.inf
        out.append(a)
    return out


def _configurations(rng, robot: Robot, mode: Mode, n: int):
    """Poses X (m, 3) near the home pose, their rho (IK, working mode +++), reachable only."""
    X = robot.home_pose(mode, 0.0) + rng.uniform(-0.25, 0.25, (n, 3))
    rho = robot.ik(mode, X)
    ok = np.isfinite(rho).all(axis=1)
    return X[ok], rho[ok]


def test_the_committed_c_file_is_the_generators_output():
    assert point_c.C_FILE.read_text() == point_c.generate(), \
        "kinematics/_point_kernels.c is stale: run python -m kinematics.point_c"


@needs_c
@pytest.mark.parametrize("robot", list(ROBOTS), ids=list(ROBOTS))
@pytest.mark.parametrize("mode", MODES)
def test_compiled_and_numpy_point_values_are_the_same_bits(robot, mode, monkeypatch):
    rng = np.random.default_rng(10 * int(mode) + len(robot))
    model = derive_mode_model(ROBOTS[robot], mode)
    X, rho = _configurations(rng, Robot(geometry=ROBOTS[robot]), mode, 400)
    assert len(X) > 100
    for name, fun in model.functions.items():
        evaluate = to_numpy(fun)
        assert kernels.point_kernel(fun) is not None, (robot, int(mode), name)
        args = [[X, rho] if fun.n_in() == 2 else [rho] if fun.name_in(0) == "rho" else [X]][0]
        if name == "ik":
            args = [X, np.broadcast_to(np.array([1.0, -1.0, 1.0]), X.shape)]
        for inputs in (_random_inputs(rng, fun, 2000), args, [a[:1] for a in args]):
            monkeypatch.setenv(kernels.ENV, "numpy")
            want = evaluate(*inputs)
            monkeypatch.setenv(kernels.ENV, "c")
            got = evaluate(*inputs)
            assert all(_same_bits(g, w) for g, w in zip(got, want)), (robot, int(mode), name)


@needs_c
@pytest.mark.parametrize("mode", MODES[1:])
def test_numpys_own_operations_stay_numpys_between_c_stages(mode):
    """dk_solve in modes 2-4 takes arctan2 and arccos (numpy's SIMD code may round otherwise
    than libm): they are not in the C, which is cut into stages around them."""
    fun = derive_mode_model(Geometry(), mode).functions["dk_solve"]
    p = point_c.plan(fun)
    ufuncs = sorted({u for stage in p.foreign for _, u, _ in stage})
    assert p.n_stages >= 2 and ufuncs == ["np.arccos", "np.arctan2"]
    assert "atan2" not in p.source and "acos" not in p.source
    # the multi-stage path on one point, and on batches of several chunks (kernels.CHUNK)
    rng = np.random.default_rng(int(mode))
    for n in (1, 5000, 2 * kernels.CHUNK):
        rho = rng.uniform(-0.5, 1.8, (n, 3))
        evaluate = to_numpy(fun)
        run = kernels.point_kernel(fun)
        got = [np.zeros((n, fun.sparsity_out(j).numel())) for j in range(fun.n_out())]
        run(n, [np.ascontiguousarray(rho)], got)
        want = [w.reshape(n, -1) for w in (_reference(evaluate, rho))]
        assert all(_same_bits(g, w) for g, w in zip(got, want))
        assert np.isfinite(got[0]).any()  # some real solutions: the branches after the cut ran


def _reference(evaluate, *inputs):
    """`evaluate` with MMPR_KERNELS=numpy (the reference), whatever the environment was."""
    import os

    old = os.environ.get(kernels.ENV)
    os.environ[kernels.ENV] = "numpy"
    try:
        return evaluate(*inputs)
    finally:
        if old is None:
            del os.environ[kernels.ENV]
        else:
            os.environ[kernels.ENV] = old


@needs_c
def test_mmpr_kernels_numpy_does_not_call_the_kernels(monkeypatch):
    fun = derive_mode_model(Geometry(), Mode(2)).functions["F"]
    evaluate = to_numpy(fun)
    calls = []
    real = kernels.point_kernel(fun)
    monkeypatch.setattr(kernels, "point_kernel", lambda f, plan=None: (calls.append(f), real)[1])
    monkeypatch.setenv(kernels.ENV, "numpy")
    evaluate(np.zeros((3, 3)), np.ones((3, 3)))
    assert calls == []
    monkeypatch.setenv(kernels.ENV, "auto")
    evaluate(np.zeros((3, 3)), np.ones((3, 3)))
    assert len(calls) == 1


@needs_c
def test_a_program_of_another_structure_or_digest_has_no_kernel():
    # d1 / 2 = d3 puts leg 2's guide on the axis: CasADi drops terms, another program
    special = derive_mode_model(Geometry(d1=0.2, d2=1.0, d3=0.1, d4=0.1, l=1.0), Mode(1)).functions["F"]
    assert kernels.point_kernel(special) is None
    rng = np.random.default_rng(0)
    X, rho = rng.uniform(-0.3, 0.3, (50, 3)), rng.uniform(0, 1, (50, 3))
    assert _same_bits(to_numpy(special)(X, rho)[0], _reference(to_numpy(special), X, rho)[0])  # numpy evaluates it
    fun = derive_mode_model(Geometry(), Mode(1)).functions["F"]
    p = point_c.plan(fun)
    data = list(p.data())
    data[1] = "0" * 32  # the digest the source would have: not the compiled kernel's
    assert kernels.point_kernel(fun, tuple(data)) is None
    assert kernels.point_kernel(fun, False) is None  # known to have no point form
    assert kernels.point_kernel(fun, p.data()) is not None


@needs_c
def test_the_digest_is_the_source_and_excludes_the_lengths():
    a = point_c.plan(derive_mode_model(Geometry(0.53, 1.07, 0.11, 0.09, 1.03), Mode(3)).functions["jacobians"])
    b = point_c.plan(derive_mode_model(Geometry(0.7, 0.9, 0.13, 0.05, 1.2), Mode(3)).functions["jacobians"])
    assert a.digest == b.digest and a.source == b.source and a.consts != b.consts
    assert not any(x.hex() in a.source for x in a.consts if x not in (0.0, 1.0, 2.0))


def test_without_the_library_auto_uses_numpy_and_c_is_an_error(monkeypatch):
    fun = derive_mode_model(Geometry(), Mode(2)).functions["det_a"]
    monkeypatch.setattr(kernels, "_library", lambda: (None, "kinematics._interval_kernels is not built"))
    assert kernels.point_kernel(fun) is None
    X, rho = np.zeros((2, 3)), np.ones((2, 3))
    assert _same_bits(to_numpy(fun)(X, rho)[0], _reference(to_numpy(fun), X, rho)[0])
    monkeypatch.setenv(kernels.ENV, "c")
    with pytest.raises(kernels.KernelsUnavailable, match="MMPR_KERNELS=c.*not built"):
        to_numpy(fun)(X, rho)


@needs_c
def test_a_kernel_calling_sin_is_refused_where_numpys_sin_is_not_libms(monkeypatch):
    model = derive_mode_model(Geometry(), Mode(2))
    monkeypatch.setattr(iv, "numpy_trig_is_libm", lambda: False)
    assert point_c.plan(model.functions["F"]).trig and kernels.point_kernel(model.functions["F"]) is None
    assert not point_c.plan(model.functions["dk_circles"]).trig
    assert kernels.point_kernel(model.functions["dk_circles"]) is not None


@needs_c
def test_a_cached_model_carries_its_kernels_plans(tmp_path, monkeypatch):
    from kinematics import model_cache

    monkeypatch.setenv("MMPR_CACHE_DIR", str(tmp_path))
    geometry = Geometry(0.7, 0.9, 0.13, 0.05, 1.2)
    derived = model_cache.load_or_derive(geometry, Mode(4))  # derives and writes the entry
    cached = model_cache.load_or_derive(geometry, Mode(4))  # reads it
    assert cached is not derived
    calls = []
    real = kernels.point_kernel
    monkeypatch.setattr(kernels, "point_kernel", lambda f, plan=None: (calls.append(plan), real(f, plan))[1])
    rho = np.array([[0.9, 0.8, 0.85]])
    for a, b in zip(cached.numpy["dk_solve"](rho), _reference(derived.numpy["dk_solve"], rho)):
        assert _same_bits(a, b)
    assert calls == [point_c.plan(derived.functions["dk_solve"]).data()]


@needs_c
@pytest.mark.parametrize("problem", ["m2-random-00", "x13-00"])
def test_the_rows_and_the_verifiers_findings_are_the_same_on_both_paths(problem, monkeypatch):
    from pathlib import Path

    from planner import PlannerOptions, plan
    from planner.checks.verification import verify_trajectory
    from planner.edge.scenario import Scenario

    path = Path(__file__).resolve().parents[2] / "benchmarks" / "problems" / f"{problem}.yaml"
    results = {}
    for choice in ("numpy", "c"):
        monkeypatch.setenv(kernels.ENV, choice)
        robot, request = Scenario.from_yaml(path).to_request()
        p = plan(robot, request, PlannerOptions(certify=False))
        rows = p.trajectory(1e-3)
        v = verify_trajectory(robot, request, rows)
        results[choice] = (rows.table(), [(x.check, x.segment, x.t, x.value, x.detail) for x in v.violations],
                           [(s.min_det_a, s.min_det_b, s.max_ratio, s.max_residual, s.samples) for s in v.segments])
    (t_n, v_n, s_n), (t_c, v_c, s_c) = results["numpy"], results["c"]
    assert _same_bits(t_c, t_n) and v_c == v_n and s_c == s_n and len(s_n) > 0


@pytest.mark.parametrize("mode", MODES[1:])
def test_a_repeated_pure_operation_is_done_once(mode):
    """The graph has a sin(alpha) and a cos(alpha) per rotated leg; the kernel calls each once
    (the same bits: `test_compiled_and_numpy_point_values_are_the_same_bits`)."""
    fun = derive_mode_model(Geometry(), mode).functions["det_a"]
    source = point_c.plan(fun).source
    n_trig = sum(1 for k in range(fun.n_instructions()) if fun.instruction_id(k) in point_c.TRIG)
    assert n_trig == 4 and source.count("pt_sin(") == 1 and source.count("pt_cos(") == 1


def test_a_library_older_than_the_point_kernels_is_stale(monkeypatch):
    """A library built before the point kernels (here libm: no kernel, no marker) means numpy
    with a warning, and an error with MMPR_KERNELS=c."""
    import ctypes
    import ctypes.util

    fun = derive_mode_model(Geometry(), Mode(1)).functions["F"]
    monkeypatch.setattr(kernels, "_library", lambda: (ctypes.CDLL(ctypes.util.find_library("m")), ""))
    monkeypatch.setattr(kernels, "_WARNED", set())
    with pytest.warns(RuntimeWarning, match="no point kernels"):
        assert kernels.point_kernel(fun) is None
    monkeypatch.setenv(kernels.ENV, "c")
    with pytest.raises(kernels.KernelsUnavailable, match="no point kernels"):
        kernels.point_kernel(fun)


@needs_c
def test_leading_shapes_broadcast_alike_on_both_paths(monkeypatch):
    """Batches of any leading shape, broadcast between the inputs, non-contiguous views and
    integer arrays: the same shapes and bits from both paths."""
    model = derive_mode_model(Geometry(), Mode(3))
    rng = np.random.default_rng(7)
    X = rng.uniform(-0.2, 0.2, (4, 5, 3))
    rho = rng.uniform(0.5, 1.5, (5, 3))
    wide = rng.uniform(0.5, 1.5, (5, 6))[:, ::2]  # a strided view
    cases = [("det_b_factors", (X, rho)), ("jacobians", (X[0], wide)), ("F", (X[:, 0], rho[0])),
             ("ik", (X, np.array([1, -1, 1]))), ("dk_solve", (rho[None],))]
    for name, args in cases:
        evaluate = to_numpy(model.functions[name])
        monkeypatch.setenv(kernels.ENV, "numpy")
        want = evaluate(*args)
        monkeypatch.setenv(kernels.ENV, "c")
        got = evaluate(*args)
        assert all(g.shape == w.shape and _same_bits(g, w) for g, w in zip(got, want)), name
