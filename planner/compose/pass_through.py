"""Pass-through waypoints (`Waypoint.stop` False): the motion passes them at speed.

The plan with every waypoint at rest (`PlanRequest.at_rest`) comes first: it is the fallback,
so a pass-through plan is never slower. Then every run of legs stop -> pass-through
waypoints -> stop that the fallback makes as one segment per leg, in one mode (no switch
between them), is replaced by one segment, the fastest verified of two kinds of candidates:

- the heuristic's: Ruckig's chain of time-optimal state-to-state motions from rest through
  each waypoint's actuator position with a velocity chosen here, to rest
  (`ruckig_stage.through`), each junction on the output grid (so that the CSV has a row at
  the pass). The velocity at a waypoint is a multiple c of the mean velocity of the two legs
  around it (an actuator that turns back there passes at v = 0, accelerating towards its
  next position by g x its limit); several (c, g) are searched (`_candidates`), the fastest
  refined per actuator (`_refined`);
- the optimiser's (`_optimised`, given an `Optimiser`): the chain NLP with a pass-through
  node at each waypoint (`NodeKind.PASS`: the pose fixed, the actuators' velocity and
  acceleration free and continuous), warm-started from the fastest heuristic chain; solved
  again with every junction on the output grid (the legs' durations fixed, rounded up,
  `GRID_MULTIPLES`); Ruckig's chains through both solutions' junction states, and the
  on-grid solution followed by Ruckig (`ruckig_stage.follow`, the pipeline's profile of an
  optimised segment). (The pattern search starts from the heuristic's chains alone: from the
  optimiser's it found nothing faster on `benchmarks/waypoints_bench.py`'s runs.)

The candidates are verified fastest first (with `objective: smooth` the optimiser's followed
motion first: its smoothness is what was asked for), and the first that the verifier (and
the certificate, when asked for) accepts is kept. A run none of whose candidates is faster
than at rest or passes keeps its stops. The whole motion is verified again (`verify_motion`:
each pass-through waypoint passed within tolerance, in order).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from kinematics import Robot

from planner.errors import GridError, ProfileError, SolverError
from planner.model.motion import Motion, NodeKind, aligned_starts, node_rests
from planner.model.problem import Objective, PlanRequest, start_state
from planner.model.properties import Check
from planner.model.segment import SegmentResult
from planner.checks.verification import CheckedSegment, Context, branch_poses, verify_motion, verify_segment
from planner.optimiser.nlp import ChainProblem, Signature
from planner.optimiser.solve import Backend, segment_setup, solve
from planner.profile import ruckig_stage
from planner.search.timing import lower_bound

SPEED_FACTORS = (2.5, 2.0, 1.6, 1.3, 1.0, 0.7, 0.4, 0.0)
"""Multiples of the two legs' mean actuator velocity tried as the velocity at a pass-through
waypoint (a rest-to-rest leg peaks at up to twice its mean velocity): first one for every
waypoint of a run, then each waypoint's changed alone (`DESCENT_ROUNDS`)."""
BEND_FACTORS = (0.0, 0.5, 0.9)
"""Fractions of max_acceleration tried as the acceleration, towards where it goes next, of an
actuator that turns back at a waypoint (it passes there at rest, but need not stop accelerating:
a bounce)."""
DESCENT_ROUNDS = 2
"""Rounds of the per-waypoint search (coordinate descent over SPEED_FACTORS x BEND_FACTORS;
Ruckig only, no verification: 0.1 ms per candidate chain)."""
VELOCITY_CAP = 0.98
"""The velocity at a waypoint stays below this fraction of the actuator's limit (Ruckig needs
room to reach it with its acceleration at 0)."""
ACCELERATION_CAP = 0.95
"""The acceleration at a waypoint stays below this fraction of the actuator's limit."""
REFINE_STEPS = (0.2, 0.0125)
"""First and smallest step of `_refined`'s pattern search, as fractions of each limit."""
REFINE_SEEDS = 4
"""Coarse chains the pattern search starts from (`_refined`), each at least SEED_SPREAD
(relative) slower or faster than the others."""
SEED_SPREAD = 0.02
GRID_MULTIPLES = (1, 4)
"""Grids (multiples of the output period dt) the optimiser's junctions are put on, in turn
(`_grid_durations`): the next only when the last one's solution is slower than the free one
by more than twice what the rounding added (plus dt). With the legs' durations fixed the
optimum of the rest of the chain can move by far more than the rounding, and not in step
with the grid: on the shipped mode-2 run the free optimum is 0.624 s, with its junctions
rounded up to 1 ms 0.672 s, to 2 ms 0.691 s, to 4 ms 0.628 s (measured; the same from every
initial guess tried)."""
MAX_TRIES = 5
"""Candidates verified per run (at most 3 refined, then 2 coarse), fastest first, before the
run keeps its stops."""


@dataclass(frozen=True)
class Optimiser:
    """What the chain NLP with pass-through nodes (`NodeKind.PASS`) is built and solved with,
    as the pipeline plans (`planner.pipeline.PlannerOptions`): `problem` (robot, signature) ->
    the built, cached `ChainProblem`; knots per leg; the factor on the limits and on the
    margins; the bound inset (of `pose_bounds`); the backend (None: fatrop, IPOPT on failure);
    the iteration cap and the solve's wall-time budget (s, None: none); `weight` per objective,
    the smoothness term's weight (`planner.pipeline.OBJECTIVE_WEIGHT`)."""

    problem: Callable[[Robot, Signature], ChainProblem]
    weight: dict[Objective, float]
    knots: int = 40
    limit_factor: float = 0.995
    margin_inflation: float = 1.1
    bound_inset: float = 2e-3
    backend: Backend | None = None
    max_iterations: int | None = None
    time_budget: float | None = None


def _guess(robot: Robot, mode, ph, junctions, poses: np.ndarray, sigma, N: int) -> list[dict]:
    """Per leg of Ruckig's chain `ph` (junction times `junctions`, poses (n, 3) at its ends),
    an NLP guess on N intervals: X, rho, v, a (N + 1, 3), j (N, 3), T."""
    bases = np.array([0.0, *junctions, ph.T])
    out = []
    for k in range(len(bases) - 1):
        t = np.linspace(bases[k], bases[k + 1], N + 1)
        rho, v, a, _ = ph.evaluate(t)
        ref = poses[k] + np.linspace(0.0, 1.0, N + 1)[:, None] * (poses[k + 1] - poses[k])
        X = robot.dk_nearest(mode, rho, sigma, ref)
        X = np.where(np.isfinite(X), X, ref)
        X[0], X[-1] = poses[k], poses[k + 1]
        h = (bases[k + 1] - bases[k]) / N
        out.append({"X": X, "rho": rho, "v": v, "a": a, "j": np.diff(a, axis=0) / h, "T": bases[k + 1] - bases[k]})
    return out


def _nlp_chain(robot: Robot, request: PlanRequest, opt: Optimiser, mode, poses: np.ndarray,
               guesses: list[dict] | None, durations: list[float] | None = None):
    """The chain NLP of one run in `mode` through `poses` (n, 3) (first and last stops, the rest
    pass-through nodes), `opt.knots` per leg, from `guesses` (per leg, `_guess`; None: straight
    lines), with the legs' `durations` fixed (None: free): the solved legs (`SegmentResult`
    each, n - 1), or None when the solver fails."""
    sigma = np.asarray(request.working_mode, float)
    n = len(poses)
    sig = Signature((mode,) * (n - 1), (NodeKind.PASS,) * (n - 2), (opt.knots,) * (n - 1))
    problem = opt.problem(robot, sig)
    rho = robot.ik(mode, poses, sigma)
    da, db = robot.margins(mode, poses, rho)
    ea, eb = request.margins.det_a[mode], request.margins.det_b[mode]
    setups = []
    for s in range(n - 1):
        # both ends fixed poses (a stop or a pass): the margin there may lie between the margin
        # and the inflated one, as the pipeline allows at a stop
        ea_s = max(ea, min(ea * opt.margin_inflation, float(da[s:s + 2].min()) * (1 - 1e-9)))
        eb_s = max(eb, min(eb * opt.margin_inflation, float(db[s:s + 2].min()) * (1 - 1e-9)))
        setups.append(segment_setup(robot, mode, poses[s], sigma, ea_s, eb_s))
    node_poses = [(None, poses[0])] + [(poses[s + 1], poses[s + 1] if s + 2 < n else None) for s in range(n - 1)]
    try:
        result = solve(problem, robot, [poses[0], poses[-1]], [], setups, request.limits.scaled(opt.limit_factor),
                       sigma=sigma, weight=opt.weight[request.objective], node_poses=node_poses,
                       guesses=guesses, pose_bounds=request.pose_bounds, bound_inset=opt.bound_inset,
                       backend=opt.backend, max_iterations=opt.max_iterations, time_budget=opt.time_budget,
                       passes=list(poses[1:-1]), durations=durations)
    except SolverError:
        return None
    return result.segments


def junction_states(rho: np.ndarray, limits, factor, bend=0.0) -> tuple[np.ndarray, np.ndarray]:
    """Velocities and accelerations (n, 3) each at the actuator positions rho (n, 3) of a run
    (first and last at rest). At inner one k: v = factor[k - 1] (a number: the same for all) x
    (rho[k+1] - rho[k-1]) / (the two legs' rest-to-rest times), within VELOCITY_CAP x
    max_velocity, a = 0; an actuator that turns back there passes at v = 0 with a = bend[k - 1]
    x max_acceleration towards its next position."""
    m = max(len(rho) - 2, 0)
    factor = np.broadcast_to(np.asarray(factor, float), (m,))
    bend = np.broadcast_to(np.asarray(bend, float), (m,))
    v, acc = np.zeros_like(rho), np.zeros_like(rho)
    vmax = np.asarray(limits.max_velocity, float)
    amax = np.asarray(limits.max_acceleration, float)
    for k in range(1, len(rho) - 1):
        before, after = rho[k] - rho[k - 1], rho[k + 1] - rho[k]
        span = lower_bound(rho[k - 1], rho[k], limits) + lower_bound(rho[k], rho[k + 1], limits)
        if span <= 0:
            continue
        mean = (rho[k + 1] - rho[k - 1]) / span
        same = np.sign(before) * np.sign(after) > 0
        v[k] = np.where(same, np.clip(factor[k - 1] * mean, -VELOCITY_CAP * vmax, VELOCITY_CAP * vmax), 0.0)
        acc[k] = np.where(same, 0.0, bend[k - 1] * amax * np.sign(after))
    return v, acc


def _runs(request: PlanRequest, motion: Motion) -> list[tuple[int, int]]:
    """(first segment, last segment + 1) of each run of the at-rest motion to merge: from a stop
    through pass-through waypoints to the next stop, one segment per leg, one mode."""
    stops = request.stops
    stop_nodes = [k for k, n in enumerate(motion.nodes) if n.kind is NodeKind.STOP]
    if len(stop_nodes) != len(stops):
        return []
    out = []
    # a run from a moving start keeps its stops: the chain of `ruckig_stage.through` starts at rest
    i = 0 if start_state(request) is None else next(q for q in range(1, len(stops)) if stops[q].stop)
    while i < len(stops) - 1:
        j = i + 1
        while not stops[j].stop:
            j += 1
        if j > i + 1:
            a, b = stop_nodes[i], stop_nodes[j]
            if b - a == j - i and len({motion.segments[s].mode for s in range(a, b)}) == 1:
                out.append((a, b))
        i = j
    return out


def _candidates(mode, rho: np.ndarray, limits, dt: float) -> dict:
    """Ruckig's chains (`ruckig_stage.through`) by junction (speed factor, bend) pairs (one per
    waypoint): every uniform choice of SPEED_FACTORS x BEND_FACTORS, then DESCENT_ROUNDS of
    changing one waypoint's pair at a time from the fastest so far."""
    tried: dict[tuple[tuple[float, float], ...], object] = {}
    n = len(rho) - 2
    pairs = [(c, g) for c in SPEED_FACTORS for g in BEND_FACTORS]

    def duration(f: tuple[tuple[float, float], ...]) -> float:
        if f not in tried:
            v, a = junction_states(rho, limits, [c for c, _ in f], [g for _, g in f])
            tried[f] = ruckig_stage.through(mode, rho, v, limits, dt, a=a)
        return np.inf if tried[f] is None else tried[f][0].T

    best = min(((p,) * n for p in pairs), key=duration)
    for _ in range(DESCENT_ROUNDS):
        start = best
        for k in range(n):
            best = min((best[:k] + (p,) + best[k + 1:] for p in pairs), key=lambda f: (duration(f), f != best))
        if best == start:
            break
    return tried


def _refined(mode, rho: np.ndarray, limits, dt: float, start) -> list:
    """A pattern search from the chain `start` (the fastest of `_candidates`) over every
    actuator's velocity and acceleration at every waypoint separately: each changed by +-step x
    its limit (within VELOCITY_CAP, ACCELERATION_CAP), a change kept when Ruckig's chain is
    faster, the step halved from REFINE_STEPS[0] down to REFINE_STEPS[1] when none is. Returns
    the chains that improved, fastest first (Ruckig only, no verification)."""
    ph, junctions = start
    seg = ph.as_segment(np.zeros((len(rho), 3)), np.array([0.0, *junctions, ph.T]))
    knots = [int(np.argmin(np.abs(seg.t - tj))) for tj in junctions]
    state = np.stack([seg.v[knots], seg.a[knots]])  # (2, n - 2, 3)
    vmax, amax = np.asarray(limits.max_velocity, float), np.asarray(limits.max_acceleration, float)
    scale = np.stack([np.broadcast_to(vmax, state[0].shape), np.broadcast_to(amax, state[1].shape)])
    cap = scale * np.array([VELOCITY_CAP, ACCELERATION_CAP])[:, None, None]

    def chain(x: np.ndarray):
        full_v, full_a = np.zeros_like(rho), np.zeros_like(rho)
        full_v[1:-1], full_a[1:-1] = x[0], x[1]
        return ruckig_stage.through(mode, rho, full_v, limits, dt, a=full_a)

    best, best_T, out = state, ph.T, []
    step = REFINE_STEPS[0]
    while step >= REFINE_STEPS[1]:
        improved = False
        for idx in np.ndindex(state.shape):
            for sign in (1.0, -1.0):
                x = best.copy()
                x[idx] = np.clip(x[idx] + sign * step * scale[idx], -cap[idx], cap[idx])
                if x[idx] == best[idx]:
                    continue
                got = chain(x)
                if got is not None and got[0].T < best_T * (1 - 1e-9):
                    best, best_T, improved = x, got[0].T, True
                    out.append(got)
                    break
        if not improved:
            step /= 2
    return out[::-1]


def _joined(legs: list[SegmentResult]) -> SegmentResult:
    """The NLP's legs of a run as one segment: their knots end to end (each junction a knot, in
    `passes`), times from the first leg's start."""
    t, X, rho, v, a, j, passes = [legs[0].t[:1]], [legs[0].X[:1]], [legs[0].rho[:1]], [legs[0].v[:1]], \
        [legs[0].a[:1]], [], []
    t0, n = 0.0, 0
    for leg in legs:
        t.append(t0 + leg.t[1:])
        for lst, arr in ((X, leg.X), (rho, leg.rho), (v, leg.v), (a, leg.a)):
            lst.append(arr[1:])
        j.append(leg.j)
        t0, n = t0 + leg.T, n + leg.N
        passes.append(n)
    return SegmentResult(legs[0].mode, np.concatenate(t), np.vstack(X), np.vstack(rho), np.vstack(v),
                         np.vstack(a), np.vstack(j), False, tuple(passes[:-1]))


def _grid_durations(legs: list[SegmentResult], grid: float) -> list[float | None]:
    """Fixed leg durations (s) that put every junction on a grid of `grid` s: each leg but the
    last its free solution's duration rounded up to the grid (never shorter: a shorter leg may
    have no motion), the last leg free (the segment's end need not be on the grid: the next one
    starts on it)."""
    return [float(np.ceil(leg.T / grid - 1e-9) * grid) for leg in legs[:-1]] + [None]


@dataclass(frozen=True)
class _Candidate:
    """A motion for a run: Ruckig's phases `ph` with the junction times (s), the poses X_ref (m,
    3) at times t_ref (m,) as the DK reference, and the optimiser's segment it follows (None:
    Ruckig's chain of state-to-state motions)."""

    ph: object
    junctions: tuple
    X_ref: np.ndarray
    t_ref: np.ndarray
    optimised: SegmentResult | None = None

    @property
    def T(self) -> float:
        return float(self.ph.T)


def _chain_candidate(mode, rho: np.ndarray, poses: np.ndarray, v: np.ndarray, a: np.ndarray, limits,
                     dt: float) -> _Candidate | None:
    """Ruckig's chain through the run's actuator positions rho (n, 3) with the junction states
    v, a (n, 3) (within VELOCITY_CAP, ACCELERATION_CAP), junctions on the grid of dt."""
    vmax, amax = np.asarray(limits.max_velocity, float), np.asarray(limits.max_acceleration, float)
    got = ruckig_stage.through(mode, rho, np.clip(v, -VELOCITY_CAP * vmax, VELOCITY_CAP * vmax), limits, dt,
                               a=np.clip(a, -ACCELERATION_CAP * amax, ACCELERATION_CAP * amax))
    if got is None:
        return None
    ph, junctions = got
    return _Candidate(ph, tuple(junctions), poses, np.array([0.0, *junctions, ph.T]))


def _optimised(robot: Robot, request: PlanRequest, opt: Optimiser, mode, rho: np.ndarray, poses: np.ndarray,
               seed, limits, dt: float) -> list[_Candidate]:
    """The optimiser's candidates for a run (module doc): the chain NLP with pass-through nodes
    from Ruckig's chain `seed` ((phases, junction times); None: straight lines), then again with
    every junction on the grid of dt (`_grid_durations`): that solution followed by Ruckig
    (`ruckig_stage.follow`, the pipeline's profile of an optimised segment), and Ruckig's chains
    through both solutions' junction states."""
    sigma = np.asarray(request.working_mode, float)
    guesses = None if seed is None else _guess(robot, mode, seed[0], seed[1], poses, sigma, opt.knots)
    legs = _nlp_chain(robot, request, opt, mode, poses, guesses)
    if legs is None and guesses is not None:
        legs = _nlp_chain(robot, request, opt, mode, poses, None)
    if legs is None:
        return []
    out = []
    on_grid = []
    free = sum(leg.T for leg in legs)
    for multiple in GRID_MULTIPLES:
        durations = _grid_durations(legs, multiple * dt)
        got = _nlp_chain(robot, request, opt, mode, poses, [_as_guess(leg, T) for leg, T in zip(legs, durations)],
                         durations=durations)
        if got is not None:
            on_grid.append(got)
            rounding = sum(d - leg.T for d, leg in zip(durations[:-1], legs))
            if sum(leg.T for leg in got) <= free + 2 * rounding + dt:
                break  # the rounding cost what it added: no coarser grid needed
    for found in (legs, *on_grid):
        v = np.array([np.zeros(3)] + [leg.v[-1] for leg in found[:-1]] + [np.zeros(3)])
        a = np.array([np.zeros(3)] + [leg.a[-1] for leg in found[:-1]] + [np.zeros(3)])
        chained = _chain_candidate(mode, rho, poses, v, a, limits, dt)
        if chained is not None:
            out.append(chained)
    for found in on_grid:
        seg = _joined(found)
        seg = replace(seg, rho=seg.rho.copy())
        seg.rho[list(seg.passes)] = rho[1:-1]  # the waypoints' actuator positions exactly
        try:
            ph = ruckig_stage.follow(seg, limits)
        except ProfileError:  # Ruckig cannot follow a knot interval: the chains remain
            continue
        # junctions on the grid exactly (fatrop's fixed durations are a few ulps off)
        out.append(_Candidate(ph, tuple(round(seg.t[k] / dt) * dt for k in seg.passes), seg.X, seg.t, seg))
    return out


def _as_guess(leg: SegmentResult, T: float | None = None) -> dict:
    """A solved leg as an NLP guess, time-scaled to the duration T (s; None: its own): the same
    path, v / c, a / c^2, j / c^3 for c = T / leg.T (a consistent start for a fixed duration)."""
    c = 1.0 if T is None else T / leg.T
    return {"X": leg.X, "rho": leg.rho, "v": leg.v / c, "a": leg.a / c**2, "j": leg.j / c**3, "T": leg.T * c}


def _merged(robot: Robot, ctx: Context, motion: Motion, a: int, b: int, *, dt: float, certify: bool,
            request: PlanRequest, optimiser: Optimiser | None) -> tuple[CheckedSegment, SegmentResult | None] | None:
    """The fastest verified single segment for the run of segments a .. b - 1 (module doc) that
    is faster than the run at rest, with the optimiser's segment it follows (None: Ruckig's
    chain), or None."""
    segs = motion.segments[a:b]
    mode = segs[0].mode
    rho = np.array([segs[0].rho[0]] + [s.rho[-1] for s in segs])
    poses = np.array([segs[0].X[0]] + [s.X[-1] for s in segs])
    at_rest = float(motion.starts[b - 1] + segs[-1].T - motion.starts[a])
    found = [o for o in _candidates(mode, rho, ctx.limits, dt).values()
             if o is not None and o[0].T < at_rest * (1 - 1e-9)]
    found.sort(key=lambda o: o[0].T)
    # The optimiser's candidates (module doc), from the fastest coarse chain.
    nlp = [] if optimiser is None else _optimised(robot, request, optimiser, mode, rho, poses,
                                                  found[0] if found else None, ctx.limits, dt)
    nlp = [c for c in nlp if c.T < at_rest * (1 - 1e-9)]
    # The pattern search from REFINE_SEEDS coarse chains of distinct durations (its local
    # optima differ: up to 6 % on the benchmark's runs), their results fastest first, then the
    # coarse search's own two fastest: a refinement that the verifier refuses leaves those.
    seeds: list = []
    for o in found:
        if all(abs(o[0].T - q[0].T) > SEED_SPREAD * q[0].T for q in seeds):
            seeds.append(o)
        if len(seeds) == REFINE_SEEDS:
            break
    refined = sorted((r[0] for r in (_refined(mode, rho, ctx.limits, dt, q) for q in seeds) if r),
                     key=lambda o: o[0].T)
    heuristic = [_Candidate(ph, tuple(junctions), poses, np.array([0.0, *junctions, ph.T]))
                 for ph, junctions in refined[:MAX_TRIES - 2] + found[:2]]
    tries = sorted(heuristic + nlp, key=lambda c: c.T)
    if request.objective is Objective.SMOOTH:
        # the optimiser's own motion first (its smoothness is what was asked for), then the rest
        tries.sort(key=lambda c: c.optimised is None)
    sign_f = np.sign(robot.det_a_factors(mode, poses[0], rho[0]))
    for cand in tries[:MAX_TRIES + len(nlp)]:
        ph, junctions, t_ref = cand.ph, cand.junctions, cand.t_ref
        seg = ph.as_segment(cand.X_ref, t_ref, time_optimal=cand.optimised is None)
        knots = tuple(int(np.argmin(np.abs(seg.t - tj))) for tj in junctions)
        if any(abs(seg.t[k] - tj) > 1e-9 for k, tj in zip(knots, junctions)):
            continue
        # the junction states exactly (as_segment evaluates Ruckig's phases there, ~1e-15 off),
        # at their times exactly (Ruckig following the optimiser's knots ends each to ~1e-13 s;
        # the output grid needs a pass within 1e-12 s of its row)
        seg = replace(seg, t=seg.t.copy(), rho=seg.rho.copy(), passes=knots)
        seg.rho[list(knots)] = rho[1:-1]
        seg.t[list(knots)] = junctions
        checked = verify_segment(ctx, seg, poses[0], index=a, sign_f=sign_f, certify=certify)
        if any(v.check in (Check.DK_BRANCH, Check.WORKING_MODE) for v in checked.violations):
            # the interpolated reference strays: follow the DK branch sample by sample
            tr = np.unique(np.concatenate([np.linspace(0.0, ph.T, 201), seg.t]))
            line = np.column_stack([np.interp(tr, t_ref, cand.X_ref[:, q]) for q in range(3)])
            X = branch_poses(robot, mode, ph.evaluate(tr)[0], sigma=ctx.sigma, start=poses[0], reference=line)
            if X is None:
                continue
            seg = replace(seg, X=X[np.searchsorted(tr, seg.t)])
            checked = verify_segment(ctx, seg, poses[0], index=a, sign_f=sign_f, certify=certify)
        if checked.violations:
            continue
        ts, dense = checked.dense
        seg = replace(seg, X=dense[np.clip(np.searchsorted(ts, seg.t), 0, len(ts) - 1)])
        return CheckedSegment(seg, checked), cand.optimised
    return None


def pass_through(robot: Robot, request: PlanRequest, base, *, certify: bool, dt: float,
                 optimiser: Optimiser | None = None):
    """The plan `base` (a `planner.pipeline.Plan` of `request.at_rest()`) with its runs through
    pass-through waypoints merged where that is faster and verified (module doc): a Plan for
    `request`. `optimiser`: how the chain NLP with pass-through nodes is solved (None: the
    heuristic chains only); `dt`: the output period (s) every pass is a row of. Runs that cannot be merged keep their stops (the verifier accepts a pass-through
    waypoint passed at rest)."""
    t0 = time.perf_counter()
    ctx = Context.of(robot, request)
    motion = base.motion
    known = list(getattr(base, "_findings", None) or [None] * len(motion.segments))
    segments, nodes, refs, found = list(motion.segments), list(motion.nodes), list(motion.references or ()), list(known)
    optimised = list(base.optimised)
    merged = []
    for a, b in reversed(_runs(request, motion)):  # from the end: the indices before stay valid
        got = _merged(robot, ctx, motion, a, b, dt=dt, certify=certify, request=request, optimiser=optimiser)
        if got is None:
            continue
        got, nlp_segment = got
        merged.append(a)
        segments[a:b] = [got.segment]
        nodes[a + 1:b] = []
        if refs:
            refs[a:b] = [got.findings.dense]
        found[a:b] = [got.findings]
        optimised[a:b] = [nlp_segment]  # None: Ruckig's chain, not the optimiser's
    if not merged:
        result = replace(base, request=request)
    else:
        starts = aligned_starts([s.T for s in segments], node_rests(nodes, request.transitions.dwell), dt)
        new = Motion(tuple(segments), tuple(nodes), starts, tuple(refs) if refs else None)
        verification = verify_motion(robot, request, new, certify=certify, known=found)
        if not verification.ok or (certify and not verification.certified):
            result = replace(base, request=request)  # the at-rest plan: never slower
            result.stats = replace(base.stats, failures=base.stats.failures + [
                "pass-through: the merged motion fails verification: " + "; ".join(verification.lines()[:2])])
        else:
            result = replace(base, request=request, motion=new, verification=verification,
                             optimised=optimised)
            result.stats = replace(base.stats)
            try:  # the motion as written: on the output grid (a pass is a row), never slower
                slower = result.output(dt).duration > base.output(dt).duration + 1e-9
                why = "slower on the output grid than at rest"
            except GridError as exc:
                slower, why = True, str(exc)
            if slower:
                result = replace(base, request=request)
                result.stats = replace(base.stats, failures=base.stats.failures + [f"pass-through: {why}"])
    if merged and optimiser is not None and result.motion is base.motion:
        # The merged motion failed as a whole (its verification, or on the output grid: a
        # chain the optimiser timed for dt may have no grid motion there, e.g. the shipped
        # mode-2 scenario at dt = 10 ms): the heuristic's chains alone, as before the optimiser
        # chose junction states, so that the plan is never slower than theirs.
        t_base = base.stats.t_plan
        alone = pass_through(robot, request, base, certify=certify, dt=dt, optimiser=None)
        alone.stats = replace(alone.stats, failures=alone.stats.failures + result.stats.failures[
            len(base.stats.failures):])
        alone.stats.t_plan = t_base + time.perf_counter() - t0
        return alone
    if result.request is request and result.motion is base.motion:
        result.verification = verify_motion(robot, request, base.motion, certify=certify, known=known)
    result.stats.t_plan += time.perf_counter() - t0
    return result
