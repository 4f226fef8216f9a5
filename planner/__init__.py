"""mmpr planner: singularity-free, jerk-limited motions of the 3-PRPiR robot across modes.

Public API: `plan(robot, request) -> Plan` (the one pipeline, `planner.pipeline`), the problem
statement (`PlanRequest`, `Waypoint`, `Limits`, `Margins`, `Transitions`), `Plan` (the final
verified motion: `trajectory(dt)`, `report(dt)`), `ActuatorStart` (a start given by the
actuators' state; `planner.online` replans from and stops any plan's state), the verifier
(`verify_motion`, `verify_trajectory`, `Verification`, `Violation`), `Trajectory`, `SegmentProblem` (one segment
as a library NLP), and the `PlanningError` family.
"""

from .errors import (NoRouteError, PlanningError, ProfileError, SingularPoseError, SolverError,
                     StartStateError, UnreachablePoseError, VerificationError)
from .pipeline import Plan, PlannerOptions, PlanStats, PlanStatus, plan
from .problem import ActuatorStart, Limits, Margins, PlanRequest, Transitions, Waypoint
from .segment import SegmentProblem, SegmentSolution
from .trajectory import Trajectory
from .verification import Tolerances, Verification, Violation, verify_motion

__all__ = [
    "ActuatorStart", "StartStateError", "Limits", "Margins", "NoRouteError", "SegmentProblem", "SegmentSolution", "Plan", "PlanRequest",
    "PlanStats", "PlanStatus", "PlannerOptions", "PlanningError", "ProfileError", "SingularPoseError",
    "SolverError", "Tolerances", "Trajectory", "Transitions", "UnreachablePoseError", "Verification",
    "VerificationError", "Violation", "Waypoint", "plan", "verify_motion",
]
