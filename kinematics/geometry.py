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
