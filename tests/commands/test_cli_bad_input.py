"""Bad input: each case exits 2 before planning, names the field, prints no traceback,
writes no file, leaves an existing output untouched. Most run in-process via `main(argv)`;
a few as real subprocesses of the console script."""

from __future__ import annotations

import copy
import os
import re
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import planner
from mmpr import plan as cli

BASE: dict = {
    "name": "bad-input",
    "robot": {"d1": 0.5, "d2": 1.0, "d3": 0.1, "d4": 0.1, "l": 1.0},
    "working_mode": [1, 1, 1],
    "limits": {"max_velocity": 1.0, "max_acceleration": 5.0, "max_jerk": 50.0, "stroke": [-3.0, 3.0]},
    "margins": {"det_a": 0.01, "det_b": {1: 0.02}},
    "transitions": {"policy": "home", "dwell": 0.5},
    "objective": "time",
    "start": {"mode": 2, "pose": {"x": 0.1, "y": 0.0, "alpha": 0.2}},
    "goal": {"mode": 4, "pose": {"y": 0.3, "z": 0.2, "alpha": -0.1}},
    "waypoints": [{"mode": 1, "pose": {"x": 0.0, "y": 0.1, "z": 0.1}}],
    "output": {"dt": 0.001},
}

_DELETE = object()


def mutate(path: tuple, value) -> dict:
    """BASE with the value at `path` replaced (or deleted with _DELETE)."""
    data = copy.deepcopy(BASE)
    node = data
    for key in path[:-1]:
        node = node[key]
    if value is _DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


# (id, scenario text, the field path the message must name, a fragment of the message)
CASES: list[tuple[str, str, str, str]] = []


def case(name: str, data_or_text, field: str, fragment: str = "") -> None:
    text = data_or_text if isinstance(data_or_text, str) else yaml.safe_dump(data_or_text, sort_keys=False)
    CASES.append((name, text, field, fragment))


# missing required fields
case("missing-goal-alpha", mutate(("goal", "pose", "alpha"), _DELETE), "goal.pose.alpha: field required")
case("missing-start", mutate(("start",), _DELETE), "start: field required")
case("missing-goal", mutate(("goal",), _DELETE), "goal: field required")
case("missing-limits", mutate(("limits",), _DELETE), "limits: field required")
case("missing-max-jerk", mutate(("limits", "max_jerk"), _DELETE), "limits.max_jerk: field required")
case("missing-start-mode", mutate(("start", "mode"), _DELETE), "start.mode: field required")
case("missing-start-pose", mutate(("start", "pose"), _DELETE), "start.pose: field required")
case("missing-waypoint-z", mutate(("waypoints", 0, "pose", "z"), _DELETE), "waypoints[0].pose.z: field required")
# unknown keys
case("unknown-top", mutate(("nmae",), "x"), "nmae: unknown key", "did you mean 'name'")
case("unknown-robot", mutate(("robot", "d5"), 0.1), "robot.d5: unknown key")
case("unknown-limits", mutate(("limits", "max_speed"), 1.0), "limits.max_speed: unknown key")
case("unknown-transitions", mutate(("transitions", "mode"), "fast"), "transitions.mode: unknown key")
case("unknown-output", mutate(("output", "format"), "csv"), "output.format: unknown key")
case("unknown-stop", mutate(("goal", "speed"), 1), "goal.speed: unknown key")
case("pose-key-of-another-mode", mutate(("start", "pose", "z"), 0.0), "start.pose.z: unknown key",
     "mode 2 poses have x, y, alpha")
case("mode1-alpha", mutate(("waypoints", 0, "pose", "alpha"), 0.0), "waypoints[0].pose.alpha: unknown key")
# wrong types
case("mode-string", mutate(("start", "mode"), "two"), "start.mode", "must be one of 1, 2, 3, 4")
case("mode-bool", mutate(("start", "mode"), True), "start.mode", "must be one of 1, 2, 3, 4")
case("mode-float", mutate(("goal", "mode"), 2.5), "goal.mode", "must be one of 1, 2, 3, 4")
case("pose-string", mutate(("goal", "pose", "y"), "abc"), "goal.pose.y", "valid number")
case("pose-bool", mutate(("goal", "pose", "y"), False), "goal.pose.y", "valid number")
case("pose-list", mutate(("goal", "pose"), [0.3, 0.2, -0.1]), "goal.pose", "valid dictionary")
case("limit-string", mutate(("limits", "max_velocity"), "fast"), "limits.max_velocity", "a number or a list of 3")
case("limit-wrong-length", mutate(("limits", "max_acceleration"), [1, 2]), "limits.max_acceleration", "list of 2")
case("limits-not-mapping", mutate(("limits",), 5), "limits", "valid dictionary")
case("waypoints-not-list", mutate(("waypoints",), {"mode": 1}), "waypoints", "valid tuple")
case("name-number", mutate(("name",), 5), "name", "valid string")
case("working-mode-length", mutate(("working_mode",), [1, 1]), "working_mode", "")
case("margin-string", mutate(("margins", "det_a"), "small"), "margins.det_a", "a number (every mode) or a mapping")
# values out of their domain
case("mode-5", mutate(("goal", "mode"), 5), "goal.mode", "got 5")
case("alpha-degrees", mutate(("start", "pose", "alpha"), 30.0), "start.pose.alpha", "within [-pi, pi]")
case("pose-nan", mutate(("start", "pose", "x"), float("nan")), "start.pose.x", "finite")
case("pose-inf", mutate(("goal", "pose", "z"), float("inf")), "goal.pose.z", "finite")
case("negative-velocity", mutate(("limits", "max_velocity"), -1.0), "limits.max_velocity", "must be > 0")
case("zero-jerk", mutate(("limits", "max_jerk"), 0), "limits.max_jerk", "must be > 0")
case("negative-actuator-limit", mutate(("limits", "max_velocity"), [1, -1, 1]), "limits.max_velocity[1]", "greater than 0")
case("stroke-reversed", mutate(("limits", "stroke"), [3.0, -3.0]), "limits.stroke", "min < max")
case("stroke-three", mutate(("limits", "stroke"), [1, 2, 3]), "limits.stroke", "")
case("robot-zero", mutate(("robot", "l"), 0.0), "robot.l", "greater than 0")
case("robot-negative", mutate(("robot", "d1"), -0.5), "robot.d1", "greater than 0")
case("working-mode-zero", mutate(("working_mode",), [1, 0, 1]), "working_mode[1]", "must be 1 or -1")
case("margin-negative", mutate(("margins", "det_b"), -0.1), "margins.det_b", "must be >= 0")
case("margin-mode-key", mutate(("margins", "det_a"), {7: 0.1}), "margins.det_a[7]", "invalid key")
case("margin-value-negative", mutate(("margins", "det_b"), {2: -1}), "margins.det_b[2]", "greater than or equal to 0")
case("dwell-negative", mutate(("transitions", "dwell"), -0.5), "transitions.dwell", "greater than or equal to 0")
case("policy-unknown", mutate(("transitions", "policy"), "teleport"), "transitions.policy", "'home' or 'manifold'")
case("objective-unknown", mutate(("objective",), "fastest"), "objective", "'time' or 'smooth'")
case("dt-zero", mutate(("output", "dt"), 0.0), "output.dt", "greater than or equal to")
case("dt-huge", mutate(("output", "dt"), 10.0), "output.dt", "less than or equal to 1")
# stroke per actuator, scaling factors, pose bounds, unit
case("stroke-actuator-reversed", mutate(("limits", "stroke"), [[-1, 1], [2, 1], [-1, 1]]), "limits.stroke[1]",
     "min < max")
case("stroke-actuator-string", mutate(("limits", "stroke"), [[-1, 1], [-1, 1], [-1, "x"]]), "limits.stroke[2]",
     "numbers")
case("stroke-two-pairs", mutate(("limits", "stroke"), [[-1, 1], [-1, 1]]), "limits.stroke", "3 pairs")
case("stroke-four-pairs", mutate(("limits", "stroke"), [[-1, 1]] * 4), "limits.stroke", "3 pairs")
case("stroke-actuator-inf", mutate(("limits", "stroke"), [[-1, 1], [float("-inf"), 1], [-1, 1]]),
     "limits.stroke[1]", "finite")
case("velocity-scaling-zero", mutate(("velocity_scaling",), 0.0), "velocity_scaling", "(0, 1]")
case("velocity-scaling-above-one", mutate(("velocity_scaling",), 1.5), "velocity_scaling", "(0, 1]")
case("velocity-scaling-string", mutate(("velocity_scaling",), "half"), "velocity_scaling", "valid number")
case("acceleration-scaling-negative", mutate(("acceleration_scaling",), -0.5), "acceleration_scaling", "(0, 1]")
case("pose-bounds-reversed", mutate(("pose_bounds",), {"x": [0.5, -0.5]}), "pose_bounds.x", "min < max")
case("pose-bounds-scalar", mutate(("pose_bounds",), {"y": 0.5}), "pose_bounds.y", "expected [min, max]")
case("pose-bounds-alpha-degrees", mutate(("pose_bounds",), {"alpha": [-30, 30]}), "pose_bounds.alpha",
     "within [-pi, pi]")
case("pose-bounds-unknown", mutate(("pose_bounds",), {"beta": [0, 1]}), "pose_bounds.beta: unknown key")
case("pose-bounds-exclude-start", mutate(("pose_bounds",), {"x": [0.2, 0.5]}), "start.pose.x",
     "outside pose_bounds.x")
case("pose-bounds-exclude-locked", mutate(("pose_bounds",), {"z": [0.05, 0.5]}), "start.mode",
     "mode 2 holds z at 0")
case("pose-bounds-exclude-goal-alpha", mutate(("pose_bounds",), {"alpha": [0.0, 1.0]}), "goal.pose.alpha",
     "outside pose_bounds.alpha")
case("robot-unit-symbol", mutate(("robot", "unit"), "m$"), "robot.unit", "1 to 8 letters")
case("robot-unit-number", mutate(("robot", "unit"), 1), "robot.unit", "1 to 8 letters")
# files and YAML
case("yaml-syntax", "limits: {max_velocity: 1\nstart: [\n", "YAML syntax error", "line")
case("yaml-duplicate-key", yaml.safe_dump(BASE, sort_keys=False) + "goal: {mode: 1}\n",
     "duplicate key 'goal'", "line")
case("yaml-tab-indent", "limits:\n\tmax_velocity: 1\n", "YAML syntax error")
case("yaml-python-tag", "start: !!python/object/apply:os.system ['echo hi']\n", "YAML syntax error")
case("top-level-list", "- 1\n- 2\n", "expected a mapping of scenario keys")
case("top-level-scalar", "42\n", "expected a mapping of scenario keys")
case("empty-file", "", "the scenario is empty")
case("comments-only", "# nothing\n", "the scenario is empty")


def with_raw(path: tuple, raw: str) -> str:
    """BASE's YAML with the value at `path` written as the raw YAML text `raw`."""
    return yaml.safe_dump(mutate(path, "@@"), sort_keys=False).replace("'@@'", raw)


BIG_INT = int("9" * 400)
# fuzzing findings: tracebacks before (RecursionError, OverflowError, ValueError / KeyError from
# a YAML tag), or values so large that the planner overflowed or ran for minutes
case("yaml-nested-500-in-a-list", with_raw(("waypoints",), "[" * 500 + "]" * 500), "waypoints: nested more than 32",
     "line")
case("yaml-nested-500-in-a-pose", with_raw(("goal", "pose", "y"), "[" * 500 + "0.3" + "]" * 500),
     "goal.pose.y: nested more than 32")
case("yaml-nested-mappings", with_raw(("robot",), "{a: " * 100 + "1" + "}" * 100), "robot.a.a.a: nested more than")
case("yaml-recursive-alias", with_raw(("waypoints",), "&w [*w]"), "waypoints: the alias *w is inside its own anchor")
case("yaml-int-tag-on-a-float", with_raw(("goal", "pose", "y"), "!!int 1.5"), "goal.pose.y: cannot read '1.5' as !!int",
     "line")
case("yaml-bool-tag-on-a-number", with_raw(("goal", "pose", "y"), "!!bool 1"), "goal.pose.y: cannot read '1' as !!bool")
case("yaml-float-tag-on-a-word", with_raw(("start", "pose", "x"), "!!float abc"), "start.pose.x: cannot read 'abc'")
case("yaml-int-of-5000-digits", with_raw(("limits", "max_jerk"), "9" * 5000), "limits.max_jerk: cannot read")
case("yaml-timestamp-tag", with_raw(("name",), "!!timestamp 2020-13-45"), "name: cannot read")
case("dwell-a-million", mutate(("transitions", "dwell"), 1000000), "transitions.dwell", "less than or equal to 3600")
case("dwell-1e308", mutate(("transitions", "dwell"), 1e308), "transitions.dwell", "less than or equal to 3600")
case("dwell-400-digits", mutate(("transitions", "dwell"), BIG_INT), "transitions.dwell", "")
case("velocity-1e308", mutate(("limits", "max_velocity"), 1e308), "limits.max_velocity", "must be <= 1e+09")
case("jerk-1e308", mutate(("limits", "max_jerk"), 1e308), "limits.max_jerk", "must be <= 1e+09")
case("acceleration-per-actuator-1e308", mutate(("limits", "max_acceleration"), [5, 1e308, 5]),
     "limits.max_acceleration[1]", "less than or equal to 1000000000")
case("velocity-400-digits", mutate(("limits", "max_velocity"), BIG_INT), "limits.max_velocity", "must be <= 1e+09")
case("margin-400-digits", mutate(("margins", "det_a"), BIG_INT), "margins.det_a", "in the floats' range")
case("margin-mode-400-digits", mutate(("margins", "det_a"), {2: BIG_INT}), "margins.det_a[2]", "")
case("stroke-400-digits", mutate(("limits", "stroke"), [-3, BIG_INT]), "limits.stroke", "finite")
case("stroke-actuator-400-digits", mutate(("limits", "stroke"), [[-3, 3], [-BIG_INT, 3], [-3, 3]]),
     "limits.stroke[1]", "finite")
case("robot-l-1e308", mutate(("robot", "l"), 1e308), "robot: no kinematics model", "OverflowError")
case("pose-400-digits", mutate(("goal", "pose", "z"), BIG_INT), "goal.pose.z", "")
case("stroke-a-400-digit-scalar", mutate(("limits", "stroke"), BIG_INT), "limits.stroke", "expected [min, max]")
case("yaml-int-tag-on-a-float-in-a-limit", with_raw(("limits", "max_velocity"), "!!int 1.5"),
     "limits.max_velocity: cannot read '1.5' as !!int")
# a pose far beyond any reach overflowed in the kinematics (exit 3, "pose [inf, 0.0, 0.2]" and a RuntimeWarning)
case("start-x-1e308", mutate(("start", "pose", "x"), 1e308), "start.pose.x: 1e+308 is beyond any reach of this robot",
     "at most 1e+06 u")
case("goal-z-minus-1e308", mutate(("goal", "pose", "z"), -1e308), "goal.pose.z: -1e+308 is beyond any reach")
case("waypoint-x-1e300", mutate(("waypoints", 0, "pose", "x"), 1e300), "waypoints[0].pose.x: 1e+300 is beyond any reach")
# keys equal as values are one key (PyYAML kept the last silently: det_a[2] was 0.5); merge keys
case("yaml-duplicate-key-0x2", with_raw(("margins", "det_a"), "{2: 0.001, 0x2: 0.5}"),
     "margins.det_a: duplicate key '0x2': the same as the key '2'", "line")
case("yaml-duplicate-key-2.0", with_raw(("margins", "det_a"), "{2: 0.001, 2.0: 0.5}"),
     "margins.det_a: duplicate key '2.0': the same as the key '2'")
case("yaml-duplicate-key-plus-2", with_raw(("margins", "det_b"), "{+2: 0.001, 2: 0.5}"),
     "margins.det_b: duplicate key '2': the same as the key '+2'")
case("yaml-duplicate-key-true-and-1", with_raw(("margins", "det_a"), "{1: 0.001, true: 0.5}"),
     "margins.det_a: duplicate key 'true': the same as the key '1'")
case("yaml-duplicate-key-quoted", with_raw(("margins", "det_a"), "{'2': 0.001, 2: 0.5}"),
     "margins.det_a: duplicate key '2'")
case("yaml-duplicate-pose-key-quoted", with_raw(("goal", "pose"), "{y: 0.3, z: 0.2, alpha: -0.1, \"y\": 1}"),
     "goal.pose: duplicate key 'y'")
case("yaml-merge-key", with_raw(("goal",), "{<<: {mode: 4}, pose: {y: 0.3, z: 0.2, alpha: -0.1}}"),
     "goal: merge keys (<<) are not supported", "line")
case("yaml-merge-key-of-an-alias", "base: &b {mode: 4}\n" + with_raw(("goal",), "{<<: *b, pose: {y: 0.3, z: 0.2, alpha: -0.1}}"),
     "goal: merge keys (<<) are not supported")
case("yaml-merge-key-at-the-top", "<<: {objective: smooth}\n" + yaml.safe_dump(BASE, sort_keys=False),
     "case.yaml: invalid: merge keys (<<) are not supported")

case("pass-through-in-another-mode",
     mutate(("waypoints",), [{"mode": 1, "pose": {"x": 0.0, "y": 0.1, "z": 0.1}, "stop": False}]),
     "waypoints[0].stop", "mode of the stops around it")
case("pass-through-stop-not-a-bool",
     mutate(("waypoints",), [{"mode": 1, "pose": {"x": 0.0, "y": 0.1, "z": 0.1}, "stop": "no"}]),
     "waypoints[0].stop", "boolean")


@pytest.fixture
def no_planning(monkeypatch):
    """Any call of the planner fails the test: exit 2 must happen before planning."""
    def plan(robot, request):  # pragma: no cover - called only on a bug
        raise AssertionError("planned an invalid scenario")
    monkeypatch.setattr(planner, "plan", plan, raising=False)


def run_bad(tmp_path: Path, text: str, capsys, extra: list[str] | None = None) -> str:
    scen = tmp_path / "case.yaml"
    scen.write_text(text)
    out = tmp_path / "out.csv"
    out.write_text("existing output")
    before = sorted(p.name for p in tmp_path.iterdir())
    status = cli.main([str(scen), "-o", str(out), "--plot", str(tmp_path / "p.png"),
                       "--trajectory-yaml", str(tmp_path / "t.yaml"), *(extra or [])])
    captured = capsys.readouterr()
    assert status == 2, captured.err
    assert captured.out == ""
    assert "Traceback" not in captured.err
    assert out.read_text() == "existing output"
    assert sorted(p.name for p in tmp_path.iterdir()) == before
    return captured.err


@pytest.mark.parametrize("name, text, field, fragment", CASES, ids=[c[0] for c in CASES])
def test_bad_scenario_exits_2_naming_the_field(tmp_path, capsys, no_planning, name, text, field, fragment):
    err = run_bad(tmp_path, text, capsys)
    assert field in err
    assert fragment in err
    assert "case.yaml" in err          # the file is named too


def test_several_issues_are_all_reported(tmp_path, capsys, no_planning):
    data = mutate(("goal", "pose", "alpha"), _DELETE)
    data["limits"]["max_jerk"] = -1
    data["extra"] = 1
    err = run_bad(tmp_path, yaml.safe_dump(data), capsys)
    for field in ("goal.pose.alpha: field required", "limits.max_jerk", "extra: unknown key"):
        assert field in err


def test_missing_file(tmp_path, capsys, no_planning, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["nothere.yaml"]) == 2
    err = capsys.readouterr().err
    assert "nothere.yaml: invalid: cannot read the file" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_directory_as_scenario(tmp_path, capsys, no_planning):
    assert cli.main([str(tmp_path)]) == 2
    assert "cannot read the file" in capsys.readouterr().err


def test_unreadable_file(tmp_path, capsys, no_planning):
    p = tmp_path / "locked.yaml"
    p.write_text(yaml.safe_dump(BASE))
    os.chmod(p, 0)
    try:
        if os.access(p, os.R_OK):
            pytest.skip("running as a user that reads anything")
        assert cli.main([str(p), "-o", str(tmp_path / "o.csv")]) == 2
        assert "cannot read the file" in capsys.readouterr().err
    finally:
        os.chmod(p, 0o644)


def test_binary_file(tmp_path, capsys, no_planning):
    p = tmp_path / "bin.yaml"
    p.write_bytes(b"\xff\xfe\x00garbage")
    assert cli.main([str(p), "-o", str(tmp_path / "o.csv")]) == 2
    assert "not UTF-8" in capsys.readouterr().err


# -- usage errors -----------------------------------------------------------------------------------
USAGE = [
    ([], "the following arguments are required"),
    (["s.yaml", "-q", "-v"], "not allowed with argument"),
    (["s.yaml", "--jobs", "0"], "--jobs"),
    (["s.yaml", "--jobs", "many"], "--jobs"),
    (["s.yaml", "--frobnicate"], "unrecognized arguments"),
    (["s.yaml", "-o", "missing/dir/out.csv"], "-o: directory missing/dir does not exist"),
    (["s.yaml", "t.yaml", "-o", "file.csv"], "-o: file.csv is a file"),
    (["s.yaml", "sub/s.yaml"], "would both write"),
    (["s.yaml", "-o", "s.yaml"], "is an input scenario file"),
    (["s.yaml", "--plot", "x.csv", "-o", "x.csv"], "would both write"),
    (["s.yaml", "t.yaml", "-o", "new.csv"], "-o: new.csv names a file, but several scenarios need a directory"),
    (["s.yaml", "t.yaml", "--plot", "plots.png"], "--plot: plots.png names a file"),
    (["s.yaml", "t.yaml", "--trajectory-yaml", "sub/t.yaml.d"], "--trajectory-yaml: sub/t.yaml.d names a file"),
    # --scheduler is checked before anything connects (an empty one started a local cluster)
    (["s.yaml", "--scheduler", "foo"], "argument --scheduler: 'foo': no port; expected tcp://HOST:PORT"),
    (["s.yaml", "--scheduler", ""], "argument --scheduler: the address is empty"),
    (["s.yaml", "--scheduler", "http://x"], "argument --scheduler: 'http://x': unsupported protocol 'http://'"),
    (["s.yaml", "--scheduler", "inproc://x"], "'inproc://x': an inproc:// address names a scheduler inside one process"),
    (["s.yaml", "--scheduler", "tls://x"], "'tls://x': tls:// needs TLS certificates"),
    (["s.yaml", "--scheduler", "tcp://x:99999"], "the port '99999' is not a number from 1 to 65535"),
    (["s.yaml", "--scheduler", "tcp://:8786"], "'tcp://:8786': no host"),
    (["s.yaml", "--scheduler", "tcp://a b:8786"], "contains spaces"),
]


@pytest.mark.parametrize("argv, message", USAGE, ids=[" ".join(a) or "no-args" for a, _ in USAGE])
def test_usage_errors_exit_2(tmp_path, monkeypatch, capsys, no_planning, argv, message):
    monkeypatch.chdir(tmp_path)
    valid = yaml.safe_dump(BASE)
    (tmp_path / "s.yaml").write_text(valid)
    (tmp_path / "t.yaml").write_text(valid)
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "s.yaml").write_text(valid)
    (tmp_path / "file.csv").write_text("existing")
    before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and "usage:" in err
    assert {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()} == before
    assert sorted(p.name for p in tmp_path.rglob("*") if p.is_dir()) == ["sub"]  # no directory made


def test_trailing_slash_makes_a_directory_even_with_a_suffix(tmp_path, monkeypatch, fake_plan):
    monkeypatch.chdir(tmp_path)
    from cli_helpers import VALID_YAML  # the stand-in planner's motion fits this request
    for name in ("s.yaml", "t.yaml"):
        (tmp_path / name).write_text(VALID_YAML)
    assert cli.main(["s.yaml", "t.yaml", "-o", "run.v2/", "-q"]) == 0
    assert sorted(p.name for p in (tmp_path / "run.v2").iterdir()) == ["s.csv", "t.csv"]


@pytest.fixture
def fake_plan(monkeypatch):
    from cli_helpers import fake_planner
    monkeypatch.setattr(planner, "plan", fake_planner(), raising=False)


@pytest.mark.parametrize("option, name", [("-o", "o.csv"), ("--plot", "p.png"), ("--trajectory-yaml", "t.yaml")])
def test_read_only_output_is_refused_before_planning(tmp_path, monkeypatch, capsys, no_planning, option, name):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(BASE))
    target = tmp_path / name
    target.write_text("keep")
    os.chmod(target, 0o444)
    try:
        assert cli.main(["s.yaml", option, name]) == 2
        err = capsys.readouterr().err
        assert f"{name} is read-only" in err and "Traceback" not in err
        assert target.read_text() == "keep"
        assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["s.yaml", name])
    finally:
        os.chmod(target, 0o644)


OUTPUT_OPTIONS = [("-o", "o.csv"), ("--report", "r.json"), ("--plot", "p.png"), ("--trajectory-yaml", "t.yaml"),
                  ("--view", "v.html")]


@pytest.mark.parametrize("option, name", OUTPUT_OPTIONS)
def test_a_fifo_as_output_is_refused_and_left_alone(tmp_path, monkeypatch, capsys, no_planning, option, name):
    """The atomic rename would replace a FIFO (or, as root, /dev/null) with a regular file."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(BASE))
    os.mkfifo(tmp_path / name)
    assert cli.main(["s.yaml", option, name]) == 2
    err = capsys.readouterr().err
    assert f"{name} is a FIFO (named pipe), not a regular file" in err and "Traceback" not in err
    assert stat.S_ISFIFO(os.stat(tmp_path / name).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["s.yaml", name])


@pytest.mark.parametrize("option, suffix", [("-o", ".csv"), ("--report", ".json"), ("--view", ".html")])
def test_a_fifo_in_an_output_directory_is_refused(tmp_path, monkeypatch, capsys, no_planning, option, suffix):
    monkeypatch.chdir(tmp_path)
    for n in ("s", "t"):
        (tmp_path / f"{n}.yaml").write_text(yaml.safe_dump(BASE))
    (tmp_path / "out").mkdir()
    os.mkfifo(tmp_path / "out" / f"t{suffix}")
    assert cli.main(["s.yaml", "t.yaml", option, "out"]) == 2
    assert f"t{suffix} is a FIFO" in capsys.readouterr().err
    assert [p.name for p in (tmp_path / "out").iterdir()] == [f"t{suffix}"]
    assert stat.S_ISFIFO(os.stat(tmp_path / "out" / f"t{suffix}").st_mode)


def test_a_fifo_appearing_after_the_check_is_not_replaced(tmp_path, monkeypatch, capsys, fake_plan):
    """The writer checks again: a target made a FIFO while planning is refused (exit 2)."""
    monkeypatch.chdir(tmp_path)
    from cli_helpers import VALID_YAML
    (tmp_path / "s.yaml").write_text(VALID_YAML)
    real = cli._check_targets

    def then_a_fifo(jobs, inputs):
        real(jobs, inputs)
        os.mkfifo(tmp_path / "o.csv")
    monkeypatch.setattr(cli, "_check_targets", then_a_fifo)
    assert cli.main(["s.yaml", "-o", "o.csv", "--trajectory-yaml", "t.yaml"]) == 2
    err = capsys.readouterr().err
    assert "invalid output" in err and "o.csv: is a FIFO" in err and "Traceback" not in err
    assert stat.S_ISFIFO(os.stat(tmp_path / "o.csv").st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o.csv", "s.yaml"]


def test_version_is_the_installed_distributions(capsys):
    import tomllib
    from importlib.metadata import version
    assert cli.main(["--version"]) == 0
    out = capsys.readouterr().out.strip()
    project = tomllib.loads((Path(__file__).resolve().parents[2] / "pyproject.toml").read_text())["project"]
    assert out == f"mmpr-plan {version('mmpr')}" and version("mmpr") == project["version"]


# -- generated cases -------------------------------------------------------------------------------
def _paths(node, prefix=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield prefix + (k,)
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


ALL_PATHS = list(_paths(BASE))


def _get(data, path):
    for k in path:
        data = data[k]
    return data


LEAF_PATHS = [p for p in ALL_PATHS if isinstance(_get(BASE, p), (int, float)) and not isinstance(_get(BASE, p), bool)]
MAPPING_PATHS = [()] + [p for p in ALL_PATHS if isinstance(_get(BASE, p), dict)]
REQUIRED = [("limits",), ("start",), ("goal",), ("limits", "max_velocity"), ("limits", "max_acceleration"),
            ("limits", "max_jerk"), ("start", "mode"), ("start", "pose"), ("goal", "mode"), ("goal", "pose"),
            ("start", "pose", "x"), ("start", "pose", "y"), ("start", "pose", "alpha"),
            ("goal", "pose", "y"), ("goal", "pose", "z"), ("goal", "pose", "alpha"),
            ("waypoints", 0, "mode"), ("waypoints", 0, "pose"), ("waypoints", 0, "pose", "x")]

bad_values = st.one_of(
    st.text(alphabet="abcxyz!? ", min_size=1, max_size=6),
    st.just(True), st.just(None), st.just(float("nan")), st.just(float("-inf")),
    st.lists(st.just("q"), min_size=1, max_size=2), st.dictionaries(st.just("k"), st.just(1), min_size=1))
# every numeric field rejects these; a nested path must then be named in the message


def cli_format(path) -> str:
    from planner.edge.scenario import format_loc
    return format_loc(path)


FAST = settings(max_examples=25, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


@FAST
@given(path=st.sampled_from(LEAF_PATHS), value=bad_values)
def test_generated_bad_values(tmp_path, capsys, no_planning, path, value):
    data = mutate(path, value)
    err = run_bad(tmp_path, yaml.safe_dump(data, sort_keys=False), capsys)
    assert cli_format(path) in err


@FAST
@given(path=st.sampled_from(MAPPING_PATHS), key=st.text(alphabet="qwvbnm_", min_size=3, max_size=8))
def test_generated_unknown_keys(tmp_path, capsys, no_planning, path, key):
    data = copy.deepcopy(BASE)
    _get(data, path)[key] = 1
    err = run_bad(tmp_path, yaml.safe_dump(data, sort_keys=False), capsys)
    assert f"{cli_format(path + (key,))}: unknown key" in err


@FAST
@given(path=st.sampled_from(REQUIRED))
def test_generated_missing_fields(tmp_path, capsys, no_planning, path):
    err = run_bad(tmp_path, yaml.safe_dump(mutate(path, _DELETE), sort_keys=False), capsys)
    assert f"{cli_format(path)}: field required" in err


@FAST
@given(text=st.text(alphabet="{}[]:,-'\"\n #&*!|>", max_size=40))
def test_generated_garbage_never_crashes(tmp_path, capsys, no_planning, text):
    run_bad(tmp_path, text, capsys)


# -- hostile files: a prompt exit 2 -----------------------------------------------------------------
HANG_GUARD = 20.0
"""s: a generous bound that only catches a hang (each case takes well under a second here; before
the loader's bounds they ran for minutes or ended in a RecursionError)."""


def test_an_alias_bomb_is_refused_at_once():
    """Nine levels of nine aliases (9**9 strings expanded): refused after a few thousand values."""
    from planner.edge.scenario import Scenario, ScenarioError
    text = _alias_bomb() + yaml.safe_dump(BASE, sort_keys=False)
    t0 = time.perf_counter()
    with pytest.raises(ScenarioError, match="lol4: the document has more than 10000 values, aliases expanded"):
        Scenario.from_text(text, "case.yaml")
    assert time.perf_counter() - t0 < 1.0  # about 5 ms here


def _alias_bomb(levels: int = 9) -> str:
    """'Billion laughs': each anchor a list of 9 aliases of the previous one (9**levels strings)."""
    lines = ["lol0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for i in range(1, levels):
        lines.append(f"lol{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9) + "]")
    return "\n".join(lines) + "\n"


def _pose_list(n: int) -> str:
    return with_raw(("goal", "pose", "y"), "[" + ", ".join(["0.3"] * n) + "]")


HOSTILE = [
    # (id, the file's text (built lazily), what the message must say)
    ("a-pose-of-a-million-numbers", lambda: _pose_list(10**6), "case.yaml: invalid: the file is too large"),
    ("a-pose-of-100k-numbers-under-1-MiB", lambda: _pose_list(10**5),
     "goal.pose.y: the document has more than 10000 values"),
    ("alias-bomb-nine-levels", lambda: _alias_bomb() + yaml.safe_dump(BASE, sort_keys=False), "aliases expanded"),
    ("alias-bomb-used-in-a-field", lambda: _alias_bomb() + with_raw(("waypoints",), "*l8"), "aliases expanded"),
    ("nested-500-deep", lambda: with_raw(("waypoints",), "[" * 500 + "]" * 500), "waypoints: nested more than 32"),
    ("nested-100k-deep", lambda: with_raw(("goal", "pose", "y"), "[" * 10**5 + "]" * 10**5),
     "goal.pose.y: nested more than 32"),
    ("a-long-chain-of-aliases", lambda: "".join(f"c{i}: &c{i} [{'*c' + str(i - 1) if i else 0}]\n" for i in range(2000))
     + yaml.safe_dump(BASE, sort_keys=False), "nested more than 32"),
    ("two-MiB-of-comments", lambda: yaml.safe_dump(BASE) + ("#" * 99 + "\n") * 21000, "the file is too large"),
]


@pytest.mark.parametrize("name, make, message", HOSTILE, ids=[h[0] for h in HOSTILE])
def test_hostile_files_exit_2_promptly(tmp_path, capsys, no_planning, name, make, message):
    t0 = time.monotonic()
    err = run_bad(tmp_path, make(), capsys)
    assert time.monotonic() - t0 < HANG_GUARD
    assert message in err and "case.yaml" in err


SWITCH_DWELL_3600 = """\
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {dwell: 3600}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
goal: {mode: 4, pose: {y: 0.3, z: 0.2, alpha: -0.1}}
"""


def test_a_motion_of_too_many_rows_exits_2_naming_output_dt_before_sampling(tmp_path, capsys, monkeypatch):
    """An hour's dwell at the switch at output.dt = 1 ms: 3.6e6 rows, more than MAX_ROWS. Found
    once the plan knows its duration, before a row is sampled (sampling would fail the test)."""
    from planner.pipeline import Plan

    def no_sampling(self, dt=None):  # pragma: no cover - called only on a bug
        raise AssertionError("sampled a trajectory beyond the row limit")
    monkeypatch.setattr(Plan, "trajectory", no_sampling)
    monkeypatch.setattr(Plan, "output", no_sampling)
    t0 = time.monotonic()
    err = run_bad(tmp_path, SWITCH_DWELL_3600, capsys)
    assert time.monotonic() - t0 < HANG_GUARD
    assert re.search(r"case\.yaml: invalid: output\.dt: the motion lasts 36\d\d\.\d+ s: sampled every 0\.001 s "
                     r"that is 3,6\d\d,\d{3} rows, more than the limit of 2,000,000", err), err
    assert "make output.dt at least 0.0019 s" in err


def test_the_row_limit_applies_to_the_stopped_motion(tmp_path, capsys):
    """--stop-at before the switch: the motion written is the short stopped one, within the limit."""
    scen = tmp_path / "s.yaml"
    scen.write_text(SWITCH_DWELL_3600)
    out = tmp_path / "s.csv"
    assert cli.main([str(scen), "-o", str(out), "-q", "--stop-at", "0.2"]) == 0, capsys.readouterr().err
    assert 100 < len(out.read_text().splitlines()) < 2000


@pytest.mark.parametrize("value", ["-1", "-0.001", "inf", "-inf", "nan", "1e400", "soon"])
def test_stop_at_outside_the_times_exits_2_naming_it(tmp_path, capsys, no_planning, value):
    err = run_bad(tmp_path, yaml.safe_dump(BASE), capsys, [f"--stop-at={value}"])
    assert "--stop-at" in err and "must be a time >= 0 s" in err and "usage:" in err


# -- a few real subprocesses of the console script -----------------------------------------------------
SCRIPT = Path(sys.executable).with_name("mmpr-plan")


def _subprocess(args, cwd):
    return subprocess.run([str(SCRIPT), *args], cwd=cwd, capture_output=True, text=True, timeout=60)


@pytest.mark.subprocess
@pytest.mark.parametrize("name", ["missing-goal-alpha", "yaml-syntax", "alpha-degrees", "yaml-nested-500-in-a-list",
                                  "yaml-int-tag-on-a-float", "jerk-1e308"])
def test_console_script_exits_2(tmp_path, name):
    text, field = next((c[1], c[2]) for c in CASES if c[0] == name)
    (tmp_path / "s.yaml").write_text(text)
    (tmp_path / "s.csv").write_text("existing")
    proc = _subprocess(["s.yaml"], tmp_path)
    assert proc.returncode == 2
    assert field in proc.stderr and "Traceback" not in proc.stderr and proc.stdout == ""
    assert (tmp_path / "s.csv").read_text() == "existing"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.csv", "s.yaml"]


@pytest.mark.subprocess
def test_console_script_usage_error(tmp_path):
    proc = _subprocess(["--jobs", "0", "x.yaml"], tmp_path)
    assert proc.returncode == 2 and "usage:" in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.subprocess
@pytest.mark.parametrize("script", ["mmpr-plan", "mmpr-verify"])
def test_an_unknown_kernels_choice_exits_2_naming_the_variable(tmp_path, script):
    (tmp_path / "s.yaml").write_text("not read")
    proc = subprocess.run([str(SCRIPT.with_name(script)), "s.yaml", *(["s.csv"] if script == "mmpr-verify" else [])],
                          cwd=tmp_path, capture_output=True, text=True, timeout=60,
                          env={**os.environ, "MMPR_KERNELS": "fortran"})
    assert proc.returncode == 2 and "MMPR_KERNELS" in proc.stderr and "fortran" in proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]
