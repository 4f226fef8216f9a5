"""The suite bites: with the verifier swapped for one that accepts everything, every test
marked `bites` fails; with the certificate's proofs swapped for ones that prove everything,
every test marked `bites_certificate` fails; with the certificate file's re-check swapped for one
that accepts every file, every test marked `bites_recheck` fails (the swaps: tests/conftest.py).

Each swap runs the marked tests of the whole suite (picked by marker, wherever they are) in a
pytest subprocess with a small plugin that records every test's outcome per phase. A test
counts only if it fails in its call phase on its own check: an AssertionError or pytest.fail
(pytest.raises' "DID NOT RAISE" included) raised from the test code (the innermost frame of
the project's code is in tests/). An error in a fixture, a skip, a pass, or a failure raised
by other code (a TypeError in the planner, an assert in planner/) does not count.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ACCEPT, CERTIFY, RECHECK = "MMPR_ACCEPT_EVERYTHING", "MMPR_CERTIFY_EVERYTHING", "MMPR_RECHECK_EVERYTHING"  # conftest.py

TESTS = Path(__file__).resolve().parents[1]
ROOT = TESTS.parent

PLUGIN = '''
"""Records each test's outcome per phase, and for a failure what raised it (tests/house/test_meta.py)."""
import json
import os
from pathlib import Path

import pytest

try:  # the failures under a swap must not be stored and replayed in the normal runs
    from hypothesis import settings
    settings.register_profile("mmpr-meta", database=None)
    settings.load_profile("mmpr-meta")
except ImportError:
    pass

ROOT = Path(os.environ["MMPR_META_ROOT"])
TESTS = ROOT / "tests"
RECORDS = {"tests": {}, "collection_errors": []}


def _in(path, folder):
    try:
        Path(path).resolve().relative_to(folder)
        return True
    except ValueError:
        return False


def _cause(excinfo):
    """(exception type, is an assertion, innermost frame of the project's code "path:line",
    that frame is test code)."""
    project = [e for e in excinfo.traceback if _in(e.path, ROOT) and not _in(e.path, ROOT / ".venv")]
    where = project[-1] if project else None
    own = where is not None and _in(where.path, TESTS) and Path(where.path).name != "conftest.py"
    check = isinstance(excinfo.value, (AssertionError, pytest.fail.Exception))
    at = None if where is None else f"{Path(where.path).resolve().relative_to(ROOT)}:{where.lineno + 1}"
    return excinfo.typename, check, at, own


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    rep = outcome.get_result()
    rec = RECORDS["tests"].setdefault(item.nodeid, {})
    entry = {"outcome": rep.outcome}
    if rep.failed and call.excinfo is not None:
        entry["type"], entry["check"], entry["at"], entry["own"] = _cause(call.excinfo)
        entry["message"] = str(call.excinfo.value).splitlines()[0][:200] if str(call.excinfo.value) else ""
    rec[rep.when] = entry


def pytest_collectreport(report):
    if report.failed:
        RECORDS["collection_errors"].append(report.nodeid)


def pytest_sessionfinish(session):
    Path(os.environ["MMPR_META_OUT"]).write_text(json.dumps(RECORDS))
'''


def _run_marked(marker: str, swap: str, tmp_path: Path) -> tuple[dict, str]:
    """Run the tests marked `marker` with `swap`=1; (the plugin's records, pytest's output)."""
    (tmp_path / "mmpr_meta_plugin.py").write_text(PLUGIN)
    out_file = tmp_path / "records.json"
    env = {k: v for k, v in os.environ.items() if k not in (ACCEPT, CERTIFY, RECHECK, "PYTEST_ADDOPTS")}
    env.update({swap: "1", "MMPR_META_ROOT": str(ROOT), "MMPR_META_OUT": str(out_file),
                "PYTHONPATH": os.pathsep.join([str(tmp_path)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH")
                                                                  else []))})
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "--tb=line", "-p", "no:cacheprovider",
                           "-p", "mmpr_meta_plugin", "-m", marker, str(TESTS)],
                          capture_output=True, text=True, env=env, cwd=ROOT, timeout=300)
    output = proc.stdout[-3000:] + proc.stderr[-2000:]
    assert out_file.exists(), f"the pytest run under {swap}=1 did not finish:\n{output}"
    records = json.loads(out_file.read_text())
    assert records["collection_errors"] == [], output
    assert proc.returncode == 1, f"exit status {proc.returncode} (1: tests failed):\n{output}"
    return records["tests"], output


def _improper(tests: dict) -> dict[str, str]:
    """Per test that does not fail properly, why."""
    bad = {}
    for nodeid, rec in tests.items():
        setup, call, teardown = rec.get("setup", {}), rec.get("call"), rec.get("teardown", {})
        if setup.get("outcome") != "passed":
            bad[nodeid] = f"setup {setup.get('outcome')}: {setup.get('type')} at {setup.get('at')} " \
                          f"{setup.get('message', '')}"
        elif call is None or call["outcome"] != "failed":
            bad[nodeid] = f"call {None if call is None else call['outcome']} (it must fail)"
        elif not (call["check"] and call["own"]):
            bad[nodeid] = f"failed on {call['type']} at {call['at']}, not on the test's own check: " \
                          f"{call.get('message', '')}"
        elif teardown.get("outcome") == "failed":
            bad[nodeid] = f"teardown failed: {teardown.get('type')} at {teardown.get('at')}"
    return bad


@pytest.mark.slow
@pytest.mark.subprocess
@pytest.mark.parametrize("marker,swap,at_least", [
    ("bites", ACCEPT, 19),
    ("bites_certificate", CERTIFY, 36),
    ("bites_recheck", RECHECK, 38),
])
def test_every_marked_test_fails_on_its_own_check_under_its_swap(marker, swap, at_least, tmp_path):
    tests, output = _run_marked(marker, swap, tmp_path)
    assert len(tests) >= at_least, f"only {len(tests)} tests marked {marker} ran:\n{output}"
    bad = _improper(tests)
    assert not bad, f"{len(bad)} of {len(tests)} tests marked {marker} do not fail on their own check " \
                    f"under {swap}=1:\n" + "\n".join(f"{k}: {v}" for k, v in sorted(bad.items()))


def test_a_marked_test_counts_only_when_it_fails_on_its_own_check():
    """The rule of `_improper` on the records of every kind of outcome."""
    ok = {"setup": {"outcome": "passed"},
          "call": {"outcome": "failed", "type": "AssertionError", "check": True, "own": True,
                   "at": "tests/test_x.py:3"},
          "teardown": {"outcome": "passed"}}
    fixture = {"setup": {"outcome": "failed", "type": "TypeError", "check": False, "own": False}}
    passed = {"setup": {"outcome": "passed"}, "call": {"outcome": "passed"},
              "teardown": {"outcome": "passed"}}
    skipped = {"setup": {"outcome": "skipped"}}
    other = {**ok, "call": {**ok["call"], "type": "TypeError", "check": False, "own": False,
                            "at": "planner/model/motion.py:126"}}
    planner_assert = {**ok, "call": {**ok["call"], "own": False, "at": "planner/optimiser/solve.py:10"}}
    tests = {"ok": ok, "fixture": fixture, "passed": passed, "skipped": skipped, "other": other,
             "planner_assert": planner_assert}
    assert set(_improper(tests)) == set(tests) - {"ok"}
