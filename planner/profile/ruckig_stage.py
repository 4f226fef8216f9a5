"""The actuator profiles, computed by Ruckig: what an actuator controller plays.

Two uses, one representation (`SegmentResult`: piecewise-constant jerk on common knots):

- `rest_to_rest`: Ruckig's synchronised time-optimal motion from one actuator position to
  another, at rest at both ends: the time-optimal shortcut (no motion between two poses at
  rest can be faster). Its phases are Ruckig's own, jerks included (never re-derived).
- `follow`: an optimised segment's knot states (rho, rho', rho'' at the knot times) handed to
  Ruckig as a chain of state-to-state problems, interval k with the knot interval h_k as
  `minimum_duration` and time synchronisation. Each interval is first solved with the jerk
  capped just above the optimiser's own |jerk| there: the optimiser's constant jerk is then
  the only motion that fits (reaching a'' = a + j h in time h with |jerk| <= |j| forces jerk
  = j), so Ruckig reproduces it instead of switching between +-j_max. Only if Ruckig finds no
  profile within that cap does it get more room (`JERK_CAPS`).

Neither checks anything: `planner.checks.verification` does, on the result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from ruckig import ControlInterface, InputParameter, Result, Ruckig, RuckigError, Synchronization
from ruckig import Trajectory as RuckigTrajectory

from kinematics import Mode

from planner.model.arrays import unique
from planner.model.segment import SegmentResult
from planner.errors import ProfileError
from planner.model.problem import Limits

SYNCHRONIZATION = Synchronization.Time
"""All actuators start and end every knot interval together."""

JERK_CAPS = ((1e-4, 1e-6), (1e-2, 1e-4), (0.1, 1e-3))
"""(relative slack, floor x j_max) of the jerk cap tried per interval, in order, before the
actuators' own limit: cap = |j_opt| (1 + slack) + floor j_max."""


def brake_jerk(v: np.ndarray, a: np.ndarray, vmax: np.ndarray, backward: bool = False) -> np.ndarray:
    """The smallest jerk limit with which Ruckig accepts a state (v, a) at velocity limit vmax
    (see `reached_velocity`): a^2 / (2 (vmax -+ sign(a) v)), (..., 3) each."""
    room = np.maximum(vmax - (-1.0 if backward else 1.0) * np.sign(a) * v, 1e-12 * vmax)
    return a * a / (2.0 * room)


def reached_velocity(v: np.ndarray, a: np.ndarray, jerk: np.ndarray, backward: bool = False) -> np.ndarray:
    """|velocity| reached when the acceleration a of a state is brought to 0 with |jerk| = jerk,
    forward in time (a current state) or backward (a target state), (..., 3) each. Ruckig
    rejects a state for which this exceeds the velocity limit ("will inevitably have reached
    a velocity ..."), although the optimiser's constant jerk does reach it within the limits."""
    swing = a * np.abs(a) / (2.0 * np.maximum(jerk, 1e-300))
    return np.abs(v - swing if backward else v + swing)

DURATION_RTOL = 1e-6
"""Ruckig's duration of a knot interval may exceed h by this much (relative): its own precision
when the jerk cap leaves it almost no room (the next knots move by as much; the verifier
checks the result)."""

MERGE_TOL = 1e-12
"""Phase boundaries (of any actuator) closer than this (s) are one knot."""

_PHASES = 10
"""Phases per actuator and problem: 2 brake pre-phases, Ruckig's 7 phases, and a
constant-acceleration tail (zero length under time synchronisation)."""


@dataclass(frozen=True)
class SegmentPhases:
    """Ruckig's motion of one segment: per actuator i, phases starting at t0[i] (P,) (s from
    the segment's start, non-decreasing) of length dur[i], jerk j[i] and state p, v, a [i] at
    their start; `T` the duration; `caps` how many intervals needed each jerk cap."""

    mode: Mode
    T: float
    t0: np.ndarray
    dur: np.ndarray
    j: np.ndarray
    p: np.ndarray
    v: np.ndarray
    a: np.ndarray
    caps: tuple[int, ...] = ()

    def evaluate(self, t: np.ndarray):
        """(rho, v, a, j), each (m, 3), at times t (m,) in [0, T] from the segment start; the
        jerk is that of the phase starting at or before t."""
        t = np.asarray(t, float)
        out = [np.empty((len(t), 3)) for _ in range(4)]
        for i in range(3):
            live = np.flatnonzero(self.dur[i] > 0)
            t0 = self.t0[i][live]
            k = np.searchsorted(t0, t, side="right") - 1
            np.minimum(np.maximum(k, 0, out=k), len(t0) - 1, out=k)  # np.clip(k, 0, len - 1)
            tau = t - t0[k]
            idx = live[k]
            p, v, a, j = (arr[i][idx] for arr in (self.p, self.v, self.a, self.j))
            out[0][:, i] = p + tau * (v + tau * (a / 2 + tau * j / 6))
            out[1][:, i] = v + tau * (a + tau * j / 2)
            out[2][:, i] = a + tau * j
            out[3][:, i] = j
        return tuple(out)

    def as_segment(self, X: np.ndarray, t_ref: np.ndarray, end_rho: np.ndarray | None = None,
                   time_optimal: bool = False, start_state=None) -> SegmentResult:
        """The phases on common knots (the union of every actuator's phase boundaries): knot
        states evaluated exactly, each piece's jerk the phases' own. X (n, 3): poses at times
        t_ref (n,) (from the segment's start), interpolated to the knots as the DK reference.
        `start_state`: (rho, v, a) (3,) each of a moving start, kept exactly (else at rest)."""
        edges = np.concatenate([[0.0, self.T], (self.t0 + self.dur)[self.dur > 0], self.t0[self.dur > 0]])
        edges = unique(np.clip(edges, 0.0, self.T))
        knots = edges[np.concatenate([[True], np.diff(edges) > MERGE_TOL])]
        knots[-1] = self.T
        if len(knots) == 1:
            knots = np.array([0.0, self.T]) if self.T > 0 else knots
        n = len(knots)
        mid = 0.5 * (knots[:-1] + knots[1:])
        # one evaluation at the knots and the midpoints (each time on its own: the same values)
        rho, v, a, j_all = self.evaluate(np.concatenate([knots, mid]))
        rho, v, a = rho[:n], v[:n], a[:n]
        jerk = j_all[n:] if n > 1 else np.zeros((0, 3))
        v[[0, -1]] = 0.0
        a[[0, -1]] = 0.0
        if start_state is not None:
            rho[0], v[0], a[0] = (np.asarray(x, float) for x in start_state)
        if end_rho is not None:
            rho[-1] = end_rho
        scale = (t_ref[-1] / self.T) if self.T > 0 and t_ref[-1] > 0 else 1.0
        Xk = np.column_stack([np.interp(knots * scale, t_ref, X[:, i]) for i in range(3)])
        Xk[0], Xk[-1] = X[0], X[-1]
        return SegmentResult(self.mode, knots, Xk, rho, v, a, jerk, time_optimal=time_optimal)


def _input(limits: Limits) -> InputParameter:
    inp = InputParameter(3)
    inp.max_velocity = limits.max_velocity.tolist()
    inp.max_acceleration = limits.max_acceleration.tolist()
    inp.max_jerk = limits.max_jerk.tolist()
    inp.synchronization = SYNCHRONIZATION
    return inp


def _append_phases(cols, traj: RuckigTrajectory, d: float) -> tuple[list, list, list]:
    """Append one Ruckig problem's phases (per actuator) to cols; returns its end state."""
    end_p, end_v, end_a = [0.0] * 3, [0.0] * 3, [0.0] * 3
    for i, prof in enumerate(traj.profiles[0]):
        br = prof.brake
        c = cols[i]
        if br.duration > 0:
            for q, vals in enumerate((br.t, br.j, br.p, br.v, br.a)):
                c[q] += vals
        else:
            for q, val in enumerate((0.0, 0.0, prof.p[0], prof.v[0], prof.a[0])):
                c[q] += (val, val)
        ts, js, ps, vs, as_ = prof.t, prof.j, prof.p, prof.v, prof.a
        tail = max(d - br.duration - sum(ts), 0.0)  # a synchronised actuator has none
        c[0] += ts; c[0].append(tail)
        c[1] += js; c[1].append(0.0)
        c[2] += ps
        c[3] += vs
        c[4] += as_
        end_p[i] = ps[7] + tail * (vs[7] + tail * as_[7] / 2)
        end_v[i] = vs[7] + tail * as_[7]
        end_a[i] = as_[7]
    return end_p, end_v, end_a


def _phases(mode: Mode, cols, bases: list[float], caps: tuple[int, ...] = ()) -> SegmentPhases:
    dur, jj, pp, vv, aa = (np.array([cols[i][q] for i in range(3)]) for q in range(5))
    starts = np.array(bases)
    n = len(bases) - 1
    D = dur.reshape(3, n, _PHASES)
    t0 = (starts[None, :-1, None] + np.cumsum(D, axis=2) - D).reshape(3, n * _PHASES)
    return SegmentPhases(mode, float(starts[-1]), t0, dur, jj, pp, vv, aa, caps)


def _one_problem(mode: Mode, inp: InputParameter) -> SegmentPhases | None:
    """One Ruckig problem end to end as a segment's phases; None if Ruckig finds no motion."""
    traj = RuckigTrajectory(3)
    try:
        if Ruckig(3).calculate(inp, traj) != Result.Working:
            return None
    except (RuckigError, ValueError):
        return None
    cols = [[[] for _ in range(5)] for _ in range(3)]
    _append_phases(cols, traj, traj.duration)
    return _phases(mode, cols, [0.0, traj.duration])


def rest_to_rest(mode: Mode, rho0: np.ndarray, rho1: np.ndarray, limits: Limits,
                 *, v0: np.ndarray | None = None, a0: np.ndarray | None = None) -> SegmentPhases | None:
    """Ruckig's synchronised time-optimal rest-to-rest motion from rho0 to rho1 (3,); None if
    Ruckig finds none (or the move is empty). v0, a0 (3,): a moving start's velocity and
    acceleration (Ruckig's state-to-state motion, to rest at rho1)."""
    inp = _input(limits)
    inp.current_position = np.asarray(rho0, float).tolist()
    if v0 is not None:
        inp.current_velocity = np.asarray(v0, float).tolist()
    if a0 is not None:
        inp.current_acceleration = np.asarray(a0, float).tolist()
    inp.target_position = np.asarray(rho1, float).tolist()
    return _one_problem(mode, inp)


GRID_TRIES = 8
"""Grid multiples tried per inner problem of `through` for Ruckig to end exactly on the grid."""


def _on_grid(otg: Ruckig, inp: InputParameter, traj: RuckigTrajectory, dt: float, q: int) -> bool:
    """Ruckig's motion of `inp` ending exactly on a grid point from q dt on, into `traj`: each try
    with minimum_duration q dt; a longer result (a blocked interval's end) moves q past it.
    GRID_TRIES tries."""
    for _ in range(GRID_TRIES):
        want = q * dt
        inp.minimum_duration = want
        if otg.calculate(inp, traj) != Result.Working:
            return False
        if abs(traj.duration - want) <= 1e-12 * max(1.0, want):
            return True
        q = max(q + 1, math.ceil(traj.duration / dt - 1e-9))
    return False


def through(mode: Mode, rho: np.ndarray, v: np.ndarray, limits: Limits,
            dt: float | None = None, a: np.ndarray | None = None,
            slack: int = 0) -> tuple[SegmentPhases, list[float]] | None:
    """Ruckig's chain of time-optimal state-to-state motions from rest at rho[0] through the
    states (rho[k], v[k], a[k]) to rest at rho[-1]: rho, v, a (n, 3) (a None: 0; the first and
    last rows ignored: at rest).
    With `dt` every junction's time is a multiple of dt (each inner problem gets its duration
    rounded up to the grid, plus `slack` intervals, as `minimum_duration`), so that a pass
    lands on an output row.
    Returns (the phases, the junction times (n - 2,) from the start, s), or None when Ruckig
    finds no motion or cannot keep a junction on the grid."""
    inp = _input(limits)
    traj = RuckigTrajectory(3)
    otg = Ruckig(3)
    cols = [[[] for _ in range(5)] for _ in range(3)]
    bases = [0.0]
    n = len(rho)
    cur = (np.asarray(rho[0], float).tolist(), [0.0] * 3, [0.0] * 3)
    for k in range(1, n):
        inp.current_position, inp.current_velocity, inp.current_acceleration = cur
        inp.target_position = np.asarray(rho[k], float).tolist()
        inp.target_velocity = [0.0] * 3 if k == n - 1 else np.asarray(v[k], float).tolist()
        inp.target_acceleration = [0.0] * 3 if k == n - 1 or a is None else np.asarray(a[k], float).tolist()
        inp.minimum_duration = None
        try:
            if otg.calculate(inp, traj) != Result.Working:
                return None
            if dt is not None and k < n - 1:
                # Ruckig may have no profile of exactly the rounded duration (inside a blocked
                # interval of the time-synchronised problem with a target velocity it returns the
                # interval's end): then the next grid point after what it returns, and so on; a
                # blocked interval may begin right after the optimum, so the slack is dropped
                # when it finds nothing.
                first = math.ceil(traj.duration / dt - 1e-9)
                if not (_on_grid(otg, inp, traj, dt, first + slack) or (slack and _on_grid(otg, inp, traj, dt, first))):
                    return None
        except (RuckigError, ValueError):
            return None
        bases.append(bases[-1] + traj.duration)
        _append_phases(cols, traj, traj.duration)
        # the next problem starts exactly in the target state (Ruckig reaches it to ~1e-12)
        cur = (inp.target_position, inp.target_velocity, inp.target_acceleration)
    if dt is not None:  # sums of grid multiples: exact multiples, not their rounding
        bases = [round(b / dt) * dt for b in bases[:-1]] + [bases[-1]]
    return _phases(mode, cols, bases), bases[1:-1]


def follow(seg: SegmentResult, limits: Limits, index: int = 0, otg: Ruckig | None = None) -> SegmentPhases:
    """Ruckig's chain of state-to-state problems over an optimised segment's knots (module doc).

    Raises ProfileError (segment `index`, knot) when Ruckig rejects an input or cannot reach
    a knot within the limits in its interval."""
    otg = otg or Ruckig(3)
    inp = _input(limits)
    traj = RuckigTrajectory(3)
    cols = [[[] for _ in range(5)] for _ in range(3)]
    bases = [0.0]
    cur_p, cur_v, cur_a = seg.rho[0].tolist(), seg.v[0].tolist(), seg.a[0].tolist()  # rest, or a moving start
    rho_t, v_t, a_t = seg.rho.tolist(), seg.v.tolist(), seg.a.tolist()
    v_t[-1], a_t[-1] = [0.0] * 3, [0.0] * 3  # and end at rest
    where = f"segment {index} (mode {int(seg.mode)})"
    jmax = limits.max_jerk.tolist()
    jabs = np.abs(seg.j)
    vmax = limits.max_velocity
    tight = [np.minimum(jabs * (1.0 + slack) + floor * limits.max_jerk, limits.max_jerk)
             for slack, floor in JERK_CAPS]
    # First the velocity limit Ruckig is given per interval is raised only as far as its state
    # checks need under the jerk cap (the verifier holds the motion to the real one); then the
    # jerk cap is raised to what those checks need at the real velocity limit; then j_max.
    vlim = np.broadcast_to(vmax, jabs.shape)
    need = np.maximum(brake_jerk(seg.v[:-1], seg.a[:-1], vmax), brake_jerk(seg.v[1:], seg.a[1:], vmax, True))
    options = [(cap, np.maximum(vmax, (1 + 1e-9) * np.maximum(reached_velocity(seg.v[:-1], seg.a[:-1], cap),
                                                              reached_velocity(seg.v[1:], seg.a[1:], cap, True))))
               for cap in tight]
    options += [(np.minimum(np.maximum(cap, need * (1 + slack)), limits.max_jerk), vlim)
                for cap, (slack, _) in zip(tight, JERK_CAPS)]
    options.append((np.broadcast_to(limits.max_jerk, jabs.shape), vlim))
    caps = [cap.tolist() for cap, _ in options]
    vseen = [v.tolist() for _, v in options]
    used = [0] * len(caps)
    h = np.diff(seg.t).tolist()
    for k in range(seg.N):
        inp.current_position, inp.current_velocity, inp.current_acceleration = cur_p, cur_v, cur_a
        inp.target_position, inp.target_velocity, inp.target_acceleration = rho_t[k + 1], v_t[k + 1], a_t[k + 1]
        inp.minimum_duration = h[k]
        result, error = None, None
        for c, cap in enumerate(caps):
            inp.max_jerk = cap[k]
            inp.max_velocity = vseen[c][k]
            try:
                result = otg.calculate(inp, traj)
            except (RuckigError, ValueError) as exc:
                error = str(exc).strip()
                continue
            if result in (Result.Working, Result.Finished) and traj.duration <= h[k] * (1 + DURATION_RTOL) + 1e-15:
                used[c] += 1
                break
        else:
            if result is None:
                raise ProfileError(f"{where}, knot {k} -> {k + 1}: Ruckig rejected the input: {error}",
                                   segment=index)
            raise ProfileError(f"{where}, knot {k} -> {k + 1}: Ruckig needs {traj.duration:.9g} s > the "
                               f"knot interval {h[k]:.9g} s within the actuator limits ({result})",
                               segment=index)
        bases.append(bases[-1] + traj.duration)
        cur_p, cur_v, cur_a = _append_phases(cols, traj, traj.duration)
    return _phases(seg.mode, cols, bases, tuple(used))


def brake(mode: Mode, rho0: np.ndarray, v0: np.ndarray, a0: np.ndarray, limits: Limits) -> SegmentPhases | None:
    """Ruckig's fastest jerk-limited stop from the state (rho0, v0, a0) (3,) each: velocity
    control to v = a = 0, each actuator as fast as it can (no synchronisation: the shortest
    stopping distance of each); None if Ruckig finds none."""
    inp = _input(limits)
    inp.control_interface = ControlInterface.Velocity
    inp.synchronization = Synchronization.No
    inp.current_position = np.asarray(rho0, float).tolist()
    inp.current_velocity = np.asarray(v0, float).tolist()
    inp.current_acceleration = np.asarray(a0, float).tolist()
    inp.target_velocity = [0.0] * 3
    inp.target_acceleration = [0.0] * 3
    return _one_problem(mode, inp)
