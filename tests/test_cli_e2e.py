"""End to end with the real planner: the console script on every shipped scenario (one
subprocess, parallel jobs), each CSV re-verified from the file alone; infeasible scenarios
exit 3 and write nothing; the same scenario planned twice gives byte-identical files."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from planner import cli
from planner.scenario import Scenario
from planner.writers import read_csv
from test_cli_helpers import SCENARIOS, verify_csv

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


def test_every_shipped_scenario_plans(planned):
    out, proc = planned
    assert proc.stdout == ""
    assert "Traceback" not in proc.stderr
    for path in SHIPPED:
        assert f"{path}: ok:" in proc.stderr, proc.stderr
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in (out / "csv").iterdir()) == sorted(f"{p.stem}.csv" for p in SHIPPED)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_csv_reverifies_from_the_file_alone(planned, path: Path):
    out, _ = planned
    csv = out / "csv" / f"{path.stem}.csv"
    assert csv.exists(), f"{csv} was not written"
    verify_csv(csv, Scenario.from_yaml(path))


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
    points = [(s, p) for s in segs for p in s["trajectory"]["points"]]
    assert len(points) == len(tr)
    for k in (0, len(tr) // 3, len(tr) - 1):
        s, p = points[k]
        assert p["positions"] == tr.rho[k].tolist() and tr.segment[k] == s["index"]
        t = sum(d["sec"] + 1e-9 * d["nanosec"] for d in (s["t_start"], p["time_from_start"]))
        assert abs(t - tr.t[k]) <= 1e-9


def test_aspect_change_goes_through_mode_1(planned):
    out, _ = planned
    for name in ("aspect-change-mode2", "aspect-change-mode4"):
        tr = read_csv(out / "csv" / f"{name}.csv")
        assert 1 in set(tr.mode.tolist())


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


def test_single_scenario_cold_subprocess(tmp_path: Path):
    proc = run([str(SCENARIOS / "mode2-move.yaml"), "--plot", "m.png"], tmp_path, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "mode2-move.csv").exists() and (tmp_path / "m.png").exists()
    verify_csv(tmp_path / "mode2-move.csv", Scenario.from_yaml(SCENARIOS / "mode2-move.yaml"))
