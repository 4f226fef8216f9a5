"""Why a plan could not be made: one exception type per cause, all `PlanningError`s."""


class PlanningError(Exception):
    """A valid request for which no verified motion was found."""


class UnreachablePoseError(PlanningError):
    """A start, goal, waypoint or switch pose that a leg cannot reach."""


class SingularPoseError(PlanningError):
    """A pose closer to a parallel or serial singularity than the margin (value and margin)."""


class NoRouteError(PlanningError):
    """No sequence of modes and transitions joins the poses (e.g. another aspect, home policy)."""


class SolverError(PlanningError):
    """The optimiser failed (after refinement) on a segment: segment index and IPOPT status."""


class VerificationError(PlanningError):
    """A solved trajectory that failed the independent dense check after every refinement."""


class ProfileError(PlanningError):
    """Ruckig could not time a segment within the actuator limits (segment and knot)."""
