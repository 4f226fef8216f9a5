"""What the written motion costs: the grid stage and the proof of the rows, per shipped scenario.

    .venv/bin/python benchmarks/output_bench.py [--repeats 5] [--dt 0.001 0.004 0.01]

For every scenario in scenarios/ (not scenarios/infeasible/), planned once: the median time of
`Plan.output(dt)` (the motion moved onto the grid, `planner.profile.grid`: one LP per actuator and
segment), of its rows (`Motion.rows`), and of `verify_trajectory(..., certify=True, dt=dt)` on
those rows (what mmpr-plan runs before it writes), against a baseline in the same process:
sampling the planned motion at the grid times (`Motion.sample`, what `Plan.trajectory` did
before the rows became a motion of their own). Also the largest change of rho from the plan
(x l) and the written duration over the planned one.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from planner.model import jerk_profile  # noqa: E402
from planner import plan
from planner.model.motion import sample_grid  # noqa: E402
from planner.edge.scenario import Scenario  # noqa: E402
from planner.checks.verification import verify_trajectory  # noqa: E402
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)


def deviation(p, grid) -> float:
    """Largest |rho_written - rho_planned| over the grid knots, x l."""
    worst = 0.0
    for seg, g in zip(p.motion.segments, grid.segments):
        if seg.N == 0:
            continue
        ref = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, np.minimum(g.t, seg.T))[0]
        worst = max(worst, float(np.abs(g.rho - ref).max()))
    return worst / p.robot.geometry.l


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--dt", type=float, nargs="+", default=[1e-3, 4e-3, 1e-2])
    _results.add_argument(ap)
    args = ap.parse_args()
    with _results.recorded(args.results, "output_bench", 'The written motion: the output grid and the proof of the rows', doc=__doc__):
        paths = sorted((ROOT / "scenarios").glob("*.yaml"))
        rows = []
        for path in paths:
            robot, req = Scenario.from_yaml(path).to_request()
            p = plan(robot, req)
            resolved = replace(p.request, margins=p.request.margins.resolve(robot))
            for dt in args.dt:
                motion = p.timeline(dt)
                grid_t = sample_grid(motion.duration, dt)
                base = _results.median_seconds(lambda: motion.sample(robot, req.working_mode, grid_t), args.repeats)

                def grid():
                    p.__dict__.pop("_outputs", None)
                    return p.output(dt)

                t_grid = _results.median_seconds(grid, args.repeats)
                out = p.output(dt)
                t_rows = _results.median_seconds(lambda: out.rows(robot), args.repeats)
                traj = out.rows(robot)
                t_cert = _results.median_seconds(lambda: verify_trajectory(robot, resolved, traj, certify=True, dt=dt), args.repeats)
                ok = verify_trajectory(robot, resolved, traj, certify=True, dt=dt).certified
                rows.append((path.stem, dt, base, t_grid, t_rows, t_cert, deviation(p, out),
                             out.duration / motion.duration, ok))
        print("| scenario | dt (ms) | sample plan (ms) | grid (ms) | rows (ms) | verify + certify rows (ms) "
              "| (grid + rows) / sample | max change of rho (x l) | duration written / planned | certified |")
        print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
        for name, dt, base, tg, tr, tc, dev, dur, ok in rows:
            print(f"| {name} | {dt * 1e3:g} | {base * 1e3:.1f} | {tg * 1e3:.1f} | {tr * 1e3:.1f} | {tc * 1e3:.1f} "
                  f"| {(tg + tr) / base:.1f} | {dev:.1e} | {dur:.4f} | {'yes' if ok else 'NO'} |")
        for dt in args.dt:
            sel = [r for r in rows if r[1] == dt]
            print(f"\ndt {dt * 1e3:g} ms, medians over {len(sel)} scenarios: sample {np.median([r[2] for r in sel]) * 1e3:.1f} ms, "
                  f"grid {np.median([r[3] for r in sel]) * 1e3:.1f} ms, rows {np.median([r[4] for r in sel]) * 1e3:.1f} ms, "
                  f"verify + certify {np.median([r[5] for r in sel]) * 1e3:.1f} ms; "
                  f"ratio (grid + rows) / sample {np.median([(r[3] + r[4]) / r[2] for r in sel]):.1f}; "
                  f"max change of rho {max(r[6] for r in sel):.1e} l; certified {sum(r[8] for r in sel)}/{len(sel)}")


if __name__ == "__main__":
    main()
