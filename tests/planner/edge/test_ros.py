"""`mmpr-plan --ros DIR`: the ROS 2 files parse, their limits are the scenario's, their
trajectories are the CSV's rows and their tolerances follow the plan's."""

from __future__ import annotations


import numpy as np
import pytest
import yaml

from mmpr import plan as cli
from planner.edge.csv_file import read_csv
from planner.edge.ros import POSITION_TOLERANCE

SCENARIO = """name: ros
robot: {l: 1.2, d2: 1.1}
limits:
  max_velocity: [1.0, 0.9, 0.8]
  max_acceleration: 5.0
  max_jerk: 50.0
  stroke: [[-3, 3], [-2.5, 2.5], [-2, 3]]
  max_force: [100, 200, 300]
velocity_scaling: 0.5
transitions: {policy: home, dwell: 0.4}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.1}}
goal: {mode: 1, pose: {x: -0.05, y: 0.1, z: 0.05}}
"""


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    d = tmp_path_factory.mktemp("ros")
    scn = d / "ros.yaml"
    scn.write_text(SCENARIO)
    assert cli.main([str(scn), "-o", str(d / "ros.csv"), "--ros", str(d / "out"), "-q",
                     "--report", str(d / "ros.json")]) == 0
    return d


def test_joint_limits_are_the_scenarios(written):
    doc = yaml.safe_load((written / "out" / "ros.joint_limits.yaml").read_text())
    assert doc["default_velocity_scaling_factor"] == 0.5 and doc["default_acceleration_scaling_factor"] == 1.0
    lim = doc["joint_limits"]
    assert list(lim) == ["rho1", "rho2", "rho3"]
    for i, (v, lo, hi, f) in enumerate(zip([1.0, 0.9, 0.8], [-3, -2.5, -2], [3, 2.5, 3], [100, 200, 300])):
        j = lim[f"rho{i + 1}"]
        assert all(j[k] is True for k in ("has_position_limits", "has_velocity_limits", "has_acceleration_limits",
                                          "has_jerk_limits", "has_effort_limits"))
        assert (j["max_velocity"], j["max_acceleration"], j["max_jerk"]) == (v, 5.0, 50.0)  # unscaled
        assert (j["min_position"], j["max_position"], j["max_effort"]) == (lo, hi, f)


def test_each_segment_is_a_trajectory_with_its_constraints(written):
    traj = read_csv(written / "ros.csv")
    files = sorted((written / "out").glob("ros.segment*.yaml"))
    assert len(files) == int(traj.segment.max()) + 1 >= 2
    tol = POSITION_TOLERANCE * 1.2
    rows = 0
    for k, path in enumerate(files):
        doc = yaml.safe_load(path.read_text())
        assert doc["index"] == k and doc["mode"] in (1, 2)
        c = doc["constraints"]
        assert c["goal_time"] == pytest.approx(0.2) and c["stopped_velocity_tolerance"] == pytest.approx(tol / 0.2)
        assert all(c[f"rho{i}"] == {"trajectory": pytest.approx(tol), "goal": pytest.approx(tol)} for i in (1, 2, 3))
        assert [g["name"] for g in doc["goal_tolerance"]] == ["rho1", "rho2", "rho3"]
        assert doc["goal_time_tolerance"] == {"sec": 0, "nanosec": 200_000_000}
        pts = doc["trajectory"]["points"]
        t0 = doc["t_start"]["sec"] + doc["t_start"]["nanosec"] * 1e-9
        first = int(round(t0 / 1e-3))
        got = np.array([p["positions"] for p in pts])
        np.testing.assert_array_equal(got, traj.rho[first:first + len(pts)])  # exactly the CSV's rows
        assert np.abs(got[-1] - got[0]).max() > 0  # it moves
        rows += len(pts)
    assert rows >= len(traj) - 400  # every row but the dwells' (0.4 s)


def test_the_readme_names_the_switch_events_of_the_report(written):
    import json
    report = json.loads((written / "ros.json").read_text())
    text = (written / "out" / "ros.README.md").read_text()
    assert len(report["switches"]) == 1
    sw = report["switches"][0]
    assert f"mode {sw['from_mode']} -> {sw['to_mode']}: at rest from t_stop = {sw['t_stop']:.6f} s" in text


def test_ros_refuses_a_file(tmp_path, capsys):
    scn = tmp_path / "s.yaml"
    scn.write_text(SCENARIO)
    (tmp_path / "f").write_text("x")
    assert cli.main([str(scn), "-o", str(tmp_path / "s.csv"), "--ros", str(tmp_path / "f")]) == 2
    assert "--ros" in capsys.readouterr().err and not (tmp_path / "s.csv").exists()


def test_no_force_limit_means_no_effort_limit(tmp_path):
    from planner.edge.ros import joint_limits_yaml_bytes
    from planner.edge.scenario import Scenario
    s = Scenario.from_text(SCENARIO.replace("  max_force: [100, 200, 300]\n", "").replace(
        "  stroke: [[-3, 3], [-2.5, 2.5], [-2, 3]]\n", ""))
    doc = yaml.safe_load(joint_limits_yaml_bytes(s.limits))
    assert all(j["has_effort_limits"] is False and j["has_position_limits"] is False and "max_effort" not in j
               for j in doc["joint_limits"].values())


def test_joint_limits_of_the_librarys_limits_are_the_same():
    from planner.edge.ros import joint_limits_yaml_bytes
    from planner.edge.scenario import Scenario
    s = Scenario.from_text(SCENARIO)
    spec = yaml.safe_load(joint_limits_yaml_bytes(s.limits, max_force=s.limits.max_force))
    lim = s.to_limits()  # the library's Limits: velocity scaled by 0.5 there
    from planner.model.problem import Limits
    unscaled = Limits(s.limits.max_velocity, lim.max_acceleration, lim.max_jerk, lim.stroke)
    assert yaml.safe_load(joint_limits_yaml_bytes(unscaled, max_force=s.limits.max_force)) == spec
