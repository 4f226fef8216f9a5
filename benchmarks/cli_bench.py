"""Wall time of a cold `mmpr-plan` on a 4-segment cross-mode scenario, against 16f00a8.

    .venv/bin/python benchmarks/cli_bench.py [--runs 7] [--baseline 16f00a8 [--baseline REV ...]] [--scenario FILE]
                                             [--plot] [--check] [--instructions]

Each run is a fresh process of the console script (interpreter start, imports, validation,
the kinematic models, planning, sampling at the scenario's dt, the check of the rows, CSV
written atomically). Timed in rounds, each round one run of every variant in turn (so that
the load of a shared machine falls on all alike):
- this code, with its kinematic model cache (`kinematics.model_cache`, in a temporary
  MMPR_CACHE_DIR filled by the warm-up run: a user's every run after the first);
- this code with MMPR_NO_CACHE=1 (every model derived: what the cache saves);
- each baseline revision (checked out with `git worktree` into a temporary directory, its
  compiled extensions built: `_baseline.py`, and run from there with the same interpreter and
  packages; its own `main`), 16f00a8 by default; the ratio is against the first.
Python's bytecode cache is on, as by default (PYTHONDONTWRITEBYTECODE is dropped for the
children) and each variant runs once before the rounds: the numbers are a user's second
and later runs, not the first after installing. Each run's CPU time (user + system, the
children's rusage) is reported too: on a loaded machine it varies less than the wall time
(the target is on the wall time). Also reported: the import time of the
`mmpr.plan` module alone (a fresh process each). Reports medians and the ratio of the
baseline's median to this code's. Target (issue 20): >= 2x faster than 16f00a8 (<= 0.35 s on
an idle machine); with --check the exit status is 1 when the ratio misses it.

--instructions: also one run of each variant under valgrind's callgrind, after the rounds
(so with every cache warm), counting the instructions it executes: a measure that the load
of a shared machine does not change (it counts work, not cache misses or waiting; valgrind's
floating point differs slightly from the hardware's, so the CSV it writes is not compared).
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from contextlib import ExitStack
from pathlib import Path

import _baseline  # noqa: E402  (benchmarks/_baseline.py: a baseline's worktree)
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "four-segments.yaml"
SCRIPT = Path(sys.executable).with_name("mmpr-plan")
TARGET_RATIO = 2.0

BASELINE_MAIN = r'''
import sys
root = sys.argv.pop(1)
sys.path.insert(0, root)
# only the code under root: an editable install's finder would serve this tree's modules
sys.meta_path[:] = [f for f in sys.meta_path if not getattr(f, '__module__', '').startswith('__editable__')]
try:
    from mmpr.plan import main
except ImportError:  # a revision before the mmpr package (16f00a8: planner.cli)
    from planner.cli import main
sys.argv[0] = "mmpr-plan"
sys.exit(main())
'''


CPU: dict[str, list[float]] = {}
"""The CPU time (user + system, s) of every run of a variant, by its name (`_time`)."""


def _time(cmd: list[str], cwd: Path, env: dict[str, str], name: str = "") -> float:
    """The wall time (s) of one run of cmd; its CPU time goes to CPU[name] (the children's
    rusage before and after: this process runs one child at a time)."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env)
    elapsed = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} exited {proc.returncode}:\n{proc.stderr}")
    CPU.setdefault(name, []).append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
    return elapsed


def _instructions(cmd: list[str], cwd: Path, env: dict[str, str]) -> int:
    """The instructions one run of cmd executes (valgrind --tool=callgrind's count)."""
    run = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *cmd], cwd=cwd,
                         capture_output=True, text=True, env=env)
    found = re.search(r"Collected : (\d+)", run.stderr)
    if run.returncode != 0 or found is None:
        raise SystemExit(f"valgrind {' '.join(cmd)} exited {run.returncode}:\n{run.stderr[-2000:]}")
    return int(found.group(1))


def _stats(ts: list[float]) -> str:
    return f"median {statistics.median(ts):.3f} s (min {min(ts):.3f}, max {max(ts):.3f})"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=7, help="rounds (each runs every variant once)")
    p.add_argument("--baseline", action="append", help="a revision to compare with (repeatable; default 16f00a8)")
    p.add_argument("--scenario", type=Path, default=SCENARIO)
    p.add_argument("--plot", action="store_true", help="also write the PNG plot")
    p.add_argument("--check", action="store_true", help=f"exit 1 if not {TARGET_RATIO}x faster than the baseline")
    p.add_argument("--instructions", action="store_true",
                   help="also count each variant's instructions (valgrind --tool=callgrind, one run each)")
    _results.add_argument(p)
    args = p.parse_args(argv)
    baselines = args.baseline or ["16f00a8"]
    with _results.recorded(args.results, "cli_bench", '`mmpr-plan` cold wall time', doc=__doc__, fenced=True):
        with tempfile.TemporaryDirectory() as tmp:
            cwd = Path(tmp)
            env = {k: v for k, v in os.environ.items()
                   if k not in ("PYTHONDONTWRITEBYTECODE", "MMPR_NO_CACHE", "MMPR_CACHE_DIR")}
            env["MMPR_CACHE_DIR"] = str(cwd / "cache")
            tail = [str(args.scenario.resolve()), "-q", "-o", "out.csv"] + (["--plot", "out.png"] if args.plot else [])
            variants = {"this code (model cache)": ([str(SCRIPT), *tail], env),
                        "this code, MMPR_NO_CACHE=1": ([str(SCRIPT), *tail], {**env, "MMPR_NO_CACHE": "1"})}
            with ExitStack() as trees:
                for k, rev in enumerate(baselines):
                    root = trees.enter_context(_baseline.checked_out(rev, cwd / f"base{k}"))
                    variants[f"baseline {rev}"] = ([sys.executable, "-c", BASELINE_MAIN, str(root), *tail], env)
                walls: dict[str, list[float]] = {name: [] for name in variants}
                for cmd, e in variants.values():  # warm-up: the OS file cache, bytecode, the model cache
                    _time(cmd, cwd, e)
                CPU.clear()
                for _ in range(args.runs):
                    for name, (cmd, e) in variants.items():
                        walls[name].append(_time(cmd, cwd, e, name))
                imports = [_time([sys.executable, "-c", "import mmpr.plan"], cwd, env) for _ in range(args.runs)]
                rows = (cwd / "out.csv").read_text().count("\n") - 1
                counts = ({name: _instructions(cmd, cwd, e) for name, (cmd, e) in variants.items()}
                          if args.instructions else {})

        ours = statistics.median(walls["this code (model cache)"])
        print(f"mmpr-plan cold wall time, {args.scenario.name}{' + plot' if args.plot else ''} "
              f"({rows} samples), {args.runs} rounds")
        print(f"  machine: {platform.machine()}, Python {platform.python_version()}, "
              f"load average {os.getloadavg()[0]:.2f} at the end")
        cpu = {name: CPU[name] for name in variants}
        for name, ts in walls.items():
            print(f"  {name}: {_stats(ts)}; CPU (user + system) median {statistics.median(cpu[name]):.3f} s")
        print(f"  'import mmpr.plan' alone (fresh process): median {statistics.median(imports):.3f} s")
        met = True
        for k, rev in enumerate(baselines):
            base = walls[f"baseline {rev}"]
            per_round = [b / o for b, o in zip(base, walls["this code (model cache)"])]
            ratio = statistics.median(base) / ours
            verdict = ""
            if k == 0:
                met = ratio >= TARGET_RATIO
                verdict = f"; target >= {TARGET_RATIO:.0f}x: {'met' if met else 'MISSED'}"
            cpu_ratio = statistics.median(cpu[f"baseline {rev}"]) / statistics.median(cpu["this code (model cache)"])
            print(f"  speed-up against {rev}: {ratio:.2f}x (ratio of the medians; per round: median "
                  f"{statistics.median(per_round):.2f}x, min {min(per_round):.2f}x, max {max(per_round):.2f}x; "
                  f"CPU time: {cpu_ratio:.2f}x)" + verdict)
        if counts:
            print("  instructions (callgrind, one run each, caches warm):")
            for name, n in counts.items():
                print(f"    {name}: {n / 1e9:.3f} G")
            for rev in baselines:
                print(f"  instructions, {rev} / this code (model cache): "
                      f"{counts[f'baseline {rev}'] / counts['this code (model cache)']:.2f}x")
        return 1 if args.check and not met else 0


if __name__ == "__main__":
    sys.exit(main())
