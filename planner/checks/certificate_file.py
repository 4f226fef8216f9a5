"""The certificate as data anyone can re-check: the boxes that tile a CSV's time, and their re-check.

`mmpr-plan --certificate FILE.json` writes what `planner.checks.certify` proved about the
rows it writes (`certificate_of`), and `mmpr-verify SCENARIO CSV --certificate FILE.json`
re-checks it (`recheck`) without any search: no bisection, no Newton, no Ruckig, no NLP. The
file's format and what the re-check proves: docs/certificate.md. The JSON itself is read and
written at the edge (`planner.edge.certificate_json`); here are the named types and the checks.

For each segment (a run of rows: `verification.rows_to_motion`, the controller contract) and
each of its tiles (a time box [s0, s1] of one piece, the cubic from a row to the next), the
re-check recomputes, in outward-rounded interval arithmetic with the robot's lengths as
intervals [nominal - delta, nominal + delta] (`CertificateFile.halfwidth`) and rho widened by
the tracking bound e:

1. the enclosure of the CSV's cubic over the time box: it must lie inside the tile's rho box;
2. Krawczyk's test along the cubic (the mean-value form): on the tile's pose enclosure, one
   iteration, K inside its interior proving one pose there for every rho(t) of the tile; where
   that fails, on the producer's box (centre +- radius), three iterations, whose enclosure must
   lie inside the tile's;
3. the lower bound of every row of `KINEMATIC_BOUNDS` on the tile's boxes: each must be at least
   the tile's stored bound, and the stored bounds must prove the margins (det A factors and
   B_ii of the right signs, s_A det A >= eps_a, |det B| >= eps_b); the pose enclosure inside
   the scenario's pose bounds;
4. that the tiles tile [0, T] of the segment: sorted, contiguous (the end of one is the start
   of the next, to the bit), from the first row to the last;
5. the junctions: at every common instant, Krawczyk's test on the junction's box, whose
   enclosure lies in the boxes where both neighbours' poses were proved unique (or theirs in
   its), so that the poses of the tiles are one continuous DK branch;
6. the rows inside the boxes: each row's rho in the tile that starts at it, its pose in that
   tile's enclosure (so the branch is the CSV's); the rows chained by their cubics; the dwell
   of a switch one state at rest; the CSV's digest, the robot, the working mode, the margins,
   each segment's mode and its aspect (the signs of det A's factors at its first row).

A failure is a `Failure` naming the segment, the tile (index and time interval) and the
property.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from kinematics import Mode, Robot, as_mode, wrap
from kinematics import interval as iv
from kinematics.cubic import rho_at, rho_range, velocity_range
from kinematics.kernels import parametric_interval
from kinematics.krawczyk import jacobian_inverse, krawczyk_iterations

from planner.checks.certify import STATE_TOL, Tiles, _inside_bounds
from planner.checks.verification import Context, mode_pose_bounds, rows_to_motion
from planner.model.properties import KINEMATIC_BOUNDS, Check, Sign, bound_values, kinematic_bound_name
from planner.model.trajectory import Trajectory

FORMAT = "mmpr-certificate"
"""The file's `format` field."""
VERSION = 1
"""The file's `version` field (a reader refuses others)."""
LENGTHS = ("d1", "d2", "d3", "d4", "l")
"""The robot's lengths, in the order of `Geometry.lengths()`."""
KRAWCZYK_ITERATIONS = 3
"""Krawczyk iterations of the re-check (the producer's, `krawczyk.enclose_pose`)."""
ROW_POSE_TOL = 1e-9
"""How far (x l; rad for the angle) a row's pose column may lie outside its tile's pose
enclosure: the column is the DK rounded to doubles, the enclosure a proof."""


class Part(StrEnum):
    """What the re-check found false, besides a row of `KINEMATIC_BOUNDS` (whose `Check` names
    it, as it names the segment's aspect and working mode): docs/certificate.md, "What the
    re-check does"."""

    ROBOT = "robot"
    CSV = "csv"
    UNCERTAINTY = "uncertainty"
    ROWS = "rows"
    SEGMENTS = "segments"
    SEGMENT = "segment"
    MARGINS = "margins"
    TILING = "tiling"
    CONTINUITY = "continuity"
    RHO_BOX = "rho box"
    POSE = "pose"
    POSE_BOUNDS = "pose bounds"
    JUNCTION = "junction"
    DWELL = "dwell"


@dataclass(frozen=True)
class SegmentCertificate:
    """One segment's part of the file. index: the segment's number in the CSV (its run of rows);
    mode; sigma (3,): the working mode; sign_f (k,): the aspect (det A factor signs); eps_a,
    eps_b: the margins proved; t0, t1 (s): the segment's motion in the CSV's time (rows
    `first_row` to `last_row`, included); min_det_a, min_det_b, min_factor (k,): the certified
    lower bounds over the segment; tiles: the boxes (`certify.Tiles`)."""

    index: int
    mode: Mode
    sigma: np.ndarray
    sign_f: np.ndarray
    eps_a: float
    eps_b: float
    t0: float
    t1: float
    first_row: int
    last_row: int
    min_det_a: float
    min_det_b: float
    min_factor: np.ndarray
    tiles: Tiles


@dataclass(frozen=True)
class CertificateFile:
    """The whole certificate: lengths (5,) of the robot (d1, d2, d3, d4, l, its unit);
    halfwidth (5,): how far each real length may be from them (0: the nominal robot); tracking
    (length unit): how far the played rho may be from the CSV's cubic; csv_sha256 and csv_rows:
    the CSV certified; segments: one per run of rows."""

    lengths: np.ndarray
    halfwidth: np.ndarray
    tracking: float
    csv_sha256: str
    csv_rows: int
    segments: tuple[SegmentCertificate, ...]

    @property
    def tiles(self) -> int:
        return sum(s.tiles.piece.size for s in self.segments)


@dataclass(frozen=True)
class Failure:
    """Why a certificate does not hold: the segment (None: the whole file), the tile (index in
    the segment, None: the segment) and its time interval (t0, t1) (s, the CSV's time), the
    property (a `Part`, or the `Check` of a row of `KINEMATIC_BOUNDS`, of the aspect or of the
    working mode) and the detail."""

    segment: int | None
    tile: int | None
    time: tuple[float, float] | None
    prop: Part | Check
    detail: str

    def __str__(self) -> str:
        where = "certificate" if self.segment is None else f"segment {self.segment}"
        if self.tile is not None:
            where += f", tile {self.tile}"
        if self.time is not None:
            where += f" (t = {self.time[0]:.9g} .. {self.time[1]:.9g} s)"
        return f"{where}: {self.prop}: {self.detail}"


class CertificateInvalid(Exception):
    """Raised inside the re-check with the first `Failure`."""

    def __init__(self, failure: Failure):
        super().__init__(str(failure))
        self.failure = failure


# -- producing ----------------------------------------------------------------------------------------
def segment_rows(traj: Trajectory) -> list[tuple[int, int]]:
    """(first row, last row) of each segment's motion, as `verification.rows_to_motion` cuts them:
    from the segment's last lock_change row (or its first row) to the next segment's first row
    (the last row for the last segment), included."""
    seg = np.asarray(traj.segment, dtype=int)
    lock = np.asarray(traj.lock_change, dtype=int)
    n = seg.size
    first = np.concatenate([[0], np.flatnonzero(np.diff(seg)) + 1]) if n else np.zeros(0, int)
    out = []
    for s, r0 in enumerate(first):
        r_end = int(first[s + 1]) if s + 1 < len(first) else n - 1
        run = int(r0)
        while run + 1 < r_end and lock[run + 1]:
            run += 1
        out.append((run, r_end))
    return out


def _asked(request) -> tuple[np.ndarray, float]:
    """The uncertainty a request asks its certificate for (`PlanRequest.uncertainty`):
    (half-widths (5,), tracking), zeros when it has none."""
    u = request.uncertainty
    if u is None:
        return np.zeros(5), 0.0
    return np.asarray(u.geometry, float), float(u.tracking)


def certificate_of(robot: Robot, request, traj: Trajectory, verification, *, csv_sha256: str,
                   halfwidth=None, tracking: float | None = None) -> CertificateFile:
    """The certificate file of the rows `traj` from their verification (`verify_trajectory(robot,
    request, traj, certify=True, tiles=True)` on these very rows). ValueError when it is not
    certified or a segment kept no boxes. csv_sha256: the hex SHA-256 of the CSV's bytes;
    halfwidth (5,) (length unit) and tracking (length unit): the uncertainty the boxes were
    proved under; by default the request's (`request.uncertainty`, where requests have one),
    else 0 (the nominal robot and the CSV's own cubics)."""
    if not verification.certified:
        raise ValueError("verification: not certified, so there is no certificate to write")
    ctx = Context.of(robot, request)
    runs = segment_rows(traj)
    if len(runs) != len(verification.segments):
        raise ValueError(f"verification: {len(verification.segments)} segments, the rows have {len(runs)}")
    segments = []
    for s, ((r0, r1), verdict) in enumerate(zip(runs, verification.segments)):
        cert = verdict.certificate
        if cert.tiles is None:
            raise ValueError(f"verification: segment {s} has no boxes (certify with tiles=True; a segment "
                             "of one row has none)")
        mode = as_mode(verdict.mode)
        X = robot.from_full(mode, traj.pose[r0:r0 + 1], tol=np.inf)
        sign_f = np.sign(robot.det_a_factors(mode, X, traj.rho[r0:r0 + 1])[0])
        segments.append(SegmentCertificate(
            index=s, mode=mode, sigma=np.asarray(ctx.sigma, float), sign_f=sign_f, eps_a=float(ctx.eps_a[mode]),
            eps_b=float(ctx.eps_b[mode]), t0=float(traj.t[r0]), t1=float(traj.t[r1]), first_row=r0, last_row=r1,
            min_det_a=cert.min_det_a, min_det_b=cert.min_det_b, min_factor=np.asarray(cert.min_factor, float),
            tiles=cert.tiles))
    asked_hw, asked_e = _asked(request)
    hw = asked_hw if halfwidth is None else np.asarray(halfwidth, float)
    e = asked_e if tracking is None else float(tracking)
    return CertificateFile(np.asarray(robot.geometry.lengths(), float), hw, e, csv_sha256,
                           len(traj), tuple(segments))


# -- the re-check ---------------------------------------------------------------------------------------
def _widen(lo, hi, e):
    """[lo - e, hi + e] rounded outward; e = 0 leaves the bits (a rounding would widen them)."""
    e = np.asarray(e, float)
    if not np.any(e > 0):
        return lo, hi
    return np.where(e > 0, iv.down(lo - e), lo), np.where(e > 0, iv.up(hi + e), hi)


def _krawczyk(model, g, rho_lo, rho_hi, xc, Xl, Xh, Y, path=None, iterations: int = KRAWCZYK_ITERATIONS):
    """Krawczyk's operator iterated on the pose boxes [Xl, Xh] (n, 3) around the points xc (n, 3)
    inside them, with the point matrices Y (n, 3, 3) and the lengths g = (lo, hi) (5,) each:
    (proved (n,), enclosure lo, hi (n, 3)). path: (rho_mid lo, hi, velocity lo, hi, half time
    (n,)) for the mean-value form along the motion, else F over the box of rho. model: the
    mode's `ModeModel`. The producer's iterations (`kinematics.krawczyk.krawczyk_iterations`:
    compiled where built, else numpy, the same bits), without its Newton step or retry."""
    c = np.ascontiguousarray
    if path is None:
        mid = velocity = half = None
    else:
        ml, mh, vl, vh, half = path
        mid, velocity = (c(ml), c(mh)), (c(vl), c(vh))
    proved, Xl, Xh, _ = krawczyk_iterations(model, c(rho_lo), c(rho_hi), c(xc), c(Xl, dtype=float),
                                            c(Xh, dtype=float), c(Y), iterations, mid, velocity, half,
                                            lengths=g)
    return proved, Xl, Xh


def _lower(lo, hi, sign):
    return np.where(sign > 0, lo, -hi)


def _bounds(mode: Mode, g, Xl, Xh, Rl, Rh, sigma, sign_f) -> dict:
    """Lower bounds of sign * quantity per row of `KINEMATIC_BOUNDS` on the boxes, lengths g =
    (lo, hi): (n, k) per factor, (n,) for a product (the larger of its direct enclosure and the
    product of its factors' bounds), as `certify._bounds` but with the lengths as intervals."""
    signs = {Sign.ASPECT: np.asarray(sign_f, float), Sign.WORKING_MODE: np.asarray(sigma, float)}
    n = Xl.shape[0]
    out: dict = {}
    for row in sorted(KINEMATIC_BOUNDS, key=lambda r: not r.per_factor):  # factors first
        sign = signs[row.sign] if row.per_factor else np.prod(signs[row.sign])
        lower = None
        if row.factors is not None:
            f = out[row.factors]
            p = f[:, 0]
            for q in range(1, f.shape[1]):
                p = iv.down(p * f[:, q])
            lower = np.where(np.all(f > 0, axis=1), p, -np.inf)
        if row.direct or lower is None:
            lo, hi = parametric_interval(mode, row.quantity)(Xl, Xh, Rl, Rh, *g)[0]
            lo, hi = lo.reshape(n, -1), hi.reshape(n, -1)
            if not row.per_factor:
                lo, hi = lo[:, 0], hi[:, 0]
            direct = _lower(lo, hi, sign)
            lower = direct if lower is None else np.maximum(direct, lower)
        out[row.check] = lower
    return out


def recheck(robot: Robot, request, traj: Trajectory, cert: CertificateFile, *, csv_sha256: str) -> Failure | None:
    """Re-check the certificate `cert` of the rows `traj` (whose CSV bytes have the SHA-256
    `csv_sha256`) against the scenario's robot and request (module doc): None when it holds,
    else the first `Failure`. No search: every box is the file's, every enclosure recomputed."""
    try:
        _recheck(robot, request, traj, cert, csv_sha256)
    except CertificateInvalid as exc:
        return exc.failure
    return None


def _fail(segment, tile, time, prop, detail):
    raise CertificateInvalid(Failure(segment, tile, time, prop, detail))


def _recheck(robot: Robot, request, traj: Trajectory, cert: CertificateFile, csv_sha256: str) -> None:
    lengths = np.asarray(robot.geometry.lengths(), float)
    if not np.array_equal(cert.lengths, lengths):
        _fail(None, None, None, Part.ROBOT, "the certificate's robot ("
              + ", ".join(f"{n} {v!r}" for n, v in zip(LENGTHS, cert.lengths)) + ") is not the scenario's ("
              + ", ".join(f"{n} {v!r}" for n, v in zip(LENGTHS, lengths)) + ")")
    if cert.csv_sha256 != csv_sha256 or cert.csv_rows != len(traj):
        _fail(None, None, None, Part.CSV, f"the certificate is of another CSV (SHA-256 {cert.csv_sha256[:16]}..., "
              f"{cert.csv_rows} rows; this one: {csv_sha256[:16]}..., {len(traj)} rows)")
    if np.any(cert.halfwidth < 0) or cert.tracking < 0:
        _fail(None, None, None, Part.UNCERTAINTY, "negative half-widths or tracking bound")
    asked_hw, asked_e = _asked(request)
    if np.any(cert.halfwidth < asked_hw) or cert.tracking < asked_e:
        _fail(None, None, None, Part.UNCERTAINTY, f"the certificate is for half-widths {cert.halfwidth.tolist()} "
              f"and tracking {cert.tracking!r}, less than the scenario's {asked_hw.tolist()} and {asked_e!r}")
    ctx = Context.of(robot, request)
    built = rows_to_motion(ctx, traj, [])
    if built is None:
        _fail(None, None, None, Part.ROWS, "the rows do not form a motion (mmpr-verify says why)")
    motion = built[0]
    runs = segment_rows(traj)
    if len(cert.segments) != len(motion.segments):
        _fail(None, None, None, Part.SEGMENTS, f"{len(cert.segments)} in the certificate, {len(motion.segments)} "
              "in the rows")
    # the lengths' box as the certificate's producer rounds it (kinematics.Uncertainty.lengths)
    g = (np.where(cert.halfwidth > 0, iv.down(lengths - cert.halfwidth), lengths),
         np.where(cert.halfwidth > 0, iv.up(lengths + cert.halfwidth), lengths))
    for s, (sc, seg, (r0, r1)) in enumerate(zip(cert.segments, motion.segments, runs)):
        _recheck_segment(robot, ctx, traj, cert, sc, seg, s, r0, r1, g)
    # between segments: a switch's dwell is one state at rest, the state the next segment's
    # first tile certifies in its mode (without a dwell the segments share their row)
    for s in range(len(runs) - 1):
        a, b = runs[s][1], runs[s + 1][0]
        if b == a:
            continue
        rows = np.arange(a, b + 1)
        same = all(np.array_equal(getattr(traj, c)[rows], np.broadcast_to(getattr(traj, c)[b], (rows.size,) +
                   getattr(traj, c)[b].shape)) for c in ("rho", "pose"))
        still = not (np.any(traj.v[rows]) or np.any(traj.a[rows]) or np.any(traj.j[rows[:-1]]))
        if not (same and still):
            _fail(s + 1, None, (float(traj.t[a]), float(traj.t[b])), Part.DWELL,
                  f"rows {a} to {b} (between the segments' motions) are not one state at rest")


def _recheck_segment(robot, ctx, traj, cert, sc: SegmentCertificate, seg, s, r0, r1, g) -> None:
    mode = as_mode(seg.mode)
    model = robot.model(mode)
    l = robot.geometry.l
    T = sc.tiles
    e = cert.tracking
    t0 = float(traj.t[r0])
    if (sc.index != s or sc.first_row != r0 or sc.last_row != r1 or sc.mode != mode
            or sc.t0 != t0 or sc.t1 != float(traj.t[r1])):
        _fail(s, None, (sc.t0, sc.t1), Part.SEGMENT, f"the certificate's segment (mode {int(sc.mode)}, rows "
              f"{sc.first_row}..{sc.last_row}) is not the rows' (mode {int(mode)}, rows {r0}..{r1})")
    if not np.array_equal(sc.sigma, ctx.sigma):
        _fail(s, None, (sc.t0, sc.t1), Check.WORKING_MODE, f"sigma {sc.sigma.tolist()} is not the scenario's "
              f"{ctx.sigma.tolist()}")
    aspect = np.sign(robot.det_a_factors(mode, seg.X[:1], seg.rho[:1])[0])
    if sc.sign_f.shape != aspect.shape or not np.array_equal(sc.sign_f, aspect):
        _fail(s, None, (sc.t0, sc.t1), Check.ASPECT, f"sign_f {sc.sign_f.tolist()} is not the det A factor signs "
              f"{aspect.tolist()} at the segment's first row")
    if not (sc.eps_a >= ctx.eps_a[mode] and sc.eps_b >= ctx.eps_b[mode]):
        _fail(s, None, (sc.t0, sc.t1), Part.MARGINS, f"eps_a {sc.eps_a!r}, eps_b {sc.eps_b!r} are below the "
              f"scenario's {ctx.eps_a[mode]!r}, {ctx.eps_b[mode]!r}")
    h = np.diff(seg.t)
    M = h.size
    n = T.piece.size
    if n == 0 or M == 0:
        _fail(s, None, (sc.t0, sc.t1), Part.TILING, "no tiles" if n == 0 else "a segment of one row has no motion")
    p, s0, s1 = T.piece, T.s0, T.s1

    def when(k):
        k = int(k)
        return (t0 + float(seg.t[p[k]] + s0[k]), t0 + float(seg.t[p[k]] + s1[k])) if 0 <= p[k] < M else None

    # 4. the tiling: sorted, contiguous to the bit, from the first row to the last
    if np.any((p < 0) | (p >= M)):
        k = int(np.argmax((p < 0) | (p >= M)))
        _fail(s, k, None, Part.TILING, f"piece {int(p[k])} does not exist (the segment has {M})")
    bad = ~(s0 < s1) | (s0 < 0) | (s1 > h[p])
    if bad.any():
        k = int(np.argmax(bad))
        _fail(s, k, when(k), Part.TILING, f"time box [{s0[k]!r}, {s1[k]!r}] is not inside its piece [0, {h[p[k]]!r}]")
    if p[0] != 0 or s0[0] != 0.0:
        _fail(s, 0, when(0), Part.TILING, f"a gap: the first tile starts at piece {int(p[0])}, {s0[0]!r} s, not "
              "at the segment's start")
    same = p[1:] == p[:-1]
    joined = np.where(same, s0[1:] == s1[:-1], (p[1:] == p[:-1] + 1) & (s1[:-1] == h[p[:-1]]) & (s0[1:] == 0.0))
    if not joined.all():
        k = int(np.argmax(~joined))
        kind = "an overlap" if same[k] and s0[k + 1] < s1[k] or p[k + 1] <= p[k] and not same[k] else "a gap"
        _fail(s, k + 1, when(k + 1), Part.TILING, f"{kind} between tiles {k} and {k + 1} (tile {k} ends at "
              f"piece {int(p[k])}, {s1[k]!r} s; tile {k + 1} starts at piece {int(p[k + 1])}, {s0[k + 1]!r} s)")
    if p[-1] != M - 1 or s1[-1] != h[M - 1]:
        _fail(s, n - 1, when(n - 1), Part.TILING, "a gap: the last tile does not end at the segment's end")
    j = seg.j
    # the data is continuous: each piece's cubic ends at the next row, to rounding
    end_l, end_h = rho_at(seg.rho[:-1], seg.v[:-1], seg.a[:-1], j, j, h)
    tol = STATE_TOL * l
    gap = np.maximum(end_l - tol - seg.rho[1:], seg.rho[1:] - end_h - tol).max(axis=1)
    if np.any(gap > 0):
        k = int(np.argmax(gap > 0))
        _fail(s, None, (t0 + float(seg.t[k]), t0 + float(seg.t[k + 1])), Part.CONTINUITY,
              f"the cubic of row {r0 + k} ends {gap[k] + tol:.3g} from the next row's rho")
    r, v, a, jj = seg.rho[p], seg.v[p], seg.a[p], j[p]
    # 1. rho over each time box, from the CSV's cubic, widened by the tracking bound
    Rl, Rh = _widen(*rho_range(r, v, a, jj, jj, s0, s1), e)
    outside = np.any((Rl < T.rho_lo) | (Rh > T.rho_hi) | ~(T.rho_lo <= T.rho_hi), axis=1)
    if outside.any():
        k = int(np.argmax(outside))
        _fail(s, k, when(k), Part.RHO_BOX, f"the CSV's motion over the tile, [{Rl[k].tolist()}, {Rh[k].tolist()}], "
              f"is not inside the tile's rho box [{T.rho_lo[k].tolist()}, {T.rho_hi[k].tolist()}]")
    # 6. the rows inside the boxes: each knot's row in the tile that starts at it
    starts = np.flatnonzero(s0 == 0.0)
    ai = model.spec.angle_index
    ptol = np.full(3, ROW_POSE_TOL * l)
    if ai is not None:
        ptol[ai] = ROW_POSE_TOL
    for rows_of, k_of, rho_slack in ((p[starts], starts, 0.0), (np.array([M]), np.array([n - 1]), STATE_TOL * l)):
        x, rho_row = seg.X[rows_of], seg.rho[rows_of]
        lo, hi = T.pose_lo[k_of], T.pose_hi[k_of]
        d = np.maximum(lo - x, x - hi)
        if ai is not None:  # the column's angle is wrapped, the boxes' are not
            d[:, ai] = np.abs(wrap(x[:, ai] - np.clip(x[:, ai], lo[:, ai], hi[:, ai])))
            d[:, ai] = np.where((x[:, ai] >= lo[:, ai]) & (x[:, ai] <= hi[:, ai]), 0.0, d[:, ai])
        off = np.any(d > ptol, axis=1) | np.any((rho_row < T.rho_lo[k_of] - rho_slack) |
                                                 (rho_row > T.rho_hi[k_of] + rho_slack), axis=1)
        if off.any():
            q = int(np.argmax(off))
            k = int(k_of[q])
            _fail(s, k, when(k), Part.ROWS, f"row {r0 + int(rows_of[q])} (rho {rho_row[q].tolist()}, pose "
                  f"{x[q].tolist()}) is not inside the tile's boxes")
    # 2. Krawczyk's test on each tile's pose box, along the cubic
    if np.any(~(T.radius > 0)):
        k = int(np.argmax(np.any(~(T.radius > 0), axis=1)))
        _fail(s, k, when(k), Part.POSE, "the pose box's radius is not positive")
    sm = 0.5 * (s0 + s1)
    ml, mh = _widen(*rho_at(r, v, a, jj, jj, sm), e)
    vl, vh = velocity_range(v, a, jj, jj, s0, s1)
    half = iv.up(np.maximum(sm - s0, s1 - sm))
    Y = jacobian_inverse(model, T.centre, 0.5 * (T.rho_lo + T.rho_hi))
    path = (ml, mh, vl, vh, half)
    # First on the enclosure itself, one iteration: K(E) inside E's interior proves one pose in
    # E for every rho(t) of the tile (most tiles; the centre must lie in E).
    centred = np.all((T.pose_lo <= T.centre) & (T.centre <= T.pose_hi) & (T.pose_lo <= T.pose_hi), axis=1)
    fast = centred & _krawczyk(model, g, T.rho_lo, T.rho_hi, T.centre, T.pose_lo, T.pose_hi, Y, path=path,
                               iterations=1)[0]
    # The others as the producer proved them: the box centre +- radius, three iterations, the
    # enclosure they give inside the tile's.
    U_lo, U_hi = iv.down(T.centre - T.radius), iv.up(T.centre + T.radius)
    unique_lo, unique_hi = np.where(fast[:, None], T.pose_lo, U_lo), np.where(fast[:, None], T.pose_hi, U_hi)
    slow = np.flatnonzero(~fast)
    if slow.size:
        sub = tuple(x[slow] for x in path)
        proved, El, Eh = _krawczyk(model, g, T.rho_lo[slow], T.rho_hi[slow], T.centre[slow], U_lo[slow], U_hi[slow],
                                   Y[slow], path=sub)
        if not proved.all():
            k = int(slow[np.argmax(~proved)])
            _fail(s, k, when(k), Part.POSE, "Krawczyk's test does not prove a unique pose in the tile's pose box "
                  f"(centre {T.centre[k].tolist()}, radius {T.radius[k].tolist()}) nor in its enclosure")
        loose = np.any((El < T.pose_lo[slow]) | (Eh > T.pose_hi[slow]), axis=1)
        if loose.any():
            q = int(np.argmax(loose))
            k = int(slow[q])
            _fail(s, k, when(k), Part.POSE, f"the pose's enclosure [{El[q].tolist()}, {Eh[q].tolist()}] is not inside "
                  f"the tile's [{T.pose_lo[k].tolist()}, {T.pose_hi[k].tolist()}]")
    # 3. the bounds on the tile's boxes, and the margins they prove
    found = _bounds(mode, g, T.pose_lo, T.pose_hi, T.rho_lo, T.rho_hi, sc.sigma, sc.sign_f)
    margin = bound_values(sc.eps_a, sc.eps_b)
    for row in KINEMATIC_BOUNDS:
        stored = np.asarray(T.bounds.get(row.check), float) if row.check in T.bounds else None
        if stored is None or stored.shape != found[row.check].shape:
            _fail(s, None, (sc.t0, sc.t1), row.check, "the tiles have no bounds of it (or of another shape)")
        low = stored.reshape(n, -1)
        raised = np.any(~(found[row.check].reshape(n, -1) >= low), axis=1)
        if raised.any():
            k = int(np.argmax(raised))
            _fail(s, k, when(k), row.check, f"the stored lower bound of {kinematic_bound_name(row)} "
                  f"{low[k].tolist()} is above the recomputed one {found[row.check].reshape(n, -1)[k].tolist()}")
        weak = np.any(~(low > 0), axis=1) if row.per_factor else ~(low[:, 0] >= margin[row.bound])
        if weak.any():
            k = int(np.argmax(weak))
            _fail(s, k, when(k), row.check, f"the lower bound {low[k].tolist()} does not prove "
                  f"{kinematic_bound_name(row, 1) if row.per_factor else kinematic_bound_name(row)} "
                  f"{'> 0' if row.per_factor else f'>= {margin[row.bound]!r}'}")
    # the segment's own claims (`certified`): no more than its tiles prove
    claims = {Check.DET_A_MARGIN: np.atleast_1d(sc.min_det_a), Check.DET_B_MARGIN: np.atleast_1d(sc.min_det_b),
              Check.ASPECT: np.asarray(sc.min_factor, float)}
    for check, claimed in claims.items():
        least = np.asarray(T.bounds[check], float).reshape(n, -1).min(axis=0)
        if claimed.shape != least.shape or not np.all(claimed <= least):
            _fail(s, None, (sc.t0, sc.t1), check, f"the segment claims {claimed.tolist()}, more than its "
                  f"tiles' least lower bounds {least.tolist()}")
    inside = _inside_bounds(T.pose_lo, T.pose_hi, mode_pose_bounds(ctx, mode), ai)
    if not inside.all():
        k = int(np.argmax(~inside))
        _fail(s, k, when(k), Part.POSE_BOUNDS, "the pose enclosure is not inside the scenario's pose bounds")
    # 5. the junctions: the same solution on both sides of every common instant
    _recheck_junctions(model, g, e, sc, seg, s, t0, when, unique_lo, unique_hi)


def _recheck_junctions(model, g, e, sc, seg, s, t0, when, unique_lo, unique_hi) -> None:
    """5.: Krawczyk's test at every common instant of two tiles (and at both ends), on the
    junction's box, whose solution must be the tiles' on both sides: their poses form one
    continuous branch (as `certify._junctions` proves it). unique_lo, unique_hi (n, 3): the box in
    which each tile's pose was proved unique. The rows' check (6.) ties the branch to the rows'
    poses: each row's pose lies in the enclosure of the tile that starts at it."""
    T = sc.tiles
    p, s0, s1 = T.piece, T.s0, T.s1
    n = p.size
    rho, v, a, j = seg.rho, seg.v, seg.a, seg.j
    h = np.diff(seg.t)
    if T.junction_centre.shape != (n + 1, 3):
        _fail(s, None, (sc.t0, sc.t1), Part.JUNCTION, f"{T.junction_centre.shape[0]} junctions for {n} tiles "
              f"(expected {n + 1})")
    end_l, end_h = rho_at(rho[:-1], v[:-1], a[:-1], j, j, h)
    at_knot = np.append(s0 == 0.0, True)
    pp = np.append(p, p[-1])
    ss = np.append(s0, s1[-1])
    Rl, Rh = rho_at(rho[pp], v[pp], a[pp], j[pp], j[pp], ss)
    knot = np.append(p, p[-1] + 1)
    Rl = np.where(at_knot[:, None], rho[knot], Rl)
    Rh = np.where(at_knot[:, None], rho[knot], Rh)
    after = at_knot & (knot >= 1)
    prev = np.maximum(knot - 1, 0)
    Rl = np.where(after[:, None], np.minimum(Rl, end_l[prev]), Rl)
    Rh = np.where(after[:, None], np.maximum(Rh, end_h[prev]), Rh)
    Rl, Rh = _widen(Rl, Rh, e)
    xj, rj = T.junction_centre, T.junction_radius
    if not np.all(np.isfinite(xj)) or np.any(~(rj > 0)):
        k = int(np.argmax(~(np.all(np.isfinite(xj), axis=1) & np.all(rj > 0, axis=1))))
        _fail(s, min(k, n - 1), when(min(k, n - 1)), Part.JUNCTION, f"junction {k}'s box is not a box")
    Y = jacobian_inverse(model, xj, 0.5 * (Rl + Rh))
    ulo, uhi = iv.down(xj - rj), iv.up(xj + rj)
    box_lo, box_hi = unique_lo, unique_hi
    sides = [(np.arange(n + 1) - 1 >= 0, np.maximum(np.arange(n + 1) - 1, 0)),
             (np.ones(n + 1, dtype=bool), np.minimum(np.arange(n + 1), n - 1))]

    def holds(idx, iterations):
        """(proved, same solution as both neighbours) of the junctions idx."""
        proved, Jl, Jh = _krawczyk(model, g, Rl[idx], Rh[idx], xj[idx], ulo[idx], uhi[idx], Y[idx],
                                   iterations=iterations)
        inside = proved.copy()
        for valid, sd in sides:
            sd = sd[idx]
            same = (np.all((Jl >= box_lo[sd]) & (Jh <= box_hi[sd]), axis=1)
                    | np.all((T.pose_lo[sd] >= ulo[idx]) & (T.pose_hi[sd] <= uhi[idx]), axis=1))
            inside &= ~valid[idx] | same
        return proved, inside

    # One iteration proves most junctions (its enclosure K n X is looser, still inside both
    # neighbours' boxes); the producer's three (a tighter enclosure) decide the others.
    every = np.arange(n + 1)
    proved, ok = holds(every, 1)
    if not ok.all():
        again = np.flatnonzero(~ok)
        proved[again], ok[again] = holds(again, KRAWCZYK_ITERATIONS)
    if not ok.all():
        k = int(np.argmax(~ok))
        tk = t0 + float(seg.t[pp[k]] + ss[k])
        why = ("Krawczyk's test does not prove a unique pose in its box" if not proved[k] else
               "its pose is not proved to be the same solution as the tiles' on both sides")
        _fail(s, min(k, n - 1), (tk, tk), Part.JUNCTION, f"junction {k}: {why}")
