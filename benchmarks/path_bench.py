"""Task-space paths: the jerk-limited time-optimal law against a straight-forward baseline.

    .venv/bin/python benchmarks/path_bench.py [--repeats 3] [--results]

For each path leg (the two shipped path scenarios' legs and a few built here: a mode-1 line, a
mode-3 line, a mode-4 arc and a quarter circle in mode 2) it prints

- `baseline`: the duration (s) of the rest-to-rest polynomial s(tau) = 35 tau^4 - 84 tau^5 +
  70 tau^6 - 20 tau^7 in the path parameter, time-scaled (velocity / T, acceleration / T^2,
  jerk / T^3) to the least T at which every actuator keeps its limits
  (`path_timing.baseline_law`);
- `optimal`: the duration of the law that `plan` writes (`path_timing.optimal_law`, within
  0.98 of the limits, or less where the rows' spline passed a limit and the law was planned
  again; before the output grid's rounding up), and `ratio` optimal / baseline;
- `bound`: the jerk-limited time-optimal rest-to-rest time of the actuators between the two
  stops without any path (Ruckig's, `planner.search.timing.lower_bound`): no motion along any
  path between them is faster;
- `v,a s`: the time-optimal law along the path under the velocity and acceleration limits
  alone (`path_timing.va_bound`: the phase-plane passes of the classical time-optimal path
  parameterisation, which TOPP-RA computes by reachability): no jerk-limited law along the
  path is faster;
- `dist`: the largest distance of the written rows (1 ms) from the path, in path tolerances
  (1e-5 l, 1e-5 rad), as the verifier measures it, between rows too;
- `law ms`: the median wall time of one `optimal_law` at 0.98 of the limits over `--repeats`
  runs (its NLP is built once per mode and path kind, before: the plan built it).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def cases():
    """(name, robot, request) per compared request (each stop with a path is one leg)."""
    from kinematics import Robot
    from planner import Limits, PlanRequest, Waypoint
    from planner.edge.scenario import Scenario
    from planner.model.path import PathSpec

    out = []
    for stem in ("mode4-line", "mode2-arc"):
        robot, req = Scenario.from_yaml(ROOT / "scenarios" / f"{stem}.yaml").to_request()
        out.append((stem, robot, req))
    robot, lim = Robot(), Limits(1.0, 5.0, 50.0)
    out.append(("mode1-line", robot, PlanRequest(Waypoint(1, [0.1, 0.0, 0.05]),
                                                 Waypoint(1, [-0.1, 0.2, 0.15], path=PathSpec.line()), lim)))
    out.append(("mode3-line", robot, PlanRequest(Waypoint(3, [0.05, 0.0, 0.1]),
                                                 Waypoint(3, [-0.1, 0.15, -0.2], path=PathSpec.line()), lim)))
    out.append(("mode4-arc", robot, PlanRequest(Waypoint(4, [0.0, 0.1, 0.1]),
                                                Waypoint(4, [0.2, 0.3, -0.1], path=PathSpec.arc([0.16, 0.14])), lim)))
    out.append(("mode2-quarter", robot, PlanRequest(Waypoint(2, [0.15, 0.0, 0.0]),
                                                    Waypoint(2, [0.0, 0.15, 0.3],
                                                             path=PathSpec.arc([0.15 * 2**-0.5, 0.15 * 2**-0.5])),
                                                    lim)))
    return out


def main(argv=None) -> int:
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import _results  # noqa: PLC0415  (benchmarks/_results.py: the --results flag)

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    _results.add_argument(ap)
    args = ap.parse_args(argv)
    import numpy as np  # noqa: PLC0415

    from planner import plan  # noqa: PLC0415
    from planner.checks.verification import verify_trajectory  # noqa: PLC0415
    from planner.profile import path_timing  # noqa: PLC0415
    from planner.search.timing import lower_bound  # noqa: PLC0415

    with _results.recorded(args.results, "path_bench", "Task-space paths: time-optimal law against the baseline",
                           doc=__doc__, fenced=True):
        print(f"{'case':<16}{'leg':>4}{'baseline s':>12}{'optimal s':>11}{'ratio':>8}{'bound s':>10}"
              f"{'v,a s':>8}{'dist':>10}{'law ms':>9}")
        ratios = []
        for name, robot, req in cases():
            result = plan(robot, req)
            rows = result.trajectory()
            found = verify_trajectory(robot, result.request, rows, dt=result.dt)
            assert found.ok, found.lines()
            dist = {f.stop: f.distance for f in found.paths}
            for q, path in req.paths():
                fn = path_timing.path_functions(robot, path, req.working_mode)
                base = path_timing.baseline_law(fn, req.limits)
                law = result.path_laws[q]
                rho = robot.ik(path.mode, np.stack([path.start, path.end]), req.working_mode)
                bound = lower_bound(rho[0], rho[1], req.limits)
                times = []
                for _ in range(args.repeats):
                    t0 = time.perf_counter()
                    path_timing.optimal_law(fn, req.limits)
                    times.append(time.perf_counter() - t0)
                ratios.append(law.T / base)
                va = path_timing.va_bound(fn, req.limits)
                print(f"{name:<16}{q:>4}{base:>12.4f}{law.T:>11.4f}{law.T / base:>8.3f}{bound:>10.4f}"
                      f"{va:>8.4f}{dist[q]:>10.2e}{1e3 * statistics.median(times):>9.0f}", flush=True)
        print(f"\noptimal / baseline: median {statistics.median(ratios):.3f}, range {min(ratios):.3f} .. "
              f"{max(ratios):.3f} over {len(ratios)} legs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
