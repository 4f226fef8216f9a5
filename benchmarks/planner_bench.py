"""Planner speed: one warm segment per mode and knot count, and whole cross-mode plans.

    .venv/bin/python benchmarks/planner_bench.py [--quick] [--pairs 12]

Baseline, in the same process: the first (cold) solve of the same problem, which includes
building the NLP and its solver; "ratio" is cold / warm median. CPU time (process time)
is given beside wall time because it varies less when the machine is shared. Iterations are
the NLP solver's own (`iter_count`), with the solver that made them in brackets: the default
solver (`planner.optimiser.solve.DEFAULT_SOLVER`, fatrop; IPOPT where fatrop fell back) for a
solve from the straight-line guess, IPOPT for a warm start (which always runs IPOPT).
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from collections import Counter
from pathlib import Path

import casadi
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "support"))

from kinematics import Robot  # noqa: E402
from planner import Limits, PlanRequest, SegmentProblem, Waypoint, plan  # noqa: E402
from planner import PlannerOptions, pipeline  # noqa: E402
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)

ROBOT = Robot()
LIMITS = Limits(1.0, 5.0, 50.0)


def pairs(mode: int, n: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    from feasible_pairs import feasible_pair  # the tests' generator of feasible pairs

    rng = np.random.default_rng(seed)
    return [feasible_pair(mode, rng) for _ in range(n)]


def by_solver(stats: list[dict]) -> str:
    """Which solver made the iterations: 'fatrop', or 'fatrop 11, IPOPT 1' when they differ."""
    names = Counter(str(s.get("solver", "?")) for s in stats)
    return next(iter(names)) if len(names) == 1 else ", ".join(f"{k} {n}" for k, n in names.most_common())


def segment_table(n_pairs: int, knots: tuple[int, ...]) -> list[str]:
    rows = ["| mode | N | cold (ms) | warm median (ms) | warm p90 (ms) | warm median CPU (ms) | median iterations (solver) | ratio cold/warm | solved |",
            "|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for mode in (1, 2, 3, 4):
        prs = pairs(mode, n_pairs, 10 + mode)
        for N in knots:
            t0 = time.perf_counter()
            seg = SegmentProblem(ROBOT, mode, N)
            seg.solve(*prs[0], LIMITS)
            cold = time.perf_counter() - t0
            times, cpu, iters, stats, ok = [], [], [], [], 0
            for a, b in prs:
                t, c = time.perf_counter(), time.process_time()
                sol = seg.solve(a, b, LIMITS)
                times.append(time.perf_counter() - t)
                cpu.append(time.process_time() - c)
                iters.append(sol.stats["iter_count"])
                stats.append(sol.stats)
                ok += sol.check.ok
            med = float(np.median(times))
            rows.append(f"| {mode} | {N} | {cold * 1e3:.1f} | {med * 1e3:.1f} | "
                        f"{np.percentile(times, 90) * 1e3:.1f} | {np.median(cpu) * 1e3:.1f} | {np.median(iters):.0f} ({by_solver(stats)}) | {cold / med:.1f}x | {ok}/{len(prs)} |")
    return rows


def replan_table(n_pairs: int, N: int = 40) -> list[str]:
    """Replanning: the goal moves by delta (in every coordinate) after a solve; re-solved cold
    (straight-line guess) and warm (from the previous solution, `warm_start=True`)."""
    rows = ["| mode | goal moved by | cold median (ms) | cold iterations (solver) | warm median (ms) | warm iterations (solver) | ratio cold/warm |",
            "|---:|---:|---:|---:|---:|---:|---:|"]
    for mode in (1, 2, 3, 4):
        prs = pairs(mode, n_pairs, 10 + mode)
        seg = SegmentProblem(ROBOT, mode, N)
        seg.solve(*prs[0], LIMITS)
        seg.solve(*prs[0], LIMITS, warm_start=True)  # both solvers (default, warm IPOPT) built before timing
        for delta in (1e-3, 1e-2):
            res = {True: ([], [], []), False: ([], [], [])}
            for a, b in prs:
                moved = b + delta
                for warm in (False, True):
                    seg.solve(a, b, LIMITS)
                    t = time.perf_counter()
                    sol = seg.solve(a, moved, LIMITS, warm_start=warm)
                    res[warm][0].append(time.perf_counter() - t)
                    res[warm][1].append(sol.stats["iter_count"])
                    res[warm][2].append(sol.stats)
            cold, warm = (float(np.median(res[w][0])) for w in (False, True))
            rows.append(f"| {mode} | {delta:g} | {cold * 1e3:.1f} | {np.median(res[False][1]):.0f} ({by_solver(res[False][2])}) | "
                        f"{warm * 1e3:.1f} | {np.median(res[True][1]):.0f} ({by_solver(res[True][2])}) | {cold / warm:.1f}x |")
    return rows


def plan_table(repeats: int) -> list[str]:
    cases = {
        "1 segment (mode 2)": PlanRequest(Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(2, [-0.1, 0.3, -0.3]), LIMITS),
        "2 segments (2 -> 4, home)": PlanRequest(Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(4, [0.3, 0.2, -0.1]), LIMITS),
        "4 segments (1 -> 2 -> 3, home)": PlanRequest(
            Waypoint(1, [0.05, 0.0, 0.08]), Waypoint(3, [0.05, -0.05, -0.2]), LIMITS,
            waypoints=(Waypoint(2, [0.08, 0.05, 0.3]),)),
    }
    rows = ["| plan | segments | cold (ms) | warm median (ms) | ratio cold/warm | iterations (solver) | duration (s) |",
            "|---|---:|---:|---:|---:|---:|---:|"]
    for name, req in cases.items():
        pipeline._problem.cache_clear()
        opts = PlannerOptions(shortcut=False, certify=False)  # the NLP path, timed on its own
        t0 = time.perf_counter()
        p = plan(ROBOT, req, opts)
        cold = time.perf_counter() - t0
        times = []
        for _ in range(repeats):
            t = time.perf_counter()
            p = plan(ROBOT, req, opts)
            times.append(time.perf_counter() - t)
        med = float(np.median(times))
        rows.append(f"| {name} | {len(p.segments)} | {cold * 1e3:.0f} | {med * 1e3:.0f} | {cold / med:.1f}x | "
                    f"{p.stats.solver.get('iter_count', '-')} ({p.stats.solver.get('solver', '-')}) | {p.duration:.3f} |")
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a few problems only (proves the script works)")
    ap.add_argument("--pairs", type=int, default=12, help="start/goal pairs per mode")
    _results.add_argument(ap)
    args = ap.parse_args(argv)
    with _results.recorded(args.results, "planner_bench", 'Planner speed: warm segments and whole plans', doc=__doc__):
        n_pairs = 2 if args.quick else args.pairs
        knots = (40,) if args.quick else (40, 60)
        print(f"Planner speed; {platform.machine()}, {platform.python_version()}, casadi {casadi.__version__}, "
              f"numpy {np.__version__}; {n_pairs} pairs per mode\n")
        print("\n".join(segment_table(n_pairs, knots)))
        print()
        print("\n".join(replan_table(n_pairs)))
        print()
        print("\n".join(plan_table(2 if args.quick else 7)))
        return 0


if __name__ == "__main__":
    raise SystemExit(main())
