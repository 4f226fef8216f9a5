"""`planner.checks.certificate_file`: the tiles `certify_segment(record=True)` keeps, the
certificate of a CSV's rows (`certificate_of`) and its search-free re-check (`recheck`).

The command-line side (the file written and read, tampered files rejected): tests/commands/
test_certificate_cli.py. Here: what the re-check refuses that a file cannot express (rows that
are no motion, a dwell that moves, rows that do not chain, pose bounds), that recording the
tiles changes no certificate, and that the compiled and the numpy re-check agree."""

from __future__ import annotations

import hashlib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from kinematics import kernels
from planner import plan
from planner.checks import certificate_file as cf
from planner.checks.certify import certify_segment
from planner.checks.verification import verify_trajectory
from planner.edge.certificate_json import certificate_json_bytes
from planner.edge.csv_file import csv_bytes
from planner.edge.scenario import Scenario
from planner.model.properties import Check

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"
bites_recheck = pytest.mark.bites_recheck  # fails when the re-check accepts every file (tests/conftest.py)


@pytest.fixture(scope="module")
def switch():
    """mode2-to-mode3 (a switch between two segments): robot, request, rows, their verification
    with tiles, the certificate and the rows' digest."""
    scenario = Scenario.from_yaml(SCENARIOS / "mode2-to-mode3.yaml")
    robot, request = scenario.to_request()
    result = plan(robot, request)
    traj = result.trajectory(scenario.output.dt)
    ver = verify_trajectory(robot, result.request, traj, certify=True, dt=scenario.output.dt, tiles=True)
    digest = hashlib.sha256(csv_bytes(traj)).hexdigest()
    cert = cf.certificate_of(robot, result.request, traj, ver, csv_sha256=digest)
    return robot, result.request, traj, ver, cert, digest


def _recheck(switch, traj=None, cert=None, request=None):
    robot, req, rows, _, c, _ = switch
    rows = rows if traj is None else traj
    c = c if cert is None else cert
    digest = hashlib.sha256(csv_bytes(rows)).hexdigest()
    return cf.recheck(robot, req if request is None else request, rows, replace(c, csv_sha256=digest),
                      csv_sha256=digest)


def test_the_certificate_of_the_rows_holds(switch):
    robot, req, traj, ver, cert, digest = switch
    assert cf.recheck(robot, req, traj, cert, csv_sha256=digest) is None
    assert [int(s.mode) for s in cert.segments] == [2, 3]
    for sc, verdict in zip(cert.segments, ver.segments):
        assert sc.min_det_a == verdict.certificate.min_det_a >= sc.eps_a
        assert sc.min_det_a == pytest.approx(float(np.min(sc.tiles.bounds[Check.DET_A_MARGIN])), rel=0, abs=0)


def test_recording_the_tiles_changes_nothing_else(switch):
    """certify_segment with record=True proves the same, on the same boxes, and its tiles tile the
    segment: sorted, contiguous to the bit, from its first knot to its last."""
    robot, req, traj, ver, cert, _ = switch
    from planner.checks.verification import Context, rows_to_motion
    ctx = Context.of(robot, req)
    motion = rows_to_motion(ctx, traj, [])[0]
    seg = motion.segments[0]
    args = dict(sign_f=cert.segments[0].sign_f, t=seg.t, rho=seg.rho, v=seg.v, a=seg.a, j_lo=seg.j, j_hi=seg.j,
                x_knots=seg.X, eps_a=ctx.eps_a[seg.mode], eps_b=ctx.eps_b[seg.mode])
    plain = certify_segment(robot, seg.mode, ctx.sigma, **args)
    kept = certify_segment(robot, seg.mode, ctx.sigma, record=True, **args)
    assert plain.tiles is None and kept.tiles is not None
    assert (plain.certified, plain.min_det_a, plain.min_det_b, plain.boxes) == \
           (kept.certified, kept.min_det_a, kept.min_det_b, kept.boxes)
    T = kept.tiles
    h = np.diff(seg.t)
    assert T.piece[0] == 0 and T.s0[0] == 0.0 and T.piece[-1] == seg.N - 1 and T.s1[-1] == h[-1]
    same = T.piece[1:] == T.piece[:-1]
    assert np.all(np.where(same, T.s0[1:] == T.s1[:-1], (T.s1[:-1] == h[T.piece[:-1]]) & (T.s0[1:] == 0.0)))
    assert np.all((T.pose_lo >= T.centre - T.radius) & (T.pose_hi <= T.centre + T.radius))
    assert T.junction_centre.shape == (T.piece.size + 1, 3)


@bites_recheck
def test_rows_that_do_not_chain_are_refused(switch):
    traj = switch[2]
    rho = traj.rho.copy()
    rho[100, 0] += 1e-6  # 1000 x the rounding allowed: the cubic of row 99 does not end there
    f = _recheck(switch, traj=replace(traj, rho=rho))
    assert f is not None and f.prop == "continuity" and f.segment == 0 and "row 99" in f.detail


@bites_recheck
def test_a_dwell_that_moves_is_refused(switch):
    traj = switch[2]
    runs = cf.segment_rows(traj)
    k = (runs[0][1] + runs[1][0]) // 2  # a row inside the switch's dwell
    v = traj.v.copy()
    v[k, 1] = 1e-12
    f = _recheck(switch, traj=replace(traj, v=v))
    assert f is not None and f.prop == "dwell" and f.segment == 1, f


@bites_recheck
def test_rows_that_are_no_motion_are_refused(switch):
    traj = switch[2]
    lock = traj.lock_change.copy()
    lock[0] = 1  # the first row cannot be a lock change
    f = _recheck(switch, traj=replace(traj, lock_change=lock))
    assert f is not None and f.prop == "rows" and f.segment is None


@bites_recheck
def test_negative_uncertainty_is_refused(switch):
    f = _recheck(switch, cert=replace(switch[4], tracking=-1e-9))
    assert f is not None and f.prop == "uncertainty"


@bites_recheck
def test_tiles_without_a_row_of_bounds_are_refused(switch):
    cert = switch[4]
    sc = cert.segments[0]
    bounds = {k: v for k, v in sc.tiles.bounds.items() if k is not Check.ASPECT}
    tiles = replace(sc.tiles, bounds=bounds)
    f = _recheck(switch, cert=replace(cert, segments=(replace(sc, tiles=tiles),) + cert.segments[1:]))
    assert f is not None and f.prop is Check.ASPECT and "no bounds" in f.detail


@bites_recheck
def test_pose_bounds_the_boxes_leave_are_refused(switch):
    """The scenario's pose bounds tightened below the motion's largest x in mode 2: the boxes
    are not inside them."""
    robot, req, _, _, cert, _ = switch
    T = cert.segments[0].tiles
    ix = robot.model(2).spec.coords.index("x")
    top = float(T.pose_hi[:, ix].max())
    f = _recheck(switch, request=replace(req, pose_bounds={"x": (-10.0, top - 1e-3)}))
    assert f is not None and f.prop == "pose bounds" and f.segment == 0 and f.tile is not None


def test_certificate_of_wants_a_certified_verification_with_tiles(switch):
    robot, req, traj, _, _, digest = switch
    unproved = verify_trajectory(robot, req, traj, certify=False)
    with pytest.raises(ValueError, match="not certified"):
        cf.certificate_of(robot, req, traj, unproved, csv_sha256=digest)
    without = verify_trajectory(robot, req, traj, certify=True)
    with pytest.raises(ValueError, match="no boxes"):
        cf.certificate_of(robot, req, traj, without, csv_sha256=digest)


def test_a_certificate_with_a_non_finite_number_is_not_written(switch):
    cert = switch[4]
    sc = cert.segments[0]
    bounds = dict(sc.tiles.bounds)
    bounds[Check.DET_A_MARGIN] = np.where(np.arange(sc.tiles.piece.size) == 3, np.inf, bounds[Check.DET_A_MARGIN])
    bad = replace(cert, segments=(replace(sc, tiles=replace(sc.tiles, bounds=bounds)),) + cert.segments[1:])
    with pytest.raises(ValueError, match="not finite"):
        certificate_json_bytes(bad)


def test_the_numpy_and_the_compiled_recheck_agree(switch, monkeypatch):
    """The re-check's Krawczyk iterations, compiled (the kernel with the lengths as intervals)
    and in numpy: the same decisions and the same bits, nominal and with uncertain lengths."""
    if kernels.backend() != "c":
        pytest.skip("the compiled interval kernels are not built")
    robot, _, _, _, cert, _ = switch
    model = robot.model(2)
    T = cert.segments[0].tiles
    g = np.asarray(robot.geometry.lengths(), float)
    from kinematics.krawczyk import jacobian_inverse
    Y = jacobian_inverse(model, T.centre, 0.5 * (T.rho_lo + T.rho_hi))
    box = (T.centre - T.radius, T.centre + T.radius)
    for lengths in ((g, g), (g - 1e-7, g + 1e-7), (g - 1e-2, g + 1e-2)):
        compiled = cf._krawczyk(model, lengths, T.rho_lo, T.rho_hi, T.centre, *box, Y)
        monkeypatch.setenv(kernels.ENV, "numpy")
        numpy = cf._krawczyk(model, lengths, T.rho_lo, T.rho_hi, T.centre, *box, Y)
        monkeypatch.delenv(kernels.ENV)
        for x, y in zip(compiled, numpy):
            assert np.array_equal(x, y)
    assert compiled[0].sum() < T.piece.size  # 1 % of the lengths: not every box is proved
    assert _recheck(switch) is None
    monkeypatch.setenv(kernels.ENV, "numpy")
    assert _recheck(switch) is None


def test_uncertain_lengths_widen_the_krawczyk_enclosures(switch):
    """kernels.krawczyk_kernel(lengths=...): the geometry's lengths as degenerate intervals give
    the default's bits; wider intervals, enclosures that contain those."""
    if kernels.backend() != "c":
        pytest.skip("the compiled interval kernels are not built")
    robot, _, _, _, cert, _ = switch
    model = robot.model(2)
    T = cert.segments[0].tiles
    from kinematics.krawczyk import jacobian_inverse
    Y = jacobian_inverse(model, T.centre, 0.5 * (T.rho_lo + T.rho_hi))
    g = np.asarray(robot.geometry.lengths(), float)
    Xl, Xh = T.centre - T.radius, T.centre + T.radius

    def run(lengths):
        return kernels.krawczyk_kernel(model, lengths)(model, T.rho_lo, T.rho_hi, T.centre, Xl, Xh, Y, 3,
                                                       None, None, None)
    base, same, wide = run(None), run((g, g)), run((g - 1e-9, g + 1e-9))
    for x, y in zip(base[:3], same[:3]):
        assert np.array_equal(x, y)
    ok = base[0] & wide[0]
    assert ok.any()
    assert np.all(wide[1][ok] <= base[1][ok]) and np.all(wide[2][ok] >= base[2][ok])
    assert np.any((wide[1][ok] < base[1][ok]) | (wide[2][ok] > base[2][ok]))
    with pytest.raises(ValueError, match="lengths"):
        kernels.krawczyk_kernel(model, (g[:4], g))


def test_the_bounds_with_uncertain_lengths(switch, monkeypatch):
    """The re-check's bounds (`certificate_file._bounds`) with the lengths as intervals: the
    geometry's lengths as degenerate intervals give the certificate's own bounds, to the bit;
    wider intervals, lower bounds no higher; compiled and numpy the same bits."""
    robot, _, _, _, cert, _ = switch
    sc = cert.segments[0]
    T = sc.tiles
    g = np.asarray(robot.geometry.lengths(), float)
    boxes = (T.pose_lo, T.pose_hi, T.rho_lo, T.rho_hi, sc.sigma, sc.sign_f)
    nominal = cf._bounds(sc.mode, (g, g), *boxes)
    for check, stored in T.bounds.items():
        assert np.array_equal(nominal[check], stored), check
    wide = cf._bounds(sc.mode, (g - 1e-6, g + 1e-6), *boxes)
    monkeypatch.setenv(kernels.ENV, "numpy")
    wide_numpy = cf._bounds(sc.mode, (g - 1e-6, g + 1e-6), *boxes)
    for check in nominal:
        assert np.all(wide[check] <= nominal[check]) and np.any(wide[check] < nominal[check]), check
        assert np.array_equal(wide[check], wide_numpy[check]), check


def _widened(cert, delta: float, e: float, slack: float):
    """The certificate's boxes as a producer under uncertainty would give them: the lengths known
    to +-delta, rho played within e; every rho box and pose enclosure widened by `slack`, the
    stored bounds lowered by a thousandth of themselves (they stay far above the margins here)."""
    segments = []
    for sc in cert.segments:
        T = sc.tiles
        bounds = {k: v - 1e-3 * np.abs(v) for k, v in T.bounds.items()}
        tiles = replace(T, rho_lo=T.rho_lo - slack, rho_hi=T.rho_hi + slack, pose_lo=T.pose_lo - slack,
                        pose_hi=T.pose_hi + slack, bounds=bounds)
        segments.append(replace(sc, tiles=tiles, min_det_a=float(np.min(bounds[Check.DET_A_MARGIN])),
                                min_det_b=float(np.min(bounds[Check.DET_B_MARGIN])),
                                min_factor=bounds[Check.ASPECT].min(axis=0)))
    return replace(cert, halfwidth=np.full(5, delta), tracking=e, segments=tuple(segments))


@bites_recheck
def test_a_certificate_under_uncertainty_is_rechecked_under_it(switch):
    """With half-widths of the lengths and a tracking bound in the file, the re-check evaluates
    every box with the lengths as intervals and rho widened: boxes wide enough for them hold, the
    same boxes with a much larger uncertainty do not."""
    cert = switch[4]
    held = _widened(cert, delta=1e-12, e=1e-12, slack=1e-9)
    assert _recheck(switch, cert=held) is None
    f = _recheck(switch, cert=replace(held, tracking=1e-7))  # more than the slack of the rho boxes
    assert f is not None and f.prop == "rho box", f
    f = _recheck(switch, cert=replace(held, halfwidth=np.full(5, 1e-4)))
    assert f is not None and f.prop in ("pose", *(str(c) for c in Check)), f


def _asking(request, geometry, tracking):
    """The request, asking for a certificate under an uncertainty (as requests with an
    `uncertainty` field do: geometry (5,) half-widths, tracking)."""
    from types import SimpleNamespace
    asking = replace(request)
    object.__setattr__(asking, "uncertainty", SimpleNamespace(geometry=tuple(geometry), tracking=tracking))
    return asking


@bites_recheck
def test_a_certificate_for_less_uncertainty_than_the_scenario_asks_is_refused(switch):
    robot, req, traj, ver, cert, digest = switch
    held = _widened(cert, delta=1e-12, e=1e-12, slack=1e-9)
    assert _recheck(switch, cert=held, request=_asking(req, (1e-12,) * 5, 1e-12)) is None
    f = _recheck(switch, cert=held, request=_asking(req, (1e-12,) * 5, 1e-11))
    assert f is not None and f.prop == "uncertainty" and "less than the scenario's" in f.detail
    f = _recheck(switch, cert=held, request=_asking(req, (0, 0, 0, 0, 1e-11), 0.0))
    assert f is not None and f.prop == "uncertainty"
    # the producer writes what the request asks for
    written = cf.certificate_of(robot, _asking(req, (1e-12,) * 5, 2e-12), traj, ver, csv_sha256=digest)
    assert written.halfwidth.tolist() == [1e-12] * 5 and written.tracking == 2e-12
