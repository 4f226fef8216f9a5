"""Every property the verifier can report, as one table: its name (`Check`), what it says and
what the pipeline's refinement can do about a failure of it (`Cure`)."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum, StrEnum


class Check(StrEnum):
    """The name of a verified property (`Violation.check`); its value is the name printed."""

    NON_FINITE = "non_finite"
    CLOSURE = "closure"
    DK_BRANCH = "dk_branch"
    DET_A_MARGIN = "det_a_margin"
    ASPECT = "aspect"
    WORKING_MODE = "working_mode"
    DET_B_MARGIN = "det_b_margin"
    VELOCITY = "velocity"
    ACCELERATION = "acceleration"
    JERK = "jerk"
    STROKE = "stroke"
    POSE_BOUND = "pose_bound"
    START = "start"
    GOAL = "goal"
    WAYPOINT = "waypoint"
    SWITCH = "switch"
    CONTINUITY = "continuity"
    REST = "rest"
    MODE_CHANGE = "mode_change"
    POSE_MISMATCH = "pose_mismatch"
    TIME = "time"
    CERTIFICATE = "certificate"
    COLUMN = "column"
    GRID = "grid"
    LOCKED_COORDINATE = "locked_coordinate"
    LOCK_CHANGE = "lock_change"
    DWELL = "dwell"
    STOP_AT = "stop_at"


class Cure(Enum):
    """What the pipeline's refinement tries when a property fails on a planned segment."""

    MARGINS = "more margin inflation"
    LIMITS = "tighter internal limits or more knots"
    NONE = "nothing: the motion or the rows are wrong as given"


@dataclass(frozen=True)
class Property:
    check: Check
    cure: Cure
    what: str


PROPERTIES = (
    Property(Check.NON_FINITE, Cure.NONE, "every number of the motion is finite"),
    Property(Check.CLOSURE, Cure.NONE, "the loop-closure equations hold at the DK poses"),
    Property(Check.DK_BRANCH, Cure.MARGINS, "the DK follows one branch from the segment's start"),
    Property(Check.DET_A_MARGIN, Cure.MARGINS, "s_A det A and every det A factor stay above their margin"),
    Property(Check.ASPECT, Cure.MARGINS, "no det A factor changes sign (the aspect is kept)"),
    Property(Check.WORKING_MODE, Cure.MARGINS, "the IK signs are the request's working mode"),
    Property(Check.DET_B_MARGIN, Cure.MARGINS, "|det B| stays above its margin"),
    Property(Check.VELOCITY, Cure.LIMITS, "|v| <= max_velocity, at every instant"),
    Property(Check.ACCELERATION, Cure.LIMITS, "|a| <= max_acceleration, at every instant"),
    Property(Check.JERK, Cure.LIMITS, "|j| <= max_jerk, on every piece"),
    Property(Check.STROKE, Cure.LIMITS, "rho within each actuator's stroke, at every instant"),
    Property(Check.POSE_BOUND, Cure.LIMITS, "the pose within the request's pose bounds"),
    Property(Check.START, Cure.NONE, "the motion starts at the request's start (state)"),
    Property(Check.GOAL, Cure.NONE, "the motion ends at the goal, at rest"),
    Property(Check.WAYPOINT, Cure.NONE, "every stop is reached at rest"),
    Property(Check.SWITCH, Cure.NONE, "a mode switch at rest on its transition manifold"),
    Property(Check.CONTINUITY, Cure.LIMITS, "every state follows from the one before by its jerk"),
    Property(Check.REST, Cure.NONE, "segments begin and end at rest"),
    Property(Check.MODE_CHANGE, Cure.NONE, "the mode changes only at a node"),
    Property(Check.POSE_MISMATCH, Cure.NONE, "the written pose is the DK of the written rho"),
    Property(Check.TIME, Cure.NONE, "times increase"),
    Property(Check.CERTIFICATE, Cure.MARGINS, "the interval certificate proves the margins between samples"),
    Property(Check.COLUMN, Cure.NONE, "every CSV column is what the rows imply"),
    Property(Check.GRID, Cure.NONE, "the rows lie on the output grid"),
    Property(Check.LOCKED_COORDINATE, Cure.NONE, "a mode's locked coordinates are 0"),
    Property(Check.LOCK_CHANGE, Cure.NONE, "lock_change rows open a segment after a switch, at rest"),
    Property(Check.DWELL, Cure.NONE, "a switch rests for at least transitions.dwell"),
    Property(Check.STOP_AT, Cure.NONE, "a stop requested at a time is at rest there"),
)
"""One row per property, in `Check`'s order."""

MARGIN_CHECKS = frozenset(p.check for p in PROPERTIES if p.cure is Cure.MARGINS)
"""Failures that more margin inflation can cure (the pipeline's refinement reads this)."""
LIMIT_CHECKS = frozenset(p.check for p in PROPERTIES if p.cure is Cure.LIMITS)
"""Failures that tighter internal limits or more knots can cure."""

assert tuple(p.check for p in PROPERTIES) == tuple(Check), "one row per Check, in order"
