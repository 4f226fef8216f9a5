"""Online latency: replanning from a moving state, and stopping.

    .venv/bin/python benchmarks/replan_bench.py [--samples 24] [--seed 3] [--markdown]

Base plans (made once, warm-started): mode 2 -> mode 2, mode 2 -> mode 4, mode 3 -> mode 3 and
mode 1 -> mode 1 (limits 1, 5, 50). For each, `samples` states at random times of the motion.

- replan: `planner.online.replan(plan, t, goal')` with goal' the plan's goal moved by 1 mm, 1 cm
  and 10 cm (random direction in the goal's translation coordinates), warm: each state is first
  replanned to the unmoved goal, untimed, so that caches and the warm start are those of a
  running loop. Timed with certification (the default) and without (`certify=False`: verified
  on samples only). Baseline, in the same process: `plan()` from rest at the same pose to the
  same goal, cold (no warm start), certified; the ratio is baseline / replan, medians.
- stop: `planner.online.stop(plan, t)`, split by which stop won (Ruckig's brake, Ruckig to rest
  at a pose ahead, the rest of the segment), with and without certification.

Medians and 90th percentiles in ms (wall clock, one process).
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from kinematics import Robot, spec  # noqa: E402
from planner import Limits, PlannerOptions, PlanningError, PlanRequest, Waypoint, plan  # noqa: E402
from planner.online import replan, state_at, stop  # noqa: E402
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)

LIMITS = Limits(1.0, 5.0, 50.0)
BASES = {
    "2->2": (Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(2, [-0.1, 0.2, -0.1])),
    "2->4": (Waypoint(2, [0.1, 0.0, 0.2]), Waypoint(4, [0.3, 0.2, -0.1])),
    "3->3": (Waypoint(3, [0.05, 0.0, 0.1]), Waypoint(3, [-0.1, 0.15, -0.2])),
    "1->1": (Waypoint(1, [0.1, 0.0, 0.05]), Waypoint(1, [-0.1, 0.2, 0.15])),
}
MOVES = (1e-3, 1e-2, 1e-1)


def moved(goal: Waypoint, d: float, rng) -> Waypoint:
    """The goal moved by d (length unit) in a random direction of its translation coordinates."""
    coords = spec(goal.mode).coords
    idx = [i for i, c in enumerate(coords) if c != "alpha"]
    u = rng.normal(size=len(idx))
    pose = goal.pose.copy()
    pose[idx] += d * u / np.linalg.norm(u)
    return Waypoint(goal.mode, pose)


def _ms(xs) -> tuple[float, float, int]:
    a = np.asarray(xs) * 1e3
    return (float(np.median(a)), float(np.percentile(a, 90)), len(a)) if len(a) else (np.nan, np.nan, 0)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=24)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--markdown", action="store_true")
    _results.add_argument(ap)
    args = ap.parse_args(argv)
    args.markdown = args.markdown or args.results
    with _results.recorded(args.results, "replan_bench", 'Online use: replanning and stopping', doc=__doc__):
        rng = np.random.default_rng(args.seed)
        robot = Robot()
        warm = PlannerOptions(warm_start=True)
        warm_nc = PlannerOptions(warm_start=True, certify=False)
        cold = PlannerOptions()
        rep = {(d, c): [] for d in MOVES for c in (True, False)}
        base_t = {d: [] for d in MOVES}
        failed = {d: 0 for d in MOVES}
        stops = {}
        for name, (a, b) in BASES.items():
            old = plan(robot, PlanRequest(a, b, LIMITS), warm)
            for t in rng.uniform(0.0, old.duration, args.samples):
                for d in MOVES:
                    goal = moved(b, d, rng)
                    for certify, opts in ((True, warm), (False, warm_nc)):
                        try:
                            replan(old, t, b, opts)  # the loop's previous cycle: caches and warm start
                            t0 = time.perf_counter()
                            replan(old, t, goal, opts)
                            rep[(d, certify)].append(time.perf_counter() - t0)
                        except PlanningError:
                            failed[d] += 1
                            continue
                    here = state_at(old, t)
                    t0 = time.perf_counter()
                    try:
                        plan(robot, PlanRequest(Waypoint(here.mode, here.pose), goal, LIMITS), cold)
                        base_t[d].append(time.perf_counter() - t0)
                    except PlanningError:
                        pass
                for certify in (True, False):
                    t0 = time.perf_counter()
                    halt = stop(old, t, replace(warm, certify=certify))
                    stops.setdefault((halt.stats.stop, certify), []).append(time.perf_counter() - t0)
        rows = []
        for d in MOVES:
            for certify in (True, False):
                med, p90, n = _ms(rep[(d, certify)])
                bmed = _ms(base_t[d])[0]
                rows.append((f"replan, goal moved {d * 1e3:g} mm", "certified" if certify else "sampled only",
                             med, p90, n, f"{bmed / med:.1f}x" if certify else ""))
            if failed[d]:
                rows.append((f"replan, goal moved {d * 1e3:g} mm", "no motion found", np.nan, np.nan, failed[d], ""))
        for d in MOVES:
            med, p90, n = _ms(base_t[d])
            rows.append((f"baseline: cold plan() from rest, goal moved {d * 1e3:g} mm", "certified", med, p90, n, ""))
        for (kind, certify), xs in sorted(stops.items()):
            med, p90, n = _ms(xs)
            rows.append((f"stop ({kind})", "certified" if certify else "sampled only", med, p90, n, ""))
        head = f"{platform.processor() or platform.machine()}, Python {platform.python_version()}, " \
               f"{len(BASES)} base plans x {args.samples} states, seed {args.seed}"
        if args.markdown:
            print(head + "\n")
            print("| what | verification | median (ms) | p90 (ms) | n | baseline / replan |")
            print("|---|---|---:|---:|---:|---:|")
            for r in rows:
                print(f"| {r[0]} | {r[1]} | {r[2]:.2f} | {r[3]:.2f} | {r[4]} | {r[5]} |")
        else:
            print(head)
            for r in rows:
                print(f"{r[0]:<52} {r[1]:<15} median {r[2]:8.2f} ms  p90 {r[3]:8.2f} ms  n {r[4]:4d}  {r[5]}")
        return 0


if __name__ == "__main__":
    sys.exit(main())
