"""The one verifier: every motion mmpr writes, and any CSV in mmpr's format, checked on its own.

Nothing here trusts the optimiser. For a planned `Motion` (each segment piecewise-constant
jerk: the optimiser's cubic, the time-optimal shortcut and the final Ruckig profile alike) the
actuator motion is known exactly, so

- the velocity, acceleration and jerk limits and the stroke are checked exactly, on the
  extrema of every polynomial piece;
- the platform pose is recovered by the direct kinematics on dense samples (every knot, at
  least `SAMPLES_PER_PIECE` per piece and one every `MAX_GAP` s: never tied to an output
  period), following the DK branch continuously from the start in the working mode;
- on those samples: closure |F|, the det A and det B margins, the sign of every det A factor
  (the aspect) and of every B_ii (the working mode), the pose bounds (alpha periodic);
- the nodes: the start, waypoints and goal where the request puts them, every switch on its
  transition manifold with the same pose and rho on both sides, at rest;
- with `certify=True`, `planner.checks.certify` proves the margins between the samples too.

Non-finite values fail. Tolerances scale with the robot (`Tolerances.for_robot`: lengths by
l, F by l^2; angles absolute; limits relative). The result, `Verification`, lists every
violated property with its time, value and bound, and the minimum margins found.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from kinematics import FULL_COORDS, MODE_NUMBERS, Mode, Robot, Uncertainty, manifold, pose_difference, spec, wrap

from planner.model import jerk_profile
from planner.model.motion import Motion, Node, NodeKind
from planner.model.arrays import unique
from planner.model.segment import SegmentResult
from planner.model.problem import (MAX_DT, MIN_DT, Limits, PlanRequest, check_flag, check_instance,
                                   check_number)
from planner.model.trajectory import Trajectory
from planner.model.properties import (KINEMATIC_BOUNDS, Check, bound_values, kinematic_bound_name,
                                      kinematic_values)

SAMPLES_PER_PIECE = 1
"""Dense samples per polynomial piece counting its start (1: its ends only, nothing inside):
Ruckig's profiles have many short pieces, and the gap rule below already samples the long ones."""
MAX_GAP = 4e-3
"""Largest time between two dense samples, s (the certificate proves what lies between)."""

@dataclass(frozen=True)
class Tolerances:
    """How far a value may be past its bound and still pass: closure (|F|, length^2),
    position (length), angle (rad), limit_rtol (relative, for limits and margins)."""

    closure: float
    position: float
    angle: float = 1e-6  # a platform arm of 0.1 l turns by 10x the actuator error
    limit_rtol: float = 1e-9

    @classmethod
    def for_robot(cls, robot: Robot) -> "Tolerances":
        l = robot.geometry.l
        return cls(closure=1e-9 * l * l, position=1e-7 * l)  # Ruckig reaches targets to ~1e-8 l

    def pose(self, mode: Mode) -> np.ndarray:
        """Per-coordinate tolerance of a mode pose (3,)."""
        from kinematics import spec
        return np.array([self.angle if c == "alpha" else self.position for c in spec(mode).coords])


@dataclass(frozen=True)
class Violation:
    """One violated property: `check` (a `Check`), where (segment, time t in s from the
    motion's start, None when not tied to one), the value found and its bound."""

    check: Check
    segment: int | None
    t: float | None
    value: float
    bound: float
    detail: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "check", Check(self.check))  # a misspelt name fails here

    def __str__(self) -> str:
        where = []
        if self.t is not None:
            where.append(f"t = {self.t:.6f} s")
        if self.segment is not None:
            where.append(f"segment {self.segment}")
        return (f"{self.check}" + (f" at {', '.join(where)}" if where else "") + ": "
                + (f"{self.detail}: " if self.detail else "")
                + f"value {self.value:.9g}, bound {self.bound:.9g}")


@dataclass
class SegmentVerdict:
    """What was found on one segment: minimum of s_A det A (its aspect's sign) and of |det B|
    over the samples, the largest |v|/vmax etc. (exact), max |F|, and the certificate (when
    asked for)."""

    mode: int
    min_det_a: float = np.inf
    min_det_b: float = np.inf
    max_ratio: dict[str, float] = field(default_factory=dict)
    max_residual: float = 0.0
    samples: int = 0
    certificate: object | None = None


@dataclass
class Verification:
    """The verifier's result: `ok` when nothing is violated; `certified` when certification
    was asked for and proved every segment (`segments[s].certificate`)."""

    violations: list[Violation]
    segments: list[SegmentVerdict]
    certify: bool = False
    passes: list = field(default_factory=list)
    """Where each pass-through waypoint is passed (`WaypointPass`), in order."""
    paths: list = field(default_factory=list)
    """How closely each stop's task-space path is followed (`planner.checks.paths.PathFinding`)."""

    @property
    def ok(self) -> bool:
        """Nothing violated on the samples, the nodes and the exact limits (a certificate that
        could not be proved is not a violation found: see `certified`)."""
        return all(v.check is Check.CERTIFICATE for v in self.violations)

    @property
    def certified(self) -> bool:
        return not self.violations and self.certify and all(
            s.certificate is not None and s.certificate.certified for s in self.segments)

    @property
    def checks(self) -> set[str]:
        """The names of the violated properties."""
        return {v.check for v in self.violations}

    def min_margins(self) -> tuple[float, float]:
        """Smallest s_A det A and |det B| over the whole motion (sampled)."""
        return (min((s.min_det_a for s in self.segments), default=np.inf),
                min((s.min_det_b for s in self.segments), default=np.inf))

    def certified_margins(self) -> list[tuple[float, float]] | None:
        """Per segment, the certified lower bounds of s_A det A and |det B| (None: not certified)."""
        if not self.certified:
            return None
        return [(s.certificate.min_det_a, s.certificate.min_det_b) for s in self.segments]

    def lines(self) -> list[str]:
        return [str(v) for v in self.violations]

    def __str__(self) -> str:
        return "; ".join(self.lines()) if self.violations else "ok"


@dataclass(frozen=True)
class Context:
    """What a motion is checked against: the robot, its working mode, the request's margins
    (resolved per mode), limits, pose bounds and tolerances."""

    robot: Robot
    sigma: np.ndarray
    eps_a: dict
    eps_b: dict
    limits: Limits
    pose_bounds: dict[str, tuple[float, float]] | None
    tol: Tolerances
    dwell: float = 0.0  # s, the least rest of a switch (transitions.dwell)
    uncertainty: Uncertainty | None = None  # what the certificate holds under (None: the nominal robot)

    @classmethod
    def of(cls, robot: Robot, request: PlanRequest) -> "Context":
        margins = request.margins.resolve(robot)
        return cls(robot, np.asarray(request.working_mode, float), margins.det_a, margins.det_b,
                   request.limits, request.pose_bounds, Tolerances.for_robot(robot),
                   float(request.transitions.dwell), request.uncertainty)


# -- sampling and the DK branch ----------------------------------------------------------------------
def dense_times(seg: SegmentResult) -> np.ndarray:
    """Sample times of a segment (from its start): every knot, SAMPLES_PER_PIECE inside each
    piece, one at least every MAX_GAP s and every velocity peak."""
    t = seg.t
    if seg.N == 0:
        return t.copy()
    h = np.diff(t)
    per = np.maximum(SAMPLES_PER_PIECE, np.ceil(h / MAX_GAP).astype(int))
    total = int(per.sum())
    piece = np.repeat(np.arange(seg.N), per)
    first = np.cumsum(per) - per
    frac = (np.arange(total) - np.repeat(first, per)) / np.repeat(per, per)
    inner = t[piece] + frac * h[piece]
    peaks = jerk_profile.interval_extrema_times(t, seg.a, seg.j)
    return unique(np.concatenate([inner, t, peaks]))


def dk_candidates(robot: Robot, mode: Mode, rho: np.ndarray, sigma) -> np.ndarray:
    """DK solutions (m, K, 3) with those outside working mode sigma (or non-finite) set to NaN."""
    sols = robot.dk(mode, rho)
    finite = np.isfinite(sols).all(axis=-1)
    if not np.isfinite(rho).all():  # the B_ii's evaluation refuses it (as it did before)
        rho_b = np.broadcast_to(rho[:, None, :], sols.shape)
        signs = np.sign(robot.det_b_factors(mode, np.nan_to_num(sols), rho_b))
        ok = (signs == np.asarray(sigma)).all(axis=-1) & finite
        return np.where(ok[..., None], sols, np.nan)
    # the working mode's signs at the real solutions only (point by point: the same values;
    # a missing solution is no candidate whatever its signs)
    ok = finite.copy()
    at = np.nonzero(finite)
    if at[0].size:
        with np.errstate(invalid="ignore"):
            signs = np.sign(robot.det_b_factors(mode, sols[at], rho[at[0]]))
        ok[at] = (signs == np.asarray(sigma)).all(axis=-1)
    return np.where(ok[..., None], sols, np.nan)


def _nearest(ai, cands: np.ndarray, ref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Index (m,) of the candidate (m, K, 3) nearest to ref (m, 3) (angle modulo 2 pi), and the
    candidate as an offset from ref (m, 3) (so alpha comes out unwrapped next to ref)."""
    diff = cands - ref[:, None, :]
    if ai is not None:
        diff[..., ai] = wrap(diff[..., ai])
    # the squared distance is NaN or infinite exactly where diff is not finite (or overflows
    # to infinity): infinite there
    dist = np.einsum("mki,mki->mk", diff, diff)
    np.copyto(dist, np.inf, where=np.isnan(dist))
    best = dist.argmin(axis=-1)
    rows = np.arange(best.size)
    off = diff[rows, best]
    off[~np.isfinite(dist[rows, best])] = np.nan
    return best, off


def follow_dk(robot: Robot, mode: Mode, rho: np.ndarray, *, sigma, reference: np.ndarray,
              start: np.ndarray) -> tuple[np.ndarray, str | None, int | None]:
    """Platform poses (m, 3) for actuator samples rho (m, 3) on the DK branch through `start`.

    Each sample takes the working-mode solution nearest to `reference` (m, 3) (a guess of the
    path, used to vectorise the search); the choice must then be exactly the continuation:
    every sample's solution is also the one nearest to its predecessor's, and the first is
    `start`. Returns (poses with alpha unwrapped along the motion, None, None), or
    (poses, (check, reason), sample index) when the branch is lost or ambiguous (check
    'working_mode': no solution in sigma; 'dk_branch': the branch jumps or is not the start's)."""
    ai = robot.model(mode).spec.angle_index
    cands = dk_candidates(robot, mode, rho, sigma)
    best, off = _nearest(ai, cands, np.asarray(reference, float))
    chosen = off + reference
    if not np.isfinite(chosen).all():
        k = int(np.argmax(~np.isfinite(chosen).all(axis=1)))
        return chosen, (Check.WORKING_MODE, f"no DK solution in working mode {np.asarray(sigma).astype(int).tolist()}"), k
    # each sample's candidates against its predecessor's choice, the first's against `start`:
    # one search (rows are independent)
    prev, off_prev = _nearest(ai, cands, np.concatenate([np.asarray(start, float)[None], chosen[:-1]]))
    off0 = off_prev[:1]
    tol = 1e-7 * max(1.0, robot.geometry.l)
    if not np.isfinite(off0).all() or np.abs(off0).max() > tol:
        return chosen, (Check.DK_BRANCH, "the DK at the segment's start is not its start pose"), 0
    if prev[0] != best[0]:
        return chosen, (Check.DK_BRANCH, "the DK branch at the start is ambiguous"), 0
    succ = prev[1:]
    bad = np.nonzero(succ != best[1:])[0]
    if bad.size:
        return chosen, (Check.DK_BRANCH, "the DK branch is not followed continuously"), int(bad[0]) + 1
    if ai is not None:  # alpha continuous along the motion
        steps = pose_difference(ai, chosen[1:], chosen[:-1])[:, ai]
        chosen[:, ai] = chosen[0, ai] + np.concatenate([[0.0], np.cumsum(steps)])
    return chosen, None, None


def branch_poses(robot: Robot, mode: Mode, rho: np.ndarray, *, sigma, start: np.ndarray,
                 reference: np.ndarray) -> np.ndarray | None:
    """Poses (m, 3) at actuator samples rho (m, 3) on the DK branch through `start`: the
    vectorised `follow_dk` with `reference` (a guess of the path) if it accepts it, else the
    solution nearest to the previous one, sample by sample (slow, for guesses that stray).
    None when the working mode has no solution somewhere."""
    poses, problem, _ = follow_dk(robot, mode, rho, sigma=sigma, reference=reference, start=start)
    if problem is None:
        return poses
    out = np.empty_like(np.asarray(reference, float))
    out[0] = start
    for k in range(1, len(rho)):
        out[k] = robot.dk_nearest(mode, rho[k], sigma, out[k - 1])
        if not np.isfinite(out[k]).all():
            return None
    return out


# -- checks on samples ---------------------------------------------------------------------------------
def _add(out: list, check: Check, seg, t, value, bound, detail="") -> None:
    out.append(Violation(check, seg, None if t is None else float(t), float(value), float(bound), detail))


def check_kinematics(ctx: Context, mode: Mode, *, poses: np.ndarray, rho: np.ndarray, t: np.ndarray,
                     sign_f: np.ndarray, seg: int | None, verdict: SegmentVerdict,
                     out: list[Violation]) -> None:
    """Closure, the kinematic bounds (`KINEMATIC_BOUNDS`: margins, aspect, working mode) and the
    pose bounds on samples (m, 3) at times t (m,)."""
    robot, tol = ctx.robot, ctx.tol
    F = np.abs(robot.constraints(mode, poses, rho)).max(axis=1)
    verdict.max_residual = max(verdict.max_residual, float(F.max()))
    if not F.max() <= tol.closure:  # NaN fails
        k = int(np.argmax(F))
        _add(out, Check.CLOSURE, seg, t[k], F[k], tol.closure, "|F|")
    values = kinematic_values(robot, mode, poses, rho, sign_f=sign_f, sigma=ctx.sigma)
    none = np.full(1, np.inf)  # a row left out of the table: nothing found
    verdict.min_det_a = min(verdict.min_det_a, float(values.get(Check.DET_A_MARGIN, none).min()))
    verdict.min_det_b = min(verdict.min_det_b, float(values.get(Check.DET_B_MARGIN, none).min()))
    margin = bound_values(ctx.eps_a[mode], ctx.eps_b[mode])
    for row in KINEMATIC_BOUNDS:
        value, eps = values[row.check], margin[row.bound]
        if row.per_factor and not value.min() > 0:
            k = int(np.argmin(value.min(axis=1)))
            i = int(np.argmin(value[k]))
            _add(out, row.check, seg, t[k], value[k, i], 0.0, kinematic_bound_name(row, i + 1))
        elif not row.per_factor and not value.min() >= eps * (1 - tol.limit_rtol):
            k = int(np.argmin(value))
            _add(out, row.check, seg, t[k], value[k], eps, kinematic_bound_name(row))
    check_pose_bounds(ctx, mode, poses=poses, t=t, seg=seg, out=out)


def periodic_excess(alpha: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """How far angles are outside [lo, hi] read modulo 2 pi (<= 0 inside), rad: the angle is
    taken as lo + ((alpha - lo) mod 2 pi) and compared with hi, or with lo + 2 pi going down."""
    rel = alpha - lo
    rel = rel - 2 * np.pi * np.floor(rel / (2 * np.pi))  # floor-based: fast, NaN stays NaN
    return np.minimum(rel - (hi - lo), 2 * np.pi - rel)


def pose_bound_excess(ctx: Context, mode: Mode, poses: np.ndarray):
    """Per bounded full-pose coordinate c: (c, its values (m,), how far each is outside its
    bounds (<= 0 inside; alpha read modulo 2 pi), the tolerance)."""
    full = ctx.robot.to_full(mode, poses)
    for c, (lo, hi) in (ctx.pose_bounds or {}).items():
        col = full[:, FULL_COORDS.index(c)]
        if c == "alpha" and hi - lo < 2 * np.pi:
            excess = periodic_excess(col, lo, hi)
        else:
            excess = np.maximum(lo - col, col - hi)
        yield c, col, excess, ctx.tol.angle if c == "alpha" else ctx.tol.position


def check_pose_bounds(ctx: Context, mode: Mode, *, poses: np.ndarray, t: np.ndarray, seg,
                      out: list[Violation]) -> None:
    """The pose bounds at the samples poses (m, 3) (finite: the DK's, on the branch)."""
    if not ctx.pose_bounds:  # nothing to check: not even the full poses to make
        return
    for c, col, excess, tol in pose_bound_excess(ctx, mode, poses):
        if not excess.max() <= tol:
            k = int(np.argmax(excess))
            lo, hi = ctx.pose_bounds[c]
            _add(out, Check.POSE_BOUND, seg, t[k], col[k], lo if col[k] < lo else hi, f"{c} in [{lo}, {hi}]")


def check_limits(ctx: Context, *, vmax: np.ndarray, amax: np.ndarray, jmax: np.ndarray,
                 rmin: np.ndarray, rmax: np.ndarray, times: dict, seg, verdict: SegmentVerdict,
                 out: list[Violation]) -> None:
    """Limits on the exact extrema per actuator (3,) each; `times[name]` (3,) says where."""
    lim, rtol = ctx.limits, ctx.tol.limit_rtol
    for name, top, bound in (("velocity", vmax, lim.max_velocity),
                             ("acceleration", amax, lim.max_acceleration),
                             ("jerk", jmax, lim.max_jerk)):
        ratio = top / bound
        verdict.max_ratio[name] = max(verdict.max_ratio.get(name, 0.0), float(np.max(ratio)))
        if not np.all(ratio <= 1 + rtol):  # NaN fails
            i = int(np.argmax(np.where(np.isfinite(ratio), ratio, np.inf)))
            _add(out, name, seg, times[name][i], top[i], bound[i], f"|{name}| of actuator {i + 1}")
    if lim.stroke is not None:
        lo, hi = lim.stroke_bounds()
        slack = ctx.tol.position
        for i in range(3):
            if not rmin[i] >= lo[i] - slack:
                _add(out, Check.STROKE, seg, times["rho_min"][i], rmin[i], lo[i], f"rho{i + 1} below its stroke")
            if not rmax[i] <= hi[i] + slack:
                _add(out, Check.STROKE, seg, times["rho_max"][i], rmax[i], hi[i], f"rho{i + 1} above its stroke")


def piece_extrema(seg: SegmentResult) -> tuple[np.ndarray, ...]:
    """Exact extrema of a piecewise-constant-jerk segment, per actuator (3,): max |v|, |a|,
    |j|, min and max rho; and a dict of the times (from the segment start) where they occur."""
    t, p, v, a, j = seg.t, seg.rho, seg.v, seg.a, seg.j
    if seg.N == 0:
        z = np.zeros(3)
        tz = {k: np.zeros(3) for k in ("velocity", "acceleration", "jerk", "rho_min", "rho_max")}
        return np.abs(v[0]), np.abs(a[0]), z, p[0].copy(), p[0].copy(), tz
    h = np.diff(t)[:, None]
    N = j.shape[0]
    # candidate (time, value) tables: values stacked (c, N, 3), the times as c arrays (N, 3) or
    # (N, 1), read only at the chosen candidate
    kt, ke = t[:-1, None], t[1:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        tau_v = np.where(j != 0, -a[:-1] / j, np.nan)
    inside = (tau_v > 0) & (tau_v < h)
    tau_v = np.where(inside, tau_v, 0.0)
    v_pk = v[:-1] + tau_v * (a[:-1] + tau_v * j / 2)
    v_pk = np.where(inside, v_pk, v[:-1])
    vv = np.abs(np.stack([v[:-1], v[1:], v_pk]))
    av = np.abs(np.stack([a[:-1], a[1:]]))
    # rho extrema: piece ends and the roots of v + a tau + j tau^2 / 2 inside a piece
    qa, qb, qc = j / 2, a[:-1], v[:-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = qb * qb - 4 * qa * qc
        sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
        roots = [np.where(qa != 0, (-qb + sq) / (2 * qa), np.where(qb != 0, -qc / qb, np.nan)),
                 np.where(qa != 0, (-qb - sq) / (2 * qa), np.nan)]
    r_off, rv = [], [p[:-1], p[1:]]
    for r in roots:
        ok = np.isfinite(r) & (r > 0) & (r < h)
        r = np.where(ok, r, 0.0)
        pr = p[:-1] + r * (v[:-1] + r * (a[:-1] / 2 + r * j / 6))
        r_off.append(r)
        rv.append(np.where(ok, pr, p[:-1]))
    rv = np.stack(rv)
    cols = np.arange(3)

    def arg(vals, offsets, fn):
        """The extreme candidate per actuator (NaN never chosen unless all are), and its time:
        the piece's start (c = 0), end (c = 1), or start + offsets[c - 2]."""
        flat = vals.reshape(-1, 3)
        k = fn(np.where(np.isnan(flat), -np.inf if fn is np.argmax else np.inf, flat), axis=0)
        c, q = np.divmod(k, N)
        times = np.empty(3)
        for i in range(3):
            ci, qi = int(c[i]), int(q[i])
            times[i] = kt[qi, 0] if ci == 0 else ke[qi, 0] if ci == 1 else kt[qi, 0] + offsets[ci - 2][qi, i]
        return flat[k, cols], times

    vmax, tv = arg(vv, [tau_v], np.argmax)
    amax, ta = arg(av, [], np.argmax)
    jabs = np.abs(j)
    kj = np.argmax(np.where(np.isnan(jabs), np.inf, jabs), axis=0)
    jmax, tj = jabs[kj, cols], t[kj]
    rmin, tmin = arg(rv, r_off, np.argmin)
    rmax, tmax = arg(rv, r_off, np.argmax)
    if not (np.isfinite(v).all() and np.isfinite(a).all() and np.isfinite(j).all()):
        vmax = amax = jmax = np.full(3, np.nan)
    return vmax, amax, jmax, rmin, rmax, {"velocity": tv, "acceleration": ta, "jerk": tj,
                                          "rho_min": tmin, "rho_max": tmax}


def check_knot_continuity(ctx: Context, seg: SegmentResult, t0: float, s: int, out: list[Violation]) -> None:
    """The knot states are what the pieces' jerks make of them (rho, v, a continuous)."""
    if seg.N == 0:
        return
    p, v, a = jerk_profile.step(seg.rho[:-1], seg.v[:-1], seg.a[:-1], seg.j, np.diff(seg.t))
    lim = ctx.limits
    err = np.stack([np.abs(p - seg.rho[1:]) / ctx.tol.position,
                    np.abs(v - seg.v[1:]) / (lim.max_velocity * 1e-8),
                    np.abs(a - seg.a[1:]) / (lim.max_acceleration * 1e-8)])
    worst = np.nan_to_num(err, nan=np.inf).max(axis=(0, 2))
    if worst.max() > 1.0:
        k = int(np.argmax(worst))
        _add(out, Check.CONTINUITY, s, t0 + seg.t[k + 1], worst[k], 1.0,
             f"the state at knot {k + 1} is not where the jerk of piece {k} leads (in tolerances)")


# -- a planned motion -------------------------------------------------------------------------------
class DensePoses(NamedTuple):
    """The verifier's dense samples of a segment: times t (m,) from the segment's start (s) and
    the DK poses there (m, 3), on the branch it followed."""

    t: np.ndarray
    poses: np.ndarray


@dataclass(frozen=True)
class SegmentFindings:
    """What `verify_segment` found on one segment: the violations, the verdict (minima, ratios,
    certificate), and the dense poses (None when the check stopped before the DK: non-finite
    values, times that decrease, or no DK branch)."""

    violations: list[Violation]
    verdict: SegmentVerdict
    dense: DensePoses | None

    @property
    def ok(self) -> bool:
        return not self.violations


@dataclass(frozen=True)
class CheckedSegment:
    """A segment and what `verify_segment` found on it; `segment` None: no segment was made or
    it was refused, `why` says why (violations or reasons)."""

    segment: SegmentResult | None
    findings: SegmentFindings | None = None
    why: tuple = ()


def verify_segment(ctx: Context, seg: SegmentResult, start_pose: np.ndarray, *, index: int = 0,
                   t0: float = 0.0, sign_f: np.ndarray | None = None, certify: bool = False,
                   tiles: bool = False) -> SegmentFindings:
    """Check one segment (module doc), segment number `index` of its motion, starting at absolute
    time t0 (s) from `start_pose` (3,) (the DK branch to follow); sign_f: the aspect's det A
    factor signs (default: at the start); certify: prove it between the samples, too; tiles: the
    certificate keeps its boxes (`Certificate.tiles`, for the certificate file)."""
    s = index
    robot, mode = ctx.robot, seg.mode
    out: list[Violation] = []
    verdict = SegmentVerdict(int(mode))
    arrays = (seg.t, seg.rho, seg.v, seg.a, seg.j, seg.X)
    if not all(np.isfinite(x).all() for x in arrays):
        bad = [n for n, x in zip(("t", "rho", "v", "a", "j", "X"), arrays) if not np.isfinite(x).all()]
        _add(out, Check.NON_FINITE, s, t0, np.nan, 0.0, f"non-finite {', '.join(bad)}")
        return SegmentFindings(out, verdict, None)
    if seg.N and not np.all(np.diff(seg.t) >= 0):
        _add(out, Check.TIME, s, t0, float(np.diff(seg.t).min()), 0.0, "knot times decrease")
        return SegmentFindings(out, verdict, None)
    vmax, amax, jmax, rmin, rmax, times = piece_extrema(seg)
    times = {k: t0 + v for k, v in times.items()}
    check_limits(ctx, vmax=vmax, amax=amax, jmax=jmax, rmin=rmin, rmax=rmax, times=times, seg=s,
                 verdict=verdict, out=out)
    check_knot_continuity(ctx, seg, t0, s, out)
    ts = dense_times(seg)
    verdict.samples = len(ts)
    if seg.N:
        rho, _, _, _ = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, ts)
        ref = np.column_stack([np.interp(ts, seg.t, seg.X[:, i]) for i in range(3)])
    else:
        rho, ref = seg.rho[:1].copy(), seg.X[:1].copy()
    poses, problem, k = follow_dk(robot, mode, rho, sigma=ctx.sigma, reference=ref, start=start_pose)
    if problem:
        _add(out, problem[0], s, t0 + ts[k], k, 0.0, problem[1])
        if not np.isfinite(poses).all():
            return SegmentFindings(out, verdict, None)
        # Branches meet at det A = 0: say what the motion crosses there, too.
        check_kinematics(ctx, mode, poses=poses, rho=rho, t=t0 + ts,
                         sign_f=np.sign(robot.det_a_factors(mode, poses[:1], rho[:1])[0]) if sign_f is None else sign_f,
                         seg=s, verdict=verdict, out=out)
        return SegmentFindings(out, verdict, None)
    if sign_f is None:
        sign_f = np.sign(robot.det_a_factors(mode, poses[:1], rho[:1])[0])
    check_kinematics(ctx, mode, poses=poses, rho=rho, t=t0 + ts, sign_f=sign_f, seg=s, verdict=verdict,
                     out=out)
    if certify and not out and seg.N == 0 and ctx.uncertainty is None:  # no motion: the one state is the whole segment
        from planner.checks.certify import Certificate  # noqa: PLC0415
        verdict.certificate = Certificate(True, verdict.min_det_a, verdict.min_det_b,
                                          fac_signs_min(robot, mode, poses, rho, sign_f), None, None,
                                          "a single state at rest, checked exactly", 0)
    elif certify and not out:
        from planner.checks.certify import certify_segment  # noqa: PLC0415 (the certificate is optional)
        kidx = np.searchsorted(ts, seg.t)
        if seg.N == 0:  # a state at rest, under uncertainty: proved as a piece that does not move
            seg = replace(seg, t=np.array([0.0, 1.0]), rho=np.repeat(seg.rho[:1], 2, axis=0),
                          v=np.zeros((2, 3)), a=np.zeros((2, 3)), j=np.zeros((1, 3)))
            kidx = np.zeros(2, dtype=int)
        cert = certify_segment(robot, mode, ctx.sigma, sign_f=sign_f, t=seg.t, rho=seg.rho, v=seg.v, a=seg.a,
                               j_lo=seg.j, j_hi=seg.j, x_knots=poses[kidx], eps_a=ctx.eps_a[mode],
                               eps_b=ctx.eps_b[mode], pose_bounds=_mode_pose_bounds(ctx, mode),
                               uncertainty=ctx.uncertainty, record=tiles)
        verdict.certificate = cert
        if not cert.certified:
            tt = cert.failed_time[0] if cert.failed_time is not None else 0.0
            _add(out, Check.CERTIFICATE, s, t0 + tt, 0.0, 0.0, f"not certified: {cert.reason}")
    return SegmentFindings(out, verdict, DensePoses(ts, poses))


def _mode_pose_bounds(ctx: Context, mode: Mode) -> dict[int, tuple[float, float]]:
    """The pose bounds on the mode's own coordinates, by index, widened by the tolerances the
    sampled check allows (a locked coordinate is 0: the stops' check covers it)."""
    coords = ctx.robot.model(mode).spec.coords
    return {coords.index(c): (lo - tol, hi + tol) for c, (lo, hi) in (ctx.pose_bounds or {}).items()
            if c in coords for tol in [ctx.tol.angle if c == "alpha" else ctx.tol.position]}


mode_pose_bounds = _mode_pose_bounds  # the public name (planner.profile.moving_start reads it)


def fac_signs_min(robot: Robot, mode: Mode, poses, rho, sign_f) -> np.ndarray:
    """min over samples of sign_f * f per det A factor, (k,)."""
    return (robot.det_a_factors(mode, poses, rho) * sign_f).min(axis=0)


def _pose_error(ctx: Context, mode: Mode, pose: np.ndarray, wp) -> float:
    """Distance (in units of the tolerance) of a pose in `mode` from a waypoint in its mode."""
    full = ctx.robot.to_full(mode, pose)
    index, locked_at, ai = _layout(wp.mode)
    diff = full[..., index] - np.asarray(wp.pose, dtype=float)  # from_full(wp.mode, full, tol=inf) - wp.pose
    if ai is not None:
        diff[..., ai] = wrap(diff[..., ai])
    locked = np.abs(full[..., locked_at]).max(initial=0.0)
    return float(max(np.max(np.abs(diff) / _pose_tolerance(ctx.tol, wp.mode)), locked / ctx.tol.position))


@lru_cache(maxsize=None)
def _layout(mode: Mode) -> tuple[list[int], list[int], int | None]:
    """A mode's pose coordinates in the full pose (their indices), the locked ones', and its
    angle's index in the mode pose (None: no angle)."""
    ms = spec(mode)
    index = list(ms.index)
    return index, [q for q in range(len(FULL_COORDS)) if q not in index], ms.angle_index


@lru_cache(maxsize=64)
def _pose_tolerance(tol: Tolerances, mode: Mode) -> np.ndarray:
    """`tol.pose(mode)`, made once (read-only)."""
    out = tol.pose(mode)
    out.setflags(write=False)
    return out


def _check_arguments(robot, request, certify) -> None:
    check_instance("robot", robot, Robot, "a Robot")
    check_instance("request", request, PlanRequest, "a PlanRequest")
    check_flag("certify", certify)


def verify_motion(robot: Robot, request: PlanRequest, motion, certify: bool = False,
                  *, signs: list[np.ndarray] | None = None, known: list | None = None,
                  tiles: bool = False) -> Verification:
    """Check a planned `Motion` against its request (module doc). `signs`: the det A factor
    signs of each segment's aspect (default: taken at each segment's start); `known`: per
    segment, the result of `verify_segment` already computed for it (same segment, start
    pose, signs and certification), reused instead of checking the segment again. `robot` a
    `Robot`, `request` a `PlanRequest`, `motion` a `Motion`, `certify` True or False; else a
    ValueError naming the argument. `tiles`: each certificate keeps its boxes (`Certificate.tiles`)."""
    _check_arguments(robot, request, certify)
    check_instance("motion", motion, Motion, "a Motion")
    ctx = Context.of(robot, request)
    out: list[Violation] = []
    verdicts: list[SegmentVerdict] = []
    refs = []
    stops = list(request.stops)
    stop_nodes = [k for k, n in enumerate(motion.nodes) if n.kind is NodeKind.STOP]
    matched = match_stops(ctx, motion, stops, stop_nodes)
    if matched is None:
        _add(out, Check.WAYPOINT, None, None, len(stop_nodes), len(stops), "number of stops in the motion")
        matched = dict(zip(stop_nodes, range(len(stops))))
    stop_of = {k: stops[q] for k, q in matched.items() if stops[q] is not None}  # None: no stop asked there
    names = {stop_nodes[0]: "start", stop_nodes[-1]: "goal"} if stop_nodes else {}
    for s, seg in enumerate(motion.segments):
        t0 = float(motion.starts[s])
        start_pose = seg.X[0]
        if s in stop_of:
            wp = stop_of[s]
            err = _pose_error(ctx, seg.mode, seg.X[0], wp) if np.isfinite(seg.X[0]).all() else np.inf
            if err > 1.0:
                _add(out, names.get(s, "waypoint"), s, t0, err, 1.0, "the motion does not start at its stop "
                     "(distance in tolerances)")
        # rest at both ends, but the first segment starts in a moving start's state
        moving = getattr(request.start, "state", None) if s == 0 else None
        for name, q in (("start", 0), ("end", -1)):
            v_ref, a_ref = (moving[1], moving[2]) if moving is not None and q == 0 else (0.0, 0.0)
            vel = max(np.abs(seg.v[q] - v_ref).max() / ctx.limits.max_velocity.min(),
                      np.abs(seg.a[q] - a_ref).max() / ctx.limits.max_acceleration.min())
            if not vel <= 1e-9:
                _add(out, Check.REST, s, t0 + (seg.T if q else 0.0), vel, 1e-9,
                     f"not at rest at the segment's {name} (|v|/vmax, |a|/amax)" if moving is None or q else
                     "the first segment does not start in the start's velocity and acceleration "
                     "(|dv|/vmax, |da|/amax)")
        if moving is not None:
            off = np.abs(seg.rho[0] - moving[0]).max()
            if not off <= ctx.tol.position:
                _add(out, Check.START, s, t0, off, ctx.tol.position, "the first segment does not start at the "
                     "start's rho")
        if known is not None and known[s] is not None:
            found = known[s]  # checked from time 0: its times move to the segment's start
            v_out = [v if v.t is None else replace(v, t=v.t + t0) for v in found.violations]
        else:
            found = verify_segment(ctx, seg, start_pose, index=s, t0=t0,
                                   sign_f=None if signs is None else signs[s], certify=certify, tiles=tiles)
            v_out = found.violations
        verdict, ref = found.verdict, found.dense
        out += v_out
        verdicts.append(verdict)
        refs.append(ref)
        end = motion.nodes[s + 1]
        if ref is None:
            continue
        pose_end = ref[1][-1]
        if s + 1 in stop_of:
            err = _pose_error(ctx, seg.mode, pose_end, stop_of[s + 1])
            if err > 1.0:
                _add(out, names.get(s + 1, "waypoint"), s, t0 + seg.T, err, 1.0,
                     "the motion misses its stop (distance in tolerances)")
        if s + 1 < len(motion.segments) and s + 1 < len(motion.nodes) - 1:
            nxt = motion.segments[s + 1]
            if motion.starts[s + 1] < t0 + seg.T - 1e-12:
                _add(out, Check.TIME, s + 1, float(motion.starts[s + 1]), motion.starts[s + 1], t0 + seg.T,
                     "segment starts before the previous one ends")
            fa = robot.to_full(seg.mode, pose_end)
            fb = robot.to_full(nxt.mode, nxt.X[0])
            jump = max(np.abs(pose_difference(3, fa, fb)).max() / ctx.tol.position,
                       np.abs(seg.rho[-1] - nxt.rho[0]).max() / ctx.tol.position)
            if not jump <= 1.0:
                _add(out, Check.SWITCH if end.kind is NodeKind.SWITCH else Check.CONTINUITY, s + 1, float(motion.starts[s + 1]),
                     jump, 1.0, "pose or rho differs across the node (distance in tolerances)")
            if nxt.mode != seg.mode:
                off = float(manifold(seg.mode, nxt.mode).distance(fa))
                if not off <= ctx.tol.position:
                    _add(out, Check.SWITCH, s + 1, t0 + seg.T, off, ctx.tol.position,
                         f"switch {int(seg.mode)} -> {int(nxt.mode)} off its transition manifold")
    passes = check_passes(ctx, motion, stops, matched, refs, out)
    paths = []
    if request.has_paths:  # task-space paths (Waypoint.path): the DK pose within path_tolerance
        from planner.checks.paths import check_paths  # noqa: PLC0415
        paths = check_paths(ctx, request, motion, matched, refs, out)
    return Verification(out, verdicts, certify, passes, paths)


# -- pass-through waypoints ---------------------------------------------------------------------------
@dataclass(frozen=True)
class WaypointPass:
    """Where a pass-through waypoint (`Waypoint.stop` False) is passed: `index` in
    request.waypoints, time t (s from the motion's start), segment, `speed` |rho'| (length
    unit / s, 0 when passed at rest), `pose_rate` (3,) the pose's velocity in the mode's
    coordinates there, `distance` from the waypoint's pose in tolerances (<= 1), and
    `acceleration` |rho''| there (length unit / s^2; an actuator that turns back at the
    waypoint passes it at v = 0, possibly accelerating)."""

    index: int
    t: float
    segment: int
    speed: float
    pose_rate: tuple[float, float, float]
    distance: float
    acceleration: float = 0.0


def match_stops(ctx: Context, motion, stops: list, stop_nodes: list[int]) -> dict[int, int] | None:
    """Which request stop (index into `stops`) each stop node of the motion is: in order, a
    pass-through waypoint may be a stop node (passed at rest) or not (passed at speed, the
    node then is the next stop). None when the counts cannot match."""
    if all(w is None or w.stop for w in stops):
        return dict(zip(stop_nodes, range(len(stops)))) if len(stop_nodes) == len(stops) else None
    required = sum(1 for w in stops if w is None or w.stop)
    if not required <= len(stop_nodes) <= len(stops):
        return None
    out, q = {}, 0
    for i, k in enumerate(stop_nodes):
        left = len(stop_nodes) - i  # nodes still to match, this one included
        while q < len(stops) and stops[q] is not None and not stops[q].stop:
            spare = sum(1 for w in stops[q:] if w is None or w.stop)
            if spare >= left:  # enough stops after it: skip it unless this node is it
                n = motion.nodes[k]
                pose = ctx.robot.from_full(stops[q].mode, n.full, tol=np.inf)
                if _pose_error(ctx, stops[q].mode, pose, stops[q]) <= 1.0:
                    break
                q += 1
                continue
            break
        if q >= len(stops):
            return None
        out[k] = q
        q += 1
    return out


def _nearest_instants(ctx: Context, seg: SegmentResult, wp, rho_wp: np.ndarray, t_from: float,
                      ref) -> list[tuple[float, float, np.ndarray, np.ndarray, np.ndarray]]:
    """The local minima of |rho(t) - rho_wp| on the segment's exact pieces at or after t_from
    (s into the segment), in time order: (t, distance of the pose there from the waypoint in
    tolerances, rho'(t) (3,), pose (3,), rho''(t) (3,)). `ref`: the segment's dense (t, poses) on its branch."""
    if seg.N == 0 or seg.mode != wp.mode:
        return []
    ts = dense_times(seg)
    ts = ts[ts >= t_from - 1e-12]
    if ts.size == 0:
        return []

    def dist2(t: np.ndarray) -> np.ndarray:
        r = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, np.clip(t, 0.0, seg.T))[0]
        return np.einsum("mi,mi->m", r - rho_wp, r - rho_wp)

    d = dist2(ts)
    pad = np.concatenate([[np.inf], d, [np.inf]])
    minima = np.flatnonzero((pad[1:-1] <= pad[:-2]) & (pad[1:-1] <= pad[2:]))
    minima = minima[np.argsort(d[minima])[:16]]  # the 16 nearest approaches are enough to find a pass
    out = []
    g = (np.sqrt(5.0) - 1.0) / 2.0
    rt, rp = ref if ref is not None else (seg.t, seg.X)
    for i in sorted(minima):
        lo, hi = ts[max(i - 1, 0)], ts[min(i + 1, ts.size - 1)]
        best_t, best_d = ts[i], d[i]
        a_, b_ = lo, hi
        for _ in range(80):  # golden section: the exact cubic's nearest instant
            c_, e_ = b_ - g * (b_ - a_), a_ + g * (b_ - a_)
            fc, fe = dist2(np.array([c_, e_]))
            if fc <= fe:
                b_ = e_
            else:
                a_ = c_
            if b_ - a_ <= 1e-13 * max(1.0, seg.T):
                break
        tm = 0.5 * (a_ + b_)
        if dist2(np.array([tm]))[0] < best_d:
            best_t = tm
        rho, v, acc, _ = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, np.array([best_t]))
        guess = np.array([[np.interp(best_t, rt, rp[:, q]) for q in range(3)]])
        pose = ctx.robot.dk_nearest(seg.mode, rho, ctx.sigma, guess)[0]
        err = _pose_error(ctx, seg.mode, pose, wp) if np.isfinite(pose).all() else np.inf
        out.append((float(best_t), err, v[0], pose, acc[0]))
    return out


def check_passes(ctx: Context, motion, stops: list, matched: dict[int, int], refs: list,
                 out: list[Violation]) -> list[WaypointPass]:
    """Each pass-through waypoint of `stops` passed within tolerance at some instant on the exact
    pieces (between rows too), after the one before it: a `Check.PASS` violation when it is
    missed (with the nearest approach) or passed only before the waypoint before it (out of
    order). Returns where each is passed (`WaypointPass`)."""
    robot = ctx.robot
    found: list[WaypointPass] = []
    node_of = {q: k for k, q in matched.items()}
    t_last = 0.0
    for q, wp in enumerate(stops):
        if wp is None or wp.stop:
            if q in node_of and node_of[q] < len(motion.segments):
                t_last = max(t_last, float(motion.starts[node_of[q]]))
            continue
        name = f"waypoints[{q - 1}]"
        if q in node_of:  # passed at rest, as a stop node
            k = node_of[q]
            t = float(motion.starts[k]) if k < len(motion.segments) else motion.duration
            found.append(WaypointPass(q - 1, t, min(k, len(motion.segments) - 1), 0.0, (0.0, 0.0, 0.0), 0.0))
            t_last = t
            continue
        k_a = max((k for k, p in matched.items() if p < q), default=0)
        k_b = min((k for k, p in matched.items() if p > q), default=len(motion.segments))
        rho_wp = robot.ik(wp.mode, wp.pose, ctx.sigma)
        hit, nearest, early = None, (np.inf, None), None
        for s in range(k_a, min(k_b, len(motion.segments))):
            t0 = float(motion.starts[s])
            ref = refs[s] if s < len(refs) else None
            for tl, err, v, pose, acc in _nearest_instants(ctx, motion.segments[s], wp, rho_wp, 0.0, ref):
                if err < nearest[0]:
                    nearest = (err, t0 + tl)
                if err <= 1.0 and t0 + tl < t_last - 1e-12:
                    early = early or t0 + tl
                elif err <= 1.0:
                    hit = (s, t0 + tl, v, pose, err, acc)
                    break
            if hit:
                break
        if hit is None:
            if early is not None:
                _add(out, Check.PASS, None, early, early, t_last, f"{name} (pass-through) is passed only before "
                     "the waypoint before it (out of order; value: its time, bound: the earlier pass's, s)")
            else:
                _add(out, Check.PASS, None, nearest[1], nearest[0], 1.0, f"{name} (pass-through) is never passed "
                     "within tolerance (value: its nearest approach, in tolerances)")
            continue
        s, t, v, pose, err, acc = hit
        mode = motion.segments[s].mode
        A, B = robot.jacobians(mode, pose, rho_wp)
        rate = -np.linalg.solve(A, B @ v)
        found.append(WaypointPass(q - 1, t, s, float(np.linalg.norm(v)), tuple(float(x) for x in rate), err,
                                  float(np.linalg.norm(acc))))
        t_last = t
    return found


# -- a trajectory's rows (a CSV) --------------------------------------------------------------------
def _rows_at_rest(ctx: Context, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """(n,) rows at rest: |v| <= 1e-9 v_max and |a| <= 1e-9 a_max."""
    lim = ctx.limits
    return np.all(np.abs(v) <= 1e-9 * lim.max_velocity, axis=1) & np.all(np.abs(a) <= 1e-9 * lim.max_acceleration,
                                                                        axis=1)


def _check_columns(ctx: Context, traj, dt: float | None, out: list[Violation]) -> bool:
    """Integer columns, the time grid, the segment column's steps and the locked coordinates;
    False when the rows cannot be read as a motion (time or integer columns broken)."""
    t = traj.t
    for name, allowed in (("segment", None), ("mode", MODE_NUMBERS), ("lock_change", (0, 1))):
        col = np.asarray(getattr(traj, name), dtype=float)
        bad = (col != np.round(col)) | (~np.isin(col, allowed) if allowed else col < 0)
        if bad.any():
            k = int(np.argmax(bad))
            _add(out, Check.COLUMN, None, t[k], col[k], 0.0, f"{name} on row {k} must be "
                 + (f"one of {list(allowed)}" if allowed else "an integer >= 0"))
            return False
    steps = np.diff(np.asarray(traj.segment, int))
    if traj.segment[0] != 0 or np.any((steps != 0) & (steps != 1)):
        k = 0 if traj.segment[0] != 0 else int(np.argmax((steps != 0) & (steps != 1))) + 1
        _add(out, Check.COLUMN, None, t[k], traj.segment[k], 0.0, f"segment on row {k}: the segment column must "
             "start at 0 and step by 0 or 1")
        return False
    if dt is not None:
        k = t / dt
        off = np.abs(k - np.round(k)) * dt
        idx = np.round(k).astype(np.int64)
        bad = (off > 1e-9 * dt) | (np.arange(len(t)) != idx)
        if bad.any():
            q = int(np.argmax(bad))
            _add(out, Check.GRID, None, t[q], t[q], q * dt, f"row {q} is not on the output grid of dt = {dt:g} s "
                 "(the rows are t = 0, dt, 2 dt, ...)")
    for m in unique(traj.mode):
        sel = np.flatnonzero(traj.mode == m)
        spec = ctx.robot.model(int(m)).spec
        locked = [q for q, c in enumerate(FULL_COORDS) if c not in spec.coords]
        vals = np.abs(traj.pose[np.ix_(sel, locked)])
        tol = np.array([ctx.tol.angle if FULL_COORDS[q] == "alpha" else ctx.tol.position for q in locked])
        if vals.size and not np.all(vals <= tol):
            r, c = np.unravel_index(int(np.argmax(vals / tol)), vals.shape)
            _add(out, Check.LOCKED_COORDINATE, int(traj.segment[sel[r]]), t[sel[r]], traj.pose[sel[r], locked[c]], 0.0,
                 f"{FULL_COORDS[locked[c]]} is locked at 0 in mode {int(m)}")
    return True


def _check_determinants(ctx: Context, traj, poses: np.ndarray, out: list[Violation]) -> None:
    """The det_a and det_b columns are the robot's at the row's pose, rho and mode."""
    for m in unique(traj.mode):
        sel = np.flatnonzero(traj.mode == m)
        for name, fn, col in (("det_a", ctx.robot.det_a, traj.det_a), ("det_b", ctx.robot.det_b, traj.det_b)):
            ref = fn(int(m), poses[sel], traj.rho[sel])
            scale = max(float(np.abs(ref).max()), ctx.eps_a[int(m)] if name == "det_a" else ctx.eps_b[int(m)])
            err = np.abs(col[sel] - ref)
            if not np.all(err <= 1e-9 * scale + 1e-9 * np.abs(ref)):
                k = int(np.argmax(err))
                _add(out, Check.COLUMN, int(traj.segment[sel[k]]), traj.t[sel[k]], col[sel[k]], ref[k],
                     f"{name} is not the robot's at the row's pose and rho")


def rows_to_motion(ctx: Context, traj, out: list[Violation]):
    """The motion the rows describe (see docs/scenarios.md, the controller contract): each
    segment from its last lock_change row (or first row) to the next segment's first row,
    piecewise-constant jerk with the rows' j; a switch's lock_change rows are a rest in the new
    mode. Violations of the row structure go to `out`; returns (Motion, poses (n, 3) of each
    row in its mode) or None when the rows do not form a motion."""

    t, v, a, j, rho = traj.t, traj.v, traj.a, traj.j, traj.rho
    robot, lim, tol = ctx.robot, ctx.limits, ctx.tol
    n = len(t)
    rest = _rows_at_rest(ctx, v, a)
    poses = np.empty((n, 3))
    for m in unique(traj.mode):
        sel = traj.mode == m
        poses[sel] = robot.from_full(int(m), traj.pose[sel], tol=np.inf)
    seg = np.asarray(traj.segment, int)
    lock = np.asarray(traj.lock_change, int)
    first = np.concatenate([[0], np.flatnonzero(np.diff(seg)) + 1])  # first row of each segment
    bad_mode = np.flatnonzero((np.diff(traj.mode) != 0) & (np.diff(seg) == 0)) + 1
    if bad_mode.size:
        k = int(bad_mode[0])
        _add(out, Check.MODE_CHANGE, int(seg[k]), t[k], traj.mode[k], traj.mode[k - 1],
             f"mode {int(traj.mode[k - 1])} -> {int(traj.mode[k])} inside a segment (a mode changes only on the "
             "first row of a segment, a lock_change row)")
        return None
    if lock[0]:
        _add(out, Check.LOCK_CHANGE, 0, t[0], 1, 0, "the first row cannot be a lock change (no mode before it)")
        return None
    segments, nodes, starts = [], [], []
    for s, r0 in enumerate(first):
        r_end = first[s + 1] if s + 1 < len(first) else n - 1  # the row where this segment's motion ends
        mode = Mode(int(traj.mode[r0]))
        run = r0
        while run + 1 < r_end and lock[run + 1]:
            run += 1
        locks = lock[r0:r_end] if s + 1 < len(first) else lock[r0:]
        switch = s > 0 and traj.mode[r0] != traj.mode[r0 - 1]
        if s > 0:
            if not rest[r0]:
                _add(out, Check.REST, s, t[r0], float(np.abs(v[r0]).max()), 0.0, "a segment must begin at rest")
            if switch != bool(lock[r0]):
                _add(out, Check.LOCK_CHANGE, s, t[r0], lock[r0], int(switch),
                     f"mode {int(traj.mode[r0 - 1])} -> {int(traj.mode[r0])} without lock_change rows" if switch
                     else "lock_change rows without a change of mode")
        if np.any(locks[run - r0 + 1:]):
            k = r0 + int(np.argmax(locks[run - r0 + 1:])) + run - r0 + 1
            _add(out, Check.LOCK_CHANGE, s, t[k], 1, 0, "lock_change rows must be the first rows of a segment")
        if switch:  # the dwell: rows at rest at one state, in the new mode
            dwell_rows = np.arange(r0, run + 1)
            still = (np.abs(rho[dwell_rows] - rho[r0]).max(initial=0.0) <= tol.position
                     and np.abs(pose_difference(3, traj.pose[dwell_rows], traj.pose[r0])).max(initial=0.0)
                     <= tol.position)
            if not (np.all(rest[dwell_rows]) and still):
                k = int(dwell_rows[np.argmax(~rest[dwell_rows])]) if not np.all(rest[dwell_rows]) else r0
                _add(out, Check.LOCK_CHANGE, s, t[k], float(np.abs(v[k]).max()), 0.0,
                     "the robot must rest at one state on the lock_change rows")
            jz = np.abs(j[dwell_rows[:-1]]).max(initial=0.0)
            if not jz <= 1e-9 * lim.max_jerk.min():
                _add(out, Check.JERK, s, t[r0], jz, 0.0, "j must be 0 on a lock_change row before the last one")
            dwell = float(t[run] - t[r0])
            need = ctx.dwell
            if not dwell >= need * (1 - 1e-9) - 1e-12:
                _add(out, Check.DWELL, s, t[r0], dwell, need, f"the switch {int(traj.mode[r0 - 1])} -> {int(mode)} "
                     "rests for less than transitions.dwell")
            off = float(manifold(int(traj.mode[r0 - 1]), int(mode)).distance(traj.pose[r0]))
            if not off <= tol.position:
                _add(out, Check.SWITCH, s, t[r0], off, tol.position,
                     f"switch {int(traj.mode[r0 - 1])} -> {int(mode)} off its transition manifold")
        kind = NodeKind.STOP if s == 0 or not switch else NodeKind.SWITCH
        nodes.append(Node(kind, traj.pose[r0].copy(), (Mode(int(traj.mode[r0 - 1])) if s else None, mode)))
        rows = np.arange(run, r_end + 1)
        X = robot.from_full(mode, traj.pose[rows], tol=np.inf)
        if len(rows) < 2:  # the last row alone: no interval
            segments.append(SegmentResult(mode, np.zeros(1), X, rho[rows], v[rows], a[rows], np.zeros((0, 3))))
        else:
            segments.append(SegmentResult(mode, t[rows] - t[run], X, rho[rows], v[rows], a[rows], j[rows[:-1]]))
        starts.append(t[run])
    nodes.append(Node(NodeKind.STOP, traj.pose[-1].copy(), (Mode(int(traj.mode[-1])), None)))
    return Motion(tuple(segments), tuple(nodes), np.array(starts)), poses


def verify_trajectory(robot: Robot, request: PlanRequest, traj, certify: bool = False, *,
                      dt: float | None = None, stop_at: float | None = None, tiles: bool = False) -> Verification:
    """Check a controller's rows (a `Trajectory`, e.g. a CSV read by `planner.edge.writers.read_csv`)
    against a request, independently of how they were made. The rows are the motion they
    describe (the controller contract, docs/scenarios.md): on the interval from a row to the
    next the jerk is the row's j, so the next row must be where that cubic leads; a switch is
    a run of lock_change rows at rest in the new mode. Checked:

    - every cell finite, times increasing, on the grid of dt when given; the integer columns;
      the locked coordinates 0; det_a and det_b the robot's at the row;
    - the row structure: a mode changes only on the first row of a segment, which starts a run
      of lock_change rows at rest at one state on the transition manifold, lasting at least
      transitions.dwell; every segment begins and ends at rest, the first row in the start's
      state, the last row at rest with j = 0;
    - the motion itself, exactly as a planned one (`verify_motion`): limits on every piece's
      extrema (between rows too), the rows chained by their jerk, the pose column on the DK
      branch, margins, aspect, working mode and pose bounds on dense samples, the stops (the
      goal and later waypoints not with stop_at: the rows then end at rest at or after
      stop_at), and with `certify` the certificate on every segment's pieces.
    `robot` a `Robot`, `request` a `PlanRequest`, `traj` a `Trajectory`, `certify` True or
    False, `dt` None or in [MIN_DT, MAX_DT] s, `stop_at` None or a time >= 0 s; else a
    ValueError naming the argument. `tiles`: each certificate keeps its boxes (`Certificate.tiles`,
    for the certificate file, planner.checks.certificate_file)."""
    _check_arguments(robot, request, certify)
    check_instance("traj", traj, Trajectory, "a Trajectory")
    if dt is not None:
        dt = check_number("dt", dt, ge=MIN_DT, le=MAX_DT)
    if stop_at is not None:
        stop_at = check_number("stop_at", stop_at, ge=0)
    ctx = Context.of(robot, request)
    out: list[Violation] = []
    tab = traj.table()
    cols = traj.CSV_COLUMNS
    if len(tab) == 0:
        _add(out, Check.TIME, None, None, 0, 1, "no rows")
        return Verification(out, [], certify)
    bad = ~np.isfinite(tab)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        _add(out, Check.NON_FINITE, None, traj.t[r] if np.isfinite(traj.t[r]) else None, np.nan, 0.0,
             f"row {r}, column {cols[c]}")
        return Verification(out, [], certify)
    h = np.diff(traj.t)
    if len(h) and not np.all(h > 0):
        k = int(np.argmin(h))
        _add(out, Check.TIME, None, traj.t[k + 1], h[k], 0.0, f"times do not increase at row {k + 1}")
        return Verification(out, [], certify)
    if not _check_columns(ctx, traj, dt, out):
        return Verification(out, [], certify)
    built = rows_to_motion(ctx, traj, out)
    if built is None:
        return Verification(out, [], certify)
    motion, poses = built
    _check_determinants(ctx, traj, poses, out)
    jl = float(np.abs(traj.j[-1]).max())
    if not jl <= 1e-9 * ctx.limits.max_jerk.min():
        _add(out, Check.JERK, int(traj.segment[-1]), traj.t[-1], jl, 0.0, "j must be 0 on the last row (no interval "
             "follows it)")
    if stop_at is not None and not traj.t[-1] >= stop_at - 1e-9:
        _add(out, Check.STOP_AT, int(traj.segment[-1]), traj.t[-1], traj.t[-1], stop_at,
             "the rows end before the stop time")
    req = request
    if stop_at is not None:  # the stops reached before the end: start and waypoints, no goal
        reached = sum(1 for nd in motion.nodes[1:-1] if nd.kind is NodeKind.STOP)
        req = replace(request, goal=None, waypoints=request.waypoints_to_stop(reached))
    result = verify_motion(robot, req, motion, certify=certify, tiles=tiles)
    out += result.violations
    _check_pose_column(ctx, traj, motion, out)
    return Verification(out, result.segments, certify, result.passes, result.paths)


def trajectory_passes(robot: Robot, request: PlanRequest, traj) -> list[WaypointPass]:
    """Where the rows pass the request's pass-through waypoints (`check_passes` on the motion
    the rows describe), without verifying anything else: for drawing them (mmpr-view); [] when
    the rows do not form a motion or the request has none."""
    if not request.passes_through:
        return []
    ctx = Context.of(robot, request)
    built = rows_to_motion(ctx, traj, [])
    if built is None:
        return []
    motion = built[0]
    stops = list(request.stops)
    matched = match_stops(ctx, motion, stops, [k for k, n in enumerate(motion.nodes) if n.kind is NodeKind.STOP])
    return [] if matched is None else check_passes(ctx, motion, stops, matched, [], [])


def _check_pose_column(ctx: Context, traj, motion, out: list[Violation]) -> None:
    """Each segment's pose column is the DK of its rho on the branch followed from its start."""
    for s, seg in enumerate(motion.segments):
        followed, problem, k = follow_dk(ctx.robot, seg.mode, seg.rho, sigma=ctx.sigma, reference=seg.X,
                                         start=seg.X[0])
        if problem is not None:
            continue  # verify_motion reports the branch on its dense samples
        ai = ctx.robot.model(seg.mode).spec.angle_index
        dev = (np.abs(pose_difference(ai, followed, seg.X)) / ctx.tol.pose(seg.mode)).max(axis=1)
        if dev.max() > 100.0:
            q = int(np.argmax(dev))
            _add(out, Check.POSE_MISMATCH, s, float(motion.starts[s] + seg.t[q]), dev[q], 100.0,
                 "the pose column is not the DK of rho on the followed branch (in tolerances)")
