"""The replanning-loop example runs, and what it plays is one valid jerk-limited motion."""

from __future__ import annotations

import runpy
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from kinematics import Robot
from planner.checks.verification import verify_trajectory

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "replan_circle.py"


@pytest.mark.subprocess
def test_the_example_runs_and_writes_its_plot(tmp_path):
    png = tmp_path / "loop.png"
    done = subprocess.run([sys.executable, str(EXAMPLE), "--replans", "4", "--plot", str(png)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "largest jump at a junction" in done.stdout and png.stat().st_size > 10_000


def test_the_played_motion_is_continuous_and_keeps_the_margins():
    run = runpy.run_path(str(EXAMPLE))["run"]
    out = run(replans=6, period=0.01, plot=None)
    assert out["jumps"].max() <= 1e-9
    # the rows the controller played, across every replan, as one CSV: consistent with
    # |jerk| <= j_max from row to row, on one DK branch, inside the margins between rows
    check = verify_trajectory(Robot(), out["request"], out["trajectory"])
    assert check.ok, check.lines()
    assert np.abs(out["det_a"]).min() >= out["eps_a"]
