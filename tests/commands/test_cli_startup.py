"""What a cold `mmpr-plan` loads (issue 20: its start-up time): once the kinematic model
cache holds the robot (a user's every run after the first), a plan loads neither CasADi
(the models and the interval programs come from the cache: `kinematics.model_cache`) nor
numpy.ma (np.unique imports it: `planner.model.arrays.unique`), nor logging (only for -v)
and concurrent.futures (only for --jobs), and writes the same CSV as a run that derives
everything."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "four-segments.yaml"

RUN = """
import json, sys
from mmpr.plan import main
sys.argv = ["mmpr-plan", sys.argv[1], "-q", "-o", sys.argv[2]]
status = main()
print(json.dumps([status, sorted(sys.modules)]))
"""


def _plan(tmp_path: Path, out: str, **env: str) -> tuple[int, set[str], bytes]:
    run = subprocess.run([sys.executable, "-c", RUN, str(SCENARIO), out], cwd=tmp_path, capture_output=True,
                         text=True, timeout=300, env={**os.environ, "MMPR_CACHE_DIR": str(tmp_path / "cache"), **env})
    assert run.returncode == 0, run.stderr
    status, modules = json.loads(run.stdout.splitlines()[-1])
    return status, set(modules), (tmp_path / out).read_bytes()


@pytest.mark.subprocess
def test_a_cached_run_loads_no_casadi_and_writes_the_same_csv(tmp_path):
    env = {k: "" for k in ("MMPR_NO_CACHE", "MMPR_KERNELS")}
    first_status, first_modules, first = _plan(tmp_path, "first.csv", **env)  # derives, fills the cache
    status, modules, second = _plan(tmp_path, "second.csv", **env)
    assert first_status == status == 0
    assert "casadi" in first_modules  # deriving the models needs it
    assert not {m for m in modules if m == "casadi" or m.startswith("casadi.")}, "a cached run imported CasADi"
    assert "numpy.ma" not in modules
    assert not {"logging", "concurrent.futures"} & modules  # only for -v and --jobs (mmpr.plan)
    assert second == first
    _, _, uncached = _plan(tmp_path, "uncached.csv", MMPR_NO_CACHE="1", MMPR_KERNELS="")
    assert uncached == first
    _, numpy_modules, numpy_kernels = _plan(tmp_path, "numpy.csv", MMPR_NO_CACHE="", MMPR_KERNELS="numpy")
    assert numpy_kernels == first  # the numpy interval and Newton paths on the cached programs: the same rows
    assert "casadi" not in numpy_modules


GC_RUN = """
import gc, json, sys
import mmpr.plan as mp
from planner.edge import scenario
seen = {}
real_read, real_run = scenario.Scenario.from_yaml.__func__, mp._interruptible
def read(cls, path):
    seen["reading"] = gc.isenabled()
    return real_read(cls, path)
def run(fn, *args):
    seen.setdefault("planning", gc.isenabled())
    seen.setdefault("frozen", gc.get_freeze_count())
    return real_run(fn, *args)
scenario.Scenario.from_yaml = classmethod(read)
mp._interruptible = run
sys.argv = ["mmpr-plan", sys.argv[1], "-q", "-o", sys.argv[2]]
from mmpr._entry import plan
try:
    plan()
except SystemExit as exc:
    seen["status"] = exc.code
print(json.dumps(seen))
"""


@pytest.mark.subprocess
def test_the_console_script_collects_garbage_from_its_first_plan_on(tmp_path):
    """mmpr._entry turns the garbage collector off while the modules and the scenarios load,
    and mmpr-plan turns it back on, the start-up's objects frozen, before it plans."""
    run = subprocess.run([sys.executable, "-c", GC_RUN, str(SCENARIO), "out.csv"], cwd=tmp_path, capture_output=True,
                         text=True, timeout=300, env={**os.environ, "MMPR_CACHE_DIR": str(tmp_path / "cache")})
    assert run.returncode == 0, run.stderr
    seen = json.loads(run.stdout.splitlines()[-1])
    assert seen["status"] == 0 and (tmp_path / "out.csv").stat().st_size > 0
    assert seen["reading"] is False  # the start-up: off
    assert seen["planning"] is True and seen["frozen"] > 10_000  # on, with what the start-up loaded frozen


def test_main_called_directly_leaves_the_collector_alone(tmp_path, monkeypatch):
    """Not started by the console script (a library or test calling main): no change."""
    import gc

    from mmpr import _entry

    assert not _entry._GC_DEFERRED
    enabled = gc.isenabled()
    _entry.end_start_up()
    assert gc.isenabled() == enabled and not _entry._GC_DEFERRED
