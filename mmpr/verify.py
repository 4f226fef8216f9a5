"""`mmpr-verify`: check any trajectory CSV in mmpr's format against a scenario.

    mmpr-verify SCENARIO.yaml TRAJ.csv [--certify] [--stop-at T]

Exit status: 0 valid (and certified, with --certify); 1 invalid, one line per violated
property on stdout (check, time, value, bound); 2 unreadable input (usage, file, YAML, schema,
CSV header or cell). The check is `planner.checks.verification.verify_trajectory`, the one that
`mmpr-plan` runs before it writes.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

import numpy as np

from planner.edge.scenario import Scenario, ScenarioError
from planner.model.trajectory import Trajectory

PROG = "mmpr-verify"


class CsvError(ValueError):
    """An unreadable trajectory CSV (the message names the row or column)."""


def read_trajectory(path: Path) -> tuple[Trajectory, list[str]]:
    """The CSV as a Trajectory, and the cells that cannot be a motion's, one violation line each
    (non-finite cells; fractional segment, mode or lock_change cells)."""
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
    if len(mode) and not np.all(np.isin(mode, (1, 2, 3, 4))):
        r = int(np.argmax(~np.isin(mode, (1, 2, 3, 4))))
        raise CsvError(f"{path}: line {r + 2}: mode must be 1, 2, 3 or 4, got {data[r, col['mode']]}")

    def cols(*names: str) -> np.ndarray:
        return data[:, [col[n] for n in names]]

    def ints(name: str) -> np.ndarray:  # fractional cells are reported above
        return np.round(clean[:, col[name]]).astype(int)

    traj = Trajectory(t=data[:, col["t"]].copy(), segment=ints("segment"), mode=mode.astype(int),
                      rho=cols("rho1", "rho2", "rho3"), v=cols("v1", "v2", "v3"), a=cols("a1", "a2", "a3"),
                      j=cols("j1", "j2", "j3"), pose=cols("x", "y", "z", "alpha"), det_a=data[:, col["det_a"]].copy(),
                      det_b=data[:, col["det_b"]].copy(), lock_change=ints("lock_change"))
    return traj, bad


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog=PROG, description="Check a trajectory CSV against a scenario: "
                                "limits, margins, aspect, working mode, DK branch, stops, switches.")
    p.add_argument("scenario", type=Path, metavar="SCENARIO.yaml")
    p.add_argument("trajectory", type=Path, metavar="TRAJ.csv")
    p.add_argument("--certify", action="store_true",
                   help="also prove the margins between the rows (interval analysis on the rows' cubics)")
    p.add_argument("--stop-at", type=float, default=None, metavar="T",
                   help="the rows are `mmpr-plan --stop-at T` output: they end at rest at or after T, "
                        "not at the goal")
    try:
        args = p.parse_args(None if argv is None else list(argv))
    except SystemExit as exc:
        return 0 if exc.code in (0, None) else 2
    try:
        scenario = Scenario.from_yaml(args.scenario)
        robot, request = scenario.to_request()
        traj, bad = read_trajectory(args.trajectory)
    except ScenarioError as exc:
        for line in exc.lines():
            sys.stderr.write(f"{PROG}: {args.scenario}: {line}\n")
        return 2
    except CsvError as exc:
        sys.stderr.write(f"{PROG}: {exc}\n")
        return 2
    from planner.checks.verification import verify_trajectory  # noqa: PLC0415 (after the cheap checks)

    if bad:
        for line in bad:
            print(line)
        return 1
    margins = request.margins.resolve(robot)
    from dataclasses import replace  # noqa: PLC0415
    if args.stop_at is not None and not (np.isfinite(args.stop_at) and args.stop_at >= 0):
        sys.stderr.write(f"{PROG}: --stop-at: must be a time >= 0 s, got {args.stop_at}\n")
        return 2
    result = verify_trajectory(robot, replace(request, margins=margins), traj, certify=args.certify,
                               dt=scenario.output.dt, stop_at=args.stop_at)
    if not result.ok or (args.certify and not result.certified):
        for line in result.lines():
            print(line)
        if result.ok:  # nothing violated, yet not every run of rows was proved
            print("certificate: not every run of rows could be certified")
        return 1
    lo_a, lo_b = result.min_margins()
    msg = f"ok: {len(traj)} rows, {traj.duration:.6g} s; min s_A det A {lo_a:.6g}, min |det B| {lo_b:.6g}"
    if args.certify:
        certs = [s.certificate for s in result.segments if s.certificate is not None]
        msg += (f"; certified: s_A det A >= {min((c.min_det_a for c in certs), default=np.inf):.6g}, "
                f"|det B| >= {min((c.min_det_b for c in certs), default=np.inf):.6g}")
    print(msg)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
