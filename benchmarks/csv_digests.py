"""The SHA-256 of the CSV that `mmpr-plan` writes for every shipped scenario: a refactoring
that changes no behaviour leaves every digest as it was.

    .venv/bin/python benchmarks/csv_digests.py > before.txt      # on the old commit
    .venv/bin/python benchmarks/csv_digests.py --check before.txt  # on the new one

Each scenario is planned by its own `mmpr-plan` process (so no cache of an earlier plan is
warm), into a temporary directory. Prints `<digest>  <scenario>.csv` lines (sha256sum's
format); with --check, the lines that differ and exits 1 when any does. The digests depend on
the machine's floating point (CasADi's solvers, BLAS): compare runs on one machine.
"""

from __future__ import annotations

import argparse
import hashlib
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PLAN = Path(sys.executable).with_name("mmpr-plan")


def digests(scenarios: list[Path]) -> dict[str, str]:
    """scenario CSV name -> SHA-256 hex of the CSV mmpr-plan writes for it."""
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for path in scenarios:
            csv = Path(tmp) / f"{path.stem}.csv"
            run = subprocess.run([str(PLAN), str(path), "-o", str(csv), "-q"], capture_output=True, text=True)
            if run.returncode != 0:
                out[csv.name] = f"exit {run.returncode}: {run.stderr.strip()[:200]}"
            else:
                out[csv.name] = hashlib.sha256(csv.read_bytes()).hexdigest()
    return out


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--check", type=Path, metavar="FILE", help="digests recorded earlier (this script's output)")
    args = p.parse_args()
    now = digests(sorted((ROOT / "scenarios").glob("*.yaml")))
    if args.check is None:
        for name, digest in now.items():
            print(f"{digest}  {name}")
        return 0
    before = dict(reversed(line.split(maxsplit=1)) for line in args.check.read_text().splitlines() if line.strip())
    differ = [name for name in sorted(set(now) | set(before)) if now.get(name) != before.get(name)]
    for name in differ:
        print(f"{name}: {before.get(name, 'absent')} before, {now.get(name, 'absent')} now")
    print(f"{len(now) - len(differ)} of {len(now)} CSVs byte-identical")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
