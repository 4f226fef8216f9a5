"""Bad input: each case exits 2 before planning, names the field, prints no traceback,
writes no file, leaves an existing output untouched. Most run in-process via `main(argv)`;
a few as real subprocesses of the console script."""

from __future__ import annotations

import copy
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import planner
from planner import cli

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
    from test_cli_helpers import VALID_YAML  # the stand-in planner's motion fits this request
    for name in ("s.yaml", "t.yaml"):
        (tmp_path / name).write_text(VALID_YAML)
    assert cli.main(["s.yaml", "t.yaml", "-o", "run.v2/", "-q"]) == 0
    assert sorted(p.name for p in (tmp_path / "run.v2").iterdir()) == ["s.csv", "t.csv"]


@pytest.fixture
def fake_plan(monkeypatch):
    from test_cli_helpers import fake_planner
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


def test_version_is_the_installed_distributions(capsys):
    import tomllib
    from importlib.metadata import version
    assert cli.main(["--version"]) == 0
    out = capsys.readouterr().out.strip()
    project = tomllib.loads((Path(__file__).resolve().parents[1] / "pyproject.toml").read_text())["project"]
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
    from planner.scenario import format_loc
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


# -- a few real subprocesses of the console script -----------------------------------------------------
SCRIPT = Path(sys.executable).with_name("mmpr-plan")


def _subprocess(args, cwd):
    return subprocess.run([str(SCRIPT), *args], cwd=cwd, capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize("name", ["missing-goal-alpha", "yaml-syntax", "alpha-degrees"])
def test_console_script_exits_2(tmp_path, name):
    text, field = next((c[1], c[2]) for c in CASES if c[0] == name)
    (tmp_path / "s.yaml").write_text(text)
    (tmp_path / "s.csv").write_text("existing")
    proc = _subprocess(["s.yaml"], tmp_path)
    assert proc.returncode == 2
    assert field in proc.stderr and "Traceback" not in proc.stderr and proc.stdout == ""
    assert (tmp_path / "s.csv").read_text() == "existing"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.csv", "s.yaml"]


def test_console_script_usage_error(tmp_path):
    proc = _subprocess(["--jobs", "0", "x.yaml"], tmp_path)
    assert proc.returncode == 2 and "usage:" in proc.stderr and "Traceback" not in proc.stderr
