"""Which robot model an analysis runs on: the corrected model, or the paper's printed variant.

`corrected` is `kinematics.Robot()` (the geometry of the paper's dimensions, from which every
equation is derived). `paper` is, per mode, the robot whose derived equations are the ones
the paper *prints* where those differ from the geometry (docs/errata.md):

- mode 1: Eq. (c1) prints (z - 7/10)^2 for leg 3, and the printed mode-1 parallel
  singularity polynomial follows from it. `Robot(d2=0.9)` reproduces exactly these two
  printed items, nothing more: it is not a robot the paper describes (its other mode-1
  equations and every other mode are the corrected geometry's).
- mode 4: the printed mode-4 inverse kinematics has discriminants
  sin^2 a - 100 z^2 + 10 cos a + 74 (leg 1), 99 - 100 z^2 (leg 2) and
  -400 z^2 + 640 z + 119 (leg 3). They are the constraints of legs whose guides sit at
  x = -1/2, 1/10 and 1/4 (instead of -1/4, 3/20 and 0), see `PrintedMode4Geometry`.
- modes 2 and 3: the printed equations agree with the geometry; the variant is the corrected
  model.

The variant exists only to show where the paper's numbers come from; planning never uses it.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from kinematics import Geometry, Mode, Robot, as_mode

MODELS = ("corrected", "paper")
"""Selectable models: the corrected geometry and the paper's printed variant."""


@dataclass(frozen=True)
class PrintedMode4Geometry(Geometry):
    """Geometry whose mode-4 equations are the paper's printed mode-4 IK.

    Only the x-coordinates of the actuator guides differ from `Geometry`: `guide_x` (3,) in
    length units. In mode 4 the platform stays in the plane x = 0, so each guide's x enters
    the constraint only through the constant (guide_x - C_i,x)^2, i.e. the leg's radius."""

    guide_x: tuple[float, float, float] = (-0.5, 0.1, 0.25)

    def base_points(self) -> np.ndarray:
        b = super().base_points().copy()
        b[:, 0] = self.guide_x
        return b


@lru_cache(maxsize=None)
def corrected_robot() -> Robot:
    """The corrected model (paper dimensions)."""
    return Robot()


@lru_cache(maxsize=None)
def paper_robot(mode: int | Mode) -> Robot:
    """The robot whose `mode` equations are the paper's printed ones (see module docstring)."""
    m = as_mode(mode)
    if m == Mode.TRANSLATION:
        return Robot(d2=0.9)
    if m == Mode.PLANAR_YZ:
        return Robot(geometry=PrintedMode4Geometry())
    return corrected_robot()


def robot_for(mode: int | Mode, model: str = "corrected") -> Robot:
    """The robot to analyse `mode` with, for model "corrected" or "paper"."""
    if model == "corrected":
        return corrected_robot()
    if model == "paper":
        return paper_robot(mode)
    raise ValueError(f"model: must be one of {', '.join(MODELS)}, got {model!r}")
