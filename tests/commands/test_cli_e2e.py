"""End to end with the real planner: the console script on every shipped scenario (one
subprocess, parallel jobs), each CSV re-verified from the file alone; infeasible scenarios
exit 3 and write nothing; the same scenario planned twice gives byte-identical files."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from mmpr import plan as cli
from planner.edge.scenario import Scenario
from planner.edge.writers import read_csv
from cli_helpers import SCENARIOS, verify_csv

SCRIPT = Path(sys.executable).with_name("mmpr-plan")
SHIPPED = sorted(SCENARIOS.glob("*.yaml"))
INFEASIBLE = sorted((SCENARIOS / "infeasible").glob("*.yaml"))


def run(args: list[str], cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    return subprocess.run([str(SCRIPT), *args], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout)


@pytest.fixture(scope="module")
def planned(tmp_path_factory) -> tuple[Path, subprocess.CompletedProcess]:
    out = tmp_path_factory.mktemp("planned")
    proc = run([*map(str, SHIPPED), "-o", str(out / "csv"), "--trajectory-yaml", str(out / "traj"),
                "--jobs", "4"], out)
    return out, proc


@pytest.mark.slow
@pytest.mark.subprocess
def test_every_shipped_scenario_plans(planned):
    out, proc = planned
    assert proc.stdout == ""
    assert "Traceback" not in proc.stderr
    for path in SHIPPED:
        assert f"{path}: ok:" in proc.stderr, proc.stderr
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in (out / "csv").iterdir()) == sorted(f"{p.stem}.csv" for p in SHIPPED)


@pytest.mark.slow
@pytest.mark.subprocess
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_csv_reverifies_from_the_file_alone(planned, path: Path):
    out, _ = planned
    csv = out / "csv" / f"{path.stem}.csv"
    assert csv.exists(), f"{csv} was not written"
    verify_csv(csv, Scenario.from_yaml(path))


@pytest.mark.slow
@pytest.mark.subprocess
def test_trajectory_yaml_matches_the_csv(planned):
    out, _ = planned
    path = next(p for p in SHIPPED if p.stem == "mode1-to-mode2")
    tr = read_csv(out / "csv" / f"{path.stem}.csv")
    # The C safe loader (when PyYAML has it) reads the long trajectory quickly.
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)((out / "traj" / f"{path.stem}.trajectory.yaml").read_text())
    segs = loader.get_single_data()["segments"]
    assert [s["index"] for s in segs] == list(range(int(tr.segment.max()) + 1))
    assert [s["mode"] for s in segs] == [int(tr.mode[tr.segment == s["index"]][0]) for s in segs]
    assert [s["mode"] for s in segs] == [1, 2]
    # Each segment's points: from the row where it may move (a switch's last lock_change row,
    # else its first row) to the next segment's first row (the arrival at the switch), or the
    # last row; both ends at rest, the dwell's other rows in no trajectory.
    for s in segs:
        own = np.flatnonzero(tr.segment == s["index"])
        moving = own[tr.lock_change[own] == 0]
        first = moving[0] - 1 if moving[0] != own[0] else own[0]
        last = min(own[-1] + 1, len(tr) - 1)
        rows = np.arange(first, last + 1)
        points = s["trajectory"]["points"]
        assert len(points) == len(rows), (s["index"], len(points), len(rows))
        assert np.all(tr.v[[first, last]] == 0.0) and np.all(tr.a[[first, last]] == 0.0)
        for q in (0, len(rows) // 3, len(rows) - 1):
            k, p = rows[q], points[q]
            assert p["positions"] == tr.rho[k].tolist() and p["velocities"] == tr.v[k].tolist()
            t = sum(d["sec"] + 1e-9 * d["nanosec"] for d in (s["t_start"], p["time_from_start"]))
            assert abs(t - tr.t[k]) <= 1e-9
    switch = segs[1]["t_start"]["sec"] + 1e-9 * segs[1]["t_start"]["nanosec"]
    arrival = tr.t[np.flatnonzero(tr.lock_change)[0]]
    assert switch - arrival >= Scenario.from_yaml(path).transitions.dwell - 1e-9  # it waits for the dwell


@pytest.mark.slow
@pytest.mark.subprocess
def test_aspect_change_goes_through_mode_1(planned):
    out, _ = planned
    for name in ("aspect-change-mode2", "aspect-change-mode4"):
        tr = read_csv(out / "csv" / f"{name}.csv")
        assert 1 in set(tr.mode.tolist())


@pytest.mark.subprocess
def test_infeasible_scenarios_exit_3_and_write_nothing(tmp_path: Path):
    (tmp_path / "out").mkdir()
    keep = tmp_path / "out" / f"{INFEASIBLE[0].stem}.csv"
    keep.write_text("existing")
    proc = run([*map(str, INFEASIBLE), "-o", "out", "--plot", "out", "--jobs", "4"], tmp_path)
    assert proc.returncode == 3, proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""
    for path in INFEASIBLE:
        assert f"{path}: no motion: " in proc.stderr
    assert [p.name for p in (tmp_path / "out").iterdir()] == [keep.name]
    assert keep.read_text() == "existing"


def test_same_scenario_twice_is_byte_identical(tmp_path: Path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    scen = str(SCENARIOS / "mode2-to-mode4.yaml")
    for tag in ("a", "b"):
        assert cli.main([scen, "-q", "-o", f"{tag}.csv", "--plot", f"{tag}.png",
                         "--trajectory-yaml", f"{tag}.yaml"]) == 0
    for ext in ("csv", "png", "yaml"):
        assert (tmp_path / f"a.{ext}").read_bytes() == (tmp_path / f"b.{ext}").read_bytes()


@pytest.mark.subprocess
def test_single_scenario_cold_subprocess(tmp_path: Path):
    proc = run([str(SCENARIOS / "mode2-move.yaml"), "--plot", "m.png"], tmp_path, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "mode2-move.csv").exists() and (tmp_path / "m.png").exists()
    verify_csv(tmp_path / "mode2-move.csv", Scenario.from_yaml(SCENARIOS / "mode2-move.yaml"))
