"""Certified margins between samples: an interval-analysis proof that a segment stays safe.

A segment's actuator motion is given as polynomial pieces. On piece k (tau in [0, h_k],
h_k = t[k+1] - t[k]) it is

    rho(tau) = rho_k + v_k tau + a_k tau^2 / 2 + J tau^3 / 6,  J in [j_lo_k, j_hi_k] per actuator:

j_lo == j_hi is the exact cubic of a planned motion; [-j_max, j_max] is what a CSV proves
about the motion between its samples when the jerk is only known to be bounded. With an
interval, J may vary in time (any jerk signal with values in it): the kernels of the double
and triple integrals of the jerk are >= 0, so its contribution to rho' and rho lies in
[j_lo, j_hi] tau^2 / 2 and [j_lo, j_hi] tau^3 / 6, which is what the enclosures use. For every
piece the certificate encloses rho over the piece (exact polynomial ranges, outward rounded),
proves with Krawczyk's test (kinematics.krawczyk) that the closure F(X, rho) = 0 has exactly
one pose in a box for every rho of that enclosure, and evaluates the det A factors, det A,
the B_ii and det B over the pose box in interval arithmetic (kinematics.interval). A piece
whose bounds are too loose is bisected in time (all undecided pieces of a level in one
batch). Consecutive boxes are chained at their common instant by a Krawczyk proof on a box
inside both, which makes the per-box solutions one continuous DK branch through the knot
poses. When `certified` is True, these hold for every t of the segment, assuming the rho
polynomials (or the jerk bound) and IEEE arithmetic:

- the pose is on one DK branch, the one through x_knots (no branch jump);
- sign_f * f > 0 for every det A factor f, and sign_a * det A >= min_det_a >= eps_a;
- sigma_i * B_ii > 0 (working mode kept) and |det B| >= min_det_b >= eps_b.

Under an `Uncertainty` (kinematics.Uncertainty: a box of the lengths d1, d2, d3, d4, l and a
tracking band e), these hold for every robot in the box and every actuator motion
rho(t) + delta(t) with |delta_i(t)| <= e: the lengths enter every interval evaluation as their
box (Krawczyk's uniqueness is proved over it: kinematics.krawczyk), and each box of rho is
widened by e. The path form of Krawczyk's test keeps the planned velocity: at a fixed t,
F(x~, rho(t) + delta) = F(x~, rho(t_m) + delta) + B(x~, xi) (rho(t) - rho(t_m)), with xi in the
widened box, so the mid-time box is widened by e and the velocity is the plan's; the rate of
delta is not bounded (nor needed). The knot poses are the nominal robot's: the anchor at the
ends measures their distance to the enclosure over the whole box, which holds the nominal
solution.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from kinematics import Mode, Robot, Uncertainty, as_mode, wrap
from kinematics import interval as iv
from kinematics.cubic import rho_at, rho_range, velocity_range
from kinematics.kernels import model_interval, model_intervals
from kinematics.krawczyk import enclose_pose, jacobian_inverse, newton, pose_spread

from planner.model.properties import (KINEMATIC_BOUNDS, Check, Sign, bound_values, kinematic_bound_name,
                                      kinematic_values)

MAX_DEPTH = 12
"""Bisections of a piece in time before the certificate gives up on it (2^-12 of the piece)."""
MAX_BOXES = 200_000
"""Boxes evaluated in all before the certificate gives up (a bound on the cost)."""
INFLATE = 2.0
"""Pose box radius / linearised spread of the pose over the box of rho (room for curvature)."""
POSE_ABS = 1e-9
"""Smallest pose box radius: x l for lengths, rad for the angle."""
POSE_TOL = 1e-4
"""Distance (x l; rad) within which a knot pose must lie from the certified branch: the poses
are the data's (an NLP's knots satisfy F = 0 only to the solver's tolerance), the branch is
the proof's; other DK branches are much further away wherever the margins hold."""
INITIAL_TRAVEL = 0.005
"""Actuator travel (x l) per initial box: a longer piece starts as several boxes."""
STATE_TOL = 1e-9
"""Jump (x l) allowed between a piece's end and the next piece's start (rounding of the data)."""
JUNCTION_ROUNDS = 6
"""Times the boxes on either side of a junction that could not be proved are halved again."""
_EPS = np.finfo(float).eps


def _quiet(fn):
    """Run fn with floating-point warnings off: inf - inf and the like are NaN bounds, which
    `interval.sanitize` and the comparisons (NaN never passes) already treat as unknown."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with np.errstate(all="ignore"):
            return fn(*args, **kwargs)
    return wrapper


@dataclass(frozen=True)
class Certificate:
    """Outcome of `certify_segment`.

    certified: every property was proved on every box. min_det_a: certified lower bound of
    sign_a * det A over the segment; min_det_b: of |det B|; min_factor (k,): of sign_f * f per
    det A factor (when not certified: over the boxes proved before the failure). failed_piece,
    failed_time (t0, t1) in s: where the proof failed (None when certified). reason: which
    property could not be proved, with the bounds found. boxes: pose boxes evaluated.
    uncertainty: the `Uncertainty` it was proved under (None: the nominal robot, exact
    tracking)."""

    certified: bool
    min_det_a: float
    min_det_b: float
    min_factor: np.ndarray
    failed_piece: int | None
    failed_time: tuple[float, float] | None
    reason: str
    boxes: int
    uncertainty: Uncertainty | None = None
    tiles: "Tiles | None" = None
    """The accepted boxes (`certify_segment(..., record=True)` and certified only), else None."""


@dataclass(frozen=True)
class Tiles:
    """The boxes of a certified segment that tile its time, in time order (n boxes), and the
    n + 1 junction boxes at their common instants (the first box's start, every box's end):
    what `planner.checks.certificate_file` writes and re-checks without any search.

    piece (n,): the piece (knot interval) of each box; s0, s1 (n,): its time box, s from the
    piece's knot; rho_lo, rho_hi (n, 3): the enclosure of rho over the time box (length unit);
    centre, radius (n, 3): the pose box [centre - radius, centre + radius] (outward rounded) in
    which Krawczyk's test proved a unique pose for every rho(t) of the box (the mode's pose
    coordinates: lengths, the angle in rad); pose_lo, pose_hi (n, 3): the enclosure of that
    pose (inside the box); bounds: per row of `KINEMATIC_BOUNDS` (by its `Check`), the
    certified lower bound of sign * quantity on each box, (n,) or (n, k).
    junction_centre, junction_radius (n + 1, 3): the box of each junction's Krawczyk proof."""

    piece: np.ndarray
    s0: np.ndarray
    s1: np.ndarray
    rho_lo: np.ndarray
    rho_hi: np.ndarray
    centre: np.ndarray
    radius: np.ndarray
    pose_lo: np.ndarray
    pose_hi: np.ndarray
    bounds: dict
    junction_centre: np.ndarray
    junction_radius: np.ndarray


# -- enclosures of the actuator motion: kinematics.cubic (rho_range, velocity_range, rho_at) --------
def _rho_point(r, v, a, j, s):
    s = s[:, None]
    return r + v * s + a * s**2 / 2.0 + j * s**3 / 6.0


# -- kinematic bounds on boxes ----------------------------------------------------------------------
def _lower(lo, hi, sign):
    """Lower bound of sign * x for x in [lo, hi] (sign +-1, broadcast)."""
    return np.where(sign > 0, lo, -hi)


def _product_lower(bounds: np.ndarray) -> np.ndarray:
    """Lower bound of a product of positive factors from their lower bounds (..., k)."""
    p = bounds[..., 0]
    for q in range(1, bounds.shape[-1]):
        p = iv.down(p * bounds[..., q])
    return np.where((bounds > 0).all(axis=-1), p, -np.inf)


MINIMA = (("det_a", Check.DET_A_MARGIN), ("det_b", Check.DET_B_MARGIN), ("factor", Check.ASPECT))
"""The certificate's lower bounds (min_det_a, min_det_b, min_factor) and the rows they are of."""


_ROW_LAYOUTS: dict[int, tuple] = {}


def _row_layout(table: tuple) -> tuple[tuple, tuple[str, ...]]:
    """A `KINEMATIC_BOUNDS` table's rows with the per-factor rows first, and the Functions that
    `_bounds` encloses directly, made once per table (a test may swap the table)."""
    found = _ROW_LAYOUTS.get(id(table))
    if found is None or found[0] is not table:
        rows = tuple(sorted(table, key=lambda r: not r.per_factor))  # factors first
        found = _ROW_LAYOUTS[id(table)] = (table, rows, tuple(r.quantity for r in rows
                                                              if r.direct or r.factors is None))
    return found[1], found[2]


def _bounds(robot: Robot, mode: Mode, *, Xl, Xh, Rl, Rh, sigma, sign_f, lengths=None) -> dict[Check, np.ndarray]:
    """Certified lower bounds over the boxes of sign * quantity, per row of `KINEMATIC_BOUNDS`:
    (n, k) for a per-factor row, (n,) for a product; over the lengths' box `lengths` (lo, hi)
    (5,) each, None: the geometry's). A product of positive factors is bounded
    below by the product of their bounds; where the row encloses the quantity itself too, the
    larger of the two lower bounds holds (both are valid)."""
    signs = {Sign.ASPECT: np.asarray(sign_f, float), Sign.WORKING_MODE: np.asarray(sigma, float)}
    products = {key: np.prod(value) for key, value in signs.items()}
    rows, direct_names = _row_layout(KINEMATIC_BOUNDS)
    # every Function a row encloses directly, on the boxes packed once (kinematics.kernels)
    enclosed = model_intervals(robot.model(mode), direct_names, lengths)(Xl, Xh, Rl, Rh)
    out: dict[Check, np.ndarray] = {}
    for row in rows:
        sign = signs[row.sign] if row.per_factor else products[row.sign]
        lower = _product_lower(out[row.factors]) if row.factors is not None else None
        if row.direct or lower is None:
            lo, hi = enclosed[row.quantity][0]
            if row.per_factor:  # (n, k) also for a single factor
                lo, hi = lo.reshape(len(lo), -1), hi.reshape(len(hi), -1)
            direct = _lower(lo, hi, sign)
            lower = direct if lower is None else np.maximum(direct, lower)
        out[row.check] = lower
    return out


def _proved(bnd: dict, margin: dict) -> np.ndarray:
    """(n,) boxes on which every row of `KINEMATIC_BOUNDS` holds (bnd from `_bounds`)."""
    ok = np.ones(len(bnd[KINEMATIC_BOUNDS[0].check]), dtype=bool)
    for row in KINEMATIC_BOUNDS:
        low = bnd[row.check]
        ok &= (low > 0).all(axis=1) if row.per_factor else low >= margin[row.bound]
    return ok


def _inside_bounds(Xl, Xh, pose_bounds, ai) -> np.ndarray:
    """(n,) pose boxes [Xl, Xh] (n, 3) inside every bound {coordinate: (lo, hi)}; the angle
    (coordinate ai) read modulo 2 pi when its bounds are an arc shorter than 2 pi."""
    ok = np.ones(len(Xl), dtype=bool)
    for q, (lo, hi) in (pose_bounds or {}).items():
        xl, xh = Xl[:, q], Xh[:, q]
        if q == ai and hi - lo < 2 * np.pi:
            turns = np.floor((xl - lo) / (2 * np.pi))  # move the box's low end into [lo, lo + 2 pi)
            xl, xh = xl - 2 * np.pi * turns, xh - 2 * np.pi * turns
            # the shift is rounded: widen by its rounding before the comparison
            slack = 4 * _EPS * (np.abs(xl) + np.abs(2 * np.pi * turns) + 1.0)
            ok &= (xl - slack >= lo) & (xh + slack <= hi)
        else:
            ok &= (xl >= lo) & (xh <= hi)
    return ok


def _failures(bnd: dict, k: int, eps_a: float, eps_b: float, proved: bool) -> list[str]:
    """The properties that box k's bounds do not prove, with the bounds."""
    out = []
    if "pose" in bnd and not bnd["pose"][k]:
        out.append("pose bounds: the pose box is not inside pose_bounds")
    if not proved:
        out.append("pose: Krawczyk's test could not prove a unique pose in the box (no "
                   "isolated DK branch: near det A = 0, or the box is too wide)")
    margin = bound_values(eps_a, eps_b)
    for row in KINEMATIC_BOUNDS:
        low = bnd[row.check][k]
        if row.per_factor:
            out += [f"{row.check}: certified lower bound of {kinematic_bound_name(row, q + 1)} is {f:.3g} "
                    "(must be > 0)" for q, f in enumerate(low) if not f > 0]
        elif not low >= margin[row.bound]:
            out.append(f"{row.check}: certified lower bound of {kinematic_bound_name(row)} is {low:.6g} "
                       f"< {row.bound.value} = {margin[row.bound]:.6g}")
    return out


def _witness(robot: Robot, mode: Mode, *, x, rho, sigma, sign_f, eps_a, eps_b, l):
    """Point values at (x, rho) (n, 3) that violate a property: (mask (n,), message(k))."""
    with np.errstate(all="ignore"):
        x0 = np.nan_to_num(x)
        F = robot.model(mode).numpy["F"](x0, rho)[0]
        values = kinematic_values(robot, mode, x0, rho, sign_f=sign_f, sigma=sigma)
    on = np.isfinite(x).all(axis=-1) & (np.abs(F).max(axis=-1) <= 1e-10 * l * l)
    margin = bound_values(eps_a, eps_b)
    wrong = {row.check: ~(values[row.check] > 0) if row.per_factor else ~(values[row.check] >= margin[row.bound])
             for row in KINEMATIC_BOUNDS}
    bad = on.copy()
    bad &= np.any([w.any(axis=1) if w.ndim == 2 else w for w in wrong.values()], axis=0)

    def message(n: int) -> str:
        m = []
        for row in KINEMATIC_BOUNDS:
            v, w = values[row.check][n], wrong[row.check][n]
            if row.per_factor:
                m += [f"{kinematic_bound_name(row, q + 1)} = {v[q]:.3g} has the wrong sign" for q in range(len(v)) if w[q]]
            elif w:
                m.append(f"{kinematic_bound_name(row)} = {v:.6g} < {row.bound.value} = {margin[row.bound]:.6g}")
        return "; ".join(m)

    return bad, message


# -- the certificate ----------------------------------------------------------------------------------
def _finite(arr: np.ndarray) -> bool:
    """Every entry finite."""
    return bool(np.isfinite(arr).all())


def _unit_signs(arr: np.ndarray) -> bool:
    """Every entry +1 or -1."""
    return bool(((arr == 1.0) | (arr == -1.0)).all())


def _validate(mode, *, sigma, sign_f, t, rho, v, a, j_lo, j_hi, x_knots, eps_a, eps_b, n_factors):
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"t: expected shape (M+1,) with M >= 1, got {t.shape}")
    M = t.size - 1
    arrays = {}
    for name, arr, shape in (("rho", rho, (M + 1, 3)), ("v", v, (M + 1, 3)), ("a", a, (M + 1, 3)),
                             ("j_lo", j_lo, (M, 3)), ("j_hi", j_hi, (M, 3)),
                             ("x_knots", x_knots, (M + 1, 3))):
        arr = np.asarray(arr, dtype=float)
        if arr.shape != shape:
            raise ValueError(f"{name}: expected shape {shape}, got {arr.shape}")
        if not _finite(arr):
            raise ValueError(f"{name}: contains NaN or infinite values")
        arrays[name] = arr
    if not _finite(t) or not (t[1:] > t[:-1]).all():
        raise ValueError("t: must be finite and strictly increasing")
    if (arrays["j_lo"] > arrays["j_hi"]).any():
        raise ValueError("j_lo: must be <= j_hi")
    sigma = np.asarray(sigma, dtype=float)
    if sigma.shape != (3,) or not _unit_signs(sigma):
        raise ValueError(f"sigma: must be three entries of +1/-1, got {sigma.tolist()}")
    sign_f = np.asarray(sign_f, dtype=float).reshape(-1)
    if sign_f.shape != (n_factors,) or not _unit_signs(sign_f):
        raise ValueError(f"sign_f: must be {n_factors} entries of +1/-1 (one per det A factor of "
                         f"mode {int(mode)}), got {sign_f.tolist()}")
    for name, eps in (("eps_a", eps_a), ("eps_b", eps_b)):
        if not (np.isfinite(eps) and eps >= 0):
            raise ValueError(f"{name}: must be finite and >= 0, got {eps!r}")
    return t, arrays, sigma, sign_f


@_quiet
def certify_segment(robot: Robot, mode: int | Mode, sigma, *, sign_f, t, rho, v, a, j_lo, j_hi,
                    x_knots, eps_a: float, eps_b: float, max_depth: int = MAX_DEPTH,
                    max_boxes: int = MAX_BOXES, anchor: str = "ends",
                    pose_bounds: dict[int, tuple[float, float]] | None = None,
                    uncertainty: Uncertainty | None = None, record: bool = False) -> Certificate:
    """Certify one segment in one mode (see the module docstring for what is proved).

    sigma (3,): working mode; sign_f (k,): det A factor signs of the segment's aspect;
    t (M+1,) knot times (s); rho, v, a (M+1, 3): the state at each knot (each piece starts
    from its knot's state); j_lo, j_hi (M, 3): jerk bounds per piece; x_knots (M+1, 3): the
    poses at the knots (alpha may be wrapped: it is unwrapped here); eps_a, eps_b: margins.
    anchor: "ends" (the certified branch must pass within POSE_TOL of the first and last knot
    pose; the others only guide the search: planners may store reference poses there) or
    "knots" (of every knot pose). pose_bounds: {index of a coordinate of the mode's pose:
    (lo, hi)}, proved on every pose box too (the angle modulo 2 pi when hi - lo < 2 pi).
    uncertainty: an `Uncertainty` (None or all zero: the nominal robot, the motion exact);
    the claim is then for every robot in its box of lengths and every actuator motion within
    its tracking band (module docstring); a ValueError naming the field when it makes no
    sense for the robot (`Uncertainty.check`).
    record: a certified result carries its boxes (`Certificate.tiles`, for the certificate file)."""
    if anchor not in ("ends", "knots"):
        raise ValueError(f"anchor: must be 'ends' or 'knots', got {anchor!r}")
    mode = as_mode(mode)
    model = robot.model(mode)
    t, arr, sigma, sign_f = _validate(mode, sigma=sigma, sign_f=sign_f, t=t, rho=rho, v=v, a=a, j_lo=j_lo,
                                      j_hi=j_hi, x_knots=x_knots, eps_a=eps_a, eps_b=eps_b,
                                      n_factors=model.n_det_a_factors)
    rho, v, a, jl, jh, xk = (arr[k] for k in ("rho", "v", "a", "j_lo", "j_hi", "x_knots"))
    if uncertainty is not None and not isinstance(uncertainty, Uncertainty):
        raise ValueError(f"uncertainty: must be an Uncertainty or None, got {uncertainty!r:.60}")
    if uncertainty is not None:
        uncertainty.check(robot.geometry)
    lengths = uncertainty.lengths(robot.geometry) if uncertainty is not None and any(uncertainty.geometry) else None
    track = uncertainty.tracking if uncertainty is not None else 0.0
    uncertain = lengths is not None or track > 0
    l = robot.geometry.l
    ai = model.spec.angle_index
    if ai is not None:
        xk = xk.copy()
        xk[:, ai] = np.unwrap(xk[:, ai])
    abs_tol = np.full(3, POSE_ABS * l)
    pose_tol = np.full(3, POSE_TOL * l)
    if ai is not None:
        abs_tol[ai], pose_tol[ai] = POSE_ABS, POSE_TOL
    h = np.diff(t)
    M = h.size
    # long pieces start as several boxes, so that one batch does what bisection levels would
    Rl, Rh = rho_range(rho[:-1], v[:-1], a[:-1], jl, jh, np.zeros(M), h)
    travel = (Rh - Rl).max(axis=1)
    travel[np.isnan(travel)] = np.inf  # (nan_to_num's finite stand-ins for +-inf clip to the same parts)
    parts = np.clip(np.ceil(travel / (INITIAL_TRAVEL * l)), 1, 256).astype(int)
    piece = np.repeat(np.arange(M), parts)
    first = np.concatenate([[0], np.cumsum(parts)[:-1]])
    k = np.arange(piece.size) - np.repeat(first, parts)
    s0 = h[piece] * k / parts[piece]
    s1 = np.where(k + 1 == parts[piece], h[piece], h[piece] * (k + 1) / parts[piece])
    mins = {"det_a": np.inf, "det_b": np.inf, "factor": np.full(model.n_det_a_factors, np.inf)}
    leaves = []
    boxes = 0

    junctions: list | None = [] if record else None

    def result(ok: bool, reason: str, k: int | None = None, when=None) -> Certificate:
        tiles = _tiles(leaves, junctions) if ok and record else None
        return Certificate(ok, float(mins["det_a"]), float(mins["det_b"]), mins["factor"].copy(),
                           k, when, reason, boxes, uncertainty, tiles=tiles)

    for junction_round in range(JUNCTION_ROUNDS + 1):
        for depth in range(max_depth + 1):
            n = piece.size
            boxes += n
            r0, v0, a0, jl0, jh0 = rho[piece], v[piece], a[piece], jl[piece], jh[piece]
            Rl, Rh = _widened(rho_range(r0, v0, a0, jl0, jh0, s0, s1), track)
            sm = 0.5 * (s0 + s1)
            frac = (sm / h[piece])[:, None]
            guess = xk[piece] + frac * (xk[piece + 1] - xk[piece])
            rho_m = _rho_point(r0, v0, a0, 0.5 * (jl0 + jh0), sm)
            mid = _widened(rho_at(r0, v0, a0, jl0, jh0, sm), track)
            vel = velocity_range(v0, a0, jl0, jh0, s0, s1)
            half = iv.up(np.maximum(sm - s0, s1 - sm))  # |t - t_m| <= half on the whole box
            xt, radius = _pose_box(robot, mode, guess=guess, rho_m=rho_m, mid=mid, abs_tol=abs_tol, vel=vel,
                                   half=half, lengths=lengths)
            if uncertain:  # the part of the radius that no bisection in time removes
                fixed = _pose_box(robot, mode, guess=guess, rho_m=rho_m, mid=mid, abs_tol=abs_tol,
                                  lengths=lengths)[1]
            used = np.empty_like(radius)
            proved, Xl, Xh = enclose_pose(robot, mode, Rl, Rh, xt, radius, rho_mid=mid,
                                          velocity=vel, half_time=half, out_radius=used, lengths=lengths)
            radius = used  # the box where the solution is unique (the junctions need it)
            bnd = _bounds(robot, mode, Xl=Xl, Xh=Xh, Rl=Rl, Rh=Rh, sigma=sigma, sign_f=sign_f, lengths=lengths)
            bnd["pose"] = _inside_bounds(Xl, Xh, pose_bounds, ai)
            ok = proved & _proved(bnd, bound_values(eps_a, eps_b)) & bnd["pose"]
            if ok.any():
                sel = slice(None) if ok.all() else ok  # every box: the arrays themselves (none is changed later)
                for name, check in MINIMA:  # a row left out of the table proves nothing
                    if check in bnd:
                        mins[name] = np.minimum(mins[name], bnd[check][sel].min(axis=0))
                leaf = (piece[sel], s0[sel], s1[sel], xt[sel], radius[sel], Xl[sel], Xh[sel])
                if record:  # what the certificate file needs besides (`Tiles`)
                    leaf += (Rl[sel], Rh[sel], *(bnd[row.check][sel] for row in KINEMATIC_BOUNDS))
                leaves.append(leaf)
            bad = np.flatnonzero(~ok)
            if bad.size == 0:
                break
            order = bad[np.argsort(t[piece[bad]] + s0[bad], kind="stable")]
            seen, message = _witness(robot, mode, x=xt[order], rho=rho_m[order], sigma=sigma, sign_f=sign_f,
                                     eps_a=eps_a, eps_b=eps_b, l=l)
            if seen.any():
                q = int(np.argmax(seen))
                k = order[q]
                if q == 0 or depth == max_depth:
                    first = order[0]
                    at = t[piece[k]] + sm[k]
                    return result(False, f"violated {at:.6g} s into the segment by the motion with jerk "
                                  f"(j_lo + j_hi) / 2 (point value on the branch): {message(q)}",
                                  int(piece[first]),
                                  (float(t[piece[first]] + s0[first]), float(t[piece[k]] + s1[k])))
                # the certificate fails: only the boxes up to the first violation can still
                # move the first failure earlier
                bad = order[:q + 1]
            if uncertain:
                # Under uncertainty a box's pose spread does not shrink below what the lengths'
                # box and the tracking band give it: a box whose radius is already within
                # 1/16 of that would be bisected in vain (as a CSV's jerk bound near a
                # singularity), so the certificate gives up on it at once.
                stuck = np.all(radius[bad] - fixed[bad] <= fixed[bad] / 16.0, axis=1)
                if stuck.any():
                    k = bad[np.argmax(stuck)]
                    why = "; ".join(_failures(bnd, k, eps_a, eps_b, bool(proved[k])))
                    return result(False, f"not proved under the uncertainty (geometry +-{_widths(uncertainty)}, "
                                  f"tracking +-{uncertainty.tracking:g}; bisection in time cannot narrow the box "
                                  f"further): {why}", int(piece[k]),
                                  (float(t[piece[k]] + s0[k]), float(t[piece[k]] + s1[k])))
            if depth == max_depth or boxes + 2 * bad.size > max_boxes:
                k = order[0]
                why = "; ".join(_failures(bnd, k, eps_a, eps_b, bool(proved[k])))
                limit = (f"after {max_depth} bisections" if depth == max_depth
                         else f"after {boxes} boxes (limit {max_boxes})")
                return result(False, f"not proved {limit}: {why}", int(piece[k]),
                              (float(t[piece[k]] + s0[k]), float(t[piece[k]] + s1[k])))
            piece = np.repeat(piece[bad], 2)  # each undecided box becomes its two halves
            left, centre, right = s0[bad], sm[bad], s1[bad]
            s0 = np.stack([left, centre], axis=1).reshape(-1)
            s1 = np.stack([centre, right], axis=1).reshape(-1)

        reason, where, extra, split = _junctions(robot, mode, t=t, rho=rho, v=v, a=a, jl=jl, jh=jh, xk=xk,
                                             leaves=leaves, abs_tol=abs_tol, pose_tol=pose_tol, l=l,
                                             every_knot=anchor == "knots", lengths=lengths, track=track,
                                             record=junctions)
        boxes += extra
        if not reason:
            return result(True, "certified")
        if split is None or junction_round == JUNCTION_ROUNDS or boxes + 4 * len(split[0]) > max_boxes:
            return result(False, reason, *where)
        # a junction not proved: the boxes on both sides are halved, proved again, then chained
        leaves = _without(leaves, split)
        piece = np.repeat(split[0], 2)
        centre = 0.5 * (split[1] + split[2])
        s0 = np.stack([split[1], centre], axis=1).reshape(-1)
        s1 = np.stack([centre, split[2]], axis=1).reshape(-1)
    raise AssertionError("unreachable: the last junction round returns")


def _tiles(leaves: list, junctions: list) -> Tiles:
    """The recorded leaves (`certify_segment(record=True)`) in `_junctions`' order, with the
    junction boxes it recorded last."""
    cols = [np.concatenate([lf[q] for lf in leaves]) for q in range(len(leaves[0]))]
    order = np.lexsort((cols[1], cols[0]))
    cols = [c[order] for c in cols]
    n = cols[0].size
    centre, radius = junctions[-1] if junctions else (np.full((n + 1, 3), np.nan),) * 2  # a swapped _junctions
    return Tiles(piece=cols[0], s0=cols[1], s1=cols[2], centre=cols[3], radius=cols[4], pose_lo=cols[5],
                 pose_hi=cols[6], rho_lo=cols[7], rho_hi=cols[8],
                 bounds={row.check: cols[9 + q] for q, row in enumerate(KINEMATIC_BOUNDS)},
                 junction_centre=centre, junction_radius=radius)


def _without(leaves: list, drop: tuple) -> list:
    """The proved boxes (`leaves`: tuples of arrays whose first two are piece and s0) less
    those whose (piece, s0) are in `drop` = (pieces, s0s, ...)."""
    gone = set(zip(drop[0].tolist(), drop[1].tolist()))
    out = []
    for lf in leaves:
        keep = np.array([(pc, a) not in gone for pc, a in zip(lf[0].tolist(), lf[1].tolist())], dtype=bool)
        if keep.any():
            out.append(tuple(x[keep] for x in lf))
    return out


def _widths(u: Uncertainty) -> str:
    """The lengths' half-widths, as one number when they are all the same."""
    if len(set(u.geometry)) == 1:
        return f"{u.geometry[0]:g}"
    return "(" + ", ".join(f"{n} {d:g}" for n, d in zip(("d1", "d2", "d3", "d4", "l"), u.geometry)) + ")"


def _widened(box: tuple, e: float) -> tuple:
    """The box (lo, hi) of rho widened by the tracking error e on both sides (outward
    rounded); the box itself when e is 0."""
    if not e:
        return box
    return iv.down(box[0] - e), iv.up(box[1] + e)


def _pose_box(robot: Robot, mode: Mode, *, guess, rho_m, mid, abs_tol, vel=None, half=None, lengths=None):
    """Centre (Newton's solution at rho_m from the guess) and radius of the pose boxes: INFLATE
    x the linearised spread of the pose, at least abs_tol. The spread is |A^-1 B rho'| over
    the half time box (the motion's direction kept), plus |A^-1 B| times the radius of rho at
    mid-time (mid = (lo, hi): a CSV's jerk uncertainty, the tracking band) and of the
    velocity, plus the Newton residual; with a box of lengths, plus |A^-1 F_g| times the
    lengths' half-widths (how far the other robots' poses lie)."""
    model = robot.model(mode)
    xt = newton(robot, mode, guess, rho_m)
    xt = np.where(np.isfinite(xt), xt, guess)
    with np.errstate(all="ignore"):
        spread = pose_spread(model, xt, rho_m, mid, vel, half)
        if lengths is not None:
            # |A^-1 F_g| (G - g0): F_g at the point (the lengths' midpoints), its columns kept
            # apart (the rows of F share the lengths)
            g0 = 0.5 * (lengths[0] + lengths[1])
            FG = model_interval(model, "F_lengths", (g0, g0))(xt, xt, rho_m, rho_m)[0][0]  # (n, 3, 5)
            YG = np.einsum("nij,njk->nik", jacobian_inverse(model, xt, rho_m), FG)
            spread = spread + np.abs(YG) @ (0.5 * (lengths[1] - lengths[0]))
    radius = INFLATE * spread + abs_tol
    radius = np.where(np.isfinite(radius), radius, abs_tol)
    return xt, radius


def _junctions(robot, mode, *, t, rho, v, a, jl, jh, xk, leaves, abs_tol, pose_tol, l, every_knot,
               lengths=None, track=0.0, record=None):
    """Prove that consecutive boxes hold the same solution at their common instant, and that
    the knot poses are on it (over the lengths' box `lengths`, with rho widened by the
    tracking error `track`: `certify_segment`). Returns (reason or "", (piece, (t0, t1)), boxes used, the boxes
    (pieces, s0, s1) on either side of the junctions not proved, or None). `record` (a list):
    on success, (centre, radius) (n + 1, 3) of the junctions' boxes is appended to it."""
    piece = np.concatenate([lf[0] for lf in leaves])
    s0 = np.concatenate([lf[1] for lf in leaves])
    s1 = np.concatenate([lf[2] for lf in leaves])
    xt = np.concatenate([lf[3] for lf in leaves])
    rad = np.concatenate([lf[4] for lf in leaves])
    enc_lo = np.concatenate([lf[5] for lf in leaves])
    enc_hi = np.concatenate([lf[6] for lf in leaves])
    order = np.lexsort((s0, piece))
    piece, s0, s1, xt, rad = piece[order], s0[order], s1[order], xt[order], rad[order]
    enc_lo, enc_hi = enc_lo[order], enc_hi[order]
    box_lo, box_hi = iv.down(xt - rad), iv.up(xt + rad)
    n = piece.size
    # instants: the start of every box, and the end of the last; at a knot (s0 == 0) the
    # state is the knot's own
    at_knot = np.concatenate([s0 == 0.0, [True]])
    p = np.concatenate([piece, piece[-1:]])
    s = np.concatenate([s0, s1[-1:]])
    Rl, Rh = rho_at(rho[p], v[p], a[p], jl[p], jh[p], s)
    knot = np.concatenate([piece, piece[-1:] + 1])
    Rl = np.where(at_knot[:, None], rho[knot], Rl)
    Rh = np.where(at_knot[:, None], rho[knot], Rh)
    # the data must be continuous: each piece's end encloses the next knot's rho
    end_l, end_h = rho_at(rho[:-1], v[:-1], a[:-1], jl, jh, np.diff(t))
    tol = STATE_TOL * l
    gap = np.maximum(end_l - tol - rho[1:], rho[1:] - end_h - tol).max(axis=1)
    if (gap > 0).any():
        k = int(np.argmax(gap > 0))
        return (f"motion is not continuous at knot {k + 1} ({t[k + 1]:.6g} s into the segment): rho there is "
                f"{gap[k] + tol:.3g} outside what piece {k} reaches with its jerk bounds",
                (k, (float(t[k]), float(t[k + 1]))), 0, None)
    # at knot k >= 1 the box of rho also holds what piece k-1 reaches there, so the proof
    # covers both sides of a rounding-level jump in the data
    after = at_knot & (knot >= 1)
    prev = np.maximum(knot - 1, 0)
    Rl = np.where(after[:, None], np.minimum(Rl, end_l[prev]), Rl)
    Rh = np.where(after[:, None], np.maximum(Rh, end_h[prev]), Rh)
    guess = np.concatenate([xt, xt[-1:]])
    rho_m = 0.5 * (Rl + Rh)
    Rl, Rh = _widened((Rl, Rh), track)
    xj, radius = _pose_box(robot, mode, guess=guess, rho_m=rho_m, mid=(Rl, Rh), abs_tol=abs_tol, lengths=lengths)
    used = np.empty_like(radius)
    proved, El, Eh = enclose_pose(robot, mode, Rl, Rh, xj, radius, out_radius=used, lengths=lengths)
    jlo, jhi = iv.down(xj - used), iv.up(xj + used)  # where the junction's solution is unique
    left = np.arange(n + 1) - 1
    right = np.minimum(np.arange(n + 1), n - 1)
    inside = np.ones(n + 1, dtype=bool)
    for side in (left, right):
        valid = side >= 0
        sd = np.maximum(side, 0)
        # The same solution on both: the junction's inside the box's unique region, or the
        # box's enclosure inside the junction's unique region (a tiny box, e.g. the last
        # fraction of a sample period, is narrower than the junction's rho uncertainty).
        same = (((El >= box_lo[sd]) & (Eh <= box_hi[sd])).all(axis=1)
                | ((enc_lo[sd] >= jlo) & (enc_hi[sd] <= jhi)).all(axis=1))
        inside &= ~valid | same
    dist = np.abs(xk[knot] - np.clip(xk[knot], El, Eh))
    ai = robot.model(mode).spec.angle_index
    if ai is not None:
        dist[:, ai] = np.abs(wrap(dist[:, ai]))
    anchored = at_knot if every_knot else at_knot & ((knot == 0) | (knot == t.size - 1))
    on_branch = ~anchored | (dist <= pose_tol).all(axis=1)
    ok = proved & inside & on_branch
    if ok.all():
        if record is not None:
            record.append((xj, used))
        return "", None, n + 1, None
    q = int(np.argmax(~ok))
    tq = float(t[p[q]] + s[q]) if not (at_knot[q]) else float(t[knot[q]])
    k = int(min(p[q], t.size - 2))
    if not on_branch[q] and proved[q]:
        return (f"DK branch: the knot pose {tq:.6g} s into the segment is {dist[q].max():.3g} from the "
                f"certified branch (tolerance {POSE_TOL:g} x l)", (k, (tq, tq)), n + 1, None)
    # the boxes next to every junction not proved, to be halved (junction i lies between
    # boxes i - 1 and i)
    fail = np.flatnonzero(~(proved & inside))
    sides = np.unique(np.clip(np.concatenate([fail - 1, fail]), 0, n - 1))
    return (f"DK branch: not proved that the boxes before and after {tq:.6g} s into the segment hold the same "
            f"solution", (k, (tq, tq)), n + 1, (piece[sides], s0[sides], s1[sides]))


def certify_samples(robot: Robot, mode: int | Mode, sigma, *, sign_f, t, rho, v, a, j_max, poses,
                    eps_a: float, eps_b: float, **options) -> Certificate:
    """Certify the motion between the samples of a CSV: t (n,), rho, v, a, poses (n, 3), and
    j_max (3,) the jerk bound. Between samples the true motion is taken to be any motion that
    starts from the sample's state with |jerk| <= j_max (a scalar: the same for all three),
    so each piece gets J in
    [-j_max, j_max] (the data must be consistent with that: see `Certificate.reason`)."""
    j_max = np.asarray(j_max, dtype=float)
    if j_max.ndim == 0:
        j_max = np.full(3, float(j_max))
    if j_max.shape != (3,) or not np.all(np.isfinite(j_max)) or np.any(j_max < 0):
        raise ValueError(f"j_max: must be three finite values >= 0, got {j_max.tolist()}")
    n = np.asarray(t).shape[0] if np.ndim(t) == 1 else 0
    j = np.broadcast_to(j_max, (max(n - 1, 0), 3))
    return certify_segment(robot, mode, sigma, sign_f=sign_f, t=t, rho=rho, v=v, a=a, j_lo=-j, j_hi=j,
                           x_knots=poses, eps_a=eps_a, eps_b=eps_b, **options)


def certify_result(robot: Robot, segment, *, sigma, sign_f, eps_a: float, eps_b: float,
                   **options) -> Certificate:
    """Certify a planned segment (anything with mode, t, rho, v, a, j, X: `SegmentResult`):
    its exact piecewise-cubic motion, j_lo = j_hi = its jerk."""
    j = np.asarray(segment.j, dtype=float)
    return certify_segment(robot, segment.mode, sigma, sign_f=sign_f, t=segment.t, rho=segment.rho,
                           v=segment.v, a=segment.a, j_lo=j, j_hi=j, x_knots=segment.X, eps_a=eps_a,
                           eps_b=eps_b, **options)
