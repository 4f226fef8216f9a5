"""Why a plan could not be made: one exception type per cause, all `PlanningError`s.

Every error carries typed fields besides its message, so that callers (the pipeline's
refinement, the CLI, other planners) branch on data, never on the message text:
`segment` (index or None), `check` (the verifier's property name, see planner.checks.verification
CHECKS, or None), `status` (the NLP solver's return status or None)."""

from __future__ import annotations


class PlanningError(Exception):
    """A valid request for which no verified motion was found."""

    def __init__(self, message: str = "", *, segment: int | None = None, check: str | None = None,
                 status: str | None = None, verification=None):
        super().__init__(message)
        self.segment = segment
        self.check = check
        self.status = status
        self.verification = verification


class UnreachablePoseError(PlanningError):
    """A start, goal, waypoint or switch pose that a leg cannot reach."""


class SingularPoseError(PlanningError):
    """A pose closer to a parallel or serial singularity than the margin (value and margin)."""

    def __init__(self, message: str = "", *, value: float | None = None, margin: float | None = None,
                 **kw):
        super().__init__(message, **kw)
        self.value = value
        self.margin = margin


class NoRouteError(PlanningError):
    """No sequence of modes and transitions joins the poses (e.g. another aspect, home policy)."""


class SolverError(PlanningError):
    """The optimiser failed (after refinement): `status` is its return status."""

    @property
    def infeasible(self) -> bool:
        """IPOPT proved the problem locally infeasible (more knots rarely help)."""
        return self.status == "Infeasible_Problem_Detected"


class VerificationError(PlanningError):
    """A motion that failed the independent verification after every refinement;
    `verification` holds the verifier's full result."""


class ProfileError(PlanningError):
    """Ruckig could not time a segment within the actuator limits (segment and knot)."""


class StartStateError(PlanningError):
    """A moving start (velocity, acceleration) that no verified motion brings to rest: a state
    beyond the limits, or one whose fastest stop crosses a margin or a limit."""


class GridError(PlanningError):
    """No jerk-limited motion on the output grid was found for a segment (`segment`; `dt`, s)."""

    def __init__(self, message: str = "", *, dt: float | None = None, **kw):
        super().__init__(message, **kw)
        self.dt = dt
