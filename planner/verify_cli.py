"""`mmpr-verify`: check any trajectory CSV in mmpr's format against a scenario.

    mmpr-verify SCENARIO.yaml TRAJ.csv [--certify]

Exit status: 0 valid (and certified, with --certify); 1 invalid, one line per violated
property on stdout (check, time, value, bound); 2 unreadable input (usage, file, YAML, schema,
CSV header or cell). The check is `planner.verification.verify_trajectory`, the one that
`mmpr-plan` runs before it writes.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

import numpy as np

from planner.scenario import Scenario, ScenarioError
from planner.trajectory import Trajectory

PROG = "mmpr-verify"


class CsvError(ValueError):
    """An unreadable trajectory CSV (the message names the row or column)."""


def read_trajectory(path: Path) -> tuple[Trajectory, list[str]]:
    """The CSV as a Trajectory, and the non-finite cells found ('row r, column c')."""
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
    bad = [f"line {r + 2}, column {header[c]}" for r, c in np.argwhere(~np.isfinite(data))]
    col = {n: k for k, n in enumerate(header)}
    clean = np.nan_to_num(data, nan=0.0, posinf=0.0, neginf=0.0)
    mode = clean[:, col["mode"]]
    if len(mode) and not np.all(np.isin(mode, (1, 2, 3, 4))):
        r = int(np.argmax(~np.isin(mode, (1, 2, 3, 4))))
        raise CsvError(f"{path}: line {r + 2}: mode must be 1, 2, 3 or 4, got {data[r, col['mode']]}")

    def cols(*names: str) -> np.ndarray:
        return data[:, [col[n] for n in names]]

    traj = Trajectory(t=data[:, col["t"]].copy(), segment=clean[:, col["segment"]].astype(int),
                      mode=mode.astype(int), rho=cols("rho1", "rho2", "rho3"), v=cols("v1", "v2", "v3"),
                      a=cols("a1", "a2", "a3"), j=cols("j1", "j2", "j3"), pose=cols("x", "y", "z", "alpha"),
                      det_a=data[:, col["det_a"]].copy(), det_b=data[:, col["det_b"]].copy())
    return traj, bad


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog=PROG, description="Check a trajectory CSV against a scenario: "
                                "limits, margins, aspect, working mode, DK branch, stops, switches.")
    p.add_argument("scenario", type=Path, metavar="SCENARIO.yaml")
    p.add_argument("trajectory", type=Path, metavar="TRAJ.csv")
    p.add_argument("--certify", action="store_true",
                   help="also prove the margins between the rows (interval analysis, |jerk| <= j_max)")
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
    from planner.verification import verify_trajectory  # noqa: PLC0415 (after the cheap checks)

    if bad:
        print(f"non_finite: {bad[0]}" + (f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""))
        return 1
    margins = request.margins.resolve(robot)
    from dataclasses import replace  # noqa: PLC0415
    result = verify_trajectory(robot, replace(request, margins=margins), traj, certify=args.certify)
    if not result.ok or (args.certify and not result.certified):
        for line in result.lines():
            print(line)
        if result.ok:  # nothing violated, yet not every run of rows was proved
            print("certificate: not every run of rows could be certified")
        return 1
    lo_a, lo_b = result.min_margins()
    msg = f"ok: {len(traj)} rows, {traj.duration:.6g} s; min s_A det A {lo_a:.6g}, min |det B| {lo_b:.6g}"
    if args.certify:
        certs = [s.certificate for s in result.segments]
        msg += (f"; certified: s_A det A >= {min(c.min_det_a for c in certs):.6g}, "
                f"|det B| >= {min(c.min_det_b for c in certs):.6g}")
    print(msg)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
