"""Random planning problems from a seed, and every property a plan and its online use promise
(in the style of Ruckig's randomised tests). No tests here: tests/planner/pipeline/test_properties.py and
benchmarks/property_bench.py run them.

- `case_for_seed(seed)` / `draw_case(rng, seed)`: a random but valid problem (`Case`): the
  operation modes of the start and the goal (any of the 16 pairs; with a seed the pair is
  `MODE_PAIRS[seed % 16]`, so any 16 consecutive seeds cover them all), a working mode
  (redrawn while a stop, or the home pose of a cross-mode problem, is unreachable or near a
  singularity), the robot (the paper's, or scaled by a factor in [0.5, 2], or perturbed), the
  limits (sometimes per actuator), a stroke and pose bounds (sometimes, loose enough), 0-2
  waypoints, sometimes a moving start (the state of another plan mid-motion, `state_at`), the
  output dt, the dwell and the transition policy. `str(case)` is a scenario YAML (with the
  seed in a comment) that `mmpr-plan` reads: the replay text.
- `run_case(case)`: the problems found (a list of lines, empty when fine), with counts as
  attributes (`Outcome`). A PlanningError from `plan` is "no motion", not a failure; a plan
  that the pipeline returns uncertified (its documented fallback, which `mmpr-plan` refuses)
  is counted apart. For a plan: its rows (`trajectory(dt)`) verified and certified
  (`verify_trajectory`), and the independent `check_trajectory`; from about 3 of its states
  (one inside a switch's dwell when there is a switch) `splice(p, t, stop(p, t))` and
  `splice(p, t, replan(p, t, goal'))` for a goal' near the goal: certified, continuous with the
  plan at t (rho, v, a to 1e-9 of their scale), their rows verified and certified. A
  PlanningError from `stop` or `replan` is counted ("no stop found" / "no replan found").
"""

from __future__ import annotations

import math
import traceback
from dataclasses import dataclass, field, replace

import numpy as np

from kinematics import WORKING_MODES, Robot, spec
from planner.errors import GridError
from planner import Limits, PlanningError, PlanRequest, Transitions, Waypoint, plan
from planner.online import replan, splice, state_at, stop
from planner.pipeline import least_duration
from planner.model.problem import ActuatorStart, default_margins
from planner.checks.verification import verify_trajectory
from trajectory_checks import check_trajectory

PAPER = {"d1": 0.5, "d2": 1.0, "d3": 0.1, "d4": 0.1, "l": 1.0}
MODE_PAIRS = tuple((a, b) for a in (1, 2, 3, 4) for b in (1, 2, 3, 4))
DTS = (0.001, 0.002, 0.004, 0.01)
DWELLS = (0.0, 0.1, 0.5)
POSE_BOX = {  # per mode, (lo, hi) of each coordinate for the paper's robot (lengths scale with l)
    1: ((-0.15, 0.15), (-0.15, 0.3), (-0.2, 0.25)),  # x, y, z
    2: ((-0.2, 0.2), (-0.15, 0.3), (-0.35, 0.35)),  # x, y, alpha
    3: ((-0.2, 0.2), (-0.15, 0.3), (-0.35, 0.35)),  # x, y, alpha
    4: ((-0.15, 0.3), (-0.2, 0.35), (-0.35, 0.35)),  # y, z, alpha
}
MARGIN_ROOM = 1.5
"""A drawn stop keeps |det A| and |det B| at least this many times the default margins."""
ONLINE_STATES = 3
CONTINUITY = 1e-9


@dataclass
class Case:
    """One drawn problem: `seed`, `robot`, `request`, output `dt`; `scale` is the robot's length
    scale (its l), `note` how a moving start was made."""

    seed: int | None
    robot: Robot
    request: PlanRequest
    dt: float
    scale: float = 1.0
    note: str = ""

    def __str__(self) -> str:
        return dump(self)


# -- the replay text: a scenario YAML -------------------------------------------------------------
def _num(x) -> str:
    return repr(float(x))


def _list(v) -> str:
    return "[" + ", ".join(_num(x) for x in np.asarray(v, float).ravel()) + "]"


def _limit(v) -> str:
    v = np.asarray(v, float)
    return _num(v[0]) if np.all(v == v[0]) else _list(v)


def _pose(mode, pose) -> str:
    return "{" + ", ".join(f"{c}: {_num(x)}" for c, x in zip(spec(mode).coords, pose)) + "}"


def _stop(wp: Waypoint) -> str:
    text = f"{{mode: {int(wp.mode)}, pose: {_pose(wp.mode, wp.pose)}"
    if isinstance(wp, ActuatorStart):
        text += f", rho: {_list(wp.rho)}, velocity: {_list(wp.velocity)}, acceleration: {_list(wp.acceleration)}"
    return text + "}"


def dump(case: Case) -> str:
    """The case as a scenario YAML (mmpr-plan reads it), the seed and notes in comments."""
    g, req, lim = case.robot.geometry, case.request, case.request.limits
    lines = [f"# property case seed {case.seed}"
             + (f": replay with MMPR_PROPERTY_SEED={case.seed} MMPR_PROPERTY_CASES=1 "
                "pytest tests/planner/pipeline/test_properties.py" if case.seed is not None else "")]
    if case.note:
        lines.append(f"# {case.note}")
    lines += [f"name: property-{case.seed}",
              f"robot: {{d1: {_num(g.d1)}, d2: {_num(g.d2)}, d3: {_num(g.d3)}, d4: {_num(g.d4)}, l: {_num(g.l)}}}",
              f"working_mode: {list(req.working_mode)}",
              "limits:",
              f"  max_velocity: {_limit(lim.max_velocity)}",
              f"  max_acceleration: {_limit(lim.max_acceleration)}",
              f"  max_jerk: {_limit(lim.max_jerk)}"]
    if lim.stroke is not None:
        lo, hi = lim.stroke_bounds()
        pairs = ", ".join(f"[{_num(a)}, {_num(b)}]" for a, b in zip(lo, hi))
        lines.append(f"  stroke: [{_num(lo[0])}, {_num(hi[0])}]" if np.all(lo == lo[0]) and np.all(hi == hi[0])
                     else f"  stroke: [{pairs}]")
    if req.pose_bounds:
        lines.append("pose_bounds: {" + ", ".join(f"{c}: [{_num(a)}, {_num(b)}]"
                                                  for c, (a, b) in req.pose_bounds.items()) + "}")
    lines += [f"transitions: {{policy: {req.transitions.policy}, dwell: {_num(req.transitions.dwell)}}}",
              f"objective: {req.objective}",
              f"start: {_stop(req.start)}",
              f"goal: {_stop(req.goal)}",
              "waypoints: [" + ", ".join(_stop(w) for w in req.waypoints) + "]",
              f"output: {{dt: {_num(case.dt)}}}"]
    return "\n".join(lines)


# -- drawing -----------------------------------------------------------------------------------------
def _draw_robot(rng) -> Robot:
    u = rng.random()
    dims = dict(PAPER)
    if u >= 0.6:
        if u >= 0.8:  # slightly perturbed, non-degenerate dimensions (other-robot.yaml is ~20 % off)
            dims = {k: v * rng.uniform(0.85, 1.15) for k, v in dims.items()}
        f = math.exp(rng.uniform(math.log(0.5), math.log(2.0))) if rng.random() < 0.7 else 1.0
        dims = {k: v * f for k, v in dims.items()}  # a robot in mm is the same robot
    return Robot(**dims)


def _pose_ok(robot: Robot, mode: int, pose, sigma, margins) -> np.ndarray | None:
    """rho of a pose reachable in the working mode with room to both singularities, else None."""
    rho = robot.ik(mode, pose, sigma)
    if not np.isfinite(rho).all():
        return None
    da, db = robot.margins(mode, pose, rho)
    if not (float(da) >= MARGIN_ROOM * margins[0][mode] and float(db) >= MARGIN_ROOM * margins[1][mode]):
        return None
    return rho


def _draw_pose(rng, robot: Robot, mode: int, sigma, margins, s: float, tries: int = 100):
    box = POSE_BOX[mode]
    ai = spec(mode).angle_index
    for _ in range(tries):
        pose = np.array([rng.uniform(lo, hi) * (1.0 if q == ai else s) for q, (lo, hi) in enumerate(box)])
        if _pose_ok(robot, mode, pose, sigma, margins) is not None:
            return pose
    return None


def _in_bounds(robot: Robot, wp: Waypoint, bounds) -> bool:
    full = robot.to_full(wp.mode, wp.pose)
    return all(lo <= full["xyz".index(c) if c != "alpha" else 3] <= hi for c, (lo, hi) in (bounds or {}).items())


def case_for_seed(seed: int) -> Case:
    return draw_case(np.random.default_rng(seed), seed)


def draw_case(rng: np.random.Generator, seed: int | None = None) -> Case:
    """A random valid problem (module doc); with `seed` its mode pair is MODE_PAIRS[seed % 16]."""
    for _ in range(100):
        case = _try_draw(rng, seed)
        if case is not None:
            return case
    raise RuntimeError(f"draw_case: no valid problem in 100 draws (seed {seed})")


def _try_draw(rng, seed) -> Case | None:
    robot = _draw_robot(rng)
    try:
        margins = default_margins(robot)
    except ValueError:
        return None
    s = robot.geometry.l
    m0, m1 = MODE_PAIRS[seed % 16] if seed is not None else MODE_PAIRS[rng.integers(16)]
    n_wp = int(rng.choice([0, 1, 2], p=[0.6, 0.25, 0.15]))
    modes = [m0] + [int(rng.integers(1, 5)) for _ in range(n_wp)] + [m1]
    # working mode: every stop reachable away from the singularities, and (across modes) the home pose
    for _ in range(20):
        sigma = WORKING_MODES[rng.integers(8)]
        if len(set(modes)) > 1 and any(_pose_ok(robot, m, robot.home_pose(m), sigma, margins) is None
                                       for m in set(modes)):
            continue
        poses = [_draw_pose(rng, robot, m, sigma, margins, s) for m in modes]
        if all(p is not None for p in poses):
            break
    else:
        return None
    stops = [Waypoint(m, p) for m, p in zip(modes, poses)]
    # limits (per actuator sometimes), in the robot's unit
    v, a, j = rng.uniform(0.5, 2.0) * s, rng.uniform(2.0, 10.0) * s, rng.uniform(20.0, 200.0) * s
    if rng.random() < 0.3:
        v, a, j = (x * rng.uniform(0.6, 1.0, 3) for x in (v, a, j))
    # stroke (sometimes): around the rho of every stop and the home poses, with room
    stroke = None
    if rng.random() < 0.25:
        rhos = np.array([robot.ik(w.mode, w.pose, sigma) for w in stops]
                        + [robot.ik(m, robot.home_pose(m), sigma) for m in set(modes)])
        rhos = rhos[np.isfinite(rhos).all(axis=1)]
        lo, hi = rhos.min(axis=0), rhos.max(axis=0)
        if rng.random() < 0.5:
            room = rng.uniform(0.15, 0.6) * s
            stroke = (float(lo.min() - room), float(hi.max() + room))
        else:
            stroke = [(float(x - rng.uniform(0.15, 0.6) * s), float(y + rng.uniform(0.15, 0.6) * s))
                      for x, y in zip(lo, hi)]
    limits = Limits(v, a, j, stroke)
    # pose bounds (sometimes): around every stop and the home pose (x = z = alpha = 0)
    bounds = None
    if rng.random() < 0.25:
        full = np.vstack([robot.to_full(w.mode, w.pose) for w in stops] + [np.zeros(4)])
        coords = [c for c in ("x", "y", "z", "alpha") if rng.random() < 0.5] or ["y"]
        bounds = {}
        for c in coords:
            q = ("x", "y", "z", "alpha").index(c)
            unit = 1.0 if c == "alpha" else s
            lo = full[:, q].min() - rng.uniform(0.05, 0.3) * unit
            hi = full[:, q].max() + rng.uniform(0.05, 0.3) * unit
            if c == "alpha":
                lo, hi = max(lo, -math.pi), min(hi, math.pi)
            bounds[c] = (float(lo), float(hi))
    transitions = Transitions(str(rng.choice(["home", "manifold"])), float(rng.choice(DWELLS)))
    dt = float(rng.choice(DTS))
    request = PlanRequest(stops[0], stops[-1], limits, tuple(stops[1:-1]), sigma,
                          transitions=transitions, pose_bounds=bounds)
    note = ""
    if rng.random() < 0.2:  # a moving start: another plan's state mid-motion (feasible by construction)
        other = _draw_pose(rng, robot, m0, sigma, margins, s)
        if other is not None and _in_bounds(robot, Waypoint(m0, other), bounds):
            frac = rng.uniform(0.1, 0.9)
            try:
                aux = plan(robot, replace(request, goal=Waypoint(m0, other), waypoints=()))
                t = frac * aux.segments[0].T
                start = state_at(aux, t)
                if start.moving:
                    request = replace(request, start=start)
                    note = (f"moving start: state_at(plan({_pose(m0, stops[0].pose)} -> {_pose(m0, other)}), "
                            f"{t!r})")
            except PlanningError:
                pass
    return Case(seed, robot, request, dt, s, note)


# -- checking -------------------------------------------------------------------------------------
class Outcome(list):
    """The problems found (str lines; empty: fine), and what was checked: `motion` (a plan was
    found), `uncertified` (the plan came back uncertified), `no_motion` (the PlanningError's
    message), `stops` / `replans` checked, `no_stop` / `no_replan` (PlanningErrors)."""

    def __init__(self) -> None:
        super().__init__()
        self.motion = False
        self.uncertified = False
        self.no_motion = ""
        self.stops = self.replans = self.no_stop = self.no_replan = 0
        self.dwell_states = 0
        self.grid_rejected: list[str] = []  # rows mmpr-plan refuses to write (exit 3): not failures


DEVIATION_CHECKS = frozenset({"pose_bound", "det_a_margin", "det_b_margin", "aspect", "working_mode", "dk_branch",
                              "stroke", "certificate"})
"""Violations the written motion can have where the plan has none: it is the plan moved onto the
grid (up to ~1e-4 l at 10 ms), so a plan touching a margin or bound may not survive the move.
mmpr-plan then writes nothing and exits 3; these count as refused rows, not as failures."""


def _crash(what: str, exc: BaseException) -> str:
    tb = traceback.extract_tb(exc.__traceback__)
    where = f" at {tb[-1].filename.rsplit('/', 1)[-1]}:{tb[-1].lineno}" if tb else ""
    return f"{what}: {type(exc).__name__}: {exc}{where}"


def _check_rows(out: Outcome, what: str, robot, request, traj, dt, certified_expected: bool = True) -> None:
    v = verify_trajectory(robot, request, traj, certify=True, dt=dt)
    if v.violations and v.checks <= DEVIATION_CHECKS:
        out.grid_rejected.append(f"{what}: " + "; ".join(v.lines()[:2]))
        return
    if not v.ok:
        out.append(f"{what}: verify_trajectory fails: " + "; ".join(v.lines()[:3]))
    elif certified_expected and not v.certified:
        out.append(f"{what}: verify_trajectory not certified: " + "; ".join(v.lines()[:3]))


def online_times(p, traj) -> list[tuple[float, str]]:
    """About ONLINE_STATES times of the plan to stop and replan from: every k-th row of its
    trajectory, and (when there is a switch) the middle of the first switch's dwell (its instant
    with dwell 0)."""
    times: list[tuple[float, str]] = []
    switches = [k for k in range(1, len(p.nodes) - 1) if p.nodes[k].kind == "switch"]
    if switches:
        k = switches[0]
        end = float(p.motion.starts[k - 1] + p.segments[k - 1].T)
        times.append((0.5 * (end + float(p.motion.starts[k])), "in the dwell of a switch"))
    n = len(traj.t)
    want = ONLINE_STATES - len(times)
    step = max(1, n // (want + 1))
    for i in range(step, n - 1, step)[:want]:
        times.append((float(traj.t[i]), f"row {i}"))
    return times


def _nearby(case: Case, rng) -> Waypoint:
    """A goal near the case's goal, valid like a drawn stop (else the goal itself)."""
    robot, req = case.robot, case.request
    g = req.goal
    ai = spec(g.mode).angle_index
    margins = default_margins(robot)
    for _ in range(20):
        d = rng.normal(0.0, 0.02, 3) * np.array([1.0 if q == ai else case.scale for q in range(3)])
        wp = Waypoint(g.mode, g.pose + d)
        rho = _pose_ok(robot, int(g.mode), wp.pose, req.working_mode, margins)
        if rho is None or not _in_bounds(robot, wp, req.pose_bounds):
            continue
        if req.limits.stroke is not None:
            lo, hi = req.limits.stroke_bounds()
            if np.any(rho < lo) or np.any(rho > hi):
                continue
        return wp
    return g


def _continuity(out: Outcome, what: str, p, joined, t: float) -> None:
    """The joined plan's state at t is the old plan's: rho, v, a to CONTINUITY of their scale
    (rho: max(|rho|, l); v, a: the limits), and the mode."""
    a, b = state_at(p, t), state_at(joined, t)
    lim = p.request.limits
    scale_rho = max(float(np.abs(a.rho).max()), p.robot.geometry.l)
    bad = []
    for name, x, y, scale in (("rho", a.rho, b.rho, scale_rho), ("v", a.velocity, b.velocity, lim.max_velocity),
                              ("a", a.acceleration, b.acceleration, lim.max_acceleration)):
        err = np.abs(x - y) / scale
        if not np.all(err <= CONTINUITY):
            bad.append(f"{name} {np.round(x, 9).tolist()} -> {np.round(y, 9).tolist()} (relative {float(err.max()):.3g})")
    if int(a.mode) != int(b.mode):
        bad.append(f"mode {int(a.mode)} -> {int(b.mode)}")
    if bad:
        out.append(f"{what}: the joined plan is not the old one at t: " + "; ".join(bad))


def run_case(case: Case, online: bool = True) -> Outcome:
    """Plan the case and check everything (module doc); the problems found, with counts."""
    out = Outcome()
    robot, dt = case.robot, case.dt
    try:
        p = plan(robot, case.request)
    except PlanningError as exc:
        out.no_motion = f"{type(exc).__name__}: {exc}"[:300]
        return out
    except Exception as exc:  # noqa: BLE001 (a crash is a failure to report, not to raise)
        out.append(_crash("plan", exc))
        return out
    out.motion = True
    out.uncertified = not p.verification.certified
    least = least_duration(robot, case.request)  # the bound mmpr-plan checks output.dt against
    if not least <= p.duration * (1 + 1e-9):
        out.append(f"least_duration {least!r} s exceeds the plan's duration {p.duration!r} s")
    if not p.verification.ok:
        out.append("plan: returned unverified: " + "; ".join(p.verification.lines()[:3]))
    try:
        traj = p.trajectory(dt)
    except GridError as exc:  # mmpr-plan: exit 3, nothing written
        out.grid_rejected.append(f"plan.trajectory({dt}): {exc}")
        return out
    except Exception as exc:  # noqa: BLE001
        out.append(_crash(f"plan.trajectory({dt})", exc))
        return out
    try:
        _check_rows(out, "plan rows", robot, p.request, traj, dt, certified_expected=not out.uncertified)
    except Exception as exc:  # noqa: BLE001
        out.append(_crash("verify_trajectory(plan rows)", exc))
    if out.grid_rejected:  # mmpr-plan writes nothing of these rows: nothing more to check on them
        return out
    try:
        check_trajectory(robot, p.request, traj)
    except AssertionError as exc:
        tb = traceback.extract_tb(exc.__traceback__)[-1]
        out.append(f"plan rows: check_trajectory fails at trajectory_checks.py:{tb.lineno} ({tb.line}): {exc}")
    except Exception as exc:  # noqa: BLE001
        out.append(_crash("check_trajectory(plan rows)", exc))
    if not online:
        return out
    rng = np.random.default_rng([case.seed or 0, 1])
    for t, where in online_times(p, traj):
        out.dwell_states += where.startswith("in the dwell")
        for kind in ("stop", "replan"):
            what = f"{kind} at t = {t!r} ({where})"
            try:
                if kind == "stop":
                    new = stop(p, t)
                else:
                    goal = _nearby(case, rng)
                    what += f" to {_pose(goal.mode, goal.pose)}"
                    new = replan(p, t, goal)
            except PlanningError:
                if kind == "stop":
                    out.no_stop += 1
                else:
                    out.no_replan += 1
                continue
            except Exception as exc:  # noqa: BLE001
                out.append(_crash(what, exc))
                continue
            if kind == "stop":
                out.stops += 1
            else:
                out.replans += 1
            try:
                joined = splice(p, t, new)
            except Exception as exc:  # noqa: BLE001 (a VerificationError too: the parts were verified)
                out.append(_crash(what + ": splice", exc))
                continue
            if not joined.verification.certified:
                out.append(f"{what}: the spliced plan is not certified: "
                           + "; ".join(joined.verification.lines()[:3]))
            try:
                _continuity(out, what, p, joined, t)
                _check_rows(out, what + ": spliced rows", robot, joined.request, joined.trajectory(dt), dt)
            except GridError as exc:
                out.grid_rejected.append(f"{what}: spliced rows: {exc}")
            except Exception as exc:  # noqa: BLE001
                out.append(_crash(what + ": spliced rows", exc))
    return out
