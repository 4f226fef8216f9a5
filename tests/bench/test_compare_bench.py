"""benchmarks/compare_bench.py --quick still works: the comparison table is produced with every
contender (no timing asserts), and the problem set is a set of valid scenarios."""

from __future__ import annotations

import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest

from planner.edge.scenario import Scenario

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "benchmarks" / "compare_bench.py"
PROBLEMS = ROOT / "benchmarks" / "problems"
CONTENDERS = ["mmpr", "mmpr cold", "SLSQP", "straight line + Ruckig"]
OMPL = "OMPL RRTConnect + Ruckig"


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> str:
    out = tmp_path_factory.mktemp("compare") / "report.md"
    proc = subprocess.run([sys.executable, str(SCRIPT), "--quick", "--out", str(out)], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    text = out.read_text()
    assert text.strip() in proc.stdout
    return text


def table_rows(text: str) -> dict[str, list[str]]:
    """Rows of the main table (the one with a 'planning time' column), by contender."""
    lines = text.splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith("| contender |") and "planning time" in ln)
    rows = {}
    for ln in lines[start + 2:]:
        if not ln.startswith("|"):
            break
        cells = [c.strip() for c in ln.strip("|").split("|")]
        rows[cells[0]] = cells[1:]
    return rows


def check_row(rows: dict[str, list[str]], name: str) -> None:
    assert name in rows, f"no row for {name}: {list(rows)}"
    n, success = rows[name][0], rows[name][1]
    assert int(n) >= 1
    m = re.fullmatch(r"(\d+)/(\d+) \((\d+) %\)", success)
    assert m and int(m.group(2)) == int(n) and int(m.group(1)) <= int(n), success


@pytest.mark.slow
@pytest.mark.subprocess
def test_quick_table_has_every_contender(report):
    rows = table_rows(report)
    for name in CONTENDERS:
        check_row(rows, name)
    for heading in ("Success by family", "Targets (computed in this run)", "Failures", "lower bound"):
        assert heading in report
    assert re.search(r"IK [\d.e+]+ poses/s", report) and "`mmpr-plan` cold wall time" in report
    assert "python " in report and "casadi " in report  # machine and versions


@pytest.mark.slow
@pytest.mark.subprocess
def test_quick_table_has_ompl(report):
    pytest.importorskip("ompl")
    check_row(table_rows(report), OMPL)


def test_problem_set_is_loadable_and_large_enough():
    paths = sorted(PROBLEMS.glob("*.yaml"))
    modes = Counter()
    cross = 0
    for path in paths:
        sc = Scenario.from_yaml(path)
        _, req = sc.to_request()
        if req.start.mode == req.goal.mode:
            modes[int(req.start.mode)] += 1
        else:
            cross += 1
    assert all(modes[m] >= 50 for m in (1, 2, 3, 4)), modes
    assert cross >= 20
