"""mmpr against the alternatives, side by side in one process, on the same problems (issue 7).

    .venv/bin/python benchmarks/compare_bench.py              # full run (a few minutes on 2 cores), prints Markdown
    .venv/bin/python benchmarks/compare_bench.py --results    # ... and rewrites its section of benchmarks/RESULTS.md
    .venv/bin/python benchmarks/compare_bench.py --quick      # a few problems, < 1 min (CI; no timing asserts)
    .venv/bin/python benchmarks/compare_bench.py --generate   # rewrite benchmarks/problems/ (seeded)

Install OMPL for its contender with `pip install -e ".[bench]"`; without it that contender is
left out (and the report says so).

Contenders (benchmarks/compare/contenders.py): mmpr warm (problem cached) and cold (first
call: `planner.pipeline._problem.cache_clear()` first), the same NLP with scipy SLSQP (exact
CasADi derivatives, through `PlannerOptions(backend=...)`), the straight line in joint space
timed by Ruckig, and OMPL RRTConnect in pose space + shortcut + Ruckig. A success passes
mmpr's dense verification. Problems: benchmarks/problems/*.yaml (benchmarks/compare/generator.py),
each loadable by `planner.edge.scenario.Scenario.from_yaml` and plannable with `mmpr-plan`.
BLAS is single-threaded for every contender (OPENBLAS_NUM_THREADS=1 unless set): on a shared
2-core machine a multi-threaded BLAS made SLSQP's dense subproblems twice as slow.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))

import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)
from compare import generator, runner  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a few problems and short caps (proves the benchmark works)")
    _results.add_argument(ap)
    ap.add_argument("--write", action="store_true", dest="results", help=argparse.SUPPRESS)  # the old name
    ap.add_argument("--out", type=Path, help="also write the Markdown report to this file")
    ap.add_argument("--raw", type=Path, help="write every outcome as JSON to this file")
    ap.add_argument("--generate", action="store_true", help="regenerate benchmarks/problems/ and exit")
    ap.add_argument("--seed", type=int, default=generator.SEED, help="generator seed (with --generate)")
    ap.add_argument("--no-extras", action="store_true", help="skip the kinematics throughput and CLI wall time")
    args = ap.parse_args(argv)
    if args.generate:
        paths = generator.write(generator.generate(args.seed), seed=args.seed)
        print(f"wrote {len(paths)} problems to {generator.PROBLEMS_DIR}")
        return 0
    with _results.recorded(args.results, "compare_bench", "Comparison with alternatives", doc=__doc__):
        cfg = runner.Config(args.quick)
        problems = runner.load_problems()
        if args.quick:
            problems = runner.quick_problems(problems)
        log = lambda msg: print(msg, file=sys.stderr, flush=True)  # noqa: E731
        out = runner.run(problems, cfg, log)
        kin = cli = None
        if not args.no_extras:
            kin = runner.kinematics_throughput(cfg)
            cli = runner.cli_cold_wall(cfg)
        text = runner.report(out, kin, cli, _results.command(None if argv is None else [sys.argv[0], *argv]))
        print(text)
    if args.out:
        args.out.write_text(text + "\n")
    if args.raw:
        runner.dump_raw(out, args.raw)
    sys.stdout.flush()
    sys.stderr.flush()
    # OMPL's nanobind module reports (harmless) reference leaks at interpreter exit.
    os._exit(0)


if __name__ == "__main__":
    main()
