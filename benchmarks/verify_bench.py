"""The verifier's cost per second of motion (the lean check), against the DK alone.

    .venv/bin/python benchmarks/verify_bench.py [--limit N] [--repeats 5]

For the final segments of the plans of `benchmarks/problems/` (and `problems_hard/`): the
median time of `verify_segment` (exact limits on the pieces, dense samples, the DK branch,
margins, aspect, working mode, pose bounds) per second of motion, without and with the
certificate, against a baseline in the same process: `Robot.dk` on the same dense samples
(every real DK solution, the floor of any sampled check). Target (issue 12): <= 1.5 ms per
second of motion for the sampled check.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from planner import PlannerOptions, plan  # noqa: E402
from planner.model import jerk_profile  # noqa: E402
from planner.edge.scenario import Scenario  # noqa: E402
from planner.checks.verification import Context, dense_times, verify_segment  # noqa: E402
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)


def verify(ctx, seg, certify: bool = False):
    """`verify_segment` from the segment's first pose."""
    return verify_segment(ctx, seg, seg.X[0], certify=certify)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--limit", type=int, default=0)
    ap.add_argument("--repeats", type=int, default=5)
    _results.add_argument(ap)
    args = ap.parse_args()
    with _results.recorded(args.results, "verify_bench", "The lean check: the verifier's cost per second of motion", doc=__doc__):
        files = sorted((ROOT / "benchmarks" / "problems").glob("*.yaml")) + sorted(
            (ROOT / "benchmarks" / "problems_hard").glob("*.yaml"))
        files = files[:: max(1, len(files) // args.limit)] if args.limit else files
        rows = {"time-optimal": [], "followed": []}
        for f in files:
            robot, req = Scenario.from_yaml(f).to_request()
            p = plan(robot, req, PlannerOptions(certify=False))
            ctx = Context.of(robot, p.request)
            for seg in p.segments:
                if seg.T <= 0:
                    continue
                ts = dense_times(seg)
                rho = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, ts)[0]
                base = _results.median_seconds(lambda: robot.dk(seg.mode, rho), args.repeats)
                ver = _results.median_seconds(lambda: verify(ctx, seg), args.repeats)
                cert = _results.median_seconds(lambda: verify(ctx, seg, certify=True), max(1, args.repeats // 2))
                rows["time-optimal" if seg.time_optimal else "followed"].append(
                    (ver / seg.T, cert / seg.T, ver / base, seg.N, len(ts)))
        print("| segments | count | pieces (median) | samples (median) | verify, ms per s of motion (median / p90) "
              "| x DK alone | verify + certificate, ms per s (median / p90) |")
        print("|---|---:|---:|---:|---:|---:|---:|")
        for name, r in rows.items():
            if not r:
                continue
            a = np.array(r)
            print(f"| {name} | {len(a)} | {np.median(a[:, 3]):.0f} | {np.median(a[:, 4]):.0f} | "
                  f"{1e3 * np.median(a[:, 0]):.2f} / {1e3 * np.percentile(a[:, 0], 90):.2f} | {np.median(a[:, 2]):.1f} | "
                  f"{1e3 * np.median(a[:, 1]):.1f} / {1e3 * np.percentile(a[:, 1], 90):.1f} |")


if __name__ == "__main__":
    main()
