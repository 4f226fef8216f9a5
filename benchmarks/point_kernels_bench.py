"""The compiled point kernels against the numpy evaluators, in one process (issue 20).

    .venv/bin/python benchmarks/point_kernels_bench.py [--limit N] [--repeats 5]

For the problems of `benchmarks/problems/` (every `--limit`-th file: single- and cross-mode):
the median CPU time of the sampled pipeline's stages, `plan` (PlannerOptions(certify=False)),
`Plan.trajectory(1e-3)` (the output grid, recomputed each time) and `verify_trajectory` of
those rows, with MMPR_KERNELS=numpy (the models' numpy evaluators, the reference) and with
the compiled point kernels (unset: auto), alternated call by call in the same process; and, in a second
pass, the share of each stage spent in the models' evaluators (`ModeModel.numpy`: DK, IK,
closure, determinants and their factors), timed around each call. Both paths give the same
rows and findings bit for bit (tests/kinematics/test_point_kernels.py); only the time differs.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from kinematics import ALL_MODES, kernels  # noqa: E402
from planner import PlannerOptions, plan  # noqa: E402
from planner.checks.verification import verify_trajectory  # noqa: E402
from planner.edge.scenario import Scenario  # noqa: E402
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)

STAGES = ("plan", "trajectory", "verify")
PATHS = ("numpy", "c")


def _set(path: str) -> None:
    if path == "numpy":
        os.environ[kernels.ENV] = "numpy"
    else:
        os.environ.pop(kernels.ENV, None)


def _stages(robot, request):
    """The three stages as callables (each runs its predecessors' results once, not timed)."""
    state = {}

    def do_plan():
        state["plan"] = plan(robot, request, PlannerOptions(certify=False))

    def do_rows():
        state["plan"].__dict__.pop("_outputs", None)  # Plan.output caches its grid per dt
        state["rows"] = state["plan"].trajectory(1e-3)

    def do_verify():
        verify_trajectory(robot, request, state["rows"])

    return {"plan": do_plan, "trajectory": do_rows, "verify": do_verify}


class _Timed:
    """Accumulates the time spent in the models' evaluators (wrapping `ModeModel.numpy`)."""

    def __init__(self, robot):
        self.total = 0.0
        self.calls = 0
        for mode in ALL_MODES:
            model = robot.model(mode)
            for name, f in list(model.numpy.items()):
                model.numpy[name] = self._wrap(getattr(f, "__wrapped__", f))

    def _wrap(self, f):
        def timed(*args):
            t0 = time.process_time()
            try:
                return f(*args)
            finally:
                self.total += time.process_time() - t0
                self.calls += 1

        timed.__wrapped__ = f
        return timed

    def restore(self, robot):
        for mode in ALL_MODES:
            model = robot.model(mode)
            for name, f in list(model.numpy.items()):
                model.numpy[name] = getattr(f, "__wrapped__", f)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--limit", type=int, default=0, help="about this many problems (0: all)")
    ap.add_argument("--repeats", type=int, default=5)
    _results.add_argument(ap)
    args = ap.parse_args()
    with _results.recorded(args.results, "point_kernels_bench", "The point kernels against numpy (issue 20)",
                           doc=__doc__):
        files = sorted((ROOT / "benchmarks" / "problems").glob("*.yaml"))
        step = max(1, len(files) // args.limit) if args.limit else 1
        files = files[::step]
        times = {(s, p): [] for s in STAGES for p in PATHS}
        share = {(s, p): [] for s in STAGES for p in PATHS}
        calls = {s: 0 for s in STAGES}
        clock = time.process_time
        for f in files:
            robot, request = Scenario.from_yaml(f).to_request()
            stages = _stages(robot, request)
            for p in PATHS:  # warm: models, kernels, the NLP's built problems
                _set(p)
                for s in STAGES:
                    stages[s]()
            for s in STAGES:  # the two paths alternated call by call: a change of load hits both
                runs = {p: [] for p in PATHS}
                for _ in range(args.repeats):
                    for p in PATHS:
                        _set(p)
                        runs[p].append(_results.median_seconds(stages[s], 1, clock=clock))
                for p in PATHS:
                    times[s, p].append(float(np.median(runs[p])))
            timed = _Timed(robot)
            try:
                for s in STAGES:
                    for p in PATHS:
                        _set(p)
                        t0, e0, c0 = clock(), timed.total, timed.calls
                        stages[s]()
                        share[s, p].append(((timed.total - e0), clock() - t0))
                        calls[s] += (timed.calls - c0) if p == "c" else 0
            finally:
                timed.restore(robot)
        _set("c")
        print(f"{len(files)} problems of benchmarks/problems/ (every {step}-th file), "
              f"CPU time, median of {args.repeats} per problem, summed over the problems")
        print()
        print("| stage | numpy, ms | compiled, ms | ratio | evaluators' share, numpy | compiled | evaluator calls |")
        print("|---|---:|---:|---:|---:|---:|---:|")
        for s in STAGES:
            tn, tc = 1e3 * np.sum(times[s, "numpy"]), 1e3 * np.sum(times[s, "c"])
            sh = {p: sum(a for a, _ in share[s, p]) / max(1e-12, sum(b for _, b in share[s, p])) for p in PATHS}
            print(f"| {s} | {tn:.1f} | {tc:.1f} | {tn / tc:.2f} | {100 * sh['numpy']:.0f} % | {100 * sh['c']:.0f} % "
                  f"| {calls[s]} |")
        tn = 1e3 * sum(np.sum(times[s, "numpy"]) for s in STAGES)
        tc = 1e3 * sum(np.sum(times[s, "c"]) for s in STAGES)
        print(f"| all three | {tn:.1f} | {tc:.1f} | {tn / tc:.2f} | | | |")


if __name__ == "__main__":
    main()
