"""Writers of a `Trajectory`: CSV, ROS JointTrajectory-shaped YAML, PNG plot; atomic writes.

Every writer first renders the whole file in memory (`csv_bytes`, `trajectory_yaml_bytes`,
`plot_png_bytes`), then writes it atomically: to a temporary file in the target directory,
renamed over the target when complete. A failure leaves no file behind and an existing target
untouched. Output is deterministic: floats are written with `repr` (shortest round-trip
form), the PNG by matplotlib's Agg renderer without a 'Software' or date stamp, so the same
trajectory always gives byte-identical files.

CSV columns (`Trajectory.CSV_COLUMNS`): t (s), segment, mode, rho1-3 (length unit), v1-3,
a1-3, j1-3 (their 1st to 3rd time derivatives), x, y, z (length unit), alpha (rad) of the
full platform pose (a mode's locked coordinates at their locked value 0), det_a, det_b.
"""

from __future__ import annotations

import io
import os
import tempfile
from contextlib import suppress
from pathlib import Path
from typing import TYPE_CHECKING, Iterable, Sequence

import numpy as np

from planner.trajectory import Trajectory

if TYPE_CHECKING:  # imported lazily: these pull in the kinematics / matplotlib
    from planner.problem import Limits, Margins

__all__ = [
    "JOINT_NAMES", "atomic_write", "atomic_write_many", "check_trajectory", "csv_bytes",
    "format_float", "plot_png_bytes", "read_csv", "trajectory_yaml_bytes", "write_csv",
    "write_plot", "write_trajectory_yaml",
]

JOINT_NAMES: tuple[str, str, str] = ("rho1", "rho2", "rho3")
"""Joint names of the actuated prismatic joints in the trajectory YAML."""

_INT_COLUMNS = frozenset({"segment", "mode"})


# -- validation ---------------------------------------------------------------------------------
def check_trajectory(traj: Trajectory) -> None:
    """Refuse to write what a controller must not play: no samples, NaN/inf, time going back."""
    if len(traj) == 0:
        raise ValueError("trajectory: no samples")
    table = traj.table()
    bad = ~np.isfinite(table)
    if bad.any():
        row, col = (int(i) for i in np.argwhere(bad)[0])
        raise ValueError(f"trajectory: non-finite {Trajectory.CSV_COLUMNS[col]} at sample {row} "
                         f"(t = {traj.t[row]!r})")
    if np.any(np.diff(traj.t) < 0):
        raise ValueError("trajectory: t decreases")
    for name in ("segment", "mode"):
        col = np.asarray(getattr(traj, name), dtype=float)
        if np.any(col != np.round(col)):
            raise ValueError(f"trajectory: {name} column is not integral")


# -- formats ------------------------------------------------------------------------------------
def format_float(value: float) -> str:
    """Shortest text that reads back to exactly `value` (Python's float repr)."""
    return repr(float(value))


def csv_bytes(traj: Trajectory) -> bytes:
    """The CSV file: header `Trajectory.CSV_COLUMNS`, one row per sample, '\\n' line ends."""
    check_trajectory(traj)
    cols = Trajectory.CSV_COLUMNS
    int_idx = [k for k, c in enumerate(cols) if c in _INT_COLUMNS]
    rows = traj.table().tolist()
    lines = [",".join(cols)]
    for row in rows:
        for k in int_idx:
            row[k] = int(row[k])
        lines.append(",".join(map(repr, row)))
    return ("\n".join(lines) + "\n").encode("ascii")


def read_csv(path: str | Path) -> Trajectory:
    """Read a CSV written by `write_csv` back into a Trajectory (exact floats)."""
    path = Path(path)
    with path.open("r", encoding="ascii") as f:
        header = f.readline().rstrip("\n").split(",")
        if tuple(header) != Trajectory.CSV_COLUMNS:
            raise ValueError(f"{path}: unexpected header {header}")
        data = np.loadtxt(f, delimiter=",", dtype=float, ndmin=2)
    if data.shape[0] == 0:
        data = np.zeros((0, len(header)))
    c = {name: k for k, name in enumerate(header)}

    def cols(*names: str) -> np.ndarray:
        return data[:, [c[n] for n in names]]

    return Trajectory(
        t=data[:, c["t"]].copy(), segment=data[:, c["segment"]].astype(int),
        mode=data[:, c["mode"]].astype(int), rho=cols("rho1", "rho2", "rho3"),
        v=cols("v1", "v2", "v3"), a=cols("a1", "a2", "a3"), j=cols("j1", "j2", "j3"),
        pose=cols("x", "y", "z", "alpha"), det_a=data[:, c["det_a"]].copy(),
        det_b=data[:, c["det_b"]].copy())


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


def trajectory_yaml_bytes(traj: Trajectory, joint_names: Sequence[str] = JOINT_NAMES) -> bytes:
    """A `trajectory_msgs/JointTrajectory`-shaped YAML document of the actuator motion:
    header, joint_names, points with positions, velocities, accelerations, effort (empty) and
    time_from_start {sec, nanosec}."""
    check_trajectory(traj)
    out = ["header:", "  stamp: {sec: 0, nanosec: 0}", "  frame_id: ''",
           "joint_names: [" + ", ".join(joint_names) + "]", "points:"]
    for t, rho, v, a in zip(traj.t.tolist(), traj.rho.tolist(), traj.v.tolist(), traj.a.tolist()):
        sec, nanosec = _time_from_start(t)
        out.append(f"- positions: {_yaml_list(rho)}")
        out.append(f"  velocities: {_yaml_list(v)}")
        out.append(f"  accelerations: {_yaml_list(a)}")
        out.append("  effort: []")
        out.append(f"  time_from_start: {{sec: {sec}, nanosec: {nanosec}}}")
    return ("\n".join(out) + "\n").encode("ascii")


_MODE_COLORS = {1: "#1f77b4", 2: "#2ca02c", 3: "#ff7f0e", 4: "#9467bd"}
_ACTUATOR_COLORS = ("#d62728", "#1f77b4", "#2ca02c")
_POSE_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd")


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


def plot_png_bytes(traj: Trajectory, limits: "Limits | None" = None,
                   margins: "Margins | None" = None, title: str | None = None) -> bytes:
    """PNG of stacked, time-aligned panels: rho, rho', rho'', rho''' per actuator with their
    limits, |det A| and |det B| against their margins, the platform pose; the mode intervals
    shaded and labelled. Rendered with matplotlib's Agg canvas (no pyplot, no global state)."""
    check_trajectory(traj)
    import matplotlib
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    t = traj.t
    intervals = _mode_intervals(traj)
    with matplotlib.rc_context({"svg.hashsalt": "mmpr", "path.simplify": True}):
        fig = Figure(figsize=(10.0, 15.0), dpi=100)
        FigureCanvasAgg(fig)
        # fixed margins: a layout engine would double the rendering time
        axes = fig.subplots(7, 1, sharex=True, gridspec_kw=dict(
            left=0.085, right=0.985, top=0.95, bottom=0.04, hspace=0.12))
        if title:
            fig.suptitle(title)

        derivs = [(traj.rho, r"$\rho_i$", None), (traj.v, r"$\dot\rho_i$ (1/s)", "max_velocity"),
                  (traj.a, r"$\ddot\rho_i$ (1/s$^2$)", "max_acceleration"),
                  (traj.j, r"$\dddot\rho_i$ (1/s$^3$)", "max_jerk")]
        for ax, (values, label, limit_name) in zip(axes, derivs):
            for i in range(3):
                ax.plot(t, values[:, i], color=_ACTUATOR_COLORS[i], lw=1.2, label=f"actuator {i + 1}")
            if limits is not None and limit_name is not None:
                lim = np.asarray(getattr(limits, limit_name), dtype=float)
                same = bool(np.all(lim == lim[0]))
                for i in range(1 if same else 3):
                    color = "k" if same else _ACTUATOR_COLORS[i]
                    for sgn in (1.0, -1.0):
                        ax.axhline(sgn * lim[i], color=color, ls="--", lw=0.9,
                                   label=("limit" if same else f"limit {i + 1}") if sgn > 0 else None)
            if limits is not None and limit_name is None and limits.stroke is not None:
                lo, hi = float(values.min()), float(values.max())
                pad = max(0.1 * (hi - lo), 0.05)
                s_lo, s_hi = limits.stroke_bounds()
                same = bool(np.all(s_lo == s_lo[0]) and np.all(s_hi == s_hi[0]))
                for i in range(1 if same else 3):
                    for k, bound in enumerate((s_lo[i], s_hi[i])):
                        ax.axhline(bound, color="k" if same else _ACTUATOR_COLORS[i], ls="--", lw=0.9,
                                   label=(f"stroke [{s_lo[i]:g}, {s_hi[i]:g}]" if same else
                                          f"stroke {i + 1} [{s_lo[i]:g}, {s_hi[i]:g}]") if k == 0 else None)
                # the stroke is often far from the motion: keep the motion readable
                ax.set_ylim(max(lo - pad, float(s_lo.min()) - pad), min(hi + pad, float(s_hi.max()) + pad))
            ax.set_ylabel(label)
            ax.legend(loc="upper right", fontsize=7, ncol=4)

        for ax, values, name, label in ((axes[4], traj.det_a, "det_a", r"$|\det A|$"),
                                        (axes[5], traj.det_b, "det_b", r"$|\det B|$")):
            ax.plot(t, np.abs(values), color="k", lw=1.2, label=label)
            if margins is not None:
                table = getattr(margins, name)
                for k, (m, t0, t1) in enumerate(intervals):
                    ax.hlines(float(table.get(m, 0.0)), t0, t1, colors="r",  # Mode keys hash as ints
                              linestyles="--", lw=1.0, label="margin" if k == 0 else None)
            positive = np.abs(values)[np.abs(values) > 0]
            if positive.size and positive.max() / max(positive.min(), 1e-300) > 20:
                ax.set_yscale("log")
            ax.set_ylabel(label)
            ax.legend(loc="upper right", fontsize=7)

        ax = axes[6]
        for k, name in enumerate(("x", "y", "z", r"$\alpha$ (rad)")):
            ax.plot(t, traj.pose[:, k], color=_POSE_COLORS[k], lw=1.2, label=name)
        ax.set_ylabel("platform pose")
        ax.legend(loc="upper right", fontsize=7, ncol=4)
        ax.set_xlabel("t (s)")
        ax.set_xlim(float(t[0]), float(t[-1]) if t[-1] > t[0] else float(t[0]) + 1.0)

        for ax in axes:
            ax.grid(True, lw=0.3, alpha=0.5)
            for m, t0, t1 in intervals:
                ax.axvspan(t0, t1, color=_MODE_COLORS.get(m, "0.5"), alpha=0.10, lw=0)
        top = axes[0]
        for m, t0, t1 in intervals:
            top.text((t0 + t1) / 2.0, 1.02, f"mode {m}", transform=top.get_xaxis_transform(),
                     ha="center", va="bottom", fontsize=8, color=_MODE_COLORS.get(m, "0.3"))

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
    is touched."""
    global _writing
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


def write_plot(traj: Trajectory, path: str | Path, limits: "Limits | None" = None,
               margins: "Margins | None" = None, title: str | None = None) -> Path:
    """Write the PNG plot (see `plot_png_bytes`) to `path` atomically; returns the path."""
    return atomic_write(path, plot_png_bytes(traj, limits, margins, title))

