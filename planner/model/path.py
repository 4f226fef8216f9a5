"""Task-space paths: a stop reached along a given curve of the platform's pose.

A stop may carry a `PathSpec` (`Waypoint.path`): the motion from the stop before it to this
stop then keeps the platform's pose, in the mode's three coordinates, on

- `PathKind.LINE`: the straight segment from the previous stop's pose to this stop's pose
  (every coordinate linear in the path parameter s, alpha the short way round);
- `PathKind.ARC`: the circle through the previous stop, `via` and this stop in the mode's
  position coordinates (two in modes 2-4, three in mode 1), from the previous stop through
  `via` to this stop, with alpha (where the mode has it) linear in the arc length, the short
  way round.

`Path` is the resolved curve between two poses: `pose(s)` for s in [0, 1] (s proportional to
the arc length of the position part), and `distance(poses)`, the distance of poses from the
curve in units of the tolerance (`PathTolerance`: a length in the robot's unit and an angle in
rad; the default 1e-5 l and 1e-5 rad). Angles are compared modulo 2 pi.
Units: lengths in the robot's unit, angles in rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from kinematics import Mode, as_mode, spec, wrap

DEFAULT_POSITION_TOLERANCE = 1e-5
"""The default path tolerance of a length coordinate, as a fraction of the robot's l."""
DEFAULT_ANGLE_TOLERANCE = 1e-5
"""The default path tolerance of alpha, rad."""
MIN_ARC_SINE = 1e-6
"""An arc's three points must not be collinear: the sine of the angle at `via` between the
chords to the two stops is at least this (else the circle is a line, or enormous)."""


class PathKind(StrEnum):
    """What curve a path is: a straight segment or a circular arc."""

    LINE = "line"
    ARC = "arc"


@dataclass(frozen=True)
class PathSpec:
    """The path a stop is reached along, from the stop before it: `kind` (a `PathKind` or its
    name, 'line' or 'arc'); `via` (ARC only): the point the arc passes through, in the mode's
    position coordinates (the mode's coordinates without alpha: 2 numbers in modes 2-4, 3 in
    mode 1), lengths in the robot's unit. A value out of these rules is a ValueError naming
    the field."""

    kind: PathKind
    via: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        try:
            object.__setattr__(self, "kind", PathKind(self.kind))
        except (ValueError, TypeError):
            raise ValueError(f"path: must be 'line' or 'arc', got {self.kind!r:.60}") from None
        if self.kind is PathKind.LINE:
            if self.via is not None:
                raise ValueError("path.via: a line has no via point (path: line)")
            return
        if self.via is None:
            raise ValueError("path.arc.via: an arc needs its via point")
        try:
            via = np.asarray(self.via, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"path.arc.via: expected 2 or 3 finite numbers, got {self.via!r:.60}") from None
        if via.ndim != 1 or via.size not in (2, 3) or not np.isfinite(via).all():
            raise ValueError(f"path.arc.via: expected 2 or 3 finite numbers, got {self.via!r:.60}")
        object.__setattr__(self, "via", tuple(float(v) for v in via))

    @classmethod
    def line(cls) -> "PathSpec":
        return cls(PathKind.LINE)

    @classmethod
    def arc(cls, via) -> "PathSpec":
        return cls(PathKind.ARC, tuple(via))


@dataclass(frozen=True)
class PathTolerance:
    """How far the pose may be from its path: `position` (robot's length unit; None: 1e-5 l of
    the robot planned for) and `angle` (rad), each finite and > 0."""

    position: float | None = None
    angle: float = DEFAULT_ANGLE_TOLERANCE

    def __post_init__(self) -> None:
        for name in ("position", "angle"):
            v = getattr(self, name)
            if v is None and name == "position":
                continue
            if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) \
                    or not math.isfinite(v) or v <= 0:
                raise ValueError(f"path_tolerance.{name}: must be a finite number > 0, got {v!r:.60}")
            object.__setattr__(self, name, float(v))

    def per_coordinate(self, mode: Mode, l: float) -> np.ndarray:
        """The tolerance (3,) of each of the mode's coordinates, for a robot of leg length l."""
        pos = DEFAULT_POSITION_TOLERANCE * l if self.position is None else self.position
        return np.array([self.angle if c == "alpha" else pos for c in spec(mode).coords])


def position_index(mode: Mode) -> tuple[int, ...]:
    """Indices of the mode's position (length) coordinates in its pose (3,)."""
    return tuple(i for i, c in enumerate(spec(mode).coords) if c != "alpha")


def position_coords(mode: Mode) -> tuple[str, ...]:
    return tuple(c for c in spec(mode).coords if c != "alpha")


@dataclass(frozen=True)
class Path:
    """A path resolved between the poses `start` and `end` (3,) of `mode` (module doc).

    For an arc: `center`, `radius`, the orthonormal `u`, `w` (position coordinates) with the
    start at angle 0 and the arc turning through `sweep` (0, 2 pi) rad towards w, `via` on it."""

    mode: Mode
    kind: PathKind
    start: np.ndarray
    end: np.ndarray
    via: np.ndarray | None = None
    center: np.ndarray | None = field(default=None, repr=False)
    radius: float = 0.0
    u: np.ndarray | None = field(default=None, repr=False)
    w: np.ndarray | None = field(default=None, repr=False)
    sweep: float = 0.0
    turn: float = 0.0  # alpha's change from start to end (rad, the short way; 0 without alpha)

    @classmethod
    def between(cls, mode, start, spec_: PathSpec, end, name: str = "path") -> "Path":
        """The path of `spec_` from pose `start` to pose `end` (3,) of `mode`; a ValueError
        naming `name` for an arc whose via has the wrong size or is collinear with the stops."""
        mode = as_mode(mode)
        start, end = np.asarray(start, float).copy(), np.asarray(end, float).copy()
        ai = spec(mode).angle_index
        turn = 0.0 if ai is None else float(wrap(end[ai] - start[ai]))
        if spec_.kind is PathKind.LINE:
            return cls(mode, PathKind.LINE, start, end, turn=turn)
        pi = list(position_index(mode))
        via = np.asarray(spec_.via, float)
        if via.size != len(pi):
            raise ValueError(f"{name}.arc.via: mode {int(mode)} arcs lie in {', '.join(position_coords(mode))} "
                             f"({len(pi)} numbers), got {via.size}")
        p0, p1 = start[pi], end[pi]
        a, b = p0 - via, p1 - via
        na, nb = np.linalg.norm(a), np.linalg.norm(b)
        if na == 0 or nb == 0:
            raise ValueError(f"{name}.arc.via: the via point is one of the stops")
        cross2 = na * na * nb * nb - float(a @ b) ** 2
        sine = math.sqrt(max(cross2, 0.0)) / (na * nb)
        if not sine >= MIN_ARC_SINE:
            raise ValueError(f"{name}.arc.via: the via point is collinear with the stops (use path: line)")
        # the circumcentre c = via + alpha a + beta b, equidistant from via, p0 and p1:
        # alpha = |b|^2 (|a|^2 - a.b) / (2 D), beta = |a|^2 (|b|^2 - a.b) / (2 D), D = |a|^2 |b|^2 - (a.b)^2
        ab = float(a @ b)
        c = via + ((na * na * nb * nb - na * na * ab) * b + (na * na * nb * nb - nb * nb * ab) * a) / (2 * cross2)
        r = float(np.linalg.norm(p0 - c))
        u = (p0 - c) / r
        q = via - c
        w = q - (q @ u) * u
        if np.linalg.norm(w) < 1e-12 * r:  # via opposite the start: the plane from the end
            q = p1 - c
            w = q - (q @ u) * u
        w = w / np.linalg.norm(w)

        def angle(p):
            d = p - c
            return math.atan2(float(d @ w), float(d @ u)) % (2 * math.pi)

        th_v, th_1 = angle(via), angle(p1)
        if th_1 < th_v:  # turning towards w meets the end before via: turn the other way
            w = -w
            th_v, th_1 = angle(via), angle(p1)
        return cls(mode, PathKind.ARC, start, end, via=via, center=c, radius=r, u=u, w=w, sweep=th_1, turn=turn)

    def parameters(self) -> np.ndarray:
        """The numbers that place this path among those of its mode and kind (`pose_of`): a
        line: start (3), end - start (3) with alpha's short turn; an arc: centre (k), radius,
        u (k), w (k), sweep, alpha at the start, alpha's turn (k the position coordinates)."""
        ai = spec(self.mode).angle_index
        if self.kind is PathKind.LINE:
            d = self.end - self.start
            if ai is not None:
                d[ai] = self.turn
            return np.concatenate([self.start, d])
        a0 = self.start[ai] if ai is not None else 0.0
        return np.concatenate([self.center, [self.radius], self.u, self.w, [self.sweep, a0, self.turn]])

    @staticmethod
    def pose_of(mode: Mode, kind: PathKind, s, P, lib=np):
        """The pose (3,) at s of the path of `mode` and `kind` with `parameters()` P; `lib`
        numpy, or CasADi (s and P symbolic: one expression serves every such path)."""
        ai = spec(mode).angle_index
        pi = position_index(mode)
        out = [None, None, None]
        if kind is PathKind.LINE:
            for i in range(3):
                out[i] = P[i] + s * P[3 + i]
        else:
            k = len(pi)
            c, r, u, w = P[0:k], P[k], P[k + 1:2 * k + 1], P[2 * k + 1:3 * k + 1]
            sweep, a0, turn = P[3 * k + 1], P[3 * k + 2], P[3 * k + 3]
            th = s * sweep
            cth, sth = lib.cos(th), lib.sin(th)
            for q, i in enumerate(pi):
                out[i] = c[q] + r * (cth * u[q] + sth * w[q])
            if ai is not None:
                out[ai] = a0 + s * turn
        return lib.vertcat(*out) if lib is not np else np.stack(out, axis=-1)

    @property
    def length(self) -> float:
        """Length of the position part, robot's unit."""
        if self.kind is PathKind.ARC:
            return self.radius * self.sweep
        pi = list(position_index(self.mode))
        return float(np.linalg.norm(self.end[pi] - self.start[pi]))

    def pose(self, s, lib=np):
        """Poses (m, 3) at path parameters s (m,) in [0, 1] (alpha unwrapped from the start's).
        `lib`: numpy (the default), or a module with cos, sin and vertcat (CasADi: s a scalar
        SX, the result a 3-vector) for the timing's derivatives."""
        ai = spec(self.mode).angle_index
        pi = position_index(self.mode)
        symbolic = lib is not np
        if not symbolic:
            s = np.asarray(s, float)
        out = [None, None, None]
        if self.kind is PathKind.LINE:
            for i in pi:
                out[i] = self.start[i] + s * (self.end[i] - self.start[i])
        else:
            th = s * self.sweep
            cth, sth = lib.cos(th), lib.sin(th)
            for q, i in enumerate(pi):
                out[i] = self.center[q] + self.radius * (cth * self.u[q] + sth * self.w[q])
        if ai is not None:
            out[ai] = self.start[ai] + s * self.turn
        return lib.vertcat(*out) if symbolic else np.stack(out, axis=-1)

    def nearest(self, poses: np.ndarray, tol: np.ndarray, *, coarse: int = 400) -> tuple[np.ndarray, np.ndarray]:
        """(s (m,), distance (m,)) of each pose (m, 3) to its nearest point of the path, in the
        metric of the coordinates divided by `tol` (3,) (so a distance <= 1 is within
        tolerance; alpha compared modulo 2 pi): a coarse scan of the path, then Newton steps
        on the exact curve, s kept in [0, 1]."""
        poses = np.atleast_2d(np.asarray(poses, float))
        ai = spec(self.mode).angle_index
        tol = np.asarray(tol, float)
        sc = np.linspace(0.0, 1.0, coarse + 1)
        pc = self.pose(sc)

        def diff(p, q):
            d = p - q
            if ai is not None:
                d[..., ai] = wrap(d[..., ai])
            return d / tol

        s = np.empty(len(poses))
        for k0 in range(0, len(poses), 2000):  # chunks: (m, coarse) distances at once
            d = diff(poses[k0:k0 + 2000, None, :], pc[None, :, :])
            s[k0:k0 + 2000] = sc[np.argmin(np.einsum("mki,mki->mk", d, d), axis=1)]
        eps = 1e-4
        for _ in range(8):  # Newton on |diff(X, P(s))|^2 / 2, derivatives by central differences
            # (the curve's formula holds beyond [0, 1] too: the differences need no one-sided form)
            d0 = diff(poses, self.pose(s))
            p_plus, p_minus, p0 = self.pose(s + eps), self.pose(s - eps), self.pose(s)
            dp = (p_plus - p_minus) / (2 * eps) / tol
            dpp = (p_plus - 2 * p0 + p_minus) / eps**2 / tol
            g = -np.einsum("mi,mi->m", dp, d0)
            H = np.einsum("mi,mi->m", dp, dp) - np.einsum("mi,mi->m", dpp, d0)
            step = np.where(H > 0, -g / np.where(H > 0, H, 1.0), 0.0)
            s = np.clip(s + step, 0.0, 1.0)
        d0 = diff(poses, self.pose(s))
        return s, np.sqrt(np.einsum("mi,mi->m", d0, d0))
