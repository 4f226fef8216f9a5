"""mmpr planner: singularity-free, jerk-limited motions of the 3-PRPiR robot across modes.

Public API: `plan(robot, request) -> Plan` (the one pipeline, `planner.pipeline`), the problem
statement (`PlanRequest`, `Waypoint`, `Limits`, `Margins`, `Transitions`; a stop's task-space
path `PathSpec` and its `PathTolerance`), `Plan` (the final
verified motion: `trajectory(dt)`, `report(dt)`), `ActuatorStart` (a start given by the
actuators' state; `planner.online` replans from and stops any plan's state), the verifier
(`verify_motion`, `verify_trajectory`, `Verification`, `Violation`), `Trajectory`,
`SegmentProblem` (one segment as a library NLP), and the `PlanningError` family.

The names are loaded on first use (PEP 562), so that `import planner.model` (the data model
the viewer reads) loads neither CasADi's NLP nor Ruckig. The rooms:

- `planner.model`: the problem statement and the motion data model (numpy and `kinematics`);
- `planner.search`: routes across modes and aspects, time bounds, initial guesses;
- `planner.optimiser`: the CasADi NLP of a chain of segments and its solver backends;
- `planner.profile`: Ruckig's time-optimal motions, starts in motion, the motion on the output grid;
- `planner.checks`: the verifier and its interval certificate;
- `planner.edge`: files (scenario YAML, CSV and other writers) and the parallel executor;
- here: errors, the pipeline (`plan`), online replanning, `SegmentProblem`, the report.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

_WHERE = {
    "planner.errors": ("NoRouteError", "PathError", "PlanningError", "ProfileError", "SingularPoseError",
                       "SolverError", "StartStateError", "UnreachablePoseError", "VerificationError"),
    "planner.model.path": ("PathSpec", "PathTolerance"),
    "planner.pipeline": ("Plan", "PlannerOptions", "PlanStats", "PlanStatus", "plan"),
    "planner.model.problem": ("ActuatorStart", "Limits", "Margins", "Objective", "PlanRequest", "Policy",
                              "Transitions", "Waypoint"),
    "planner.segment": ("SegmentProblem", "SegmentSolution"),
    "planner.model.trajectory": ("Trajectory",),
    "planner.checks.verification": ("Tolerances", "Verification", "Violation", "verify_motion",
                                    "verify_trajectory"),
}
_MODULE_OF = {name: module for module, names in _WHERE.items() for name in names}

__all__ = sorted(_MODULE_OF)


def __getattr__(name: str):
    module = _MODULE_OF.get(name)
    if module is None:
        raise AttributeError(f"module 'planner' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # later lookups skip this function
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


if TYPE_CHECKING:  # for type checkers and IDEs: the same names, eagerly
    from planner.checks.verification import Tolerances, Verification, Violation, verify_motion, verify_trajectory
    from planner.errors import (NoRouteError, PathError, PlanningError, ProfileError, SingularPoseError,
                                SolverError, StartStateError, UnreachablePoseError, VerificationError)
    from planner.model.path import PathSpec, PathTolerance
    from planner.model.problem import (ActuatorStart, Limits, Margins, Objective, PlanRequest, Policy, Transitions,
                                       Waypoint)
    from planner.model.trajectory import Trajectory
    from planner.pipeline import Plan, PlannerOptions, PlanStats, PlanStatus, plan
    from planner.segment import SegmentProblem, SegmentSolution
