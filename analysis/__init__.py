"""Workspace, joint-space and transition analysis of the 3-PRPiR robot (the paper's Sec. 3.2
and 5), built on `kinematics`; the reach atlas (`analysis.atlas`) plans with `planner`.

Public API: `joint_space_map`, `aspect_map`, `robot_for`, `MODELS`; `aspect_of`, `Aspect`
(`analysis.query`), `find_splits`, `reachable_aspects` (`analysis.transitions`).
"""

from .joint_space import JointSpaceMap, joint_space_map
from .variants import MODELS, PrintedMode4Geometry, robot_for
from .workspace import AspectMap, aspect_map

__all__ = ["AspectMap", "JointSpaceMap", "MODELS", "PrintedMode4Geometry", "aspect_map",
           "joint_space_map", "robot_for"]
