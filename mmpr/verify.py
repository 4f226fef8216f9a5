"""`mmpr-verify`: check any trajectory CSV in mmpr's format against a scenario.

    mmpr-verify SCENARIO.yaml TRAJ.csv [--certify] [--certificate FILE.json] [--stop-at T]

Exit status: 0 valid (and certified, with --certify; and the certificate file holds, with
--certificate); 1 invalid, one line per violated property on stdout (check, time, value,
bound), or the certificate's first failure (naming the segment, the tile and its time interval,
and the property); 2 unreadable input (usage, file, YAML, schema, CSV header or cell, a
certificate file that is not one: the field is named). The check is
`planner.checks.verification.verify_trajectory`, the one that `mmpr-plan` runs before it
writes; the certificate's re-check is `planner.checks.certificate_file.recheck` (no search:
docs/certificate.md).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

import numpy as np

from planner.edge.csv_file import CsvError, read_csv_file
from planner.edge.scenario import Scenario, ScenarioError

PROG = "mmpr-verify"


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog=PROG, description="Check a trajectory CSV against a scenario: "
                                "limits, margins, aspect, working mode, DK branch, stops, switches.")
    p.add_argument("scenario", type=Path, metavar="SCENARIO.yaml")
    p.add_argument("trajectory", type=Path, metavar="TRAJ.csv")
    p.add_argument("--certify", action="store_true",
                   help="also prove the margins between the rows (interval analysis on the rows' cubics)")
    p.add_argument("--certificate", type=Path, default=None, metavar="FILE.json",
                   help="re-check the certificate file `mmpr-plan --certificate` wrote for these rows "
                        "(docs/certificate.md): every box recomputed, no search")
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
        found = read_csv_file(args.trajectory)
        traj, bad = found.trajectory, list(found.problems)
    except ScenarioError as exc:
        for line in exc.lines():
            sys.stderr.write(f"{PROG}: {args.scenario}: {line}\n")
        return 2
    except CsvError as exc:
        sys.stderr.write(f"{PROG}: {exc}\n")
        return 2
    certificate = digest = None
    if args.certificate is not None:
        import hashlib  # noqa: PLC0415

        from planner.edge.certificate_json import CertificateFileError, read_certificate  # noqa: PLC0415
        try:
            certificate = read_certificate(args.certificate)
            digest = hashlib.sha256(args.trajectory.read_bytes()).hexdigest()
        except CertificateFileError as exc:
            sys.stderr.write(f"{PROG}: --certificate: {exc}\n")
            return 2
        except OSError as exc:
            sys.stderr.write(f"{PROG}: {args.trajectory}: cannot read: {exc.strerror or exc}\n")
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
    held = None
    if certificate is not None:
        from planner.checks.certificate_file import recheck  # noqa: PLC0415
        failure = recheck(robot, replace(request, margins=margins), traj, certificate, csv_sha256=digest)
        if failure is not None:
            print(f"certificate {args.certificate}: {failure}")
            return 1
        held = (f"; certificate holds: {certificate.tiles} tiles, s_A det A >= "
                f"{min(s.min_det_a for s in certificate.segments):.6g}, |det B| >= "
                f"{min(s.min_det_b for s in certificate.segments):.6g}")
    lo_a, lo_b = result.min_margins()
    msg = f"ok: {len(traj)} rows, {traj.duration:.6g} s; min s_A det A {lo_a:.6g}, min |det B| {lo_b:.6g}"
    if args.certify:
        certs = [s.certificate for s in result.segments if s.certificate is not None]
        msg += (f"; certified: s_A det A >= {min((c.min_det_a for c in certs), default=np.inf):.6g}, "
                f"|det B| >= {min((c.min_det_b for c in certs), default=np.inf):.6g}")
        if request.uncertainty is not None:  # the scenario's `uncertainty`: proved for its box and band
            u = request.uncertainty
            msg += (f" for every robot within +-{max(u.geometry):g} of the lengths following the rows within "
                    f"+-{u.tracking:g}")
    if held is not None:
        msg += held
    if result.passes:
        msg += "; pass-through waypoints passed: " + ", ".join(
            f"waypoints[{p.index}] at t = {p.t:.6f} s (|rho'| {p.speed:.4g})" for p in result.passes)
    if result.paths:
        names = ["start"] + [f"waypoints[{i}]" for i in range(len(request.waypoints))] + ["goal"]
        msg += "; paths followed: " + ", ".join(
            f"{names[f.stop]} within {f.distance:.3g} of path_tolerance ({f.samples} samples)" for f in result.paths)
    print(msg)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
