"""Scenario limits that shape the motion, end to end through `mmpr-plan` with the real
planner: an active stroke per actuator and active pose bounds are kept by the written CSV,
the MoveIt-style scaling factors scale the velocity and acceleration peaks (not the jerk)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mmpr import plan as cli
from planner.edge.scenario import Scenario
from planner.model.trajectory import Trajectory
from planner.edge.writers import read_csv
from cli_helpers import verify_csv

L = 1.0  # the paper's leg length: length tolerances below are fractions of it
CLOSE = 1e-3 * L  # an active bound is reached to within this
KEPT = 1e-8 * L  # and never crossed by more than this (the verifier's position tolerance)

MODE2 = """\
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
goal: {mode: 2, pose: {x: -0.1, y: 0.3, alpha: -0.3}}
"""
MODE2_TO_4 = """\
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
goal: {mode: 4, pose: {y: 0.3, z: 0.2, alpha: -0.1}}
"""


def planned(tmp_path: Path, name: str, text: str) -> Trajectory:
    """Plan a scenario with the CLI; the CSV re-verified from the file alone."""
    scen = tmp_path / f"{name}.yaml"
    scen.write_text(text)
    csv = tmp_path / f"{name}.csv"
    assert cli.main([str(scen), "-o", str(csv), "-q"]) == 0
    verify_csv(csv, Scenario.from_yaml(scen))
    return read_csv(csv)


def test_active_stroke_of_one_actuator_is_kept(tmp_path: Path):
    free = planned(tmp_path, "free", MODE2_TO_4)
    ends, dip = free.rho[[0, -1], 2].min(), free.rho[:, 2].min()
    # At the home switch actuator 3 dips below both its end positions; a stroke of its own
    # between the dip and the ends must be reached there (the other two keep a wide stroke).
    assert dip < ends - 5e-3 * L
    lo = float(dip + 0.2 * (ends - dip))
    text = MODE2_TO_4.replace("max_jerk: 50.0}", f"max_jerk: 50.0, stroke: [[-3, 3], [-3, 3], [{lo!r}, 3]]}}")
    tr = planned(tmp_path, "stroke", text)
    assert free.rho[:, 2].min() < lo - 1e-3 * L  # active: the free motion would leave it
    assert tr.rho[:, 2].min() >= lo - KEPT
    # (the planner keeps it by another switch height rather than by running along it: the
    # switch height minimises the legs' jerk-limited bound among the heights that keep it)


def test_active_pose_bound_is_kept(tmp_path: Path):
    free = planned(tmp_path, "free", MODE2_TO_4)
    ends, dip = free.pose[[0, -1], 1].min(), free.pose[:, 1].min()
    # The home switch sits below both stops' y: a bound between them is reached there.
    assert dip < ends - 5e-3 * L
    lo = float(ends - 0.65 * (ends - dip))
    tr = planned(tmp_path, "bounded", MODE2_TO_4 + f"pose_bounds: {{y: [{lo!r}, 3.0]}}\n")
    assert tr.pose[:, 1].min() >= lo - KEPT
    assert tr.pose[:, 1].min() <= lo + CLOSE, "the bound is not active: the test shows nothing"


def test_scaling_factors_scale_velocity_and_acceleration_peaks_not_jerk(tmp_path: Path):
    free = planned(tmp_path, "free", MODE2)
    vmax, amax, jmax = 1.0, 5.0, 50.0
    # the time-optimal free motion reaches every limit: a scaled limit must show in the peaks
    assert np.abs(free.v).max() == pytest.approx(vmax, rel=1e-6)
    assert np.abs(free.a).max() == pytest.approx(amax, rel=1e-3)
    slow = planned(tmp_path, "slow", MODE2 + "velocity_scaling: 0.5\nacceleration_scaling: 0.25\n")
    assert np.abs(slow.v).max() == pytest.approx(0.5 * vmax, rel=1e-6)
    assert np.abs(slow.a).max() == pytest.approx(0.25 * amax, rel=1e-3)
    # MoveIt's convention leaves the jerk limit alone: the slow motion still uses it
    assert 0.5 * jmax < np.abs(slow.j).max() <= jmax * (1 + 1e-9)
    assert slow.duration > free.duration


def test_too_many_rows_even_for_the_fastest_motion_is_refused_before_planning(tmp_path, monkeypatch, capsys):
    """output.dt so fine that the least duration the stops allow already exceeds MAX_ROWS: exit 2
    naming output.dt, and plan() is never called."""
    import planner

    from cli_helpers import SCENARIOS

    text = (SCENARIOS / "tour-all-modes.yaml").read_text()
    assert "output:" not in text
    scn = tmp_path / "fine.yaml"
    scn.write_text(text + "\noutput: {dt: 1.0e-6}\n")
    calls = []
    monkeypatch.setattr(planner, "plan", lambda *a, **k: calls.append(a))
    code = cli.main([str(scn), "-o", str(tmp_path / "fine.csv")])
    err = capsys.readouterr().err
    assert code == 2 and "output.dt" in err and not calls, err
    assert not (tmp_path / "fine.csv").exists()
