"""The statement of a planning problem, independent of how it is solved.

Units: lengths in the robot's unit, time in s, angles in rad.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from enum import StrEnum
from functools import lru_cache

import numpy as np

from kinematics import FULL_COORDS, Mode, Robot, Uncertainty, as_mode
from kinematics.modes import as_working_mode

from planner.model.path import Path, PathSpec, PathTolerance

MARGIN_FRACTION_DET_A = 0.03
"""Default |det A| margin of a mode: this fraction of |det A| at the home pose (y = 0), the
largest over the 8 working modes, of the robot's own geometry. det A's scale differs a lot
between modes (the paper's robot: 1.90, 0.071, 0.142, 0.626 in modes 1-4) and with the
dimensions (a robot in millimetres has det A 1e9 times larger in mode 1), so no constant fits."""

MARGIN_FRACTION_DET_B = 0.01
"""Default |det B| margin: this fraction of |det B| at the home pose (4.69 for the paper's robot)."""


@lru_cache(maxsize=32)
def default_margins(robot: Robot | None = None) -> tuple[dict[Mode, float], dict[Mode, float]]:
    """(det A, det B) default margins per mode for `robot` (default: the paper's), see
    MARGIN_FRACTION_DET_A / _B. Raises ValueError if the home pose is out of reach."""
    from kinematics import WORKING_MODES  # noqa: PLC0415

    robot = robot or Robot()
    det_a, det_b = {}, {}
    for m in Mode:
        home = robot.home_pose(m)
        rho = np.array([robot.ik(m, home, wm) for wm in WORKING_MODES])
        da, db = robot.margins(m, np.broadcast_to(home, rho.shape), rho)
        if not (np.isfinite(da).any() and np.nanmax(da) > 0):
            raise ValueError(f"margins: the home pose of mode {int(m)} is out of reach of {robot!r}; "
                             f"give margins.det_a and margins.det_b explicitly")
        det_a[m] = float(MARGIN_FRACTION_DET_A * np.nanmax(da))
        det_b[m] = float(MARGIN_FRACTION_DET_B * np.nanmax(db))
    return det_a, det_b


def __getattr__(name: str):
    # The paper robot's defaults, computed on first use (they need the kinematics models).
    if name in ("DEFAULT_DET_A_MARGIN", "DEFAULT_DET_B_MARGIN"):
        return dict(default_margins()[0 if name.endswith("A_MARGIN") else 1])
    raise AttributeError(name)


MAX_LIMIT = 1e9
"""Largest accepted velocity, acceleration or jerk limit, in the robot's unit per s, s^2, s^3:
far beyond a real actuator's in any unit down to micrometres, and small enough that the
timing's closed forms (cubes of the limits) cannot overflow."""
MAX_DWELL = 3600.0
"""Largest accepted `Transitions.dwell`, s (an hour at rest per switch)."""
MIN_DT = 1e-6
"""Smallest accepted sample (output) period, s (smaller would make gigantic files)."""
MAX_DT = 1.0
"""Largest accepted sample (output) period, s."""
# These rules are the scenario layer's too (planner.edge.scenario imports them and
# `check_angle` / `check_angle_bound`), so that a library call and a scenario file accept the
# same values.


# -- argument checks: each raises ValueError naming the argument ------------------------------------
def _shown(value, limit: int = 60) -> str:
    try:
        text = repr(value)
    except ValueError:  # an int of more digits than Python converts
        text = "<a huge integer>"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _is_real(value) -> bool:
    """A real number (int, float, numpy's), not a bool (nor numpy's), not a string."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def check_number(name: str, value, *, gt: float | None = None, ge: float | None = None,
                 le: float | None = None, lt: float | None = None) -> float:
    """`value` as a finite float within the given bounds, else a ValueError naming `name`. Bools,
    strings, None and complex numbers are not numbers (as in a scenario file)."""
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        value = value[()]
    if not _is_real(value):
        raise ValueError(f"{name}: must be a number, got {_shown(value)}")
    try:
        x = float(value)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        raise ValueError(f"{name}: must be finite, got {_shown(value)}")
    for bound, ok, word in ((gt, lambda b: x > b, ">"), (ge, lambda b: x >= b, ">="),
                            (le, lambda b: x <= b, "<="), (lt, lambda b: x < b, "<")):
        if bound is not None and not ok(bound):
            raise ValueError(f"{name}: must be {word} {bound:g}, got {_shown(value)}")
    return x


def check_int(name: str, value, *, ge: int, le: int | None = None) -> int:
    """`value` as an int (an integral type: not a bool, not a float) within [ge, le]."""
    if not isinstance(value, numbers.Integral) or isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name}: must be an integer, got {_shown(value)}")
    n = int(value)
    if n < ge or (le is not None and n > le):
        within = f">= {ge}" if le is None else f"in [{ge}, {le}]"
        raise ValueError(f"{name}: must be {within}, got {_shown(value)}")
    return n


def check_flag(name: str, value) -> bool:
    """`value` as a bool (True or False, numpy's too; not 0, 1 or a string)."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name}: must be True or False, got {_shown(value)}")
    return bool(value)


def check_vector(name: str, value, what: str = "3 finite numbers") -> np.ndarray:
    """`value` as a float array (3,) of finite numbers (not bools or strings)."""
    try:
        arr = np.asarray(value) if not isinstance(value, (str, bytes, Mapping, set)) else None
    except (TypeError, ValueError, OverflowError):
        arr = None
    if arr is None or arr.dtype.kind not in "iuf" or arr.shape != (3,):
        raise ValueError(f"{name}: expected {what}, got {_shown(value)}")
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: expected {what}, got {arr.tolist()}")
    return arr


def check_instance(name: str, value, kind: type, what: str):
    """`value` if it is a `kind`, else a ValueError naming `name` and what it must be."""
    if not isinstance(value, kind):
        raise ValueError(f"{name}: must be {what}, got {type(value).__name__} {_shown(value)}")
    return value


def _named(name: str | None, text: str) -> str:
    return text if name is None else f"{name}: {text}"


def check_angle(name: str | None, value: float) -> float:
    """A stop's orientation alpha (rad): |alpha| <= pi, else a ValueError (naming `name`, if
    given). The scenario layer's rule for every pose's alpha."""
    if abs(value) > math.pi:
        raise ValueError(_named(name, f"must be within [-pi, pi] rad, got {value!r} (alpha is in radians)"))
    return value


def check_angle_bound(name: str | None, lo: float, hi: float) -> tuple[float, float]:
    """An alpha bound (rad): -pi <= lo, hi <= pi (the allowed arc runs from lo up to hi without
    passing +-pi), else a ValueError. The scenario layer's rule for pose_bounds.alpha."""
    if lo < -math.pi or hi > math.pi:
        raise ValueError(_named(name, f"min and max must be within [-pi, pi] rad (the allowed arc runs from min "
                                      f"up to max without passing +-pi), got {[lo, hi]}"))
    return lo, hi


def check_alpha(name: str, mode, pose: np.ndarray) -> None:
    """`check_angle` on the alpha of a pose (3,) of `mode` (if the mode has one)."""
    from kinematics import spec  # noqa: PLC0415

    ai = spec(mode).angle_index
    if ai is not None:
        check_angle(f"{name}.alpha", float(pose[ai]))


def _per_actuator(name: str, value) -> np.ndarray:
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        value = value[()]
    if _is_real(value):
        arr = np.full(3, check_number(name, value, gt=0, le=MAX_LIMIT))
    else:
        arr = check_vector(name, value, "a number or 3 numbers (one per actuator)")
    for i, x in enumerate(arr):
        check_number(f"{name}[{i}]", x, gt=0, le=MAX_LIMIT)
    return arr


def _stroke(value) -> tuple[np.ndarray, np.ndarray]:
    """(lo (3,), hi (3,)) from one [min, max] pair (every actuator), three pairs (3, 2), or
    the stored form itself, (lo (3,), hi (3,)) (2, 3)."""
    try:
        arr = None if isinstance(value, (str, bytes, Mapping, set)) else np.asarray(value)
    except (TypeError, ValueError, OverflowError):
        arr = None
    if arr is None or arr.dtype.kind not in "iuf":
        raise ValueError(f"stroke: give [min, max] or 3 pairs [[min, max], ...] (one per actuator), "
                         f"got {_shown(value)}")
    arr = arr.astype(float)
    single = arr.shape == (2,)
    if single:
        arr = np.broadcast_to(arr, (3, 2))
    elif arr.shape == (2, 3):
        arr = arr.T
    if arr.shape != (3, 2):
        raise ValueError(f"stroke: give [min, max] or 3 pairs [[min, max], ...] (one per actuator), "
                         f"got shape {arr.shape}")
    for i, (lo, hi) in enumerate(arr):
        if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
            where = "stroke" if single else f"stroke[{i}]"
            raise ValueError(f"{where}: need finite min < max, got {[float(lo), float(hi)]}")
    return arr[:, 0].copy(), arr[:, 1].copy()


@dataclass(frozen=True)
class Limits:
    """Actuator limits, each (3,) (a scalar is broadcast), in length unit / s, / s^2, / s^3.

    Each limit: a number or 3 numbers (one per actuator), each finite, > 0 and <= MAX_LIMIT
    (the scenario layer's rule); bools and strings are not numbers.
    `stroke`: None, or the range of each rho_i (length unit), stored as (lo (3,), hi (3,));
    give one (min, max) pair for every actuator or three pairs, one per actuator, each with
    finite min < max. A value out of these rules is a ValueError naming the argument."""

    max_velocity: np.ndarray
    max_acceleration: np.ndarray
    max_jerk: np.ndarray
    stroke: tuple[np.ndarray, np.ndarray] | None = None

    def __post_init__(self) -> None:
        for name in ("max_velocity", "max_acceleration", "max_jerk"):
            object.__setattr__(self, name, _per_actuator(name, getattr(self, name)))
        if self.stroke is not None:
            object.__setattr__(self, "stroke", _stroke(self.stroke))

    def stroke_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lo (3,), hi (3,)) of the actuators' stroke (+-inf without one); copies."""
        if self.stroke is None:
            return np.full(3, -np.inf), np.full(3, np.inf)
        return self.stroke[0].copy(), self.stroke[1].copy()

    def scaled(self, factor: float) -> "Limits":
        """The same limits times `factor` (a number > 0; stroke unchanged): the optimiser plans
        inside them."""
        factor = check_number("factor", factor, gt=0)
        return Limits(self.max_velocity * factor, self.max_acceleration * factor,
                      self.max_jerk * factor, self.stroke)


@dataclass(frozen=True)
class Margins:
    """Singularity margins per mode: |det A| >= det_a[mode] and |det B| >= det_b[mode].

    `det_a`, `det_b`: None (every mode's default), a number (every mode) or a mapping
    {mode (1-4 or a `Mode`): margin}; each margin a finite number >= 0 (the scenario layer's
    rule). Modes not given take the defaults of `robot` (`default_margins`; None: the paper's
    robot; else a `Robot`); `plan()` re-derives them for the robot it plans for (`resolve`), so
    a request written without margins is right for any geometry. `given_a` / `given_b`: the
    modes given explicitly. A value out of these rules is a ValueError naming the argument."""

    det_a: dict[Mode, float] = field(default_factory=dict)
    det_b: dict[Mode, float] = field(default_factory=dict)
    robot: Robot | None = field(default=None, compare=False, repr=False)
    given_a: frozenset = field(init=False, default=frozenset())
    given_b: frozenset = field(init=False, default=frozenset())

    def __post_init__(self) -> None:
        if self.robot is not None:
            check_instance("margins.robot", self.robot, Robot, "a Robot or None")
        defaults = default_margins(self.robot)
        for name, default in (("det_a", defaults[0]), ("det_b", defaults[1])):
            given = getattr(self, name)
            if given is None:
                given = {}
            elif _is_real(given):
                given = {m: given for m in Mode}
            elif not isinstance(given, Mapping):
                raise ValueError(f"margins.{name}: must be a number (every mode) or a mapping "
                                 f"{{mode: margin}}, got {_shown(given)}")
            table = {}
            for k, v in given.items():
                try:
                    m = as_mode(k)
                except ValueError:
                    raise ValueError(f"margins.{name}: invalid key {_shown(k)}: a mode must be one of "
                                     f"1, 2, 3, 4") from None
                table[m] = check_number(f"margins.{name}[{int(m)}]", v, ge=0)
            object.__setattr__(self, "given_" + name[-1], frozenset(table))
            for m in Mode:
                table.setdefault(m, default[m])
                if not np.isfinite(table[m]) or table[m] < 0:
                    raise ValueError(f"margins.{name}: must be >= 0 and finite, got {table[m]} for mode {int(m)}")
            object.__setattr__(self, name, table)

    def resolve(self, robot: Robot) -> "Margins":
        """These margins for `robot`: the given ones kept, the others derived from its geometry."""
        if (self.robot or Robot()) == robot:
            return self
        return Margins({m: self.det_a[m] for m in self.given_a}, {m: self.det_b[m] for m in self.given_b},
                       robot=robot)

    @classmethod
    def uniform(cls, det_a: float, det_b: float) -> "Margins":
        return cls({m: det_a for m in Mode}, {m: det_b for m in Mode})


@dataclass(frozen=True)
class Waypoint:
    """A pose in a mode: `pose` (3,) in the mode's coordinate order, at rest there (`stop`
    True, the default) or passed at speed (`stop` False: a pass-through waypoint, only as one of
    `PlanRequest.waypoints`, in the mode of the stops around it).

    `mode`: 1-4 (or a `Mode`); `pose`: 3 finite numbers (lengths in the robot's unit, alpha in
    rad with |alpha| <= pi, the scenario layer's rule). `unwrapped`: alpha may lie beyond +-pi
    (a pose on a motion that has turned through +-pi, as the planner's own states are).
    `path`: None, or the task-space path (`planner.model.path.PathSpec`: a line or an arc) the
    pose follows from the stop before it to this one (`check_paths`). A value out of these
    rules is a ValueError naming the argument."""

    mode: Mode
    pose: np.ndarray
    unwrapped: bool = field(default=False, kw_only=True, compare=False, repr=False)
    stop: bool = field(default=True, kw_only=True)
    path: PathSpec | None = field(default=None, kw_only=True)

    def __post_init__(self) -> None:
        object.__setattr__(self, "mode", as_mode(self.mode))
        pose = check_vector("pose", self.pose)
        object.__setattr__(self, "unwrapped", check_flag("unwrapped", self.unwrapped))
        object.__setattr__(self, "stop", check_flag("stop", self.stop))
        if self.path is not None:
            check_instance("path", self.path, PathSpec, "a PathSpec or None")
        if not self.unwrapped:
            check_alpha("pose", self.mode, pose)
        object.__setattr__(self, "pose", pose)


@dataclass(frozen=True)
class ActuatorStart(Waypoint):
    """A start given by the actuators' state: `rho`, `velocity`, `acceleration` (3,) each (length
    unit, / s, / s^2), 3 finite numbers each. `pose` (3,) is its DK solution on the working-mode
    branch (`from_rho` finds it); the first segment starts exactly in this state."""

    rho: np.ndarray = None
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    acceleration: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        super().__post_init__()
        for name in ("rho", "velocity", "acceleration"):
            arr = check_vector(f"start.{name}", getattr(self, name), "3 finite numbers (one per actuator)")
            object.__setattr__(self, name, arr)

    @property
    def moving(self) -> bool:
        return bool(np.any(self.velocity != 0) or np.any(self.acceleration != 0))

    @property
    def state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.rho, self.velocity, self.acceleration

    @classmethod
    def from_rho(cls, robot: Robot, mode, rho, working_mode=(1, 1, 1), velocity=(0.0, 0.0, 0.0),
                 acceleration=(0.0, 0.0, 0.0), hint=None, name: str = "start") -> "ActuatorStart":
        """The start whose pose is the DK solution of rho (3,) in `working_mode`. With several
        such solutions `hint` (a pose (3,)) picks the nearest (alpha modulo 2 pi); without a
        hint that is an AmbiguousStartError listing the candidates. No solution: ValueError.
        `robot` a `Robot`; `rho`, `velocity`, `acceleration` 3 finite numbers each; `hint` None or
        a pose (3,) with |alpha| <= pi; `name` (a str) names the start in the errors. A value out
        of these rules is a ValueError naming the argument."""
        from kinematics import pose_difference  # noqa: PLC0415

        name = check_instance("name", name, str, "a str")
        check_instance("robot", robot, Robot, "a Robot")
        mode = as_mode(mode)
        rho = check_vector(f"{name}.rho", rho)
        working_mode = as_working_mode(working_mode)
        velocity = check_vector(f"{name}.velocity", velocity, "3 finite numbers (one per actuator)")
        acceleration = check_vector(f"{name}.acceleration", acceleration, "3 finite numbers (one per actuator)")
        if hint is not None:
            hint = check_vector(f"{name}.pose", hint)
            check_alpha(f"{name}.pose", mode, hint)
        sols = robot.dk(mode, rho)
        sols = sols[np.isfinite(sols).all(axis=1)]
        sigma = np.asarray(as_working_mode(working_mode), float)
        if len(sols):
            signs = np.sign(robot.det_b_factors(mode, sols, np.broadcast_to(rho, sols.shape)))
            sols = sols[np.all(signs == sigma, axis=1)]
        if not len(sols):
            raise ValueError(f"{name}.rho: no direct-kinematics solution of rho = {rho.tolist()} in mode "
                             f"{int(mode)} and working mode {sigma.astype(int).tolist()}")
        if hint is None and len(sols) > 1:
            raise AmbiguousStartError(name, mode, sols)
        if hint is None:
            pose = sols[0]
        else:
            d = pose_difference(robot.model(mode).spec.angle_index, sols, hint[None])
            pose = sols[int(np.argmin(np.einsum("ki,ki->k", d, d)))]
        return cls(mode, pose, rho, velocity, acceleration)


class AmbiguousStartError(ValueError):
    """rho has several DK solutions in the working mode and no pose hint picks one."""

    def __init__(self, name: str, mode: Mode, candidates: np.ndarray):
        from kinematics import spec  # noqa: PLC0415

        coords = spec(mode).coords
        listed = "; ".join("{" + ", ".join(f"{c}: {v:.6g}" for c, v in zip(coords, p)) + "}" for p in candidates)
        super().__init__(f"{name}.pose: rho has {len(candidates)} direct-kinematics solutions in the working "
                         f"mode ({listed}); give {name}.pose as a hint (the nearest is used)")
        self.candidates = candidates


def start_state(request: "PlanRequest") -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(rho, v, a) (3,) each of a moving start, which the first segment starts in exactly, or None
    (at rest at the start pose)."""
    start = request.start
    return start.state if isinstance(start, ActuatorStart) and start.moving else None


class Policy(StrEnum):
    """Where modes are switched: HOME through x = z = alpha = 0, MANIFOLD anywhere on the
    transition manifold."""

    HOME = "home"
    MANIFOLD = "manifold"


class Objective(StrEnum):
    """What the optimiser minimises: TIME (the duration) or SMOOTH (the jerk)."""

    TIME = "time"
    SMOOTH = "smooth"


def _member(enum: type[StrEnum], value, field_name: str):
    """`value` as a member of `enum`, or a ValueError naming the field and the choices."""
    try:
        return enum(value)
    except (ValueError, TypeError):
        choices = " or ".join(f"'{m.value}'" for m in enum)
        raise ValueError(f"{field_name}: must be {choices}, got {value!r}") from None


@dataclass(frozen=True)
class Transitions:
    """How modes are switched: `policy` (a `Policy`, or its name: 'home' or 'manifold') and
    `dwell` s at rest at each switch, a finite number in [0, MAX_DWELL] (the scenario layer's
    rule). A value out of these rules is a ValueError naming the argument."""

    policy: Policy = Policy.HOME
    dwell: float = 0.5

    def __post_init__(self) -> None:
        object.__setattr__(self, "policy", _member(Policy, self.policy, "transitions.policy"))
        object.__setattr__(self, "dwell", check_number("transitions.dwell", self.dwell, ge=0, le=MAX_DWELL))


@dataclass(frozen=True)
class PlanRequest:
    """A whole planning problem: start, ordered waypoints, goal, all in one working mode.

    `start` a `Waypoint` or an `ActuatorStart`; `goal` a `Waypoint` (None only to verify a
    motion stopped before its goal: `plan` needs one); `limits` a `Limits`;
    `waypoints` a sequence of `Waypoint`s (a pass-through one, `stop` False, in the mode of the
    stops around it: `check_pass_through`; start and goal are stops); `working_mode` 3 signs +-1; `margins` a `Margins`
    and `transitions` a `Transitions` (None: the defaults); `objective` an `Objective` or its
    name ('time' or 'smooth'); `pose_bounds` None or a mapping {coordinate: (min, max)} of
    finite numbers min < max, the alpha bound within [-pi, pi] (the scenario layer's rule);
    `uncertainty` None or a `kinematics.Uncertainty` (the lengths' box and the tracking band
    the certificate must hold under; None or all zero: the nominal robot, exact tracking);
    `path_tolerance` a `PathTolerance` or None (the default: 1e-5 l, 1e-5 rad), how far the pose
    may be from a stop's path (`Waypoint.path`, whose rules are `check_paths`). A value out of
    these rules is a ValueError naming the argument."""

    start: Waypoint
    goal: Waypoint
    limits: Limits
    waypoints: tuple[Waypoint, ...] = ()
    working_mode: tuple[int, int, int] = (1, 1, 1)
    margins: Margins = field(default_factory=Margins)
    transitions: Transitions = field(default_factory=Transitions)
    objective: Objective = Objective.TIME
    pose_bounds: dict[str, tuple[float, float]] | None = None
    """Optional bounds on full-pose coordinates ('x', 'y', 'z', 'alpha'), kept in every mode."""
    uncertainty: Uncertainty | None = None
    """The robot's geometry and the actuators' tracking as far as known: certify under it."""
    path_tolerance: PathTolerance = field(default_factory=PathTolerance)
    """How far the pose may stray from a stop's path (`Waypoint.path`; default 1e-5 l, 1e-5 rad)."""

    def __post_init__(self) -> None:
        check_instance("start", self.start, Waypoint, "a Waypoint or an ActuatorStart")
        if self.goal is not None:  # None: a motion verified up to a stop time (verify_trajectory's stop_at)
            check_instance("goal", self.goal, Waypoint, "a Waypoint")
        check_instance("limits", self.limits, Limits, "a Limits")
        if self.margins is None:
            object.__setattr__(self, "margins", Margins())
        check_instance("margins", self.margins, Margins, "a Margins or None")
        if self.transitions is None:
            object.__setattr__(self, "transitions", Transitions())
        check_instance("transitions", self.transitions, Transitions, "a Transitions or None")
        object.__setattr__(self, "working_mode", tuple(int(s) for s in as_working_mode(self.working_mode)))
        if self.pose_bounds is not None:
            if not isinstance(self.pose_bounds, Mapping):
                raise ValueError(f"pose_bounds: must be a mapping {{coordinate: (min, max)}} or None, "
                                 f"got {_shown(self.pose_bounds)}")
            bounds = {}
            for c, b in self.pose_bounds.items():
                if c not in FULL_COORDS:
                    raise ValueError(f"pose_bounds: unknown coordinate {_shown(c)} (use x, y, z, alpha)")
                if isinstance(b, (str, bytes, Mapping)) or not hasattr(b, "__len__") or len(b) != 2:
                    raise ValueError(f"pose_bounds.{c}: expected (min, max), got {_shown(b)}")
                lo, hi = (check_number(f"pose_bounds.{c}", v) for v in b)
                if not lo < hi:
                    raise ValueError(f"pose_bounds.{c}: need finite min < max, got {list(b)}")
                if c == "alpha":
                    check_angle_bound("pose_bounds.alpha", lo, hi)
                bounds[c] = (lo, hi)
            object.__setattr__(self, "pose_bounds", bounds)
        waypoints = self.waypoints
        if isinstance(waypoints, (str, bytes, Mapping, Waypoint)) or not hasattr(waypoints, "__iter__"):
            raise ValueError(f"waypoints: must be a sequence of Waypoints, got {_shown(waypoints)}")
        waypoints = tuple(waypoints)
        for i, wp in enumerate(waypoints):
            check_instance(f"waypoints[{i}]", wp, Waypoint, "a Waypoint")
        object.__setattr__(self, "waypoints", waypoints)
        check_pass_through(self.start, waypoints, self.goal)
        if self.path_tolerance is None:
            object.__setattr__(self, "path_tolerance", PathTolerance())
        check_instance("path_tolerance", self.path_tolerance, PathTolerance, "a PathTolerance or None")
        check_paths(self.start, waypoints, self.goal)
        object.__setattr__(self, "objective", _member(Objective, self.objective, "objective"))
        if self.uncertainty is not None:
            check_instance("uncertainty", self.uncertainty, Uncertainty, "an Uncertainty or None")
            if self.uncertainty.nominal:
                object.__setattr__(self, "uncertainty", None)  # the nominal certificate, bit for bit

    @property
    def stops(self) -> tuple[Waypoint, ...]:
        """Start, waypoints (pass-through ones too) and goal, in order."""
        return (self.start, *self.waypoints, self.goal)

    @property
    def has_paths(self) -> bool:
        """Whether a stop is reached along a task-space path (`Waypoint.path`)."""
        return any(wp is not None and wp.path is not None for wp in self.stops)

    def paths(self) -> list[tuple[int, Path]]:
        """(index in `stops` of the stop reached along it, the resolved `Path`) of every path."""
        stops = self.stops
        return [(q, Path.between(wp.mode, stops[q - 1].pose, wp.path, wp.pose))
                for q, wp in enumerate(stops) if q and wp is not None and wp.path is not None]

    def without_paths(self) -> "PlanRequest":
        """The same stops without their paths (the plan the paths' legs are put into)."""
        if not self.has_paths:
            return self
        strip = lambda wp: wp if wp is None or wp.path is None else replace(wp, path=None)  # noqa: E731
        return replace(self, start=strip(self.start), goal=strip(self.goal),
                       waypoints=tuple(strip(wp) for wp in self.waypoints))

    @property
    def passes_through(self) -> bool:
        """Whether a waypoint is passed at speed (`Waypoint.stop` False)."""
        return any(not wp.stop for wp in self.waypoints)

    def waypoints_to_stop(self, stops: int) -> tuple[Waypoint, ...]:
        """The waypoints up to the `stops`-th stop among them (`stop` True), the pass-through
        ones before it included: those a motion stopped early has reached when it has made
        `stops` stops (its pass-through waypoints after the last are not required; a motion
        that stops at pass-through waypoints too, the at-rest fallback's, counts them)."""
        if not self.passes_through:
            return self.waypoints[:stops]
        at = [i for i, wp in enumerate(self.waypoints) if wp.stop]
        if stops <= 0:
            return ()
        return self.waypoints[:at[stops - 1] + 1] if stops <= len(at) else self.waypoints[:stops]

    def at_rest(self) -> "PlanRequest":
        """The same request with every waypoint a stop: the pass-through plan's fallback."""
        if not self.passes_through:
            return self
        return replace(self, waypoints=tuple(wp if wp.stop else replace(wp, stop=True) for wp in self.waypoints))


def check_pass_through(start: Waypoint, waypoints: tuple[Waypoint, ...], goal: Waypoint | None) -> None:
    """The rules of pass-through waypoints (`Waypoint.stop` False), each a ValueError naming the
    field: the start and the goal are stops; a pass-through waypoint is in the mode of the stop
    before it and of the stop after it (a mode switch happens at rest)."""
    if not start.stop:
        raise ValueError("start.stop: the start is a stop (stop: false is for waypoints only)")
    if goal is not None and not goal.stop:
        raise ValueError("goal.stop: the goal is a stop (stop: false is for waypoints only)")
    stops = (start, *waypoints) + (() if goal is None else (goal,))
    for i, wp in enumerate(waypoints):
        if wp.stop:
            continue
        k = i + 1  # index in stops
        before = next(stops[q] for q in range(k - 1, -1, -1) if stops[q].stop)
        after = next((stops[q] for q in range(k + 1, len(stops)) if stops[q].stop), None)
        for name, other in (("the stop before it", before), ("the stop after it", after)):
            if other is not None and other.mode != wp.mode:
                raise ValueError(f"waypoints[{i}].stop: a pass-through waypoint (stop: false) must be in the "
                                 f"mode of the stops around it (a mode switch happens at rest): it is in mode "
                                 f"{int(wp.mode)}, {name} in mode {int(other.mode)}")


def check_paths(start: Waypoint, waypoints: tuple[Waypoint, ...], goal: Waypoint | None) -> None:
    """The rules of task-space paths (`Waypoint.path`), each a ValueError naming the field: the
    start has none (no stop before it); a path leads from the stop before it in the same mode
    (a mode switch is no path); not from a moving start; from a stop to a stop (not to or from
    a pass-through waypoint, which the legs without a path may have); it joins two different poses; an arc's via point has the
    mode's position coordinates and is not collinear with the two stops."""
    if start.path is not None:
        raise ValueError("start.path: the start has no stop before it to follow a path from")
    stops = (start, *waypoints) + (() if goal is None else (goal,))
    names = ["start"] + [f"waypoints[{i}]" for i in range(len(waypoints))] + (["goal"] if goal is not None else [])
    for q in range(1, len(stops)):
        wp, prev = stops[q], stops[q - 1]
        if wp.path is None:
            continue
        name = f"{names[q]}.path"
        if not wp.stop:
            raise ValueError(f"{name}: a pass-through waypoint (stop: false) cannot end a path (a path runs from a "
                             f"stop to a stop)")
        if not prev.stop:
            raise ValueError(f"{name}: the waypoint before it is passed at speed (stop: false): a path runs from a "
                             f"stop to a stop")
        if prev.mode != wp.mode:
            raise ValueError(f"{name}: a path stays in one mode, but the stop before it is in mode {int(prev.mode)} "
                             f"and this one in mode {int(wp.mode)}")
        if q == 1 and getattr(start, "moving", False):
            raise ValueError(f"{name}: the leg from a moving start (velocity or acceleration) cannot follow a path")
        path = Path.between(wp.mode, prev.pose, wp.path, wp.pose, name=name)
        if path.length == 0.0 and path.turn == 0.0:
            raise ValueError(f"{name}: the stop is the stop before it (no path to follow between them)")
