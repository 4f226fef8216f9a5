"""NLP solver speed: fatrop on the stage-ordered problem against IPOPT on the chain problem.

    .venv/bin/python benchmarks/nlp_bench.py [--quick] [--pairs 10] [--repeats 3]

Both solvers get the very same `NumericNLP` (bounds, parameters, initial guess) in the same
process, alternately, so the ratio is measured under the same machine load.

1. One segment at N = 40 with every margin row (det A, its factors, the working mode, det B;
   the planner's defaults) on random feasible pairs per mode (the tests' generator). The
   problem and both solvers are built before timing ("warm"). Timed: the backend call
   (mapping to the stage problem and back included) and the solver's own t_wall_total.
2. The problems of benchmarks/problems/ that need the NLP: those where the time-optimal
   shortcut (Ruckig's rest-to-rest motion, verified) fails on some segment, so that `plan()`
   solves the chain NLP. Timed: `plan()` and its NLP share (PlanStats.t_nlp), median of
   `--repeats` warm calls per problem, per solver.
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

import casadi
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "support"))

from kinematics import Robot  # noqa: E402
from planner import Limits, PlannerOptions, PlanningError, PlanStatus, SegmentProblem, plan  # noqa: E402
from planner.optimiser.solve import fatrop_backend, ipopt_backend, prepare, segment_setup  # noqa: E402
from planner.pipeline import OBJECTIVE_WEIGHT  # noqa: E402
from planner.model.problem import Margins  # noqa: E402
from planner.edge.scenario import Scenario  # noqa: E402
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)

ROBOT = Robot()
LIMITS = Limits(1.0, 5.0, 50.0)
SOLVERS = {"fatrop": fatrop_backend, "IPOPT": ipopt_backend}


def segment_nlp(seg: SegmentProblem, a: np.ndarray, b: np.ndarray, options=PlannerOptions()):
    """The NumericNLP that `SegmentProblem.solve` hands its solver for a -> b."""
    sigma = np.ones(3)
    margins = Margins().resolve(ROBOT)
    ea, eb = margins.det_a[seg.mode], margins.det_b[seg.mode]
    inflate = options.margin_inflation
    setup = segment_setup(ROBOT, seg.mode, a, sigma, ea * inflate, eb * inflate)
    return prepare(seg._chain, ROBOT, [a, b], [], [setup], LIMITS.scaled(options.limit_factor), sigma=sigma,
                   weight=OBJECTIVE_WEIGHT["time"], node_poses=[(None, a), (b, None)])


def segment_table(n_pairs: int, repeats: int, N: int = 40) -> list[str]:
    from feasible_pairs import feasible_pair  # the tests' generator of feasible pairs

    rows = ["| mode | pairs | fatrop call median (ms) | fatrop p90 (ms) | fatrop solver median (ms) | "
            "IPOPT call median (ms) | IPOPT/fatrop (median of ratios) | CPU median fatrop / IPOPT (ms) | "
            "iterations fatrop / IPOPT | max abs(dT)/T | fallbacks |",
            "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    every = {name: [] for name in SOLVERS}
    for mode in (1, 2, 3, 4):
        rng = np.random.default_rng(10 + mode)
        pairs = [feasible_pair(mode, rng) for _ in range(n_pairs)]
        seg = SegmentProblem(ROBOT, mode, N)
        t_idx = seg._chain.x.slices["s0_T"].start
        calls = {name: [] for name in SOLVERS}
        cpu = {name: [] for name in SOLVERS}
        solver_t = {name: [] for name in SOLVERS}
        iters = {name: [] for name in SOLVERS}
        ratios, dT, fallbacks = [], [], 0
        for a, b in pairs:
            nlp = segment_nlp(seg, a, b)
            for backend in SOLVERS.values():
                backend(seg._chain, nlp)  # build (first pair) and settle
            per = {name: [] for name in SOLVERS}
            per_cpu = {name: [] for name in SOLVERS}
            T = {}
            for r in range(repeats):
                for name in (SOLVERS if r % 2 == 0 else reversed(list(SOLVERS))):
                    t0, c0 = time.perf_counter(), time.process_time()
                    x, st = SOLVERS[name](seg._chain, nlp)[:2]
                    per[name].append(time.perf_counter() - t0)
                    per_cpu[name].append(time.process_time() - c0)
                    if not st["success"]:
                        raise SystemExit(f"mode {mode}: {name} failed on {a} -> {b}: {st}")
                    T[name] = float(x[t_idx])
                    solver_t[name].append(st["t_wall_total"])
                    iters[name].append(st["iter_count"])
                    fallbacks += name == "fatrop" and "fallback" in st
            for name in SOLVERS:
                calls[name].append(float(np.median(per[name])))
                cpu[name].append(float(np.median(per_cpu[name])))
            ratios.append(calls["IPOPT"][-1] / calls["fatrop"][-1])
            dT.append(abs(T["fatrop"] - T["IPOPT"]) / T["IPOPT"])
        for name in SOLVERS:
            every[name] += calls[name]
        rows.append(
            f"| {mode} | {n_pairs} | {np.median(calls['fatrop']) * 1e3:.1f} | "
            f"{np.percentile(calls['fatrop'], 90) * 1e3:.1f} | {np.median(solver_t['fatrop']) * 1e3:.1f} | "
            f"{np.median(calls['IPOPT']) * 1e3:.1f} | {np.median(ratios):.2f}x | "
            f"{np.median(cpu['fatrop']) * 1e3:.1f} / {np.median(cpu['IPOPT']) * 1e3:.1f} | "
            f"{np.median(iters['fatrop']):.0f} / {np.median(iters['IPOPT']):.0f} | {max(dT):.1e} | "
            f"{fallbacks} |")
    rows.append(f"| all | {4 * n_pairs} | {np.median(every['fatrop']) * 1e3:.1f} | "
                f"{np.percentile(every['fatrop'], 90) * 1e3:.1f} | | {np.median(every['IPOPT']) * 1e3:.1f} | "
                f"{np.median(every['IPOPT']) / np.median(every['fatrop']):.2f}x (of medians) | | | | |")
    return rows


def needs_nlp(paths: list[Path]) -> list[tuple[str, Robot, object]]:
    """The problems whose plan solves the NLP (some segment's shortcut fails)."""
    out = []
    for path in paths:
        sc = Scenario.from_yaml(path)
        robot, req = sc.to_request()
        try:
            p = plan(robot, req)
        except PlanningError:
            continue
        if p.status != PlanStatus.SHORTCUT:
            out.append((path.stem, robot, req))
    return out


def problem_table(problems, repeats: int) -> list[str]:
    res = {name: {"plan": [], "nlp": [], "duration": [], "fallback": 0, "failed": []} for name in SOLVERS}
    rel, flips = [], []
    for stem, robot, req in problems:
        dur, knots, why = {}, {}, {}
        for name, backend in SOLVERS.items():
            opts = PlannerOptions(backend=backend)
            try:
                plan(robot, req, opts)  # builds the problem (cached) and the solver
                walls, nlps = [], []
                for _ in range(repeats):
                    t0 = time.perf_counter()
                    p = plan(robot, req, opts)
                    walls.append(time.perf_counter() - t0)
                    nlps.append(p.stats.t_nlp)
            except PlanningError as exc:
                res[name]["failed"].append(f"{stem}: {type(exc).__name__}")
                continue
            res[name]["plan"].append(float(np.median(walls)))
            res[name]["nlp"].append(float(np.median(nlps)))
            if "fallback" in p.stats.solver:
                res[name]["fallback"] += 1
                flips.append(f"{stem}: fatrop fell back to IPOPT ({p.stats.solver['fallback'].get('reason')})")
            dur[name], knots[name] = p.duration, p.stats.knots
            why[name] = p.stats.failures[0] if p.stats.failures else ""
        if len(dur) < 2:
            continue
        if knots["fatrop"] == knots["IPOPT"]:
            rel.append(abs(dur["fatrop"] - dur["IPOPT"]) / dur["IPOPT"])
        else:  # one solver's first attempt was refined (more knots), the other's was not
            first = max(why.values(), key=len)
            flips.append(f"{stem} (knots fatrop {knots['fatrop']}, IPOPT {knots['IPOPT']}; "
                         f"duration fatrop/IPOPT - 1 = {dur['fatrop'] / dur['IPOPT'] - 1:+.1e}; {first[:110]})")
    rows = ["| solver | problems | plan() median (ms) | plan() max (ms) | NLP median (ms) | NLP max (ms) | "
            "fallbacks to IPOPT | failed |",
            "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for name, r in res.items():
        rows.append(f"| {name} | {len(r['plan'])} | {np.median(r['plan']) * 1e3:.1f} | {max(r['plan']) * 1e3:.1f} | "
                    f"{np.median(r['nlp']) * 1e3:.1f} | {max(r['nlp']) * 1e3:.1f} | {r['fallback']} | "
                    f"{len(r['failed'])} |")
    f, i = np.array(res["fatrop"]["nlp"]), np.array(res["IPOPT"]["nlp"])
    if len(f) == len(i) and len(f):
        rows.append("")
        rows.append(f"IPOPT/fatrop NLP time: median of per-problem ratios {np.median(i / f):.2f}x; "
                    f"plan duration, max abs(fatrop - IPOPT)/IPOPT: {max(rel):.1e} over the {len(rel)} "
                    f"problems planned with the same knots by both.")
    if flips:
        rows.append("")
        rows.append("Fallbacks, and problems planned with different knots (the verification of an attempt "
                    "passed with one solver's optimum and not with the other's):")
        rows += [f"- {f}" for f in flips]
    for name, r in res.items():
        if r["failed"]:
            rows.append(f"{name} failed on: " + ", ".join(r["failed"]))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 pairs per mode, 1 repeat, 30 problems")
    ap.add_argument("--pairs", type=int, default=10)
    ap.add_argument("--repeats", type=int, default=3)
    _results.add_argument(ap)
    args = ap.parse_args()
    with _results.recorded(args.results, "nlp_bench", 'NLP solver: fatrop on the stage-ordered problem vs IPOPT', doc=__doc__):
        pairs, repeats = (3, 1) if args.quick else (args.pairs, args.repeats)
        paths = sorted((ROOT / "benchmarks" / "problems").glob("*.yaml"))
        if args.quick:
            paths = paths[::8]
        print(f"NLP solvers; {platform.machine()}, {platform.python_version()}, casadi {casadi.__version__}, "
              f"numpy {np.__version__}\n")
        print("\n".join(segment_table(pairs, repeats)))
        t0 = time.perf_counter()
        problems = needs_nlp(paths)
        print(f"\n{len(problems)} of {len(paths)} problems need the NLP (found in {time.perf_counter() - t0:.1f} s)\n")
        print("\n".join(problem_table(problems, repeats)))


if __name__ == "__main__":
    main()
