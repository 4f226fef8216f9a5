"""The statement of a planning problem, independent of how it is solved.

Units: lengths in the robot's unit, time in s, angles in rad.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from functools import lru_cache

import numpy as np

from kinematics import FULL_COORDS, Mode, Robot, as_mode
from kinematics.modes import as_working_mode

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


def _per_actuator(name: str, value) -> np.ndarray:
    arr = np.broadcast_to(np.asarray(value, dtype=float), (3,)).copy() if np.ndim(value) == 0 \
        else np.asarray(value, dtype=float)
    if arr.shape != (3,):
        raise ValueError(f"{name}: give a scalar or 3 values (one per actuator), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name}: must be positive and finite, got {arr.tolist()}")
    return arr


def _stroke(value) -> tuple[np.ndarray, np.ndarray]:
    """(lo (3,), hi (3,)) from one [min, max] pair (every actuator), three pairs (3, 2), or
    the stored form itself, (lo (3,), hi (3,)) (2, 3)."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"stroke: give [min, max] or 3 pairs [[min, max], ...] (one per actuator), "
                         f"got {value!r}") from None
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

    `stroke`: None, or the range of each rho_i (length unit), stored as (lo (3,), hi (3,));
    give one (min, max) pair for every actuator or three pairs, one per actuator."""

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
        """The same limits times `factor` (stroke unchanged): the optimiser plans inside them."""
        return Limits(self.max_velocity * factor, self.max_acceleration * factor,
                      self.max_jerk * factor, self.stroke)


@dataclass(frozen=True)
class Margins:
    """Singularity margins per mode: |det A| >= det_a[mode] and |det B| >= det_b[mode].

    Modes not given take the defaults of `robot` (`default_margins`; None: the paper's robot);
    `plan()` re-derives them for the robot it plans for (`resolve`), so a request written without
    margins is right for any geometry. `given_a` / `given_b`: the modes given explicitly."""

    det_a: dict[Mode, float] = field(default_factory=dict)
    det_b: dict[Mode, float] = field(default_factory=dict)
    robot: Robot | None = field(default=None, compare=False, repr=False)
    given_a: frozenset = field(init=False, default=frozenset())
    given_b: frozenset = field(init=False, default=frozenset())

    def __post_init__(self) -> None:
        defaults = default_margins(self.robot)
        for name, default in (("det_a", defaults[0]), ("det_b", defaults[1])):
            table = {as_mode(k): float(v) for k, v in (getattr(self, name) or {}).items()}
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
    """A pose at rest in a mode: `pose` (3,) in the mode's coordinate order."""

    mode: Mode
    pose: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "mode", as_mode(self.mode))
        pose = np.asarray(self.pose, dtype=float)
        if pose.shape != (3,) or not np.all(np.isfinite(pose)):
            raise ValueError(f"pose: expected 3 finite numbers, got {np.asarray(self.pose).tolist()}")
        object.__setattr__(self, "pose", pose)


@dataclass(frozen=True)
class ActuatorStart(Waypoint):
    """A start given by the actuators' state: `rho`, `velocity`, `acceleration` (3,) each (length
    unit, / s, / s^2). `pose` (3,) is its DK solution on the working-mode branch (`from_rho`
    finds it); the first segment starts exactly in this state."""

    rho: np.ndarray = None
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    acceleration: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        super().__post_init__()
        for name in ("rho", "velocity", "acceleration"):
            arr = np.asarray(getattr(self, name), dtype=float)
            if arr.shape != (3,) or not np.all(np.isfinite(arr)):
                raise ValueError(f"start.{name}: expected 3 finite numbers (one per actuator), "
                                 f"got {np.asarray(getattr(self, name)).tolist()}")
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
        hint that is an AmbiguousStartError listing the candidates. No solution: ValueError."""
        from kinematics import pose_difference  # noqa: PLC0415

        mode = as_mode(mode)
        rho = np.asarray(rho, dtype=float)
        if rho.shape != (3,) or not np.all(np.isfinite(rho)):
            raise ValueError(f"{name}.rho: expected 3 finite numbers, got {np.asarray(rho).tolist()}")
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
            hint = np.asarray(hint, dtype=float)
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
    except ValueError:
        choices = " or ".join(f"'{m.value}'" for m in enum)
        raise ValueError(f"{field_name}: must be {choices}, got {value!r}") from None


@dataclass(frozen=True)
class Transitions:
    """How modes are switched: `policy` (a `Policy`, or its name) and `dwell` s at rest at each
    switch."""

    policy: Policy = Policy.HOME
    dwell: float = 0.5

    def __post_init__(self) -> None:
        object.__setattr__(self, "policy", _member(Policy, self.policy, "transitions.policy"))
        if not np.isfinite(self.dwell) or self.dwell < 0:
            raise ValueError(f"transitions.dwell: must be >= 0, got {self.dwell}")


@dataclass(frozen=True)
class PlanRequest:
    """A whole planning problem: start, ordered waypoints, goal, all in one working mode."""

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

    def __post_init__(self) -> None:
        object.__setattr__(self, "working_mode", tuple(int(s) for s in as_working_mode(self.working_mode)))
        if self.pose_bounds is not None:
            bounds = {}
            for c, b in self.pose_bounds.items():
                if c not in FULL_COORDS:
                    raise ValueError(f"pose_bounds: unknown coordinate {c!r} (use x, y, z, alpha)")
                lo, hi = (float(v) for v in b)
                if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
                    raise ValueError(f"pose_bounds.{c}: need finite min < max, got {list(b)}")
                bounds[c] = (lo, hi)
            object.__setattr__(self, "pose_bounds", bounds)
        object.__setattr__(self, "waypoints", tuple(self.waypoints))
        object.__setattr__(self, "objective", _member(Objective, self.objective, "objective"))

    @property
    def stops(self) -> tuple[Waypoint, ...]:
        return (self.start, *self.waypoints, self.goal)
