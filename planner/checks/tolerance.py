"""The largest tracking error for which a motion is still certified: a controller's path tolerance.

`largest_tracking(robot, request, motion)` searches, per segment, the largest e such that the
certificate (planner.checks.certify) holds for every actuator motion within +-e of the
planned rho(t) at every instant, on the request's box of lengths (its `uncertainty.geometry`;
the nominal robot without one). A bracket first (from the request's own tracking error, which
the plan is certified for, doubling until a certificate fails), then bisection: the figure
given is one that was certified (the lower end of the last bracket), within `precision` of
the true largest one relative to it, as far as the certificate can prove it (a certificate
that could prove more with more boxes counts as failed: the figure is conservative).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics import Robot, Uncertainty

from planner.checks.certify import certify_result
from planner.checks.verification import Context
from planner.model.problem import PlanRequest

PRECISION = 1 / 32
"""Relative width of the final bracket of the search (the figure is within it of the largest
tracking error the certificate proves)."""
MAX_TRACKING = 0.1
"""Largest tracking error searched, x l (a tenth of a leg: beyond, no margin survives)."""
FLOOR = 1e-9
"""Smallest tracking error searched, x l (below it: reported as 0)."""
SEARCH_BOXES = 50_000
"""Boxes per certificate in the search (the certificate's own default is 200 000)."""


@dataclass(frozen=True)
class TrackingTolerance:
    """The result of `largest_tracking`: `tracking` the largest certified error (the robot's
    length unit; the minimum over the segments), `segments` per segment its own, `upper` per
    segment the smallest error found not certified (inf: none up to MAX_TRACKING x l),
    `precision` the bracket's relative width, `certificates` how many were computed."""

    tracking: float
    segments: tuple[float, ...]
    upper: tuple[float, ...]
    precision: float
    certificates: int


def largest_tracking(robot: Robot, request: PlanRequest, motion, *, precision: float = PRECISION,
                     max_boxes: int = SEARCH_BOXES) -> TrackingTolerance:
    """The largest tracking error (module docstring) of `motion` (a `Motion`: its segments are
    certified one by one, each in its mode with the aspect signs at its start) under the
    request's margins, working mode and box of lengths."""
    if not (isinstance(precision, float) and 0 < precision < 1):
        raise ValueError(f"precision: must be a float in (0, 1), got {precision!r}")
    ctx = Context.of(robot, request)
    geometry = request.uncertainty.geometry if request.uncertainty is not None else (0.0,) * 5
    given = request.uncertainty.tracking if request.uncertainty is not None else 0.0
    l = robot.geometry.l
    count = 0
    found, above = [], []
    for seg in motion.segments:
        sign_f = np.sign(robot.det_a_factors(seg.mode, seg.X[0], seg.rho[0]))

        def certified(e: float) -> bool:
            nonlocal count
            count += 1
            if seg.N == 0:  # a state at rest: as the verifier proves it (a piece that does not move)
                from dataclasses import replace  # noqa: PLC0415
                one = replace(seg, t=np.array([0.0, 1.0]), rho=np.repeat(seg.rho[:1], 2, axis=0),
                              v=np.zeros((2, 3)), a=np.zeros((2, 3)), j=np.zeros((1, 3)),
                              X=np.repeat(seg.X[:1], 2, axis=0))
            else:
                one = seg
            cert = certify_result(robot, one, sigma=ctx.sigma, sign_f=sign_f, eps_a=ctx.eps_a[seg.mode],
                                  eps_b=ctx.eps_b[seg.mode], uncertainty=Uncertainty(geometry, e),
                                  max_boxes=max_boxes)
            return cert.certified

        lo = given if given > 0 else 0.0
        hi = max(2.0 * lo, 1e-6 * l)
        while hi <= MAX_TRACKING * l and certified(hi):
            lo, hi = hi, 2.0 * hi
        if hi > MAX_TRACKING * l:
            found.append(lo)
            above.append(float("inf"))
            continue
        if lo == 0.0:  # nothing certified yet above 0: bisect down in factors of 2 first
            while hi > FLOOR * l and not certified(hi / 2.0):
                hi /= 2.0
            lo = hi / 2.0 if hi > FLOOR * l else 0.0
        while lo > 0 and hi - lo > precision * lo:
            mid = 0.5 * (lo + hi)
            if certified(mid):
                lo = mid
            else:
                hi = mid
        found.append(lo)
        above.append(hi)
    return TrackingTolerance(min(found, default=0.0), tuple(found), tuple(above), precision, count)
