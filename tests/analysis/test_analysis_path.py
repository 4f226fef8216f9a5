"""A planned path on the aspect map (`mmpr-analyze workspace --path`), and other robots
(`--robot`, `--scenario`)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analysis import aspect_map
from mmpr.analyze import main
from analysis.path_overlay import path_in_slice
from kinematics import Robot
from planner.edge.writers import csv_bytes
from synthetic_trajectory import synthetic_trajectory

SCENARIOS = __import__("pathlib").Path(__file__).resolve().parents[2] / "scenarios"


@pytest.fixture(scope="module")
def traj():
    return synthetic_trajectory()


def test_path_in_slice_is_the_samples_at_their_own_y(traj):
    robot = Robot()
    (seg,) = path_in_slice(robot, 2, traj.segment, traj.mode, traj.rho, traj.pose)
    rows = traj.mode == 2
    assert seg.segment == 1 and seg.working_mode == (1, 1, 1)
    assert np.allclose(seg.u, traj.pose[rows, 0]) and np.allclose(seg.v, traj.pose[rows, 3])
    assert np.ptp(traj.pose[rows, 1]) > 0.1  # the path climbs in y ...
    amap = aspect_map(2, (1, 1, 1), 200)
    labels = np.array([amap.label_at(u, v) for u, v in zip(seg.u, seg.v)])
    signs = np.array(amap.aspect_signs)[labels - 1]
    # ... and the y = 0 map still has each sample's own det A signs where the sample is
    assert (labels > 0).all() and (signs == seg.signs).all()
    assert seg.aspects() == ["++"]


def test_path_is_cut_at_the_alpha_seam():
    robot = Robot()
    alpha = np.linspace(math.pi - 0.2, math.pi + 0.2, 41)
    pose4 = np.column_stack([np.zeros(41), np.full(41, 0.1), alpha])
    rho = robot.ik(4, pose4, (1, 1, -1), strict=True)
    full = robot.to_full(4, pose4)
    full[:, 3] = alpha  # unwrapped, as a planner may write it
    (seg,) = path_in_slice(robot, 4, np.zeros(41, int), np.full(41, 4), rho, full)
    assert np.isnan(seg.v).sum() == 1 and np.nanmax(np.abs(seg.v)) <= math.pi
    assert np.nanmin(seg.v) < -math.pi + 0.25 and np.nanmax(seg.v) > math.pi - 0.25


def test_path_errors_name_the_cause(traj):
    with pytest.raises(ValueError, match="no sample is in mode 3"):
        path_in_slice(Robot(), 3, traj.segment, traj.mode, traj.rho, traj.pose)
    with pytest.raises(ValueError, match="another robot"):
        path_in_slice(Robot(l=1.1), 2, traj.segment, traj.mode, traj.rho, traj.pose)


def test_workspace_command_draws_the_path(tmp_path, traj, capsys):
    csv = tmp_path / "t.csv"
    csv.write_bytes(csv_bytes(traj))
    out = tmp_path / "w.png"
    assert main(["workspace", "--mode", "1", "--path", str(csv), "--n", "120", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "path segment 0: det A factor signs +" in text and out.stat().st_size > 10_000
    with pytest.raises(SystemExit) as exc:
        main(["workspace", "--mode", "1", "--path", str(csv), "--working-mode", "1,1,-1", "--n", "120",
              "--out", str(tmp_path / "x.png")])
    assert exc.value.code == 2 and "the path is in working mode 1,1,1" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()


@pytest.mark.parametrize("value, message", [("d5=1", "unknown key 'd5'"), ("d1=abc", "d1: must be a number"),
                                            ("l=-1", "l: must be positive"), ("d1", "KEY=VALUE")])
def test_bad_robot_names_the_key(tmp_path, capsys, value, message):
    with pytest.raises(SystemExit) as exc:
        main(["workspace", "--mode", "2", "--robot", value, "--n", "60", "--out", str(tmp_path / "x.png")])
    assert exc.value.code == 2 and message in capsys.readouterr().err


def test_other_robot_from_robot_and_scenario_agree(tmp_path, capsys):
    import json

    args = ["workspace", "--mode", "2", "--n", "100", "--json", "--out"]
    assert main(args + [str(tmp_path / "a.png"), "--robot", "d1=0.6,d2=1.2,d3=0.12,d4=0.08,l=1.1"]) == 0
    a = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert main(args + [str(tmp_path / "b.png"), "--scenario", str(SCENARIOS / "other-robot.yaml")]) == 0
    b = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert main(args + [str(tmp_path / "c.png")]) == 0
    c = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert a["model"] == b["model"] == "custom" and a["areas"] == b["areas"]
    assert a["areas"] != c["areas"]
