"""`mmpr-verify SCENARIO TRAJ.csv`: accepts what mmpr-plan writes, rejects corrupted CSVs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mmpr import plan as cli
from mmpr.verify import main as verify

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
bites = pytest.mark.bites


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    d = tmp_path_factory.mktemp("plans")
    out = {}
    for name in ("mode2-move", "four-segments"):
        csv = d / f"{name}.csv"
        assert cli.main([str(SCENARIOS / f"{name}.yaml"), "-o", str(csv), "-q"]) == 0
        out[name] = csv
    return out


@pytest.mark.parametrize("name", sorted(p.stem for p in SCENARIOS.glob("*.yaml")))
def test_every_csv_mmpr_plan_writes_is_accepted(name, tmp_path, capsys):
    csv = tmp_path / f"{name}.csv"
    assert cli.main([str(SCENARIOS / f"{name}.yaml"), "-o", str(csv), "-v"]) == 0
    err = capsys.readouterr().err
    assert "verified and certified" in err and "not certified" not in err  # the plan is certified
    assert verify([str(SCENARIOS / f"{name}.yaml"), str(csv), "--certify"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("ok:") and "certified" in out


def _corrupt(src: Path, dst: Path, row: int, col: str, value) -> Path:
    lines = src.read_text().splitlines()
    cols = lines[0].split(",")
    cells = lines[row + 1].split(",")
    old = float(cells[cols.index(col)])
    cells[cols.index(col)] = str(value(old) if callable(value) else value)
    lines[row + 1] = ",".join(cells)
    dst.write_text("\n".join(lines) + "\n")
    return dst


CORRUPTIONS = {
    "perturbed-rho": (200, "rho1", lambda x: x + 1e-4, "continuity"),
    "velocity-over-limit": (200, "v2", 1.5, "velocity"),
    "pose-not-dk-of-rho": (200, "x", lambda x: x + 1e-3, "pose_mismatch"),
    "nan-cell": (200, "a3", "nan", "non_finite"),
}


# A NaN cell is refused by the CSV reader, before the verifier: not a `bites` case.
@pytest.mark.parametrize("case", [pytest.param(c, marks=() if c == "nan-cell" else bites)
                                  for c in CORRUPTIONS])
def test_a_corrupted_csv_is_rejected(case, written, tmp_path, capsys):
    row, col, value, check = CORRUPTIONS[case]
    bad = _corrupt(written["mode2-move"], tmp_path / "bad.csv", row, col, value)
    assert verify([str(SCENARIOS / "mode2-move.yaml"), str(bad)]) == 1
    out = capsys.readouterr().out
    assert out.splitlines() and all(" at " in line or line.startswith("non_finite") for line in out.splitlines())
    assert any(line.startswith(check) for line in out.splitlines()), out


@bites
def test_a_mode_change_while_moving_is_rejected(written, tmp_path, capsys):
    from planner.edge.csv_file import read_csv_file
    traj = read_csv_file(written["four-segments"]).trajectory
    k = int(np.nonzero(traj.mode[1:] != traj.mode[:-1])[0][0]) + 1
    moving = int(np.nonzero(np.abs(traj.v).max(axis=1) > 0.1)[0][0])  # a row in motion
    lines = written["four-segments"].read_text().splitlines()
    cols = lines[0].split(",")
    cells = lines[moving + 1].split(",")
    cells[cols.index("mode")] = str(int(traj.mode[k]))
    lines[moving + 1] = ",".join(cells)
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(lines) + "\n")
    assert verify([str(SCENARIOS / "four-segments.yaml"), str(bad)]) == 1
    assert "mode_change" in capsys.readouterr().out


@bites
def test_a_dip_below_the_margin_only_between_50_ms_rows_is_rejected(tmp_path, capsys):
    import yaml
    from planner import plan
    from planner.edge.scenario import Scenario
    from planner.edge.writers import csv_bytes
    path = SCENARIOS / "aspect-change-mode4.yaml"  # its mode-4 legs pass |det A|'s minimum mid-motion
    robot, req = Scenario.from_yaml(path).to_request()
    p = plan(robot, req)
    coarse = p.trajectory(0.05)
    from dataclasses import replace
    from planner.checks.verification import verify_trajectory
    # the motion between the rows is the rows' cubics: its minimum over the verifier's dense samples
    ver = verify_trajectory(robot, replace(req, margins=req.margins.resolve(robot)), coarse)
    true_min = min(v.min_det_a for v in ver.segments if v.mode == 4)
    rows_min = float(np.abs(coarse.det_a[coarse.mode == 4]).min())
    assert rows_min > true_min * 1.001  # the premise: the 50 ms rows miss the dip
    data = yaml.safe_load(path.read_text())
    data["margins"] = {"det_a": {4: 0.5 * (true_min + rows_min)}}
    scn = tmp_path / "s.yaml"
    scn.write_text(yaml.safe_dump(data))
    csv = tmp_path / "coarse.csv"
    csv.write_bytes(csv_bytes(coarse))
    assert verify([str(scn), str(csv)]) == 1
    assert "det_a_margin" in capsys.readouterr().out


@pytest.mark.parametrize("args,needle", [
    (["nope.yaml", "x.csv"], "nope.yaml"),
    ([str(SCENARIOS / "mode2-move.yaml"), "missing.csv"], "missing.csv"),
])
def test_unreadable_input_is_exit_2(args, needle, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert verify(args) == 2
    assert needle in capsys.readouterr().err


def test_a_csv_with_a_wrong_header_is_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,rho1\n0,1\n")
    assert verify([str(SCENARIOS / "mode2-move.yaml"), str(bad)]) == 2
    assert "header" in capsys.readouterr().err


@bites
@pytest.mark.parametrize("T", [0.1, 0.45])  # inside the mode-2 segment; inside the 2 -> 4 switch's dwell
def test_stop_at_output_is_accepted_with_stop_at_and_a_corrupted_copy_is_not(T, tmp_path, capsys):
    from mmpr.plan import main as plan_main
    scn = SCENARIOS / "mode2-to-mode4.yaml"
    csv = tmp_path / "cut.csv"
    assert plan_main([str(scn), "-o", str(csv), "-q", "--stop-at", str(T)]) == 0
    capsys.readouterr()
    assert verify([str(scn), str(csv), "--stop-at", str(T), "--certify"]) == 0
    assert "certified" in capsys.readouterr().out
    assert verify([str(scn), str(csv)]) == 1  # not at the goal: only a stop-at output
    assert "goal" in capsys.readouterr().out
    lines = csv.read_text().splitlines()
    k = len(lines) // 3
    cells = lines[k].split(",")
    cells[4] = repr(float(cells[4]) + 1e-4)  # rho1 of one row
    lines[k] = ",".join(cells)
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(lines) + "\n")
    assert verify([str(scn), str(bad), "--stop-at", str(T), "--certify"]) == 1
    assert "continuity" in capsys.readouterr().out


def test_a_switch_with_dwell_0_plans_and_its_csv_is_certified(tmp_path, capsys):
    import yaml
    from mmpr.plan import main as plan_main
    data = yaml.safe_load((SCENARIOS / "mode2-to-mode4.yaml").read_text())
    data["transitions"] = {"policy": "home", "dwell": 0}
    scn = tmp_path / "d0.yaml"
    scn.write_text(yaml.safe_dump(data))
    csv = tmp_path / "d0.csv"
    assert plan_main([str(scn), "-o", str(csv), "-q"]) == 0
    assert verify([str(scn), str(csv), "--certify"]) == 0
    rows = np.loadtxt(csv, delimiter=",", skiprows=1)
    locks = np.flatnonzero(rows[:, 3])
    assert len(locks) == 1  # the switch is one row: the arrival, where the new mode moves on
    k = int(locks[0])
    assert rows[k - 1, 2] == 2 and rows[k, 2] == 4 and np.all(rows[k, 7:13] == 0.0)
