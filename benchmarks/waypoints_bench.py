"""Pass-through waypoints (`stop: false`) against the same requests with every waypoint at rest.

    .venv/bin/python benchmarks/waypoints_bench.py [--repeats 5] [--results]

For a few requests (the two shipped pass-through scenarios and three built here: mode 1
along a line, mode 3 with every actuator turning back, mode 2 with one waypoint) it plans the
request with every waypoint at rest (`PlanRequest.at_rest`, the fallback) and as given, and
prints both durations (s), their ratio, the lower bound no motion beats (`least_duration`:
Ruckig's rest-to-rest time from stop to stop, here from the start to the goal), the slowest
pass (|rho'| at the waypoint, u/s; 0: every actuator turns back there) and the median wall
time of each plan with its motion on the output grid (ms, `--repeats` plans each, after one
warm-up plan of each so that no kernel compilation is timed). A pass-through plan
includes its at-rest plan (the fallback is planned first), so its planning time is the
at-rest one plus the merge; both are certified (the default PlannerOptions).
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def cases():
    """(name, robot, request) of each compared request."""
    from kinematics import Robot
    from planner import Limits, PlanRequest, Waypoint
    from planner.edge.scenario import Scenario

    out = []
    for stem in ("mode2-pass-through", "mode4-pass-through-to-mode1"):
        robot, req = Scenario.from_yaml(ROOT / "scenarios" / f"{stem}.yaml").to_request()
        out.append((stem, robot, req))
    robot, lim = Robot(), Limits(1.0, 5.0, 50.0)
    line = [Waypoint(1, [0.1 - 0.05 * k, 0.05 * k, 0.05 + 0.025 * k], stop=False) for k in (1, 2, 3)]
    out.append(("mode1-line-3-passes", robot, PlanRequest(Waypoint(1, [0.1, 0.0, 0.05]),
                                                          Waypoint(1, [-0.1, 0.2, 0.15]), lim, tuple(line))))
    zig = [Waypoint(3, [0.0, 0.08, 0.05], stop=False), Waypoint(3, [-0.05, 0.04, -0.1], stop=False)]
    out.append(("mode3-zigzag-2-passes", robot, PlanRequest(Waypoint(3, [0.05, 0.0, 0.1]),
                                                            Waypoint(3, [-0.1, 0.15, -0.2]), lim, tuple(zig))))
    one = [Waypoint(2, [0.0, 0.1, 0.05], stop=False)]
    out.append(("mode2-1-pass", robot, PlanRequest(Waypoint(2, [0.1, 0.0, 0.2]),
                                                   Waypoint(2, [-0.1, 0.2, -0.1]), lim, tuple(one))))
    return out


def main(argv=None) -> int:
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import _results  # noqa: PLC0415  (benchmarks/_results.py: the --results flag)

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    _results.add_argument(ap)
    args = ap.parse_args(argv)
    from planner import plan
    from planner.pipeline import least_duration

    with _results.recorded(args.results, "waypoints_bench", "Pass-through waypoints against stops", doc=__doc__):
        print(f"{platform.processor() or platform.machine()}, Python {platform.python_version()}, "
              f"median of {args.repeats} plans each (wall time)\n")
        print("| request | passes | at rest (s) | pass-through (s) | pass / rest | lower bound (s) "
              "| slowest pass (u/s) | plan at rest (ms) | plan pass-through (ms) | ratio |")
        print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for name, robot, req in cases():
            rest_req = req.at_rest()
            slow, fast = plan(robot, rest_req), plan(robot, req)  # warm-up: kernels compiled
            assert slow.verification.certified and fast.verification.certified, name
            # like for like: each plan with its motion on the output grid (what is written; a
            # pass-through plan makes it to keep its passes on rows, an at-rest one when asked)
            t_rest = _results.median_seconds(lambda: plan(robot, rest_req).output(), args.repeats)
            t_pass = _results.median_seconds(lambda: plan(robot, req).output(), args.repeats)
            ways = [w for w in fast.report()["waypoints"] if not w["stop"]]
            slowest = min(w["speed"] for w in ways)
            print(f"| {name} | {len(ways)} | {slow.duration:.3f} | {fast.duration:.3f} | "
                  f"{fast.duration / slow.duration:.2f} | {least_duration(robot, req):.3f} | "
                  f"{slowest:.3f} | {1e3 * t_rest:.0f} | "
                  f"{1e3 * t_pass:.0f} | {t_pass / t_rest:.2f}x |", flush=True)
            print(f"{name}: done at {time.strftime('%H:%M:%S')}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
