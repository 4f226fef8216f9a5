"""Writers of a `Trajectory`: CSV, ROS JointTrajectory-shaped YAML, PNG plot; atomic writes.

Every writer first renders the whole file in memory (`csv_bytes`, `trajectory_yaml_bytes`,
`plot_png_bytes`), then writes it atomically: to a temporary file in the target directory,
renamed over the target when complete. A failure leaves no file behind and an existing target
untouched. Output is deterministic: floats are written with `repr` (shortest round-trip
form), the PNG by matplotlib's Agg renderer without a 'Software' or date stamp, so the same
trajectory always gives byte-identical files.

The CSV itself (columns, reading it back) is `planner.edge.csv_file`; its writer and reader
are re-exported here. The controller contract is in docs/scenarios.md.
"""

from __future__ import annotations

import io
import os
import stat
import tempfile
from contextlib import suppress
from pathlib import Path
from typing import TYPE_CHECKING, Iterable, Sequence

import numpy as np

from planner.edge.csv_file import check_trajectory, csv_bytes, format_float, read_csv
from planner.model.palette import ACTUATOR_COLORS, MODE_COLORS, POSE_COLORS
from planner.model.trajectory import Trajectory

if TYPE_CHECKING:  # imported lazily: these pull in the kinematics / matplotlib
    from planner.model.problem import Limits, Margins

__all__ = [
    "JOINT_NAMES", "OutputTargetError", "atomic_write", "atomic_write_many", "check_trajectory", "csv_bytes",
    "format_float", "plot_events", "plot_figure", "plot_png_bytes", "read_csv", "segment_runs",
    "target_problem", "trajectory_yaml_bytes", "write_csv", "write_plot", "write_trajectory_yaml",
    "writing",
]

JOINT_NAMES: tuple[str, str, str] = ("rho1", "rho2", "rho3")
"""Joint names of the actuated prismatic joints in the trajectory YAML."""


def _yaml_float(value: float) -> str:
    """A float as YAML that both YAML 1.1 (PyYAML) and 1.2 readers take as that float."""
    text = repr(float(value))
    if "." not in text and "e" in text:  # 1e-05 is a string to YAML 1.1
        text = text.replace("e", ".0e", 1)
    return text


def _yaml_list(values: Iterable[float]) -> str:
    return "[" + ", ".join(_yaml_float(v) for v in values) + "]"


def _time_from_start(t: float) -> tuple[int, int]:
    """(sec, nanosec) of a time in s, nanosec in [0, 1e9), rounded to the nearest ns."""
    total = int(round(t * 1e9))
    sec, nanosec = divmod(total, 1_000_000_000)
    return sec, nanosec


def segment_runs(traj: Trajectory) -> list[tuple[int, int, int, int]]:
    """(segment, mode, first row, end row) of each segment's motion, in order: from the row
    where it may move (its last lock_change row, or its first row) to the next segment's first
    row, included (at rest: the stop or the arrival at a switch), so that every run begins and
    ends at rest; end row exclusive."""
    seg = np.asarray(traj.segment, dtype=int)
    if len(seg) == 0:
        return []
    lock = np.asarray(traj.lock_change, dtype=int)
    starts = np.concatenate([[0], np.flatnonzero(np.diff(seg)) + 1])
    out = []
    for q, a in enumerate(starts):
        nxt = starts[q + 1] if q + 1 < len(starts) else len(seg) - 1
        b = a
        while b + 1 < nxt and lock[b + 1]:
            b += 1
        out.append((int(seg[a]), int(traj.mode[a]), int(b), int(nxt) + 1))
    return out


def trajectory_yaml_bytes(traj: Trajectory, joint_names: Sequence[str] = JOINT_NAMES) -> bytes:
    """The motion as one `trajectory_msgs/JointTrajectory` per segment, in order::

        segments:
        - index: 0                  # the CSV's segment column
          mode: 2                   # the operation mode to lock before playing it
          t_start: {sec, nanosec}   # where it may move (after a switch's dwell), from the start
          trajectory:               # a complete JointTrajectory message
            header: {stamp: {sec: 0, nanosec: 0}, frame_id: ""}
            joint_names: [rho1, rho2, rho3]
            points:                 # positions, velocities, accelerations, effort (empty),
            - ...                   # time_from_start from the segment's first row

    A controller plays each trajectory as it is, in its mode: each begins and ends at rest
    (its last point is the next one's first, or a switch's arrival, where the locks change for
    the dwell until the next trajectory's t_start)."""
    check_trajectory(traj)
    t_all, rho_all, v_all, a_all = traj.t.tolist(), traj.rho.tolist(), traj.v.tolist(), traj.a.tolist()
    out = ["segments:"]
    for seg, mode, lo, hi in segment_runs(traj):
        t0 = t_all[lo]
        sec, nanosec = _time_from_start(t0)
        out += [f"- index: {seg}", f"  mode: {mode}", f"  t_start: {{sec: {sec}, nanosec: {nanosec}}}",
                "  trajectory:", "    header:", "      stamp: {sec: 0, nanosec: 0}", "      frame_id: ''",
                "    joint_names: [" + ", ".join(joint_names) + "]", "    points:"]
        for k in range(lo, hi):
            sec, nanosec = _time_from_start(t_all[k] - t0)
            out.append(f"    - positions: {_yaml_list(rho_all[k])}")
            out.append(f"      velocities: {_yaml_list(v_all[k])}")
            out.append(f"      accelerations: {_yaml_list(a_all[k])}")
            out.append("      effort: []")
            out.append(f"      time_from_start: {{sec: {sec}, nanosec: {nanosec}}}")
    return ("\n".join(out) + "\n").encode("ascii")


_SWITCH_COLOR, _WAYPOINT_COLOR, _DWELL_COLOR = "#d62728", "#444444", "#999999"


def _mode_intervals(traj: Trajectory) -> list[tuple[int, float, float]]:
    """(mode, t_begin, t_end) of each run of samples in one mode."""
    if len(traj) == 0:
        return []
    mode = np.asarray(traj.mode, dtype=int)
    change = np.flatnonzero(np.diff(mode)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [len(mode)]])
    out = []
    for s, e in zip(starts, ends):
        t_end = traj.t[e] if e < len(mode) else traj.t[-1]
        out.append((int(mode[s]), float(traj.t[s]), float(t_end)))
    return out


def _at_rest(traj: Trajectory) -> np.ndarray:
    """(n,) rows at rest: |v| and |a| zero up to rounding (1e-12 of the motion's peaks)."""
    v, a = np.abs(traj.v), np.abs(traj.a)
    tol_v = 1e-12 * max(float(v.max(initial=0.0)), 1e-300)
    tol_a = 1e-12 * max(float(a.max(initial=0.0)), 1e-300)
    return np.all(v <= tol_v, axis=1) & np.all(a <= tol_a, axis=1)


def _rest_around(rest: np.ndarray, k: int) -> tuple[int, int] | None:
    """First and last row of the run of rows at rest that contains row k (None if k moves)."""
    if not rest[k]:
        return None
    lo, hi = k, k
    while lo > 0 and rest[lo - 1]:
        lo -= 1
    while hi + 1 < len(rest) and rest[hi + 1]:
        hi += 1
    return lo, hi


def plot_events(traj: Trajectory) -> dict[str, list]:
    """What the plot marks, from the rows alone (t in s):

    - `switches`: (t, from_mode, to_mode), t the first row of the new mode;
    - `dwells`: (t_stop, t_resume) of the rows at rest around each switch: the motion's end
      and the last row at rest before the next segment moves;
    - `waypoints`: t of each waypoint stop, a row at rest between two segments of one mode."""
    out: dict[str, list] = {"switches": [], "dwells": [], "waypoints": []}
    if len(traj) < 2:
        return out
    rest = _at_rest(traj)
    t, mode, seg = traj.t, np.asarray(traj.mode, int), np.asarray(traj.segment, int)
    for k in np.flatnonzero(np.diff(seg)) + 1:
        if mode[k] != mode[k - 1]:
            out["switches"].append((float(t[k]), int(mode[k - 1]), int(mode[k])))
            run = _rest_around(rest, k - 1) or _rest_around(rest, k)
            if run is not None:
                out["dwells"].append((float(t[run[0]]), float(t[run[1]])))
        else:
            out["waypoints"].append(float(t[k - 1] if rest[k - 1] or not rest[k] else t[k]))
    return out


def _legend(ax, handles=None, labels=None) -> None:
    """A legend right of the axes, outside the data."""
    args = () if handles is None else (handles, labels)
    ax.legend(*args, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=7,
              frameon=False)


def plot_figure(traj: Trajectory, limits: "Limits | None" = None, margins: "Margins | None" = None,
                title: str | None = None, unit: str = "u", passes: Sequence[float] = (),
                paths: Sequence = ()):
    """The figure of `plot_png_bytes`: a matplotlib Figure on an Agg canvas (no pyplot).

    Stacked, time-aligned panels: rho, rho', rho'', rho''' per actuator with their limits
    (and the stroke), |det A| and |det B| against their margins, the platform pose (x, y, z
    left, alpha on the right axis). Every axis names its unit (`unit`: the robot's length
    unit); the modes are shaded and named, mode switches (solid lines) and waypoint stops
    (dotted) are marked and dwells hatched (`plot_events`); `passes`: the times (s) at which
    pass-through waypoints are passed at speed (`planner.report.waypoint_passes`), marked by
    dashed lines; legends sit right of the panels. `paths`: the stops' task-space paths
    (`planner.model.path.Path`); with any, a workspace map below the panels draws each path
    (a wide light band, its stops and via point marked) and the platform's position along the rows in the
    plane of the first path's position coordinates (x, y in mode 2 and 3, y, z in mode 4, x, z
    for a mode-1 path)."""
    check_trajectory(traj)
    import matplotlib
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    t = traj.t
    intervals = _mode_intervals(traj)
    events = plot_events(traj)
    u = unit
    with matplotlib.rc_context({"svg.hashsalt": "mmpr", "path.simplify": True, "hatch.linewidth": 0.6}):
        fig = Figure(figsize=(11.0, 15.0 if not paths else 20.0), dpi=100)
        FigureCanvasAgg(fig)
        # fixed margins (a layout engine would double the rendering time); legends on the right
        axes = fig.subplots(7, 1, sharex=True, gridspec_kw=dict(
            left=0.085, right=0.77, top=0.94 if not paths else 0.955,
            bottom=0.04 if not paths else 0.27, hspace=0.12))
        if paths:
            _workspace_map(fig.add_axes((0.085, 0.03, 0.45, 0.19)), traj, paths, u)
        if title:  # user text: "$" is no mathtext delimiter here (a name "$$" failed to plot)
            fig.suptitle(title, parse_math=False)

        derivs = [(traj.rho, rf"$\rho_i$ ({u})", None),
                  (traj.v, rf"$\dot\rho_i$ ({u}/s)", "max_velocity"),
                  (traj.a, rf"$\ddot\rho_i$ ({u}/s$^2$)", "max_acceleration"),
                  (traj.j, rf"$\dddot\rho_i$ ({u}/s$^3$)", "max_jerk")]
        for ax, (values, label, limit_name) in zip(axes, derivs):
            for i in range(3):
                ax.plot(t, values[:, i], color=ACTUATOR_COLORS[i], lw=1.2, label=f"actuator {i + 1}")
            if limits is not None and limit_name is not None:
                lim = np.asarray(getattr(limits, limit_name), dtype=float)
                same = bool(np.all(lim == lim[0]))
                for i in range(1 if same else 3):
                    color = "k" if same else ACTUATOR_COLORS[i]
                    for sgn in (1.0, -1.0):
                        ax.axhline(sgn * lim[i], color=color, ls="--", lw=0.9,
                                   label=(f"limit \u00b1{lim[i]:g}" if same else f"limit {i + 1}: \u00b1{lim[i]:g}")
                                   if sgn > 0 else None)
            if limits is not None and limit_name is None and limits.stroke is not None:
                lo, hi = float(values.min()), float(values.max())
                pad = max(0.1 * (hi - lo), 0.05 * max(abs(lo), abs(hi), 1e-9))
                s_lo, s_hi = limits.stroke_bounds()
                same = bool(np.all(s_lo == s_lo[0]) and np.all(s_hi == s_hi[0]))
                for i in range(1 if same else 3):
                    for k, bound in enumerate((s_lo[i], s_hi[i])):
                        ax.axhline(bound, color="k" if same else ACTUATOR_COLORS[i], ls="--", lw=0.9,
                                   label=(f"stroke [{s_lo[i]:g}, {s_hi[i]:g}]" if same else
                                          f"stroke {i + 1} [{s_lo[i]:g}, {s_hi[i]:g}]") if k == 0 else None)
                # the stroke is often far from the motion: keep the motion readable
                ax.set_ylim(max(lo - pad, float(s_lo.min()) - pad), min(hi + pad, float(s_hi.max()) + pad))
            ax.set_ylabel(label)

        for ax, values, name in ((axes[4], traj.det_a, "det_a"), (axes[5], traj.det_b, "det_b")):
            ax.plot(t, np.abs(values), color="k", lw=1.2, label=rf"$|\det {name[-1].upper()}|$")
            if margins is not None:
                table = getattr(margins, name)
                for k, (m, t0, t1) in enumerate(intervals):
                    ax.hlines(float(table.get(m, 0.0)), t0, t1, colors="r",  # Mode keys hash as ints
                              linestyles="--", lw=1.0, label="margin" if k == 0 else None)
            positive = np.abs(values)[np.abs(values) > 0]
            if positive.size and positive.max() / max(positive.min(), 1e-300) > 20:
                ax.set_yscale("log")
        # F is a length^2: dF/d(length) is a length, dF/d(alpha) a length^2 per rad
        axes[4].set_ylabel(rf"$|\det A|$ ({u}$^3$ | {u}$^4$/rad)")
        axes[5].set_ylabel(rf"$|\det B|$ ({u}$^3$)")

        pose_ax = axes[6]
        for k, name in enumerate(("x", "y", "z")):
            pose_ax.plot(t, traj.pose[:, k], color=POSE_COLORS[k], lw=1.2, label=f"{name} ({u})")
        pose_ax.set_ylabel(f"x, y, z ({u})")
        twin = pose_ax.twinx()
        twin.plot(t, traj.pose[:, 3], color=POSE_COLORS[3], lw=1.2, ls="-.", label=r"$\alpha$ (rad, right)")
        twin.set_ylabel(r"$\alpha$ (rad)")
        pose_ax.set_xlabel("t (s)")
        pose_ax.set_xlim(float(t[0]), float(t[-1]) if t[-1] > t[0] else float(t[0]) + 1.0)

        for ax in axes:
            ax.grid(True, lw=0.3, alpha=0.5)
            for m, t0, t1 in intervals:
                ax.axvspan(t0, t1, color=MODE_COLORS.get(m, "0.5"), alpha=0.08, lw=0)
            for k, (t0, t1) in enumerate(events["dwells"]):
                ax.axvspan(t0, t1, facecolor="none", edgecolor=_DWELL_COLOR, hatch="///", lw=0,
                           label="dwell (at rest)" if k == 0 else None, gid="dwell")
            for k, (ts, _, _) in enumerate(events["switches"]):
                ax.axvline(ts, color=_SWITCH_COLOR, lw=1.0, label="mode switch" if k == 0 else None,
                           gid="switch")
            for k, tw in enumerate(events["waypoints"]):
                ax.axvline(tw, color=_WAYPOINT_COLOR, lw=1.0, ls=":", label="waypoint" if k == 0 else None,
                           gid="waypoint")
            for k, tp in enumerate(passes):
                ax.axvline(float(tp), color=_WAYPOINT_COLOR, lw=1.0, ls="--",
                           label="pass-through waypoint" if k == 0 else None, gid="pass")
        for ax in axes[:6]:
            _legend(ax)
        handles, labels = [], []
        for a in (pose_ax, twin):
            h, lab = a.get_legend_handles_labels()
            handles, labels = handles + h, labels + lab
        # right of the twin axis' tick labels
        pose_ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.08, 1.0), borderaxespad=0.0,
                       fontsize=7, frameon=False)
        top = axes[0]
        for m, t0, t1 in intervals:
            top.text((t0 + t1) / 2.0, 1.02, f"mode {m}", transform=top.get_xaxis_transform(),
                     ha="center", va="bottom", fontsize=8, color=MODE_COLORS.get(m, "0.3"))
        for ts, a, b in events["switches"]:
            top.text(ts, 1.13, f"{a}\u2192{b}", transform=top.get_xaxis_transform(), ha="center",
                     va="bottom", fontsize=7, color=_SWITCH_COLOR)
    return fig


def _workspace_map(ax, traj: Trajectory, paths: Sequence, unit: str) -> None:
    """The platform's position along the rows and each task-space path, in one plane (the first
    path's first two position coordinates: `plot_figure`)."""
    from kinematics import FULL_COORDS, Robot  # noqa: PLC0415
    from planner.model.path import position_coords  # noqa: PLC0415

    plane = position_coords(paths[0].mode)
    if len(plane) == 3:
        plane = ("x", "z")
    qi = [FULL_COORDS.index(c) for c in plane[:2]]
    ax.plot(traj.pose[:, qi[0]], traj.pose[:, qi[1]], color="k", lw=1.2, label="platform (rows)")
    s = np.linspace(0.0, 1.0, 401)
    for k, path in enumerate(paths):
        full = Robot.to_full(path.mode, path.pose(s))
        # wide and light under the rows' thin line: the two coincide where the path is followed
        ax.plot(full[:, qi[0]], full[:, qi[1]], color=_WAYPOINT_COLOR, lw=6.0, alpha=0.3, zorder=1,
                label="task-space path" if k == 0 else None, gid="path")
        ends = Robot.to_full(path.mode, np.stack([path.start, path.end]))
        ax.plot(ends[:, qi[0]], ends[:, qi[1]], "o", color=_WAYPOINT_COLOR, ms=4,
                label="stop" if k == 0 else None)
        if path.via is not None:
            pos = list(position_coords(path.mode))
            ax.plot(path.via[pos.index(plane[0])], path.via[pos.index(plane[1])], "x", color=_WAYPOINT_COLOR,
                    ms=6, label="via" if k == 0 else None)
    ax.set_xlabel(f"{plane[0]} ({unit})")
    ax.set_ylabel(f"{plane[1]} ({unit})")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("workspace map", fontsize=9)
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.legend(loc="upper left", bbox_to_anchor=(1.04, 1.0), fontsize=7, frameon=False)


def plot_png_bytes(traj: Trajectory, limits: "Limits | None" = None,
                   margins: "Margins | None" = None, title: str | None = None, unit: str = "u",
                   passes: Sequence[float] = (), paths: Sequence = ()) -> bytes:
    """PNG of `plot_figure` (matplotlib's Agg renderer, no 'Software' stamp)."""
    fig = plot_figure(traj, limits, margins, title, unit, passes, paths)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()


# -- atomic writes ------------------------------------------------------------------------------
def _new_file_mode(path: Path) -> int:
    """Permission bits for `path`: an existing file's, else 0o666 less the umask."""
    with suppress(OSError):
        return path.stat().st_mode & 0o7777
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


class OutputTargetError(ValueError):
    """An output target that is neither absent nor a regular file (a FIFO, a device such as
    /dev/null, a socket, a directory): the rename of the atomic write would replace it with a
    regular file, so it is refused and left alone (`target_problem`). `path`, `problem`."""

    def __init__(self, path: str | Path, problem: str):
        self.path, self.problem = Path(path), problem
        super().__init__(f"{path}: {problem}")


def target_problem(path: str | Path) -> str | None:
    """Why `path` may not be the target of an atomic write, or None if it may: it must be
    absent or a regular file (a symlink is followed). Only examined, never opened: opening a
    FIFO would block. The one check of every command's outputs (`atomic_write_many` makes it
    too, and mmpr-plan before it plans)."""
    try:
        info = os.stat(path)
    except FileNotFoundError:
        return None
    except OSError as exc:
        return f"cannot be examined ({exc.strerror or exc})"
    mode = info.st_mode
    if stat.S_ISREG(mode):
        return None
    what = ("a directory" if stat.S_ISDIR(mode) else "a FIFO (named pipe)" if stat.S_ISFIFO(mode)
            else "a character device" if stat.S_ISCHR(mode) else "a block device" if stat.S_ISBLK(mode)
            else "a socket" if stat.S_ISSOCK(mode) else "not a file")
    return (f"is {what}, not a regular file: outputs are written to a temporary file renamed over "
            f"the target, which would replace it; give a regular file or a new name")


_writing = 0
"""How many atomic_write_many calls are under way in this process (see `writing`)."""


def writing() -> bool:
    """Whether atomic_write_many is staging or renaming files in this process: a signal handler
    that stops the process must then unwind (so temporaries are removed), elsewhere no
    temporary file exists and it may exit at once."""
    return _writing > 0


def atomic_write_many(items: Sequence[tuple[str | Path, bytes]]) -> list[Path]:
    """Write several files all-or-nothing (as far as a file system allows): each goes to a
    temporary file in its target directory; only when all are written and synced are they
    renamed over their targets. On any failure the temporary files are removed and no target
    is touched. A target that exists and is not a regular file (a FIFO, a device such as
    /dev/null) raises OutputTargetError before anything is written (`target_problem`)."""
    global _writing
    for target, _ in items:
        problem = target_problem(target)
        if problem is not None:
            raise OutputTargetError(target, problem)
    staged: list[tuple[str, Path]] = []
    _writing += 1
    try:
        for target, data in items:
            target = Path(target)
            fd, tmp = tempfile.mkstemp(dir=target.parent if str(target.parent) else ".",
                                       prefix=f".{target.name}.", suffix=".tmp")
            staged.append((tmp, target))
            with os.fdopen(fd, "wb") as f:
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
            os.chmod(tmp, _new_file_mode(target))
        for tmp, target in staged:
            os.replace(tmp, target)
    except BaseException:
        for tmp, _ in staged:
            with suppress(OSError):
                os.unlink(tmp)
        raise
    finally:
        _writing -= 1
    return [target for _, target in staged]


def atomic_write(path: str | Path, data: bytes) -> Path:
    """Write one file atomically (temporary file in the same directory, then rename)."""
    return atomic_write_many([(path, data)])[0]


# -- public writers -----------------------------------------------------------------------------
def write_csv(traj: Trajectory, path: str | Path) -> Path:
    """Write the trajectory's CSV to `path` atomically; returns the path."""
    return atomic_write(path, csv_bytes(traj))


def write_trajectory_yaml(traj: Trajectory, path: str | Path) -> Path:
    """Write the JointTrajectory-shaped YAML to `path` atomically; returns the path."""
    return atomic_write(path, trajectory_yaml_bytes(traj))


def write_plot(traj: Trajectory, path: str | Path, *, limits: "Limits | None" = None,
               margins: "Margins | None" = None, title: str | None = None, unit: str = "u",
               passes: Sequence[float] = (), paths: Sequence = ()) -> Path:
    """Write the PNG plot (see `plot_figure`) to `path` atomically; returns the path."""
    return atomic_write(path, plot_png_bytes(traj, limits, margins, title, unit, passes, paths))

