"""Why a plan could not be made: one exception type per cause, all `PlanningError`s.

Every error carries typed fields besides its message, so that callers (the pipeline's
refinement, the CLI, other planners) branch on data, never on the message text:
`segment` (index or None), `check` (the verifier's property name, see planner.checks.verification
CHECKS, or None), `status` (the NLP solver's return status or None)."""

from __future__ import annotations

import copy
from enum import Enum


class PlanningError(Exception):
    """A valid request for which no verified motion was found."""

    def __init__(self, message: str = "", *, segment: int | None = None, check: str | None = None,
                 status: str | None = None, verification=None):
        super().__init__(message)
        self.segment = segment
        self.check = check
        self.status = status
        self.verification = verification

    def reworded(self, message: str):
        """The same error (type and every field) with another message."""
        new = copy.copy(self)
        new.args = (message,)
        return new


class UnreachablePoseError(PlanningError):
    """A start, goal, waypoint or switch pose that a leg cannot reach: `leg` (1..3) and its IK
    `discriminant` (< 0) when a leg is the cause (None for a pose outside bounds or stroke)."""

    def __init__(self, message: str = "", *, leg: int | None = None, discriminant: float | None = None,
                 **kwargs):
        super().__init__(message, **kwargs)
        self.leg = leg
        self.discriminant = discriminant


class SingularPoseError(PlanningError):
    """A pose closer to a parallel or serial singularity than the margin (value and margin)."""

    def __init__(self, message: str = "", *, value: float | None = None, margin: float | None = None,
                 **kw):
        super().__init__(message, **kw)
        self.value = value
        self.margin = margin


class NoRouteError(PlanningError):
    """No sequence of modes and transitions joins the poses (e.g. another aspect, home policy)."""


class SolverOutcome(Enum):
    """How an NLP solve ended, in the backends' common terms (`status` keeps the solver's own)."""

    SOLVED = "solved"
    INFEASIBLE = "locally infeasible"  # proved by the solver: more knots rarely help
    LIMIT = "iteration or time limit reached"
    FAILED = "failed otherwise"


class SolverError(PlanningError):
    """The optimiser failed (after refinement): `status` is its return status (the solver's
    text), `outcome` what that means (`SolverOutcome`); `time_budget`: the wall-time budget (s)
    that the solve used up (outcome LIMIT; None: it did not), which ends the plan at once."""

    def __init__(self, message: str = "", *, outcome: SolverOutcome = SolverOutcome.FAILED,
                 time_budget: float | None = None, **kwargs):
        super().__init__(message, **kwargs)
        self.outcome = outcome
        self.time_budget = time_budget

    @property
    def infeasible(self) -> bool:
        """The solver proved the problem locally infeasible (more knots rarely help)."""
        return self.outcome is SolverOutcome.INFEASIBLE


class VerificationError(PlanningError):
    """A motion that failed the independent verification after every refinement;
    `verification` holds the verifier's full result."""


class ProfileError(PlanningError):
    """Ruckig could not time a segment within the actuator limits (segment and knot)."""


class StartStateError(PlanningError):
    """A moving start (velocity, acceleration) that no verified motion brings to rest: a state
    beyond the limits, or one whose fastest stop crosses a margin or a limit. `proved`: the
    verdict is a proof (no motion from the state can keep the limits and margins); `closest`:
    the name of the stop tried that got furthest before it failed (its failed check in
    `check`, where and when in the message); `nlp_solves`: the NLP solves the plan call ran
    (None when it ended before planning)."""

    def __init__(self, message: str = "", *, proved: bool = False, closest: str | None = None,
                 nlp_solves: int | None = None, **kwargs):
        super().__init__(message, **kwargs)
        self.proved = proved
        self.closest = closest
        self.nlp_solves = nlp_solves


class GridError(PlanningError):
    """No jerk-limited motion on the output grid was found for a segment (`segment`; `dt`, s)."""

    def __init__(self, message: str = "", *, dt: float | None = None, **kw):
        super().__init__(message, **kw)
        self.dt = dt


class PathError(PlanningError):
    """A stop's task-space path (`Waypoint.path`) that no motion can follow: it crosses a margin,
    changes the aspect or the working mode, or leaves the workspace, the pose bounds or the
    stroke (`check`: the property, as the verifier names it). `stop`: the stop's name (e.g.
    'goal'); `parameter`: the path parameter s in [0, 1] where it first does; `pose`: the
    pose there (3,), in the mode's coordinates; `value`, `margin`: the quantity there and its
    bound (None where it has none: out of reach)."""

    def __init__(self, message: str = "", *, stop: str | None = None, parameter: float | None = None,
                 pose=None, value: float | None = None, margin: float | None = None, **kwargs):
        super().__init__(message, **kwargs)
        self.stop = stop
        self.parameter = parameter
        self.pose = pose
        self.value = value
        self.margin = margin
