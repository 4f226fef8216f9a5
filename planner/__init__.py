"""mmpr planner: singularity-free, jerk-limited motions of the 3-PRPiR robot across modes.

Public API: `plan(robot, request) -> Plan`, the problem statement (`PlanRequest`, `Waypoint`,
`Limits`, `Margins`, `Transitions`), `Plan`, `Trajectory`, `SegmentProblem` (one segment as
a library NLP), and the `PlanningError` family.
"""

from .errors import (NoRouteError, PlanningError, ProfileError, SingularPoseError, SolverError,
                     UnreachablePoseError, VerificationError)
from .planning import Plan, PlannerOptions, PlanStatus, plan
from .actuator_profile import Profile, profile
from .problem import Limits, Margins, PlanRequest, Transitions, Waypoint
from .segment import SegmentProblem, SegmentSolution
from .trajectory import Trajectory

__all__ = [
    "Limits", "Margins", "NoRouteError", "SegmentProblem", "SegmentSolution", "Plan", "PlanRequest", "PlanStatus", "PlannerOptions",
    "PlanningError", "Profile", "ProfileError", "profile", "SingularPoseError", "SolverError", "Trajectory",
    "Transitions", "UnreachablePoseError", "VerificationError", "Waypoint", "plan",
]
