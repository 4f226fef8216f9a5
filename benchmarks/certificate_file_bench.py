"""Re-checking a certificate file against producing it, on the shipped scenarios.

    .venv/bin/python benchmarks/certificate_file_bench.py [--runs 5] [--scenarios a b ...] [--results]

For each shipped scenario (scenarios/*.yaml), planned once, its rows at output.dt (what
`mmpr-plan` writes) are certified and re-checked in one process:
- produce: `certify_segment(..., record=True)` on every segment of the rows (their own cubics,
  as `verify_trajectory(certify=True, tiles=True)` does: bisection, Newton, Krawczyk with
  epsilon-inflation, junction rounds), then the file object (`certificate_of`);
- write: rendering the JSON (`certificate_json_bytes`);
- read: parsing and validating the file (`read_certificate`);
- re-check: `recheck`, every box's enclosures and bounds recomputed once, no search.
"ratio" is re-check / produce, "ratio with I/O" is (read + re-check) / (produce + write).
The last two columns are what `mmpr-verify` does with the rows, in process: "--certify" the
sampled check and the certificate proved anew (`verify_trajectory(certify=True)`),
"--certificate" the sampled check, the CSV's digest, reading the file and its re-check.
Figures are medians of `--runs` runs of CPU time (time.process_time: the 2 cores are shared).
"""

from __future__ import annotations

import argparse
import hashlib
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from kinematics import kernels  # noqa: E402
from planner import plan  # noqa: E402
from planner.checks.certificate_file import certificate_of, recheck  # noqa: E402
from planner.checks.certify import certify_segment  # noqa: E402
from planner.checks.verification import Context, mode_pose_bounds, rows_to_motion, verify_trajectory  # noqa: E402
from planner.edge.certificate_json import certificate_json_bytes, read_certificate  # noqa: E402
from planner.edge.csv_file import csv_bytes  # noqa: E402
from planner.edge.scenario import Scenario  # noqa: E402
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"


def median_ms(fn, runs: int) -> float:
    times = []
    for _ in range(runs):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return 1e3 * statistics.median(times)


def measure(name: str, runs: int, tmp: Path) -> str:
    scenario = Scenario.from_yaml(SCENARIOS / f"{name}.yaml")
    robot, request = scenario.to_request()
    result = plan(robot, request)
    req = result.request
    traj = result.trajectory(scenario.output.dt)
    data = csv_bytes(traj)
    digest = hashlib.sha256(data).hexdigest()
    ver = verify_trajectory(robot, req, traj, certify=True, dt=scenario.output.dt, tiles=True)
    if not ver.certified:
        return f"| {name} | not certified | | | | | | | | | | | |"
    ctx = Context.of(robot, req)
    motion = rows_to_motion(ctx, traj, [])[0]
    cert = certificate_of(robot, req, traj, ver, csv_sha256=digest)

    def produce():
        for seg, sc in zip(motion.segments, cert.segments):
            c = certify_segment(robot, seg.mode, ctx.sigma, sign_f=sc.sign_f, t=seg.t, rho=seg.rho, v=seg.v,
                                a=seg.a, j_lo=seg.j, j_hi=seg.j, x_knots=seg.X, eps_a=ctx.eps_a[seg.mode],
                                eps_b=ctx.eps_b[seg.mode], pose_bounds=mode_pose_bounds(ctx, seg.mode), record=True)
            assert c.certified, c.reason
        return certificate_of(robot, req, traj, ver, csv_sha256=digest)

    body = certificate_json_bytes(cert)
    path = tmp / f"{name}.certificate.json"
    path.write_bytes(body)
    assert recheck(robot, req, traj, read_certificate(path), csv_sha256=digest) is None
    t_produce = median_ms(produce, runs)
    t_write = median_ms(lambda: certificate_json_bytes(cert), runs)
    t_read = median_ms(lambda: read_certificate(path), runs)
    t_check = median_ms(lambda: recheck(robot, req, traj, cert, csv_sha256=digest), runs)
    dt = scenario.output.dt

    def with_file():
        verify_trajectory(robot, req, traj, certify=False, dt=dt)
        assert recheck(robot, req, traj, read_certificate(path), csv_sha256=hashlib.sha256(data).hexdigest()) is None

    t_certify = median_ms(lambda: verify_trajectory(robot, req, traj, certify=True, dt=dt), runs)
    t_file = median_ms(with_file, runs)
    return (f"| {name} | {traj.duration:.3f} | {len(cert.segments)} | {cert.tiles} | {len(body) / 1024:.0f} | "
            f"{t_produce:.1f} | {t_write:.1f} | {t_read:.1f} | {t_check:.1f} | {t_check / t_produce:.2f} | "
            f"{(t_read + t_check) / (t_produce + t_write):.2f} | {t_certify:.1f} | {t_file:.1f} |")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--scenarios", nargs="*", default=None, help="scenario stems (default: every shipped one)")
    _results.add_argument(ap)
    args = ap.parse_args(argv)
    names = args.scenarios or sorted(p.stem for p in SCENARIOS.glob("*.yaml"))
    with _results.recorded(args.results, "certificate_file_bench", "Certificate file: re-check against produce",
                           doc=__doc__):
        print(f"certificate_file_bench: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
              f"numpy {np.__version__}, median of {args.runs} runs (CPU ms), interval Functions: "
              f"{kernels.backend()}\n")
        print("| scenario | duration s | segments | tiles | file KiB | produce ms | write ms | read ms | re-check ms | "
              "ratio | ratio with I/O | --certify ms | --certificate ms |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        with tempfile.TemporaryDirectory() as tmp:
            for name in names:
                print(measure(name, args.runs, Path(tmp)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
