"""Which modes to pass through: a search over (mode, aspect label) states.

A segment cannot leave its aspect (det A = 0 separates aspects), so a stop can only be
joined to a stop of another aspect by switching modes on transition manifolds. The aspect
label of a pose is the vector of signs of the det A factors of its mode. Everything here is
invariant under a translation along y (all actuators and the platform move together), so
switch candidates are sampled on the manifolds' other free coordinate only.
With alpha's periodicity taken into account the labels identify the aspects in every mode
(docs/paper_reproduction.md counts them on grids); should two aspects ever share a label,
the optimiser would fail to join them and the planner tries the next route.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from kinematics import FULL_COORDS, Mode, Robot, manifold

from planner.model.problem import Limits, Margins, Policy
from planner.search.timing import lower_bound

SAMPLES_PER_MANIFOLD = 161
MAX_SWITCHES = 3


@dataclass(frozen=True)
class SwitchCandidate:
    """A full pose (4,) (y = 0) where modes `a` -> `b` may switch, with its labels in both."""

    a: Mode
    b: Mode
    full: np.ndarray
    label_a: tuple[int, ...]
    label_b: tuple[int, ...]
    clearance: float  # min over both modes of |det A| / margin and |det B| / margin


@dataclass(frozen=True)
class Route:
    """Modes of the segments between two stops and the switch candidate of each change."""

    modes: tuple[Mode, ...]
    switches: tuple[SwitchCandidate, ...]


@lru_cache(maxsize=8192)
def _ik_point(robot: Robot, mode: Mode, pose: tuple[float, ...], sigma: tuple[int, ...]) -> np.ndarray:
    return robot.ik(mode, np.array(pose), sigma)


def ik_point(robot: Robot, mode: Mode, pose, sigma) -> np.ndarray:
    """rho (3,) of one pose (3,), cached: a plan asks for the IK of the same stops and switch
    poses many times (routes, labels, bounds, signs, the shortcut)."""
    return _ik_point(robot, Mode(int(mode)), tuple(float(x) for x in np.asarray(pose, float)),
                     tuple(int(x) for x in np.asarray(sigma))).copy()


@lru_cache(maxsize=8192)
def _factor_signs(robot: Robot, mode: Mode, pose: tuple[float, ...], sigma: tuple[int, ...]) -> np.ndarray:
    x = np.array(pose)
    out = np.sign(robot.det_a_factors(mode, x, _ik_point(robot, mode, pose, sigma)))
    out.setflags(write=False)
    return out


def factor_signs(robot: Robot, mode: Mode, pose, sigma) -> np.ndarray:
    """The det A factors' signs (k,) (+-1, 0 on a singularity) at one pose (3,) and its IK,
    cached as `ik_point` is: the route search's labels and the pipeline's aspect signs ask for
    the same stops'."""
    return _factor_signs(robot, Mode(int(mode)), tuple(float(x) for x in np.asarray(pose, float)),
                         tuple(int(x) for x in np.asarray(sigma))).copy()


def label(robot: Robot, mode: Mode, pose: np.ndarray, sigma) -> tuple[int, ...]:
    return tuple(int(s) for s in factor_signs(robot, mode, pose, sigma).astype(int))


def switch_candidates(robot: Robot, a: Mode, b: Mode, *, sigma, margins: Margins, policy: Policy,
                      inflate: float = 1.0) -> list[SwitchCandidate]:
    """Poses of the a<->b manifold that are reachable and clear of singularities in both
    modes by the margins (times `inflate`): the home pose only, or a sampled manifold."""
    m = manifold(a, b)
    free = [c for c in m.free if c != "y"]
    if Policy(policy) is Policy.HOME or not free:
        fulls = np.zeros((1, 4))
    else:
        if len(free) != 1:
            raise NotImplementedError(f"manifold {a}<->{b} with free coordinates {free}")
        span = 2.0 * robot.geometry.l
        grid = np.linspace(-span, span, SAMPLES_PER_MANIFOLD)
        fulls = np.zeros((len(grid), 4))
        fulls[:, FULL_COORDS.index(free[0])] = grid
    out = []
    pa, pb = robot.from_full(a, fulls), robot.from_full(b, fulls)
    ra, rb = robot.ik(a, pa, sigma), robot.ik(b, pb, sigma)
    ok = np.isfinite(ra).all(axis=1) & np.isfinite(rb).all(axis=1)
    for k in np.nonzero(ok)[0]:
        clear = []
        for mode, p, r in ((a, pa[k], ra[k]), (b, pb[k], rb[k])):
            da, db = robot.margins(mode, p, r)
            clear.append(float(da) / max(margins.det_a[mode] * inflate, 1e-300))
            clear.append(float(db) / max(margins.det_b[mode] * inflate, 1e-300))
        if min(clear) < 1.0:
            continue
        out.append(SwitchCandidate(a, b, fulls[k], label(robot, a, pa[k], sigma),
                                   label(robot, b, pb[k], sigma), min(clear)))
    return out


def find_routes(robot: Robot, start: tuple[Mode, np.ndarray], *, goal: tuple[Mode, np.ndarray], sigma,
                margins: Margins, policy: Policy, limit: int = 6, limits: Limits | None = None,
                dwell: float = 0.0) -> list[Route]:
    """Routes from start to goal (mode, pose): fewest mode switches first, then (with `limits`)
    the shortest estimated duration; at most `limit` of them.

    Between two stops in the same mode and aspect label the direct route comes first. Per
    switch, the candidate is the one nearest to the middle of start and goal among those
    well clear of the margins (the optimiser then moves it)."""
    (ma, pa), (mb, pb) = start, goal
    la, lb = label(robot, ma, pa, sigma), label(robot, mb, pb, sigma)
    middle = 0.5 * (robot.to_full(ma, pa) + robot.to_full(mb, pb))
    cands = _candidates(robot, tuple(int(s) for s in sigma), _margins_key(margins), Policy(policy))
    found: list[Route] = []
    queue: deque = deque([((ma,), la, ())])
    while queue and len(found) < 3 * limit:
        modes, lab, switches = queue.popleft()
        if modes[-1] == mb and lab == lb:
            found.append(Route(modes, switches))
            continue
        if len(switches) >= MAX_SWITCHES:
            continue
        here = modes[-1]
        for nxt in Mode:
            if nxt == here:
                continue
            by_label: dict[tuple[int, ...], list[SwitchCandidate]] = {}
            for c in cands[(here, nxt)]:
                if c.label_a == lab:
                    by_label.setdefault(c.label_b, []).append(c)
            for lab_b, options in by_label.items():
                if len(modes) >= 2 and modes[-2] == nxt and lab_b == _label_before(switches):
                    continue  # going straight back where we came from
                queue.append((modes + (nxt,), lab_b, switches + (_pick(options, middle),)))
    if limits is not None and len(found) > 1:  # (one route: nothing to order)
        found.sort(key=lambda r: (len(r.switches), _estimate(robot, r, start=start, goal=goal, sigma=sigma,
                                                             limits=limits, dwell=dwell)))
    return found[:limit]


def _pick(options: list[SwitchCandidate], middle: np.ndarray) -> SwitchCandidate:
    clear = max(c.clearance for c in options)
    good = [c for c in options if c.clearance >= min(2.0, clear)]
    return min(good, key=lambda c: float(np.abs(np.delete(c.full - middle, 1)).sum()))


def _estimate(robot: Robot, route: Route, *, start, goal, sigma, limits: Limits, dwell: float) -> float:
    """Sum of the jerk-limited bounds between consecutive nodes, plus the dwells (s)."""
    y = 0.5 * (robot.to_full(*start)[1] + robot.to_full(*goal)[1])
    rhos = [ik_point(robot, start[0], start[1], sigma)]
    for sw in route.switches:
        full = sw.full.copy()
        full[1] = y
        rhos.append(ik_point(robot, sw.a, robot.from_full(sw.a, full), sigma))
    rhos.append(ik_point(robot, goal[0], goal[1], sigma))
    return sum(lower_bound(a, b, limits) for a, b in zip(rhos[:-1], rhos[1:])) + dwell * len(route.switches)


def _margins_key(margins: Margins) -> tuple:
    return (tuple(sorted((int(k), v) for k, v in margins.det_a.items())),
            tuple(sorted((int(k), v) for k, v in margins.det_b.items())))


@lru_cache(maxsize=64)
def _candidates(robot: Robot, sigma: tuple[int, ...], margins_key: tuple, policy: Policy
                ) -> dict[tuple[Mode, Mode], list[SwitchCandidate]]:
    margins = Margins(dict(margins_key[0]), dict(margins_key[1]))
    return {(a, b): switch_candidates(robot, a, b, sigma=sigma, margins=margins, policy=policy, inflate=1.2)
            for a in Mode for b in Mode if a != b}


def _label_before(switches: tuple[SwitchCandidate, ...]) -> tuple[int, ...] | None:
    return switches[-1].label_a if switches else None
