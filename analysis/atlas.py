"""Reach atlas: one planned motion from a start to every pose of a grid over a mode's slice.

The grid is the `analysis.workspace` slice of the mode (x-z, x-alpha, x-alpha, z-alpha; alpha
periodic on [-pi, pi)) at height y, over the workspace's padded bounds, so the outer cells lie
outside. Each pose is planned with `planner.plan` and classified by the exception it raises
(`CAUSES`). Poses are numbered index = i * n1 + j (i along the first axis); task k plans the
chunk of indices [k K, (k + 1) K). The table depends only on the `AtlasSpec`, never on the
workers: rows are placed by index and the timing column (`plan_s`) is kept out of comparisons
(`COMPARED`).

Resumable: every finished chunk is written atomically to a parts directory next to the
outputs with the spec's parameters (`AtlasSpec.params`); a later run with the same parameters
plans only the missing chunks, one with other parameters is refused.
"""

from __future__ import annotations

import json
import math
import shutil
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from kinematics import FULL_COORDS, Mode, Robot, as_mode
from kinematics.modes import as_working_mode
from planner import (Limits, NoRouteError, PlanningError, PlanRequest, ProfileError,
                     SingularPoseError, SolverError, Transitions, UnreachablePoseError,
                     VerificationError, Waypoint, plan)
from planner.model.problem import Policy

from ._progress import _bar
from .workspace import PLANE, Y_INDEX, axis_samples, plane_pose, translation_bounds

CAUSES = {
    "ok": "reached",
    "outside": "outside the workspace (a leg cannot reach)",
    "margin": "within a singularity margin (|det A| or |det B|)",
    "aspect": "no route: another aspect (no mode switch joins it)",
    "solver": "optimiser or verification failed",
    "internal": "internal error",
}
"""Cause of each row (`cause` column) and what it means."""

_CAUSE_OF = ((UnreachablePoseError, "outside"), (SingularPoseError, "margin"),
             (NoRouteError, "aspect"), (SolverError, "solver"), (VerificationError, "solver"),
             (ProfileError, "solver"), (PlanningError, "solver"))

COLUMNS = ("index", "i", "j", "u", "v", "x", "y", "z", "alpha", "reachable", "cause", "error",
           "duration", "route", "margin_a", "margin_b", "plan_s", "message")
"""Table columns: grid index and cell (i, j), slice coordinates (u, v), the goal's full pose,
reachable (0/1), cause (`CAUSES`), exception type, motion duration (s, dwells included),
route (modes of the segments, "2-1-2"), min over the motion of |det A| / margin and
|det B| / margin (>= 1 when kept), wall time of the plan in its worker (s), exception text."""

COMPARED = tuple(c for c in COLUMNS if c != "plan_s")
"""Columns that are the same whatever the workers (everything but timing)."""

_FLOATS = ("u", "v", "x", "y", "z", "alpha", "duration", "margin_a", "margin_b", "plan_s")
_INTS = ("index", "i", "j", "reachable")
FORMAT = 1  # parts-directory format version, part of the parameters checked on resume


def _default_limits() -> Limits:
    return Limits(max_velocity=1.0, max_acceleration=5.0, max_jerk=50.0)


@dataclass(frozen=True)
class AtlasSpec:
    """What an atlas plans: from `start` to every grid pose of `mode`'s slice at height y.

    grid (n0, n1) cells along the slice's two axes; limits, working mode, transition policy
    and dwell as in a `PlanRequest`;
    chunk poses per task."""

    mode: Mode
    start: Waypoint
    grid: tuple[int, int] = (60, 60)
    working_mode: tuple[int, int, int] = (1, 1, 1)
    y: float = 0.0
    limits: Limits = field(default_factory=_default_limits)
    policy: str = "home"
    dwell: float = 0.5
    chunk: int = 16
    robot: Robot = field(default_factory=Robot)

    def __post_init__(self) -> None:
        object.__setattr__(self, "mode", as_mode(self.mode))
        object.__setattr__(self, "working_mode",
                           tuple(int(s) for s in as_working_mode(self.working_mode)))
        n0, n1 = (int(g) for g in self.grid)
        if n0 < 2 or n1 < 2 or n0 * n1 > 1_000_000:
            raise ValueError(f"grid: need 2..1000 x 2..1000 cells, got {n0} x {n1}")
        object.__setattr__(self, "grid", (n0, n1))
        if not (isinstance(self.chunk, int) and self.chunk >= 1):
            raise ValueError(f"chunk: must be a positive integer, got {self.chunk!r}")
        if not math.isfinite(self.y):
            raise ValueError(f"y: must be finite, got {self.y}")
        Transitions(self.policy, self.dwell)  # validates both

    @property
    def n(self) -> int:
        return self.grid[0] * self.grid[1]

    @property
    def n_chunks(self) -> int:
        return -(-self.n // self.chunk)

    @property
    def axes(self) -> tuple[str, str]:
        return PLANE[self.mode][0]

    def samples(self) -> tuple[np.ndarray, np.ndarray]:
        """Axis samples u (n0,), v (n1,) of the slice (length unit or rad)."""
        bounds = translation_bounds(self.robot, self.mode)
        return tuple(axis_samples(lo, hi, n, name == "alpha")
                     for (lo, hi), n, name in zip(bounds, self.grid, self.axes))  # type: ignore[return-value]

    def goals(self, index: np.ndarray | None = None) -> np.ndarray:
        """Goal poses (m, 3) in the mode's coordinates of grid indices (m,) (default: all)."""
        u, v = self.samples()
        index = np.arange(self.n) if index is None else np.asarray(index)
        i, j = np.divmod(index, self.grid[1])
        pose = plane_pose(self.mode, u[i], v[j])
        pose[:, Y_INDEX[self.mode]] = self.y
        return pose

    def request(self, goal: np.ndarray) -> PlanRequest:
        return PlanRequest(start=self.start, goal=Waypoint(self.mode, goal), limits=self.limits,
                           working_mode=self.working_mode,
                           transitions=Transitions(self.policy, self.dwell))

    def params(self) -> dict:
        """JSON-able parameters that determine the table (checked when resuming)."""
        lim = self.limits
        return {"format": FORMAT, "robot": repr(self.robot), "mode": int(self.mode),
                "start_mode": int(self.start.mode), "start": [float(x) for x in self.start.pose],
                "grid": list(self.grid), "working_mode": list(self.working_mode),
                "y": float(self.y), "policy": self.policy, "dwell": float(self.dwell),
                "max_velocity": lim.max_velocity.tolist(),
                "max_acceleration": lim.max_acceleration.tolist(),
                "max_jerk": lim.max_jerk.tolist(),
                "stroke": None if lim.stroke is None else list(lim.stroke),
                "chunk": self.chunk}

    def start_text(self) -> str:
        """'home' (at y if not 0) or 'mode m [pose]'."""
        full = self.robot.to_full(self.start.mode, self.start.pose)
        if not np.any(full[[0, 2, 3]]):
            return "home" + (f" (y = {full[1]:g})" if full[1] else "")
        return f"mode {int(self.start.mode)} {np.round(self.start.pose, 4).tolist()}"

    def check_start(self) -> None:
        """ValueError naming --from when the start is unreachable or within a margin."""
        from kinematics import UnreachableError
        from planner import Margins

        m, pose = self.start.mode, self.start.pose
        try:
            rho = self.robot.ik(m, pose, self.working_mode, strict=True)
        except UnreachableError as exc:
            raise ValueError(f"--from: the start is outside the mode-{int(m)} workspace ({exc})") from None
        da, db = self.robot.margins(m, pose, rho)
        margins = Margins(robot=self.robot)
        for name, val, eps in (("A", da, margins.det_a[m]), ("B", db, margins.det_b[m])):
            if float(val) < eps:
                raise ValueError(f"--from: |det {name}| = {float(val):.4g} at the start is below the "
                                 f"mode-{int(m)} margin {eps:g} (too close to a singularity)")

    @property
    def stem(self) -> str:
        """File name stem of the outputs: atlas_mode2_wm1_1_m1 from home at y = 0 with the home
        policy; other starts, heights and policies are appended (_from1_0.1_0_0.2, _y0.3,
        _manifold), so that atlases of one mode do not overwrite each other in a directory."""
        wm = "_".join(str(s) for s in self.working_mode).replace("-", "m")
        stem = f"atlas_mode{int(self.mode)}_wm{wm}"
        if self.start_text() != "home":
            stem += f"_from{int(self.start.mode)}_" + "_".join(f"{x:g}" for x in self.start.pose)
        if self.y:
            stem += f"_y{self.y:g}"
        if Policy(self.policy) is not Policy.HOME:
            stem += f"_{self.policy}"
        return stem


def _min_margins(result) -> tuple[float, float]:
    """(min |det A| / margin, min |det B| / margin) over the verified motion (the verifier's
    dense samples, each segment against its own mode's margin; >= 1: the margins were kept)."""
    margins = result.request.margins
    ra = min(v.min_det_a / margins.det_a[Mode(v.mode)] if margins.det_a[Mode(v.mode)] > 0 else np.inf
             for v in result.verification.segments)
    rb = min(v.min_det_b / margins.det_b[Mode(v.mode)] if margins.det_b[Mode(v.mode)] > 0 else np.inf
             for v in result.verification.segments)
    return float(ra), float(rb)


def cause_of(exc: BaseException) -> str:
    """The `CAUSES` key of a planning exception."""
    for kind, cause in _CAUSE_OF:
        if isinstance(exc, kind):
            return cause
    return "internal"


def plan_pose(spec: AtlasSpec, goal: np.ndarray) -> dict:
    """Plan from spec.start to goal (3,); the row fields from `reachable` to `message`."""
    t0 = time.perf_counter()
    row = {"reachable": 0, "cause": "", "error": "", "duration": math.nan, "route": "",
           "margin_a": math.nan, "margin_b": math.nan, "message": ""}
    try:
        result = plan(spec.robot, spec.request(goal))
        margin_a, margin_b = _min_margins(result)
    except Exception as exc:  # noqa: BLE001 - every failure is a row, the atlas goes on
        row.update(cause=cause_of(exc), error=type(exc).__name__, message=str(exc))
    else:
        row.update(reachable=1, cause="ok", duration=float(result.duration),
                   route="-".join(str(int(m)) for m in result.stats.route),
                   margin_a=margin_a, margin_b=margin_b)
    row["plan_s"] = time.perf_counter() - t0
    return row


def chunk_indices(spec: AtlasSpec, k: int) -> np.ndarray:
    return np.arange(k * spec.chunk, min((k + 1) * spec.chunk, spec.n))


def plan_chunk(task: tuple[AtlasSpec, int]) -> list[dict]:
    """Rows (dicts with `COLUMNS`) of chunk k of the atlas: runs on a worker."""
    spec, k = task
    index = chunk_indices(spec, k)
    u, v = spec.samples()
    goals = spec.goals(index)
    full = spec.robot.to_full(spec.mode, goals)
    rows = []
    for idx, goal, fp in zip(index, goals, full):
        i, j = divmod(int(idx), spec.grid[1])
        row = {"index": int(idx), "i": i, "j": j, "u": float(u[i]), "v": float(v[j]),
               **{c: float(fp[n]) for n, c in enumerate(FULL_COORDS)}}
        row.update(plan_pose(spec, goal))
        rows.append(row)
    return rows


# -- the parts directory -------------------------------------------------------------------------
class ResumeError(ValueError):
    """The parts directory holds an atlas with other parameters."""


class PartsDir:
    """Finished chunks of one atlas on disk: params.json and chunk-00000.json, ... Each file
    is written atomically, so an interrupted run leaves only whole chunks."""

    def __init__(self, path: Path, params: dict):
        self.path = Path(path)
        self.params = params

    def open(self) -> dict[int, list[dict]]:
        """Create the directory, or check its parameters; returns the chunks already there."""
        from planner.edge.writers import atomic_write

        pfile = self.path / "params.json"
        if pfile.exists():
            try:
                old = json.loads(pfile.read_text())
            except (OSError, ValueError) as exc:
                raise ResumeError(f"{pfile}: unreadable ({exc}); remove {self.path} to start over") from None
            diff = [f"{k}: {old.get(k)!r} there, {v!r} now" for k, v in self.params.items()
                    if old.get(k) != v]
            if diff:
                raise ResumeError(f"{self.path} holds an interrupted atlas with other parameters ("
                                  + "; ".join(diff) + f"); remove it or choose another -o directory")
        else:
            self.path.mkdir(parents=True, exist_ok=True)
            atomic_write(pfile, (json.dumps(self.params, indent=1) + "\n").encode())
        done = {}
        for f in sorted(self.path.glob("chunk-*.json")):
            k = int(f.stem.split("-")[1])
            done[k] = [_decode(r) for r in json.loads(f.read_text())]
        return done

    def write(self, k: int, rows: list[dict]) -> None:
        from planner.edge.writers import atomic_write

        atomic_write(self.path / f"chunk-{k:05d}.json", json.dumps([_encode(r) for r in rows]).encode())

    def remove(self) -> None:
        shutil.rmtree(self.path, ignore_errors=True)


def _encode(row: dict) -> dict:
    # JSON has no NaN; floats go through repr, so a resumed table equals a fresh one bit for bit.
    return {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in row.items()}


def _decode(row: dict) -> dict:
    return {k: (math.nan if v is None and k in _FLOATS else v) for k, v in row.items()}


# -- running ----------------------------------------------------------------------------------------
@dataclass
class Atlas:
    """A finished atlas: `table` {column: (n,) array} in grid-index order, the wall time of
    this run (s), chunks planned now and resumed from disk, and the workers used."""

    spec: AtlasSpec
    table: dict[str, np.ndarray]
    wall: float
    planned: int
    resumed: int
    workers: int

    def grid(self, column: str) -> np.ndarray:
        """A column as an (n0, n1) grid."""
        return self.table[column].reshape(self.spec.grid)

    def counts(self) -> dict[str, int]:
        return {c: int((self.table["cause"] == c).sum()) for c in CAUSES}

    def summary(self) -> dict:
        """Counts, duration statistics and routes as plain Python values."""
        t = self.table
        ok = t["reachable"] == 1
        d = t["duration"][ok]
        routes: dict[str, int] = {}
        for r in t["route"][ok]:
            routes[str(r)] = routes.get(str(r), 0) + 1
        out = {"mode": int(self.spec.mode), "grid": list(self.spec.grid), "poses": self.spec.n,
               "counts": self.counts(), "routes": routes, "workers": self.workers,
               "wall_s": round(self.wall, 3), "chunks_planned": self.planned,
               "chunks_resumed": self.resumed}
        if ok.any():
            k = int(np.flatnonzero(ok)[np.argmax(d)])
            out.update(duration_min=float(d.min()), duration_median=float(np.median(d)),
                       duration_max=float(d.max()), slowest_index=int(t["index"][k]),
                       min_margin_a=float(t["margin_a"][ok].min()),
                       min_margin_b=float(t["margin_b"][ok].min()))
        return out


def _table(rows: list[dict]) -> dict[str, np.ndarray]:
    rows = sorted(rows, key=lambda r: r["index"])
    out = {}
    for c in COLUMNS:
        vals = [r[c] for r in rows]
        out[c] = np.array(vals, dtype=float if c in _FLOATS else int if c in _INTS else object)
    return out


def run_atlas(spec: AtlasSpec, parts: Path, executor, progress: bool | None = None,
              on_chunk: Callable[[int, list[dict]], None] | None = None) -> Atlas:
    """Plan the atlas on `executor` (a `planner.edge.executor.Executor`), keeping finished chunks
    in the directory `parts` (resumed from, removed by the caller once the outputs exist).

    progress=None shows a bar on stderr iff it is a terminal. on_chunk(k, rows) is called in
    this process after chunk k is on disk. A chunk that still fails after the executor's
    retries raises RuntimeError; the chunks finished so far stay on disk."""
    t0 = time.perf_counter()
    store = PartsDir(parts, spec.params())
    done = store.open()
    resumed = len(done)
    todo = [k for k in range(spec.n_chunks) if k not in done]
    if progress is None:
        progress = bool(getattr(sys.stderr, "isatty", lambda: False)())
    desc = f"atlas mode {int(spec.mode)}"
    if progress:
        _bar(resumed, spec.n_chunks, desc)
    for d in executor.imap_unordered(plan_chunk, [(spec, k) for k in todo], key_prefix="atlas"):
        k = todo[d.index]
        if d.error is not None:
            raise RuntimeError(f"atlas chunk {k} failed: {type(d.error).__name__}: {d.error} "
                               f"({len(done)} of {spec.n_chunks} chunks are saved in {parts})")
        if [r["index"] for r in d.value] != chunk_indices(spec, k).tolist():
            raise RuntimeError(f"atlas chunk {k}: the worker returned rows of other poses")
        store.write(k, d.value)
        done[k] = d.value
        if progress:
            _bar(len(done), spec.n_chunks, desc)
        if on_chunk is not None:
            on_chunk(k, d.value)
    rows = [r for k in sorted(done) for r in done[k]]
    if len(rows) != spec.n or sorted(r["index"] for r in rows) != list(range(spec.n)):
        raise RuntimeError(f"{parts}: the chunks do not cover the grid exactly; remove it and run again")
    return Atlas(spec, _table(rows), time.perf_counter() - t0, len(todo), resumed,
                 executor.n_workers)


def csv_bytes(atlas: Atlas) -> bytes:
    """The table as CSV (header `COLUMNS`; floats round-trip, NaN where not applicable)."""
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(COLUMNS)
    t = atlas.table
    for n in range(atlas.spec.n):
        w.writerow([repr(float(t[c][n])) if c in _FLOATS else t[c][n] for c in COLUMNS])
    return buf.getvalue().encode()
