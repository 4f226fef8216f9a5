"""Every property the verifier can report, as one table: its name (`Check`), what it says and
what the pipeline's refinement can do about a failure of it (`Cure`); and the kinematic bounds
(`KINEMATIC_BOUNDS`: the margins, the aspect, the working mode) as data that the three rooms
which impose or prove them read: the NLP's constraint rows (`planner.optimiser.nlp`), the
sampled check (`planner.checks.verification`) and the interval certificate
(`planner.checks.certify`). A new bound is one row here."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum, StrEnum

import numpy as np

from kinematics import Mode, Robot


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
    PASS = "pass"
    PATH = "path"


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
    Property(Check.PASS, Cure.NONE, "each pass-through waypoint is passed within tolerance, in order"),
    Property(Check.PATH, Cure.NONE, "a stop's task-space path is followed within path_tolerance"),
)
"""One row per property, in `Check`'s order."""

MARGIN_CHECKS = frozenset(p.check for p in PROPERTIES if p.cure is Cure.MARGINS)
"""Failures that more margin inflation can cure (the pipeline's refinement reads this)."""
LIMIT_CHECKS = frozenset(p.check for p in PROPERTIES if p.cure is Cure.LIMITS)
"""Failures that tighter internal limits or more knots can cure."""

assert tuple(p.check for p in PROPERTIES) == tuple(Check), "one row per Check, in order"


class Sign(Enum):
    """The signs a kinematic quantity is held to, per factor: the aspect's (sign_f, one per det A
    factor, taken at the segment's start) or the working mode's (sigma, one per B_ii)."""

    ASPECT = "sign_f"
    WORKING_MODE = "sigma"


class Bound(Enum):
    """What a signed kinematic quantity must stay above: 0 (strictly), or a margin of the request."""

    POSITIVE = "0"
    DET_A = "eps_a"
    DET_B = "eps_b"


@dataclass(frozen=True)
class KinematicBound:
    """sign * quantity(pose, rho) > 0 or >= margin at every instant of a segment.

    quantity: a function of `kinematics` (`Robot.<quantity>`, `model.functions[quantity]`,
    `Robot.interval(mode, quantity)`); per_factor: it is a vector held factor by factor to the
    signs, else a product held to the product of the signs; factors: the per-factor row whose
    product this quantity is (a second enclosure for the certificate, and its value for the
    sampled check); direct: the certificate encloses the quantity itself too (the larger lower
    bound wins); name: how messages name it, `{n}` the factor's number."""

    check: Check
    quantity: str
    sign: Sign
    per_factor: bool
    bound: Bound
    name: str
    factors: Check | None = None
    direct: bool = True


KINEMATIC_BOUNDS = (
    KinematicBound(check=Check.DET_A_MARGIN, quantity="det_a", sign=Sign.ASPECT, per_factor=False,
                   bound=Bound.DET_A, name="sign_a*det A", factors=Check.ASPECT),
    KinematicBound(check=Check.ASPECT, quantity="det_a_factors", sign=Sign.ASPECT, per_factor=True,
                   bound=Bound.POSITIVE, name="det A factor {n} (times its sign)"),
    KinematicBound(check=Check.WORKING_MODE, quantity="det_b_factors", sign=Sign.WORKING_MODE, per_factor=True,
                   bound=Bound.POSITIVE, name="working mode: sigma_{n} B_{n}{n}"),
    # B is diagonal: det B is the product of the B_ii exactly, and that product of their
    # bounds is tighter than an enclosure of det B itself
    KinematicBound(check=Check.DET_B_MARGIN, quantity="det_b", sign=Sign.WORKING_MODE, per_factor=False,
                   bound=Bound.DET_B, name="sigma_1 sigma_2 sigma_3 det B", factors=Check.WORKING_MODE,
                   direct=False),
)
"""The kinematic bounds, in the NLP's row order. A per-factor row whose product row exists is
left out of the NLP when there is one factor (the product's margin holds it)."""
BOUND_OF = {b.check: b for b in KINEMATIC_BOUNDS}


def bound_values(eps_a: float, eps_b: float) -> dict:
    """What each `Bound` stands for with the margins eps_a, eps_b: 0 for POSITIVE."""
    return {Bound.POSITIVE: 0.0, Bound.DET_A: float(eps_a), Bound.DET_B: float(eps_b)}


def kinematic_bound_name(bound: KinematicBound, n: int | None = None) -> str:
    """The row's name for messages, factor n (1-based) for a per-factor row."""
    return bound.name.format(n=n) if bound.per_factor else bound.name


def kinematic_values(robot: Robot, mode: Mode, poses: np.ndarray, rho: np.ndarray, *, sign_f: np.ndarray,
                     sigma: np.ndarray) -> dict:
    """Per row of `KINEMATIC_BOUNDS` (by its `Check`), sign * quantity at the samples (m,) or
    (m, k); and by quantity name ("det_a", "det_b", ...) the quantity itself. A product row with `factors` is the product of those factors'
    values (by construction in kinematics.symbolic), so two graph evaluations serve four rows."""
    signs = {Sign.ASPECT: np.asarray(sign_f, float), Sign.WORKING_MODE: np.asarray(sigma, float)}
    raw: dict[str, np.ndarray] = {}
    for row in sorted(KINEMATIC_BOUNDS, key=lambda r: not r.per_factor):  # factors first
        if row.factors is not None:
            raw[row.quantity] = np.prod(raw[BOUND_OF[row.factors].quantity], axis=1)
        else:
            raw[row.quantity] = getattr(robot, row.quantity)(mode, poses, rho)
    out: dict = dict(raw)
    for row in KINEMATIC_BOUNDS:
        sign = signs[row.sign]
        out[row.check] = raw[row.quantity] * (sign if row.per_factor else float(np.prod(sign)))
    return out
