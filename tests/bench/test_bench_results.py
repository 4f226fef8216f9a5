"""benchmarks/_results.py: every benchmark's --results rewrites its own section of RESULTS.md,
and only that section; the section states the command, the commit, the date and the machine."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BENCH = ROOT / "benchmarks"
sys.path.insert(0, str(BENCH))

import _results  # noqa: E402

SCRIPTS = sorted(p for p in BENCH.glob("*_bench.py"))


def test_every_benchmark_has_its_section():
    doc = (BENCH / "RESULTS.md").read_text()
    for script in SCRIPTS:
        name = script.stem
        src = script.read_text()
        assert "_results.add_argument(" in src and re.search(rf'_results\.recorded\(\w+\.results, "{name}"', src), name
        begin, end = _results.markers(name)
        assert doc.count(begin) == 1 and doc.count(end) == 1 and doc.index(begin) < doc.index(end), name
    names = re.findall(r"<!-- begin: ([a-z0-9_]+) -->", doc)
    assert sorted(names) == sorted(s.stem for s in SCRIPTS)  # no section without its benchmark


def test_recorded_rewrites_only_its_section(tmp_path, capsys):
    path = tmp_path / "RESULTS.md"
    path.write_text("# Benchmark results\n\nintro\n\n<!-- begin: a_bench -->\nold a\n<!-- end: a_bench -->\n\n"
                    "<!-- begin: b_bench -->\nold b\n<!-- end: b_bench -->\n")
    with _results.recorded(True, "a_bench", "A", doc="A.\n\n    usage\n\nWhat A measures.\n", path=path,
                           argv=[str(BENCH / "a_bench.py"), "--runs", "3", "--results"]):
        print("| x | y |\n|---|---|\n| 1 | 2 |")
        print("ratio 2.0x")
    assert "ratio 2.0x" in capsys.readouterr().out  # still printed
    doc = path.read_text()
    a = doc[doc.index("<!-- begin: a_bench -->"):doc.index("<!-- end: a_bench -->")]
    assert "old a" not in a and "old b" in doc and doc.startswith("# Benchmark results\n\nintro\n")
    assert "## A" in a and "benchmarks/a_bench.py --runs 3 --results" in a and "What A measures." in a
    assert "usage" not in a and "| 1 | 2 |\n\nratio 2.0x" in a
    assert re.search(r"Commit [0-9a-f]{4,}", a) and re.search(r"\d{4}-\d\d-\d\d", a) and "nproc " in a
    # a new section is appended; a failed run writes nothing
    with _results.recorded(True, "c_bench", "C", path=path, argv=["c_bench.py"]):
        print("c")
    assert path.read_text().rstrip().endswith("<!-- end: c_bench -->")
    before = path.read_text()
    with pytest.raises(RuntimeError):
        with _results.recorded(True, "b_bench", "B", path=path, argv=["b_bench.py"]):
            print("half")
            raise RuntimeError
    assert path.read_text() == before
    with _results.recorded(False, "b_bench", "B", path=path, argv=["b_bench.py"]):
        print("not recorded")
    assert path.read_text() == before
