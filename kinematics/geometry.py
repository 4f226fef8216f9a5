"""Robot dimensions and the points that every mode is built from.

All lengths are in the robot's (normalised) length unit. The default values are the paper's:
d1 = 1/2, d2 = 1, d3 = 1/10, d4 = 1/10, l = 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Geometry:
    """Dimensions of the 3-PRPiR robot (all strictly positive and finite).

    d1: distance between the guides of legs 1 and 2 (before the d3 offset of leg 2).
    d2: height of the guide of leg 3 (before the d4 offset).
    d3: offset of the platform point C1 from P along the platform's x-axis.
    d4: offset of the platform point C3 from P along the platform's z-axis.
    l:  length of every leg.
    """

    d1: float = 0.5
    d2: float = 1.0
    d3: float = 0.1
    d4: float = 0.1
    l: float = 1.0

    def __post_init__(self) -> None:
        for name in ("d1", "d2", "d3", "d4", "l"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
                raise ValueError(f"{name}: must be a real number, got {value!r}")
            if not math.isfinite(value) or value <= 0.0:
                raise ValueError(f"{name}: must be positive and finite, got {value!r}")
            object.__setattr__(self, name, float(value))

    def base_points(self) -> np.ndarray:
        """Points b_i with B_i(rho) = b_i + rho_i * e_y; shape (3, 3), rows are legs."""
        return np.array(base_rows(self.d1, self.d2, self.d3, self.d4))

    def platform_offsets(self) -> np.ndarray:
        """Points c_i of the platform in its own frame, relative to P; shape (3, 3).

        C2 coincides with P: leg 2's guide is moved inwards by d3 (b_2,x = d1/2 - d3) so that
        it meets the platform on every rotation axis. This is what Eqs. (c1)-(c4) print for
        leg 2 (no alpha in it); the paper's printed C2 = P + d3 e_x is an erratum
        (docs/errata.md, E1).
        """
        return np.array(platform_rows(self.d3, self.d4))

    def lengths(self) -> tuple[float, float, float, float, float]:
        """(d1, d2, d3, d4, l), in the order of `LENGTHS` (the kernels' length input)."""
        return (self.d1, self.d2, self.d3, self.d4, self.l)


LENGTHS = ("d1", "d2", "d3", "d4", "l")
"""The robot's lengths in the order the parametric models take them (`symbolic.parametric_model`)."""


def base_rows(d1, d2, d3, d4) -> tuple[tuple, tuple, tuple]:
    """The points b_i (rows are legs) as expressions in the lengths: floats give the numbers
    of `Geometry.base_points`, CasADi SX symbols the parametric points (the one definition)."""
    return ((-d1 / 2.0, 0.0, 0.0),
            (d1 / 2.0 - d3, 0.0, 0.0),
            (0.0, 0.0, d2 - d4))


def platform_rows(d3, d4) -> tuple[tuple, tuple, tuple]:
    """The points c_i (rows are legs) as expressions in the lengths (see `base_rows`)."""
    return ((-d3, 0.0, 0.0),
            (0.0, 0.0, 0.0),
            (0.0, 0.0, d4))


ACTUATOR_AXIS = np.array([0.0, 1.0, 0.0])
"""Direction of every actuated prismatic joint (the y-axis)."""


@dataclass(frozen=True)
class Uncertainty:
    """How far the real robot may be from the one planned for, in the robot's length unit.

    geometry (5,): half-widths of the boxes of d1, d2, d3, d4, l (the order of `LENGTHS`): the
    real length lies in [nominal - delta, nominal + delta]. tracking: the actuators' deviation
    from the planned rho(t), |rho_real(t) - rho(t)| <= tracking at every instant, per actuator
    (a position error only: its rate is not bounded). Both >= 0 and finite; the nominal robot
    with no tracking error is the all-zero value. A certificate under an `Uncertainty` holds
    for every robot in the box and every actuator motion within the tracking band
    (planner.checks.certify).
    """

    geometry: tuple[float, float, float, float, float] = (0.0, 0.0, 0.0, 0.0, 0.0)
    tracking: float = 0.0

    def __post_init__(self) -> None:
        g = self.geometry
        if isinstance(g, (str, bytes)) or not hasattr(g, "__len__") or len(g) != len(LENGTHS):
            raise ValueError(f"geometry: expected {len(LENGTHS)} half-widths ({', '.join(LENGTHS)}), got {g!r:.80}")
        values = []
        for name, value in zip(LENGTHS, g):
            values.append(_half_width(f"geometry.{name}", value))
        object.__setattr__(self, "geometry", tuple(values))
        object.__setattr__(self, "tracking", _half_width("tracking", self.tracking))

    @classmethod
    def of(cls, geometry: float | dict | tuple = 0.0, tracking: float = 0.0) -> "Uncertainty":
        """From one half-width for every length, a mapping {length name: half-width} (the
        others 0), or the five half-widths."""
        if isinstance(geometry, dict):
            unknown = sorted(set(geometry) - set(LENGTHS))
            if unknown:
                raise ValueError(f"geometry: unknown length {unknown[0]!r} (use {', '.join(LENGTHS)})")
            geometry = tuple(geometry.get(name, 0.0) for name in LENGTHS)
        elif not hasattr(geometry, "__len__") or isinstance(geometry, (str, bytes)):
            geometry = (geometry,) * len(LENGTHS)
        return cls(tuple(geometry), tracking)

    @property
    def nominal(self) -> bool:
        """No uncertainty at all (the certificate is then the nominal one, bit for bit)."""
        return not any(self.geometry) and self.tracking == 0.0

    def check(self, geometry: Geometry) -> "Uncertainty":
        """Itself, if it makes sense for the robot: every length's half-width below the length
        (each length in its box stays positive) and the tracking error below l (an error the
        size of a leg cannot be certified anywhere); else a ValueError naming the field."""
        for name, delta in zip(LENGTHS, self.geometry):
            nominal = getattr(geometry, name)
            if not delta < nominal:
                raise ValueError(f"geometry.{name}: the half-width {delta!r} must be below the length itself "
                                 f"({nominal!r}): the length's box would reach 0")
        if not self.tracking < geometry.l:
            raise ValueError(f"tracking: {self.tracking!r} must be below the leg length l = {geometry.l!r}")
        return self

    def lengths(self, geometry: Geometry) -> tuple[np.ndarray, np.ndarray]:
        """The boxes of (d1, d2, d3, d4, l): (lo (5,), hi (5,)), rounded outward (the kernels'
        length input)."""
        g = np.asarray(geometry.lengths(), dtype=float)
        d = np.asarray(self.geometry, dtype=float)
        lo = np.where(d > 0, np.nextafter(g - d, -np.inf), g)
        hi = np.where(d > 0, np.nextafter(g + d, np.inf), g)
        return lo, hi

    def as_dict(self) -> dict:
        """{"geometry": {d1: ..., l: ...}, "tracking": e} (a report's or a file's record)."""
        return {"geometry": dict(zip(LENGTHS, self.geometry)), "tracking": self.tracking}

    @classmethod
    def from_dict(cls, data: dict) -> "Uncertainty":
        """The inverse of `as_dict` (either key may be missing: 0); ValueError naming the field."""
        if not isinstance(data, dict) or set(data) - {"geometry", "tracking"}:
            raise ValueError(f"uncertainty: expected a mapping with geometry and tracking, got {data!r:.80}")
        return cls.of(data.get("geometry", 0.0), data.get("tracking", 0.0))


def _half_width(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise ValueError(f"{name}: must be a real number, got {value!r:.60}")
    if not math.isfinite(value) or value < 0.0:
        raise ValueError(f"{name}: must be finite and >= 0, got {value!r}")
    return float(value)
