"""The output grid (planner/profile/grid.py) against an earlier revision's, in the same process.

    .venv/bin/python benchmarks/grid_bench.py [--baseline 59c6e0e] [--repeats 5] [--limit N] [--dt 0.001]

Every problem of `benchmarks/problems/` (224) and `benchmarks/problems_hard/` is planned once
(sampled-only); then, problem by problem, `Plan.trajectory(dt)` (the motion put on the grid,
`motion_on_grid`, and its rows) and `Plan.output(dt)` (the grid alone) are timed, median of
`repeats` calls each with the plan's cache of grid motions cleared, for this code and for the
baseline's `planner/profile/grid.py` (`git show BASELINE:planner/profile/grid.py`, loaded as a
module of its own and put in place of `motion_on_grid` for its turns), in alternating order, so
that both run under the same load. Reports the medians, the p90s, the ratio of the medians and
the median of the per-problem ratios; the HiGHS calls of each (`_lp`, one pass over the
problems); and what the two grids' motions differ by: the written durations (must be equal),
the problems whose grid motion is bit-identical, and the largest change of rho (x l), v, a and
j relative to the limits (the exact optima in place of HiGHS' rounding).
"""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from planner import plan  # noqa: E402
from planner.edge.scenario import Scenario  # noqa: E402
from planner.profile import grid  # noqa: E402
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)

FAMILIES = {"problems": ROOT / "benchmarks" / "problems", "hard": ROOT / "benchmarks" / "problems_hard"}
BASELINE = "59c6e0e"
"""The last commit before the exact optima with active rows (issue 20)."""


def baseline_module(rev: str):
    """The grid module of revision `rev`, loaded under a name of its own (its imports are this
    tree's: the model, the errors, the kinematics)."""
    src = subprocess.run(["git", "show", f"{rev}:planner/profile/grid.py"], cwd=ROOT, capture_output=True,
                         text=True, check=True).stdout
    spec = importlib.util.spec_from_loader("planner.profile._grid_baseline", loader=None)
    mod = importlib.util.module_from_spec(spec)
    mod.__dict__["__file__"] = f"{rev}:planner/profile/grid.py"
    exec(compile(src, mod.__file__, "exec"), mod.__dict__)  # noqa: S102 (the repository's own source)
    return mod


class Swap:
    """`with Swap(module):` the pipeline's `motion_on_grid` (imported from planner.profile.grid
    at each call) is that module's."""

    def __init__(self, mod):
        self.mod, self.saved = mod, None

    def __enter__(self):
        self.saved = grid.motion_on_grid
        grid.motion_on_grid = self.mod.motion_on_grid

    def __exit__(self, *exc):
        grid.motion_on_grid = self.saved


def timed(p, dt: float, what: str, repeats: int) -> float:
    def call():
        p.__dict__.pop("_outputs", None)
        return p.trajectory(dt) if what == "trajectory" else p.output(dt)
    return _results.median_seconds(call, repeats)


def counted(mod, fn):
    """fn()'s result and how many times `mod._lp` (HiGHS) was called meanwhile."""
    calls = [0]
    orig = mod._lp

    def lp(*args):
        calls[0] += 1
        return orig(*args)
    mod._lp = lp
    try:
        return fn(), calls[0]
    finally:
        mod._lp = orig


def differences(p, a, b) -> tuple[bool, np.ndarray]:
    """(bit-identical, largest |difference| of rho / l, v / v_max, a / a_max, j / j_max) of two
    grid motions of one plan (same segments and rows)."""
    lim = p.request.limits
    scale = (p.robot.geometry.l, np.max(lim.max_velocity), np.max(lim.max_acceleration), np.max(lim.max_jerk))
    worst, same = np.zeros(4), True
    for sa, sb in zip(a.segments, b.segments):
        for q, (x, y) in enumerate(((sa.rho, sb.rho), (sa.v, sb.v), (sa.a, sb.a), (sa.j, sb.j))):
            same &= bool(np.array_equal(x, y))
            if x.size:
                worst[q] = max(worst[q], float(np.abs(x - y).max()) / scale[q])
    return same, worst


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default=BASELINE, help="revision of planner/profile/grid.py to compare with")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--limit", type=int, default=None, help="every k-th problem only, k chosen to keep N")
    ap.add_argument("--dt", type=float, default=1e-3)
    _results.add_argument(ap)
    args = ap.parse_args(argv)
    with _results.recorded(args.results, "grid_bench", "The output grid against the previous grid", doc=__doc__,
                           argv=argv):
        old = baseline_module(args.baseline)
        files = [(fam, f) for fam, d in FAMILIES.items() for f in sorted(d.glob("*.yaml"))]
        if args.limit:
            files = files[::max(1, len(files) // args.limit)][:args.limit]
        rows, highs, mismatch = [], [0, 0], []
        same_count, worst = 0, np.zeros(4)
        t0 = time.perf_counter()
        for k, (fam, path) in enumerate(files):
            robot, req = Scenario.from_yaml(path).to_request()
            try:
                p = plan(robot, req)
            except Exception as exc:  # a problem without a plan: no grid to time
                print(f"{path.name}: no plan ({type(exc).__name__})", file=sys.stderr)
                continue
            outs = []
            for q, mod in enumerate((grid, old)):
                with Swap(mod):
                    p.__dict__.pop("_outputs", None)
                    try:
                        out, calls = counted(mod, lambda: p.output(args.dt))
                    except Exception as exc:
                        out, calls = type(exc).__name__, 0
                highs[q] += calls
                outs.append(out)
            if isinstance(outs[0], str) or isinstance(outs[1], str):
                if outs[0] != outs[1]:
                    mismatch.append(f"{path.name}: {outs[0]!r} / {outs[1]!r}")
                continue
            if outs[0].duration != outs[1].duration or len(outs[0].segments) != len(outs[1].segments):
                mismatch.append(f"{path.name}: duration {outs[0].duration!r} / {outs[1].duration!r}")
                continue
            same, w = differences(p, outs[0], outs[1])
            same_count += same
            worst = np.maximum(worst, w)
            t = {}
            order = ((grid, "new"), (old, "old")) if k % 2 == 0 else ((old, "old"), (grid, "new"))
            for what in ("trajectory", "output"):
                for mod, name in order:
                    with Swap(mod):
                        t[what, name] = timed(p, args.dt, what, args.repeats)
            rows.append((fam, t))
            print(f"[{k + 1}/{len(files)}] {path.name}: trajectory {t['trajectory', 'new'] * 1e3:.2f} / "
                  f"{t['trajectory', 'old'] * 1e3:.2f} ms ({time.perf_counter() - t0:.0f} s)", file=sys.stderr)
        print(f"dt = {args.dt * 1e3:g} ms, {args.repeats} calls a problem (median), this code against "
              f"planner/profile/grid.py of {args.baseline}, alternating:\n")
        print("| problems | n | call | this code median (ms) | p90 | baseline median (ms) | p90 "
              "| ratio of medians | median per-problem ratio |")
        print("|---|---:|---|---:|---:|---:|---:|---:|---:|")
        for fam in (*FAMILIES, "all"):
            sel = [t for f, t in rows if fam in ("all", f)]
            if not sel:
                continue
            for what in ("trajectory", "output"):
                new = np.array([t[what, "new"] for t in sel]) * 1e3
                base = np.array([t[what, "old"] for t in sel]) * 1e3
                call = f"trajectory({args.dt:g})" if what == "trajectory" else f"output({args.dt:g}) (grid)"
                print(f"| {fam} | {len(sel)} | {call} | {np.median(new):.2f} | {np.percentile(new, 90):.2f} "
                      f"| {np.median(base):.2f} | {np.percentile(base, 90):.2f} "
                      f"| {np.median(base) / np.median(new):.2f} | {np.median(base / new):.2f} |")
        print(f"\nHiGHS calls (one pass over the {len(rows)} problems): this code {highs[0]}, baseline {highs[1]}.")
        print(f"Grid motions: written durations equal on all {len(rows)} problems"
              + (f" but {len(mismatch)}: " + "; ".join(mismatch) if mismatch else "")
              + f"; bit-identical on {same_count}; largest change rho {worst[0]:.1e} l, v {worst[1]:.1e} v_max, "
              f"a {worst[2]:.1e} a_max, j {worst[3]:.1e} j_max.")


if __name__ == "__main__":
    main()
