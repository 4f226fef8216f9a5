"""Online latency: replanning from a moving state, and stopping, against an earlier revision.

    .venv/bin/python benchmarks/replan_bench.py [--samples 24] [--seed 3] [--baseline 16f00a8] [--markdown]

Base plans (made once, warm-started): mode 2 -> mode 2, mode 2 -> mode 4, mode 3 -> mode 3 and
mode 1 -> mode 1 (limits 1, 5, 50). For each, `samples` states at random times of the motion.

- replan: `planner.online.replan(plan, t, goal')` with goal' the plan's goal moved by 1 mm, 1 cm
  and 10 cm (random direction in the goal's translation coordinates), warm: each state is first
  replanned to the unmoved goal, untimed, so that caches and the warm start are those of a
  running loop. Timed with certification (the default) and without (`certify=False`: verified
  on samples only); for the 1 cm move also replan + `trajectory(1e-3)` (what a 1 kHz controller
  waits for: the motion on its time grid). Reference, in the same process: `plan()` from rest
  at the same pose to the same goal, cold (no warm start), certified.
- stop: `planner.online.stop(plan, t)`, split by which stop won (Ruckig's brake, Ruckig to rest
  at a pose ahead, the rest of the segment), with and without certification.

Every measure is also taken on the baseline revision's code (a `git worktree` in a temporary
directory, the same script run there in a subprocess, on the same states and goals: the same
seed), in the same run; the last column is baseline median / this code's median. Medians and
90th percentiles in ms (wall clock, one process each).
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

BASES = {
    "2->2": ((2, [0.1, 0.0, 0.2]), (2, [-0.1, 0.2, -0.1])),
    "2->4": ((2, [0.1, 0.0, 0.2]), (4, [0.3, 0.2, -0.1])),
    "3->3": ((3, [0.05, 0.0, 0.1]), (3, [-0.1, 0.15, -0.2])),
    "1->1": ((1, [0.1, 0.0, 0.05]), (1, [-0.1, 0.2, 0.15])),
}
MOVES = (1e-3, 1e-2, 1e-1)


def moved(goal, d: float, rng):
    """The goal moved by d (length unit) in a random direction of its translation coordinates."""
    from kinematics import spec  # noqa: PLC0415 (the worker's code: this or the baseline's)
    from planner import Waypoint  # noqa: PLC0415
    coords = spec(goal.mode).coords
    idx = [i for i, c in enumerate(coords) if c != "alpha"]
    u = rng.normal(size=len(idx))
    pose = goal.pose.copy()
    pose[idx] += d * u / np.linalg.norm(u)
    return Waypoint(goal.mode, pose)


def _ms(xs) -> tuple[float, float, int]:
    a = np.asarray(xs) * 1e3
    return (float(np.median(a)), float(np.percentile(a, 90)), len(a)) if len(a) else (np.nan, np.nan, 0)


def measure(samples: int, seed: int) -> dict[str, list[float]]:
    """Times (s) per measure label (module doc) of the code on sys.path."""
    from kinematics import Robot  # noqa: PLC0415
    from planner import Limits, PlannerOptions, PlanningError, PlanRequest, Waypoint, plan  # noqa: PLC0415
    from planner.online import replan, state_at, stop  # noqa: PLC0415

    limits = Limits(1.0, 5.0, 50.0)
    rng = np.random.default_rng(seed)
    robot = Robot()
    warm = PlannerOptions(warm_start=True)
    warm_nc = PlannerOptions(warm_start=True, certify=False)
    cold = PlannerOptions()
    out: dict[str, list[float]] = {}
    for (ma, pa), (mb, pb) in BASES.values():
        a, b = Waypoint(ma, pa), Waypoint(mb, pb)
        old = plan(robot, PlanRequest(a, b, limits), warm)
        for t in rng.uniform(0.0, old.duration, samples):
            for d in MOVES:
                goal = moved(b, d, rng)
                for certify, opts in ((True, warm), (False, warm_nc)):
                    label = f"replan, goal moved {d * 1e3:g} mm|{'certified' if certify else 'sampled only'}"
                    try:
                        replan(old, t, b, opts)  # the loop's previous cycle: caches and warm start
                        t0 = time.perf_counter()
                        new = replan(old, t, goal, opts)
                        t1 = time.perf_counter()
                        if d == 1e-2:
                            new.trajectory(1e-3)
                            out.setdefault(f"replan + trajectory(1e-3), goal moved 10 mm|{label.split('|')[1]}",
                                           []).append(time.perf_counter() - t0)
                        out.setdefault(label, []).append(t1 - t0)
                    except PlanningError:
                        out.setdefault(f"replan, goal moved {d * 1e3:g} mm|no motion found", []).append(0.0)
                here = state_at(old, t)
                t0 = time.perf_counter()
                try:
                    plan(robot, PlanRequest(Waypoint(here.mode, here.pose), goal, limits), cold)
                    out.setdefault(f"reference: cold plan() from rest, goal moved {d * 1e3:g} mm|certified",
                                   []).append(time.perf_counter() - t0)
                except PlanningError:
                    pass
            for certify in (True, False):
                t0 = time.perf_counter()
                halt = stop(old, t, replace(warm, certify=certify))
                kind = getattr(halt.stats, "stop", None)  # a StopKind; older code: stats.solver["stop"]
                kind = halt.stats.solver.get("stop") if kind is None else kind.value
                out.setdefault(f"stop ({kind})|{'certified' if certify else 'sampled only'}",
                               []).append(time.perf_counter() - t0)
    return out


WORKER = r"""
import json, sys
sys.path.insert(0, sys.argv[1])
# only the code under sys.argv[1]: an editable install's finder would serve the installed tree
sys.meta_path[:] = [f for f in sys.meta_path if not getattr(f, '__module__', '').startswith('__editable__')]
sys.path.insert(0, sys.argv[2])
import replan_bench
print(json.dumps(replan_bench.measure(int(sys.argv[3]), int(sys.argv[4]))))
"""


def run(code_root: Path, samples: int, seed: int) -> dict[str, list[float]]:
    res = subprocess.run([sys.executable, "-c", WORKER, str(code_root), str(ROOT / "benchmarks"), str(samples),
                          str(seed)], capture_output=True, text=True, cwd=code_root, timeout=7200)
    if res.returncode != 0:
        raise RuntimeError(res.stderr[-2000:])
    return json.loads(res.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import _results  # noqa: PLC0415  (benchmarks/_results.py: the --results flag)

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=24)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--baseline", default="16f00a8")
    ap.add_argument("--markdown", action="store_true")
    _results.add_argument(ap)
    args = ap.parse_args(argv)
    args.markdown = args.markdown or args.results
    with _results.recorded(args.results, "replan_bench", 'Online use: replanning and stopping', doc=__doc__):
        ours = run(ROOT, args.samples, args.seed)
        with tempfile.TemporaryDirectory() as tmp:
            base_root = Path(tmp) / "base"
            subprocess.run(["git", "worktree", "add", "--detach", str(base_root), args.baseline], cwd=ROOT,
                           check=True, capture_output=True)
            try:
                base = run(base_root, args.samples, args.seed)
            finally:
                subprocess.run(["git", "worktree", "remove", "--force", str(base_root)], cwd=ROOT,
                               capture_output=True)
        rows = []
        for label in sorted(set(ours) | set(base), key=lambda k: (k.startswith("stop"), k.startswith("ref"), k)):
            what, verification = label.split("|")
            med, p90, n = _ms(ours.get(label, []))
            bmed, bp90, bn = _ms(base.get(label, []))
            if verification == "no motion found":
                med = p90 = bmed = bp90 = np.nan
            ratio = f"{bmed / med:.1f}x" if n and bn and np.isfinite(med) else ""
            rows.append((what, verification, med, p90, n, bmed, bp90, bn, ratio))
        head = f"{platform.processor() or platform.machine()}, Python {platform.python_version()}, " \
               f"{len(BASES)} base plans x {args.samples} states, seed {args.seed}, baseline {args.baseline}"
        if args.markdown:
            print(head + "\n")
            print("| what | verification | median (ms) | p90 (ms) | n | baseline median (ms) | baseline p90 (ms) "
                  "| baseline n | baseline / this |")
            print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
            for r in rows:
                print(f"| {r[0]} | {r[1]} | {r[2]:.2f} | {r[3]:.2f} | {r[4]} | {r[5]:.2f} | {r[6]:.2f} | {r[7]} | {r[8]} |")
        else:
            print(head)
            for r in rows:
                print(f"{r[0]:<52} {r[1]:<15} median {r[2]:8.2f} ms  p90 {r[3]:8.2f} ms  n {r[4]:4d}  "
                      f"baseline {r[5]:8.2f} ms  {r[8]}")
        return 0


if __name__ == "__main__":
    sys.exit(main())
