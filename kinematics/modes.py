"""The one definition of each operation mode: which pose coordinates move, which are locked,
and the axis the platform turns about. Points, constraints, IK, DK, Jacobians and
singularities are all derived from this table and from `Geometry` (see `symbolic.py`).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

FULL_COORDS = ("x", "y", "z", "alpha")
"""Order of the full platform pose (x, y, z, alpha); alpha turns about the mode's axis."""


class Mode(IntEnum):
    """Operation modes of the paper's Table 1."""

    TRANSLATION = 1  # x, y, z
    PLANAR_XY = 2  # x, y, rotation about z
    PPR_X = 3  # x, y, rotation about x
    PLANAR_YZ = 4  # y, z, rotation about z


@dataclass(frozen=True)
class ModeSpec:
    """Coordinates of a mode: `coords` are the mode pose's coordinates in order, `locked` the
    full-pose coordinates held at 0, `axis` the unit rotation axis (None: no rotation)."""

    mode: Mode
    coords: tuple[str, str, str]
    locked: tuple[str, ...]
    axis: tuple[float, float, float] | None

    @property
    def index(self) -> tuple[int, int, int]:
        """Indices of the mode's coordinates in the full pose (x, y, z, alpha)."""
        return tuple(FULL_COORDS.index(c) for c in self.coords)  # type: ignore[return-value]

    @property
    def rotates(self) -> bool:
        return self.axis is not None

    @property
    def angle_index(self) -> int | None:
        """Index of alpha in the mode pose, or None for mode 1."""
        return self.coords.index("alpha") if "alpha" in self.coords else None


SPECS: dict[Mode, ModeSpec] = {
    Mode.TRANSLATION: ModeSpec(Mode.TRANSLATION, ("x", "y", "z"), ("alpha",), None),
    Mode.PLANAR_XY: ModeSpec(Mode.PLANAR_XY, ("x", "y", "alpha"), ("z",), (0.0, 0.0, 1.0)),
    # The paper's C3 = [x, y + d4 sin(alpha), d4 cos(alpha)] turns [0, 0, d4] about -x: the
    # printed sign of alpha is kept because Eq. (c3) and the serial condition use it.
    Mode.PPR_X: ModeSpec(Mode.PPR_X, ("x", "y", "alpha"), ("z",), (-1.0, 0.0, 0.0)),
    Mode.PLANAR_YZ: ModeSpec(Mode.PLANAR_YZ, ("y", "z", "alpha"), ("x",), (0.0, 0.0, 1.0)),
}

ALL_MODES: tuple[Mode, ...] = tuple(Mode)
MODE_NUMBERS: tuple[int, ...] = tuple(int(m) for m in Mode)
"""The operation modes as the numbers files and command lines use."""


def as_mode(mode: int | Mode) -> Mode:
    """Validate a mode number (1-4)."""
    # bool (also numpy's) is not a mode number, and neither is 1.5 (int() would truncate it).
    if isinstance(mode, (bool, np.bool_)):
        raise ValueError(f"mode: must be one of 1, 2, 3, 4, got {mode!r}")
    try:
        number = int(mode)
        if isinstance(mode, (float, np.floating)) and number != mode:
            raise ValueError
        return Mode(number)
    except (ValueError, TypeError, OverflowError):
        raise ValueError(f"mode: must be one of 1, 2, 3, 4, got {mode!r}") from None


def spec(mode: int | Mode) -> ModeSpec:
    return SPECS[as_mode(mode)]


WORKING_MODES: tuple[tuple[int, int, int], ...] = tuple(
    (s1, s2, s3) for s1 in (1, -1) for s2 in (1, -1) for s3 in (1, -1)
)
"""All 8 working modes sigma, sigma_i = sign(rho_i - C_i,y)."""


def as_working_mode(working_mode) -> np.ndarray:
    """Validate a working mode: three entries, each +1 or -1; returns float array (3,)."""
    try:
        arr = np.asarray(working_mode) if not isinstance(working_mode, (str, bytes, dict)) else None
    except (TypeError, ValueError, OverflowError):
        arr = None
    if arr is None or arr.dtype.kind not in "biuf":
        raise ValueError(f"working_mode: must have 3 entries of +1/-1, got {working_mode!r:.60}")
    if arr.dtype == bool:
        raise ValueError(f"working_mode: entries must be +1 or -1, got booleans {arr.tolist()}")
    if arr.shape != (3,):
        raise ValueError(f"working_mode: must have 3 entries of +1/-1, got shape {arr.shape}")
    if not np.all(np.abs(arr) == 1):  # (np.isin costs ~0.1 ms per call: this is on hot paths)
        raise ValueError(f"working_mode: entries must be +1 or -1, got {arr.tolist()}")
    return arr.astype(float)
