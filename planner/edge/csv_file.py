"""The trajectory CSV, both ways: `csv_bytes` writes it, `read_csv_file` reads it back and says
which cells cannot be a motion's; `check_trajectory` refuses what a controller must not play.

Columns (`Trajectory.CSV_COLUMNS`): t (s), segment, mode, lock_change, rho1-3 (length unit),
v1-3, a1-3 (their 1st and 2nd time derivatives), j1-3 (the jerk held from the row to the
next), x, y, z (length unit), alpha (rad) of the full platform pose (a mode's locked
coordinates at 0), det_a, det_b. Floats are written with `repr` (the shortest text that reads
back to the same float), so a CSV read back is exactly the trajectory written. The controller
contract is in docs/scenarios.md.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from kinematics import MODE_NUMBERS

from planner.model.trajectory import Trajectory

INT_COLUMNS = frozenset({"segment", "mode", "lock_change"})
"""Columns written as integers."""


class CsvError(ValueError):
    """An unreadable trajectory CSV (the message names the file and the line or column)."""


@dataclass(frozen=True)
class CsvTrajectory:
    """A CSV read back: its rows as a `Trajectory`, and the cells that cannot be a motion's,
    one line each in the verifier's words (non-finite cells; fractional segment, mode or
    lock_change cells, read rounded)."""

    trajectory: Trajectory
    problems: tuple[str, ...]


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
    for name in INT_COLUMNS:
        col = np.asarray(getattr(traj, name), dtype=float)
        if np.any(col != np.round(col)):
            raise ValueError(f"trajectory: {name} column is not integral")


def format_float(value: float) -> str:
    """Shortest text that reads back to exactly `value` (Python's float repr)."""
    return repr(float(value))


def csv_bytes(traj: Trajectory) -> bytes:
    """The CSV file: header `Trajectory.CSV_COLUMNS`, one row per sample, '\\n' line ends."""
    check_trajectory(traj)
    cols = Trajectory.CSV_COLUMNS
    int_idx = [k for k, c in enumerate(cols) if c in INT_COLUMNS]
    rows = traj.table().tolist()
    lines = [",".join(cols)]
    for row in rows:
        for k in int_idx:
            row[k] = int(row[k])
        lines.append(",".join(map(repr, row)))
    return ("\n".join(lines) + "\n").encode("ascii")


def read_csv_file(path: str | Path) -> CsvTrajectory:
    """The CSV at `path` as a Trajectory with the cells that cannot be a motion's; CsvError
    (naming the line) when it cannot be read as rows of mmpr's columns at all."""
    path = Path(path)
    try:
        text = path.read_text(encoding="ascii")
    except (OSError, UnicodeDecodeError) as exc:
        raise CsvError(f"{path}: cannot read: {exc}") from None
    lines = text.splitlines()
    if not lines:
        raise CsvError(f"{path}: empty file")
    header = tuple(lines[0].split(","))
    if header != Trajectory.CSV_COLUMNS:
        raise CsvError(f"{path}: header must be {','.join(Trajectory.CSV_COLUMNS)}")
    rows = []
    for r, line in enumerate(lines[1:], start=2):
        cells = line.split(",")
        if len(cells) != len(header):
            raise CsvError(f"{path}: line {r}: {len(cells)} cells, expected {len(header)}")
        try:
            rows.append([float(c) for c in cells])
        except ValueError as exc:
            raise CsvError(f"{path}: line {r}: {exc}") from None
    data = np.array(rows, dtype=float).reshape(-1, len(header))
    nonfinite = [f"line {r + 2}, column {header[c]}" for r, c in np.argwhere(~np.isfinite(data))]
    bad = [f"non_finite: {nonfinite[0]}" + (f" (and {len(nonfinite) - 1} more)" if len(nonfinite) > 1 else "")
           ] if nonfinite else []
    col = {n: k for k, n in enumerate(header)}
    for name in ("segment", "mode", "lock_change"):
        c = data[:, col[name]]
        frac = np.isfinite(c) & (c != np.round(c))
        if frac.any():
            r = int(np.argmax(frac))
            bad.append(f"column at t = {data[r, col['t']]:.6f} s: line {r + 2}: {name} must be an integer: "
                       f"value {float(c[r])!r}, bound {float(np.round(c[r]))!r}")
    clean = np.nan_to_num(data, nan=0.0, posinf=0.0, neginf=0.0)
    mode = np.round(clean[:, col["mode"]])
    modes = list(MODE_NUMBERS)
    if len(mode) and not np.all(np.isin(mode, modes)):
        r = int(np.argmax(~np.isin(mode, modes)))
        raise CsvError(f"{path}: line {r + 2}: mode must be one of {', '.join(map(str, modes))}, "
                       f"got {data[r, col['mode']]}")

    def cols(*names: str) -> np.ndarray:
        return data[:, [col[n] for n in names]]

    def ints(name: str) -> np.ndarray:  # fractional cells are reported above
        return np.round(clean[:, col[name]]).astype(int)

    traj = Trajectory(t=data[:, col["t"]].copy(), segment=ints("segment"), mode=mode.astype(int),
                      rho=cols("rho1", "rho2", "rho3"), v=cols("v1", "v2", "v3"), a=cols("a1", "a2", "a3"),
                      j=cols("j1", "j2", "j3"), pose=cols("x", "y", "z", "alpha"), det_a=data[:, col["det_a"]].copy(),
                      det_b=data[:, col["det_b"]].copy(), lock_change=ints("lock_change"))
    return CsvTrajectory(traj, tuple(bad))


def read_csv(path: str | Path) -> Trajectory:
    """The CSV at `path` as a Trajectory (exact floats); CsvError when it cannot be read or a
    cell cannot be a motion's (see `read_csv_file`, which reports those instead)."""
    found = read_csv_file(path)
    if found.problems:
        raise CsvError(f"{path}: {found.problems[0]}")
    return found.trajectory
