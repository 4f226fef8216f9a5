"""Wall time of `mmpr-plan`, cold process, on a 4-segment cross-mode scenario.

    .venv/bin/python benchmarks/cli_bench.py [--runs 5] [--scenario FILE] [--plot] [--check]

Each run is a fresh process of the console script (interpreter start, imports, validation,
planning, sampling at the scenario's dt, CSV written atomically). Also reported: the import
time of `mmpr.plan` alone (a fresh process each), so the planning share is visible.
Target: median <= 1.5 s. With --check the exit status is 1 when the median misses it.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "four-segments.yaml"
SCRIPT = Path(sys.executable).with_name("mmpr-plan")
TARGET_S = 1.5


def _time(cmd: list[str], cwd: Path) -> float:
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    elapsed = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} exited {proc.returncode}:\n{proc.stderr}")
    return elapsed


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--scenario", type=Path, default=SCENARIO)
    p.add_argument("--plot", action="store_true", help="also write the PNG plot")
    p.add_argument("--check", action="store_true", help=f"exit 1 if the median exceeds {TARGET_S} s")
    _results.add_argument(p)
    args = p.parse_args(argv)
    with _results.recorded(args.results, "cli_bench", '`mmpr-plan` cold wall time', doc=__doc__, fenced=True):

        with tempfile.TemporaryDirectory() as tmp:
            cwd = Path(tmp)
            cmd = [str(SCRIPT), str(args.scenario.resolve()), "-q", "-o", "out.csv"]
            if args.plot:
                cmd += ["--plot", "out.png"]
            _time(cmd, cwd)  # warm the OS file cache (still a cold Python process each run)
            walls = [_time(cmd, cwd) for _ in range(args.runs)]
            imports = [_time([sys.executable, "-c", "import mmpr.plan"], cwd) for _ in range(args.runs)]
            rows = (Path(tmp) / "out.csv").read_text().count("\n") - 1

        med = statistics.median(walls)
        print(f"mmpr-plan cold wall time, {args.scenario.name}{' + plot' if args.plot else ''} "
              f"({rows} samples), {args.runs} runs")
        print(f"  machine: {platform.machine()}, Python {platform.python_version()}")
        print(f"  wall: min {min(walls):.3f} s, median {med:.3f} s, max {max(walls):.3f} s "
              f"(target <= {TARGET_S} s: {'met' if med <= TARGET_S else 'MISSED'})")
        print(f"  of which 'import mmpr.plan' (fresh process): median {statistics.median(imports):.3f} s")
        return 1 if args.check and med > TARGET_S else 0


if __name__ == "__main__":
    sys.exit(main())
