"""Kinematics of the 3-PRPiR multi-mode parallel robot, derived from its geometry.

Public API: `Robot`, `Mode`, `Geometry`, `Uncertainty` (a box of lengths and a tracking band), `WORKING_MODES`, `manifold`, `Manifold`,
`UnreachableError`, `NotOnManifoldError`, `KinematicsError`, `wrap`; interval enclosures:
`interval_function` (any SX Function), `Robot.interval`, `enclose_pose` (Krawczyk); their
compiled kernels and the numpy fallback: `kinematics.kernels` (MMPR_KERNELS=auto|c|numpy).
"""

from .angles import pose_difference, wrap
from .errors import KinematicsError, NotOnManifoldError, UnreachableError
from .geometry import Geometry, Uncertainty
from .interval import interval_function
from .krawczyk import enclose_pose
from .modes import ALL_MODES, FULL_COORDS, MODE_NUMBERS, SPECS, WORKING_MODES, Mode, ModeSpec, as_mode, spec
from .robot import Robot
from .transitions import HOME_COORDS, Manifold, manifold

__all__ = [
    "ALL_MODES", "FULL_COORDS", "MODE_NUMBERS", "HOME_COORDS", "SPECS", "WORKING_MODES",
    "Geometry", "KinematicsError", "Manifold", "Mode", "ModeSpec", "NotOnManifoldError",
    "Robot", "Uncertainty", "UnreachableError", "as_mode", "enclose_pose", "interval_function", "manifold", "pose_difference", "spec", "wrap",
]
