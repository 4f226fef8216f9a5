"""A whole motion of the robot as mmpr plans, verifies and writes it.

A `Motion` is a chain of segments, one mode each, joined at nodes (stops and mode switches)
where the robot is at rest. Each segment's actuator motion is piecewise-constant jerk on its
own knots (`SegmentResult`): the optimiser's cubic, Ruckig's phases or the time-optimal
shortcut all have this form, so one verifier and one sampler serve them all. Between the end
of a segment and the start of the next the robot rests (the dwell of a mode switch, or the
wait until the next output sample). Times in s, lengths in the robot's unit, angles in rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from kinematics import FULL_COORDS, Mode, Robot

from planner.model import jerk_profile
from planner.model.arrays import unique
from planner.model.segment import SegmentResult
from planner.model.trajectory import Trajectory


class NodeKind(StrEnum):
    """What a node is: a stop (a waypoint, the start or the goal) or a mode switch, both at
    rest; or, in the optimiser's chain only (`planner.optimiser.nlp.Signature`), a pass-through
    waypoint (`PASS`): the pose fixed, the actuators' velocity and acceleration free and
    continuous there. A `Motion`'s nodes are stops and switches (a pass is a knot of a segment,
    `SegmentResult.passes`)."""

    STOP = "stop"
    SWITCH = "switch"
    PASS = "pass"


@dataclass(frozen=True)
class Node:
    """A point where segments meet, at rest: a stop or a mode switch. `full` (4,) pose."""

    kind: NodeKind
    full: np.ndarray
    modes: tuple[Mode | None, Mode | None]  # mode before and after (None at the ends)
    zero: tuple[str, ...] = ()  # switch: full-pose coordinates held at 0 (the rest are free)
    wait: float = 0.0  # s at rest here besides a switch's dwell (a motion spliced on later)

    def __post_init__(self) -> None:
        object.__setattr__(self, "kind", NodeKind(self.kind))  # a misspelt kind fails here

    @property
    def free(self) -> tuple[str, ...]:
        return tuple(c for c in FULL_COORDS if c not in self.zero)


def node_rests(nodes, dwell: float) -> list[float]:
    """The least rest (s) at each inner node: a switch's dwell, plus the node's own wait."""
    return [(dwell if n.kind is NodeKind.SWITCH else 0.0) + n.wait for n in nodes[1:-1]]


def aligned_starts(durations, rests, dt: float | None) -> np.ndarray:
    """Start time of each segment (s): segment s + 1 starts `rests[s]` after segment s ends,
    rounded up to a multiple of dt (never earlier), so that every segment begins on a sample of
    the output grid; dt None: no rounding. durations (S,), rests (S - 1,)."""
    starts, t = [], 0.0
    for s, T in enumerate(durations):
        if s and dt is not None:
            k = math.ceil(t / dt - 1e-9)  # the -1e-9: t = k dt up to rounding stays k dt
            t = k * dt
        starts.append(t)
        t += float(T) + (float(rests[s]) if s < len(rests) else 0.0)
    return np.array(starts)


def sample_grid(total: float, dt: float) -> np.ndarray:
    """0, dt, 2 dt, ... up to `total` (s), with `total` appended when it is not on the grid."""
    n = int(math.floor(total / dt + 1e-9))
    t = np.arange(n + 1) * dt
    return np.append(t, total) if total - t[-1] > 1e-9 * max(dt, 1.0) else t


@dataclass(frozen=True)
class Motion:
    """Segments (S) with their start times `starts` (S,) and the nodes (S + 1) between them.

    `references`: per segment, dense (t (m,), poses (m, 3)) on the segment's DK branch (the
    verifier's samples), used to pick that branch when sampling."""

    segments: tuple[SegmentResult, ...]
    nodes: tuple[Node, ...]
    starts: np.ndarray
    references: tuple[tuple[np.ndarray, np.ndarray], ...] | None = None

    @property
    def modes(self) -> list[Mode]:
        return [s.mode for s in self.segments]

    @property
    def duration(self) -> float:
        """Time from the start to the end of the last segment, s."""
        return float(self.starts[-1] + self.segments[-1].T)

    def retimed(self, dwell: float, dt: float | None) -> "Motion":
        """The same segments with each switch's dwell (s) and every segment start on the grid."""
        rests = node_rests(self.nodes, dwell)
        starts = aligned_starts([s.T for s in self.segments], rests, dt)
        return Motion(self.segments, self.nodes, starts, self.references)

    def state(self, t: np.ndarray):
        """(segment index (m,), rho, v, a, j (m, 3)) at absolute times t (m,); at rest
        between segments and after the end."""
        t = np.asarray(t, float)
        seg_idx = np.clip(np.searchsorted(self.starts, t, side="right") - 1, 0, len(self.segments) - 1)
        out = [np.empty((len(t), 3)) for _ in range(4)]
        for s, seg in enumerate(self.segments):
            sel = seg_idx == s
            if not sel.any():
                continue
            tl = t[sel] - self.starts[s]
            if seg.N == 0:  # a segment without motion
                vals = (np.broadcast_to(seg.rho[0], (sel.sum(), 3)),) + (np.zeros((sel.sum(), 3)),) * 3
            else:
                vals = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, np.clip(tl, 0.0, seg.T))
                rest = tl >= seg.T
                vals = list(vals)
                for q in (1, 2, 3):
                    vals[q][rest] = 0.0
                vals[0][rest] = seg.rho[-1]
            for q in range(4):
                out[q][sel] = vals[q]
        return (seg_idx, *out)

    def sample(self, robot: Robot, working_mode, t: np.ndarray) -> Trajectory:
        """Samples at absolute times t (m,): rho and its derivatives exactly, the pose by the DK
        on each segment's branch (the solution nearest to its dense reference)."""
        seg_idx, rho, v, a, j = self.state(t)
        poses = np.empty((len(t), 3))
        modes = np.array([int(self.segments[s].mode) for s in seg_idx], dtype=int)
        full = np.empty((len(t), 4))
        det_a = np.empty(len(t))
        det_b = np.empty(len(t))
        for s, seg in enumerate(self.segments):
            sel = seg_idx == s
            if not sel.any():
                continue
            tl = np.clip(np.asarray(t)[sel] - self.starts[s], 0.0, seg.T)
            if self.references is not None:
                rt, rp = self.references[s]
            else:
                rt, rp = seg.t, seg.X
            ref = np.column_stack([np.interp(tl, rt, rp[:, i]) for i in range(3)])
            poses[sel] = robot.dk_nearest(seg.mode, rho[sel], working_mode, ref)
            full[sel] = robot.to_full(seg.mode, poses[sel])
            det_a[sel] = robot.det_a(seg.mode, poses[sel], rho[sel])
            det_b[sel] = robot.det_b(seg.mode, poses[sel], rho[sel])
        return Trajectory(np.asarray(t, float), seg_idx, modes, rho, v, a, j, full, det_a, det_b)

    def rows(self, robot: Robot) -> Trajectory:
        """The rows a controller plays, for a motion on the output grid (`planner.profile.grid`): each
        segment's knots but its last, a switch's dwell as rows at rest at the switch pose in
        the new mode with lock_change = 1 (from the arrival to the segment's first knot, where
        it may move), and the last segment's end. j on a row is the jerk of the interval that
        starts there (0 on the last row and wherever the next row is the same rest)."""
        dt = float(self.segments[0].t[1] - self.segments[0].t[0])
        cols: dict[str, list] = {k: [] for k in ("t", "segment", "mode", "lock", "rho", "v", "a", "j", "X")}

        def add(s: int, mode: Mode, t, lock, rho, v, a, j, X) -> None:
            n = len(t)
            for key, val in (("t", t), ("rho", rho), ("v", v), ("a", a), ("j", j), ("X", X)):
                cols[key].append(np.asarray(val, float).reshape(n, -1) if key != "t" else np.asarray(t, float))
            cols["segment"].append(np.full(n, s))
            cols["mode"].append(np.full(n, int(mode)))
            cols["lock"].append(np.asarray(lock, int))

        S = len(self.segments)
        for s, seg in enumerate(self.segments):
            t0 = float(self.starts[s])
            switch = s > 0 and self.nodes[s].kind is NodeKind.SWITCH
            if s > 0:  # rest rows between the previous end and this start (a dwell)
                end = float(self.starts[s - 1] + self.segments[s - 1].T)
                gap = int(round((t0 - end) / dt))
                if gap > 0:
                    tg = end + dt * np.arange(gap)
                    z = np.zeros((gap, 3))
                    add(s, seg.mode, tg, np.full(gap, int(switch)), np.repeat(seg.rho[:1], gap, 0), z, z, z,
                        np.repeat(seg.X[:1], gap, 0))
            last = s == S - 1
            k = slice(None) if last else slice(0, seg.N)
            n = seg.N + 1 if last else seg.N
            lock = np.zeros(n, int)
            lock[0] = int(switch)
            j = np.vstack([seg.j, np.zeros((1, 3))])[k]
            add(s, seg.mode, t0 + seg.t[k], lock, seg.rho[k], seg.v[k], seg.a[k], j, seg.X[k])
        cat = {key: np.concatenate(val) for key, val in cols.items()}
        modes, poses, rho = cat["mode"], cat["X"], cat["rho"]
        full = np.empty((len(modes), 4))
        det_a = np.empty(len(modes))
        det_b = np.empty(len(modes))
        for m in unique(modes):
            sel = modes == m
            full[sel] = robot.to_full(int(m), poses[sel])
            det_a[sel] = robot.det_a(int(m), poses[sel], rho[sel])
            det_b[sel] = robot.det_b(int(m), poses[sel], rho[sel])
        return Trajectory(cat["t"], cat["segment"], modes, rho, cat["v"], cat["a"], cat["j"], full, det_a, det_b,
                          cat["lock"])
