"""Scenario schema: parsing, defaults, margins semantics, request building, shipped files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from kinematics import Mode, Robot
from planner.model.problem import DEFAULT_DET_A_MARGIN, DEFAULT_DET_B_MARGIN
from planner.edge.scenario import Scenario, ScenarioError, format_loc, load_yaml
from cli_helpers import SCENARIOS, VALID_YAML

SHIPPED = sorted(SCENARIOS.glob("*.yaml"))
INFEASIBLE = sorted((SCENARIOS / "infeasible").glob("*.yaml"))


def issues(text: str) -> list[tuple[str, str]]:
    with pytest.raises(ScenarioError) as info:
        Scenario.from_text(text, "x.yaml")
    return list(info.value.issues)


def test_minimal_scenario_gets_documented_defaults():
    s = Scenario.from_text(VALID_YAML)
    robot, req = s.to_request()
    assert robot == Robot()
    assert req.working_mode == (1, 1, 1)
    assert req.transitions.policy == "home" and req.transitions.dwell == 0.5
    assert req.objective == "time"
    assert s.output.dt == 0.001
    assert req.margins.det_a == DEFAULT_DET_A_MARGIN
    assert req.margins.det_b == DEFAULT_DET_B_MARGIN
    assert req.waypoints == ()
    np.testing.assert_array_equal(req.limits.max_velocity, [1.0, 1.0, 1.0])
    assert req.limits.stroke is None


def test_pose_values_in_the_modes_coordinate_order():
    text = VALID_YAML.replace("{mode: 1, pose: {x: 0.1, y: 0.1, z: 0.05}}",
                              "{mode: 4, pose: {alpha: -0.1, z: 0.2, y: 0.3}}")
    _, req = Scenario.from_text(text).to_request()
    assert req.goal.mode == Mode.PLANAR_YZ
    np.testing.assert_array_equal(req.goal.pose, [0.3, 0.2, -0.1])   # (y, z, alpha)
    np.testing.assert_array_equal(req.start.pose, [0.1, 0.0, 0.2])   # (x, y, alpha)


def test_scalar_margin_applies_to_every_mode_mapping_overrides_listed_modes_only():
    s = Scenario.from_text(VALID_YAML + "margins: {det_a: 0.03, det_b: {2: 0.2, 4: 0.0}}\n")
    m = s.to_margins()
    assert m.det_a == {mode: 0.03 for mode in Mode}
    assert m.det_b[Mode(2)] == 0.2 and m.det_b[Mode(4)] == 0.0
    assert m.det_b[Mode(1)] == DEFAULT_DET_B_MARGIN[Mode(1)]
    assert m.det_b[Mode(3)] == DEFAULT_DET_B_MARGIN[Mode(3)]
    only_a = Scenario.from_text(VALID_YAML + "margins: {det_a: {1: 0.2}}\n").to_margins()
    assert only_a.det_a[Mode(1)] == 0.2 and only_a.det_a[Mode(2)] == DEFAULT_DET_A_MARGIN[Mode(2)]
    assert only_a.det_b == DEFAULT_DET_B_MARGIN


def test_per_actuator_limits_and_stroke():
    text = VALID_YAML.replace(
        "limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}",
        "limits: {max_velocity: [1, 2, 3], max_acceleration: 5, max_jerk: 50.0, stroke: [-3, 3]}")
    _, req = Scenario.from_text(text).to_request()
    np.testing.assert_array_equal(req.limits.max_velocity, [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(req.limits.max_acceleration, [5.0, 5.0, 5.0])
    lo, hi = req.limits.stroke
    np.testing.assert_array_equal(lo, [-3.0, -3.0, -3.0])
    np.testing.assert_array_equal(hi, [3.0, 3.0, 3.0])


def test_full_example_of_the_issue_parses():
    text = (SCENARIOS / "mode2-to-mode4.yaml").read_text()
    s = Scenario.from_text(text)
    assert s.name == "mode2-to-mode4"
    _, req = s.to_request()
    assert req.margins.det_a[Mode(2)] == 0.005 and req.margins.det_b[Mode(3)] == 0.01


def test_waypoints_keep_their_order():
    text = VALID_YAML + ("waypoints:\n"
                         "  - {mode: 3, pose: {x: 0.0, y: 0.1, alpha: 0.1}}\n"
                         "  - {mode: 1, pose: {x: 0.0, y: 0.2, z: 0.0}}\n")
    _, req = Scenario.from_text(text).to_request()
    assert [int(w.mode) for w in req.waypoints] == [3, 1]
    assert [int(w.mode) for w in req.stops] == [2, 3, 1, 1]


def test_yaml_12_exponents_are_numbers_and_duplicates_are_errors():
    assert load_yaml("dt: 1e-3") == {"dt": 0.001}
    assert load_yaml("dt: -2E+2") == {"dt": -200.0}
    assert load_yaml("v: 1e3x") == {"v": "1e3x"}
    s = Scenario.from_text(VALID_YAML + "output: {dt: 1e-3}\n")
    assert s.output.dt == 0.001
    [(path, msg)] = issues(VALID_YAML + "name: again\n")
    assert path == "" and "duplicate key 'name'" in msg and "line 5" in msg


def test_loader_is_safe():
    [(_, msg)] = issues(VALID_YAML + "evil: !!python/object/apply:os.system ['true']\n")
    assert "YAML syntax error" in msg


def test_stem_source_and_display_name(tmp_path: Path):
    p = tmp_path / "my-case.yaml"
    p.write_text(VALID_YAML.replace("name: helper\n", ""))
    s = Scenario.from_yaml(p)
    assert s.stem == "my-case" and s.source == p and s.display_name == "my-case"
    assert Scenario.from_text(VALID_YAML).stem == "helper"


def test_scenario_pickles_with_its_source(tmp_path: Path):
    import pickle
    p = tmp_path / "a.yaml"
    p.write_text(VALID_YAML)
    s = pickle.loads(pickle.dumps(Scenario.from_yaml(p)))
    assert s.source == p and s.stem == "a"


def test_error_message_format():
    err = ScenarioError([("goal.pose.alpha", "field required"), ("", "bad file")], "s.yaml")
    assert str(err) == "s.yaml: goal.pose.alpha: field required\ns.yaml: bad file"
    assert format_loc(("waypoints", 2, "pose", "x")) == "waypoints[2].pose.x"
    assert issues(VALID_YAML.replace(", z: 0.05", "")) == [("goal.pose.z", "field required")]


def test_robot_domain_errors_name_the_field():
    # Robot rejects what the schema lets through only in odd cases; the schema catches these
    [(path, msg)] = issues(VALID_YAML + "robot: {d1: -0.5}\n")
    assert path == "robot.d1" and "greater than 0" in msg


# -- shipped scenarios -----------------------------------------------------------------------------
def test_enough_scenarios_are_shipped_each_with_a_comment():
    assert len(SHIPPED) >= 12
    assert len(INFEASIBLE) >= 3
    for path in SHIPPED + INFEASIBLE:
        first = path.read_text().lstrip().splitlines()[0]
        assert first.startswith("#"), f"{path.name}: starts without a comment saying what it shows"


def test_shipped_scenarios_cover_the_issue():
    scen = [Scenario.from_yaml(p) for p in SHIPPED]
    stops = [(int(s.start.mode), int(s.goal.mode)) for s in scen]
    for m in (1, 2, 3, 4):
        assert (m, m) in stops, f"no move inside mode {m}"
        assert any(a == m and b != m for a, b in stops), f"mode {m} never starts a cross-mode plan"
        assert any(b == m and a != m for a, b in stops), f"mode {m} never ends a cross-mode plan"
    tours = [s for s in scen if {int(s.start.mode), int(s.goal.mode),
                                 *(int(w.mode) for w in s.waypoints)} == {1, 2, 3, 4}]
    assert tours and any(s.waypoints for s in tours)
    assert any(s.robot.model_dump() != Scenario.model_fields["robot"].default_factory().model_dump()
               for s in scen)
    assert sum(s.transitions.policy == "manifold" for s in scen) >= 2
    assert any(s.objective == "smooth" for s in scen)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_scenario_stops_are_reachable_and_clear_of_singularities(path: Path):
    """Every start, waypoint and goal: finite IK in the working mode, |det A| and |det B|
    above the margins (with room: x1.1), and inside the stroke."""
    s = Scenario.from_yaml(path)
    robot, req = s.to_request()
    for wp in req.stops:
        rho = robot.ik(wp.mode, wp.pose, req.working_mode)
        assert np.all(np.isfinite(rho)), f"{path.name}: {wp} unreachable"
        da, db = robot.margins(wp.mode, wp.pose, rho)
        assert da >= 1.1 * req.margins.det_a[wp.mode], f"{path.name}: |det A| = {da} at {wp}"
        assert db >= 1.1 * req.margins.det_b[wp.mode], f"{path.name}: |det B| = {db} at {wp}"
        lo, hi = req.limits.stroke_bounds()  # +-inf without a stroke
        assert np.all(lo <= rho) and np.all(rho <= hi), f"{path.name}: rho = {rho} outside the stroke"


def _aspect(robot, wp, wm):
    rho = robot.ik(wp.mode, wp.pose, wm)
    return tuple(robot.aspect_signs(wp.mode, wp.pose, rho))


def test_aspect_change_scenarios_really_change_aspect():
    for name in ("aspect-change-mode2", "aspect-change-mode4"):
        robot, req = Scenario.from_yaml(SCENARIOS / f"{name}.yaml").to_request()
        assert req.start.mode == req.goal.mode and req.transitions.policy == "manifold"
        assert _aspect(robot, req.start, req.working_mode) != _aspect(robot, req.goal, req.working_mode)
    _, req = Scenario.from_yaml(SCENARIOS / "aspect-change-mode2.yaml").to_request()
    assert req.start.pose[0] > -9 / 40 > req.goal.pose[0]


def test_straight_line_scenario_crosses_a_singularity_between_same_aspect_stops():
    robot, req = Scenario.from_yaml(SCENARIOS / "straight-line-singular.yaml").to_request()
    mode, wm = req.start.mode, req.working_mode
    assert req.goal.mode == mode
    assert _aspect(robot, req.start, wm) == _aspect(robot, req.goal, wm)
    s = np.linspace(0, 1, 201)[:, None]
    line = req.start.pose + s * (req.goal.pose - req.start.pose)
    rho = robot.ik(mode, line, wm)
    det_a = robot.det_a(mode, line, rho)
    assert np.all(np.isfinite(det_a)) and np.any(np.sign(det_a) != np.sign(det_a[0]))


def test_tight_margin_scenario_is_tight():
    robot, req = Scenario.from_yaml(SCENARIOS / "tight-margin.yaml").to_request()
    rho = robot.ik(req.goal.mode, req.goal.pose, req.working_mode)
    da, _ = robot.margins(req.goal.mode, req.goal.pose, rho)
    margin = req.margins.det_a[req.goal.mode]
    assert margin > DEFAULT_DET_A_MARGIN[req.goal.mode] and da < 1.5 * margin


@pytest.mark.parametrize("path", INFEASIBLE, ids=lambda p: p.stem)
def test_infeasible_scenarios_are_valid_input(path: Path):
    Scenario.from_yaml(path).to_request()  # they must exit 3, not 2


def test_scenario_files_are_plain_yaml():
    """Any YAML 1.1 reader gets the same scenario: no file relies on our reading of 1e-3 or
    on a duplicate key."""
    for path in SHIPPED + INFEASIBLE:
        plain = Scenario.from_data(yaml.safe_load(path.read_text()))
        assert plain.model_dump() == Scenario.from_yaml(path).model_dump(), path.name


def test_documented_margin_defaults_match_the_planners():
    import planner.edge.scenario as mod
    from planner.model.problem import MARGIN_FRACTION_DET_A, MARGIN_FRACTION_DET_B
    doc = " ".join(mod.__doc__.split())
    a, b = DEFAULT_DET_A_MARGIN, DEFAULT_DET_B_MARGIN
    assert (f"det A: mode 1: {a[Mode(1)]:.3g}, 2: {a[Mode(2)]:.3g}, 3: {a[Mode(3)]:.3g}, "
            f"4: {a[Mode(4)]:.3g}, det B: {b[Mode(1)]:.3g}") in doc
    assert f"{MARGIN_FRACTION_DET_A * 100:g} % of |det A|" in doc
    assert f"{MARGIN_FRACTION_DET_B * 100:g} % of |det B|" in doc


# -- pose bounds, scaling factors, stroke per actuator, unit ----------------------------------------
def test_new_fields_default_to_no_bounds_no_scaling_and_unit_u():
    s = Scenario.from_text(VALID_YAML)
    _, req = s.to_request()
    assert req.pose_bounds is None
    assert s.velocity_scaling == 1.0 and s.acceleration_scaling == 1.0
    assert s.robot.unit == "u"


def test_scaling_multiplies_velocity_and_acceleration_not_jerk():
    text = VALID_YAML.replace(
        "limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}",
        "limits: {max_velocity: [1, 2, 4], max_acceleration: 5, max_jerk: 50}\n"
        "velocity_scaling: 0.25\nacceleration_scaling: 0.5")
    _, req = Scenario.from_text(text).to_request()
    np.testing.assert_array_equal(req.limits.max_velocity, [0.25, 0.5, 1.0])
    np.testing.assert_array_equal(req.limits.max_acceleration, [2.5, 2.5, 2.5])
    np.testing.assert_array_equal(req.limits.max_jerk, [50.0, 50.0, 50.0])


def test_pose_bounds_reach_the_request():
    s = Scenario.from_text(VALID_YAML + "pose_bounds: {x: [-0.5, 0.5], alpha: [-0.3, 0.3]}\n")
    _, req = s.to_request()
    assert req.pose_bounds == {"x": (-0.5, 0.5), "alpha": (-0.3, 0.3)}


def test_stop_alpha_is_read_in_the_bounds_arc():
    # alpha = -pi and alpha = pi are one orientation: inside [0, pi], and passed on as pi.
    text = VALID_YAML.replace("alpha: 0.2", "alpha: -3.141592653589793")
    s = Scenario.from_text(text + "pose_bounds: {alpha: [0.0, 3.141592653589793]}\n")
    _, req = s.to_request()
    assert req.start.pose[2] == pytest.approx(np.pi, abs=1e-15)
    # without a bound, the stop keeps the value written
    _, free = Scenario.from_text(text).to_request()
    assert free.start.pose[2] == -np.pi
    # an arc that excludes the orientation is an input error naming the stop's field
    [(path, msg)] = issues(VALID_YAML + "pose_bounds: {alpha: [-0.1, 0.1]}\n")
    assert path == "start.pose.alpha" and "0.2 is outside pose_bounds.alpha [-0.1, 0.1]" in msg


@pytest.mark.parametrize("alpha, lo, hi, expect", [
    (0.2, -0.3, 0.3, 0.2), (-np.pi, 0.0, np.pi, np.pi), (np.pi, -np.pi, 0.0, -np.pi),
    (0.31, -0.3, 0.3, None), (-0.31, -0.3, 0.3, None), (-np.pi, -np.pi, np.pi, -np.pi)])
def test_in_arc(alpha, lo, hi, expect):
    from planner.edge.scenario import _in_arc
    got = _in_arc(alpha, lo, hi)
    assert (got is None) == (expect is None)
    if expect is not None:
        assert got == pytest.approx(expect, abs=1e-15) and lo <= got <= hi


def test_stroke_one_pair_or_one_per_actuator():
    base = "limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}"
    one = Scenario.from_text(VALID_YAML.replace(base, base[:-1] + ", stroke: [-3, 3]}"))
    lo, hi = one.to_limits().stroke_bounds()
    np.testing.assert_array_equal(lo, [-3, -3, -3])
    np.testing.assert_array_equal(hi, [3, 3, 3])
    three = Scenario.from_text(VALID_YAML.replace(
        base, base[:-1] + ", stroke: [[-3, 3], [-1, 2.5], [-2, 1]]}"))
    lo, hi = three.to_limits().stroke_bounds()
    np.testing.assert_array_equal(lo, [-3, -1, -2])
    np.testing.assert_array_equal(hi, [3, 2.5, 1])


def test_unit_is_a_short_name():
    assert Scenario.from_text(VALID_YAML + "robot: {unit: mm}\n").robot.unit == "mm"
    [(path, _)] = issues(VALID_YAML + "robot: {unit: 'm/s'}\n")
    assert path == "robot.unit"


def test_docs_state_every_default_the_schema_has():
    """docs/scenarios.md's table of defaults against the models' own defaults."""
    from planner.model.problem import default_margins
    from planner.edge.scenario import OutputSpec, RobotSpec, TransitionsSpec
    doc = (Path(__file__).resolve().parents[3] / "docs" / "scenarios.md").read_text()
    import re
    cells = [re.split(r"(?<!\\)\|", line) for line in doc.splitlines() if line.startswith("| `")]
    rows = {c[1].strip(): c[2].strip() for c in cells}  # a cell may hold an escaped \|
    r = RobotSpec()
    assert rows["`robot.d1`, `d2`, `d3`, `d4`, `l`"].startswith(
        ", ".join(f"`{getattr(r, k)!r}`" for k in ("d1", "d2", "d3", "d4", "l")))
    simple = {"robot.unit": r.unit, "transitions.policy": TransitionsSpec().policy,
              "transitions.dwell": TransitionsSpec().dwell, "output.dt": OutputSpec().dt,
              "objective": Scenario.model_fields["objective"].default,
              "velocity_scaling": Scenario.model_fields["velocity_scaling"].default,
              "acceleration_scaling": Scenario.model_fields["acceleration_scaling"].default}
    for key, value in simple.items():
        assert rows[f"`{key}`"] == f"`{value}`", key
    assert rows["`working_mode`"] == f"`{list(Scenario.model_fields['working_mode'].default)}`"
    a, b = default_margins()
    assert (f"mode 1: {a[Mode(1)]:.3g}, 2: {a[Mode(2)]:.3g}, 3: {a[Mode(3)]:.3g}, 4: {a[Mode(4)]:.3g}"
            in rows["`margins.det_a`"])
    assert f"{b[Mode(1)]:.3g} in every mode" in rows["`margins.det_b`"] and len(set(b.values())) == 1
    s = Scenario.from_text(VALID_YAML)
    assert s.limits.stroke is None and s.pose_bounds.as_dict() == {} and s.waypoints == ()


def test_limits_stroke_is_per_actuator_in_every_form():
    from planner.model.problem import Limits
    one = Limits(1, 5, 50, (-1.0, 2.0))
    np.testing.assert_array_equal(one.stroke[0], [-1, -1, -1])
    np.testing.assert_array_equal(one.stroke[1], [2, 2, 2])
    three = Limits(1, 5, 50, [[-1, 2], [-0.5, 1.5], [0, 3]])
    np.testing.assert_array_equal(three.stroke[0], [-1, -0.5, 0])
    np.testing.assert_array_equal(three.stroke[1], [2, 1.5, 3])
    again = Limits(2, 5, 50, three.stroke)  # the stored (lo (3,), hi (3,)) form is accepted too
    np.testing.assert_array_equal(np.array(again.stroke), np.array(three.stroke))
    scaled = three.scaled(0.5)
    np.testing.assert_array_equal(np.array(scaled.stroke), np.array(three.stroke))
    np.testing.assert_array_equal(scaled.max_velocity, [0.5, 0.5, 0.5])
    lo, hi = Limits(1, 5, 50).stroke_bounds()
    assert np.all(lo == -np.inf) and np.all(hi == np.inf)
    with pytest.raises(ValueError, match=r"^stroke\[1\]: need finite min < max"):
        Limits(1, 5, 50, [[-1, 2], [2, 1], [0, 3]])
    with pytest.raises(ValueError, match=r"^stroke: need finite min < max"):
        Limits(1, 5, 50, (2.0, 1.0))
    with pytest.raises(ValueError, match=r"^stroke: give \[min, max\] or 3 pairs"):
        Limits(1, 5, 50, [[-1, 2], [0, 1]])


# -- the loader's bounds and the row limit -----------------------------------------------------------
def test_loader_keeps_safe_load_semantics_for_anchors_and_tags():
    text = ("base: &b {x: 1, y: 2}\nagain: *b\nlist: &l [1, 2.5, 1e-3, '1e-3', true, null]\n"
            "copy: *l\ntagged: [!!str 1, !!float 2, !!int '3']\nwhen: 2020-01-02\n'<<': a plain key\n")
    expected = yaml.safe_load(text)
    expected["list"][2] = expected["copy"][2] = 0.001  # YAML 1.2's exponent (1.1 reads a string)
    assert load_yaml(text) == expected
    assert load_yaml("") is None and load_yaml("# only a comment\n") is None
    with pytest.raises(ScenarioError, match="expected a single document"):
        load_yaml("a: 1\n---\nb: 2\n")


@pytest.mark.parametrize("text, field", [
    ("base: &b {x: 1, y: 2}\nmerged: {<<: *b, x: 3}\n", "merged"),
    ("a: {b: [{<<: [{x: 1}, {y: 2}]}]}\n", "a.b"),
    ("<<: {x: 1}\n", ""),
])
def test_loader_refuses_merge_keys(text, field):
    """`<<` merge keys are refused (PyYAML would merge, letting the mapping's own keys win
    silently), naming the mapping that holds one; a quoted '<<' is a plain key."""
    with pytest.raises(ScenarioError) as info:
        load_yaml(text, "x.yaml")
    [(where, msg)] = info.value.issues
    assert where == field and msg.startswith("merge keys (<<) are not supported") and "line" in msg


@pytest.mark.parametrize("mapping, again, first", [
    ("{2: a, 0x2: b}", "0x2", "2"), ("{2: a, 2.0: b}", "2.0", "2"), ("{010: a, 8: b}", "8", "010"),
    ("{1: a, true: b}", "true", "1"), ("{null: a, ~: b}", "~", "null"), ("{1_000: a, 1000: b}", "1000", "1_000"),
    ("{.5: a, 0.50: b}", "0.50", ".5"),
])
def test_loader_refuses_keys_equal_as_values(mapping, again, first):
    """Keys written differently but equal as values are one key: PyYAML kept the last one."""
    assert yaml.safe_load(f"m: {mapping}")["m"] == {yaml.safe_load(first): "b"}  # what it did
    with pytest.raises(ScenarioError) as info:
        load_yaml(f"m: {mapping}\n", "x.yaml")
    [(where, msg)] = info.value.issues
    assert where == "m" and msg.startswith(f"duplicate key {again!r}: the same as the key {first!r}")


def test_loader_bounds_depth_nodes_and_aliases():
    from planner.edge.scenario import MAX_YAML_DEPTH, MAX_YAML_NODES

    def only(text):
        with pytest.raises(ScenarioError) as info:
            load_yaml(text, "x.yaml")
        [issue] = info.value.issues
        return issue
    # depth: the root mapping, then lists down to a scalar: MAX_YAML_DEPTH levels pass, one more fails
    ok = "a: " + "[" * (MAX_YAML_DEPTH - 2) + "1" + "]" * (MAX_YAML_DEPTH - 2)
    assert load_yaml(ok)["a"] is not None
    field, msg = only("a: " + "[" * (MAX_YAML_DEPTH - 1) + "1" + "]" * (MAX_YAML_DEPTH - 1))
    assert field == "a" and msg.startswith(f"nested more than {MAX_YAML_DEPTH} levels deep") and "line 1" in msg
    # nodes: the mapping, its key and the list are 3 of them
    assert len(load_yaml("a: [" + ", ".join(["0"] * (MAX_YAML_NODES - 3)) + "]")["a"]) == MAX_YAML_NODES - 3
    field, msg = only("a: [" + ", ".join(["0"] * (MAX_YAML_NODES - 2)) + "]")
    assert field == "a" and f"more than {MAX_YAML_NODES} values" in msg
    # an alias counts as what it stands for, so a bomb stops after a few anchors
    bomb = "x: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
        f"{k}: &{k} [{', '.join(['*' + p] * 10)}]\n" for p, k in zip("abcdefgh", "bcdefghi"))
    field, msg = only(bomb)
    assert field == "d" and "aliases expanded" in msg  # d stands for 11111 values
    # ... and as deep as what it stands for
    field, msg = only("a: &a " + "[" * 20 + "]" * 20 + "\nb: " + "[" * 15 + "*a" + "]" * 15)
    assert field == "b" and "nested more than" in msg
    field, msg = only("a: &a {b: [1, *a]}")
    assert field == "a.b" and "inside its own anchor" in msg


def test_values_their_tag_cannot_construct_name_the_field():
    for raw, shown in (("!!int 1.5", "'1.5' as !!int"), ("!!bool 1", "'1' as !!bool"), ("!!float x", "'x' as !!float"),
                       ("9" * 5000, "as !!int")):
        [(field, msg)] = issues(VALID_YAML + f"output: {{dt: {raw}}}\n")
        assert field == "output.dt" and shown in msg and "line 5" in msg, (field, msg)


def test_file_size_is_bounded(tmp_path: Path):
    from planner.edge.scenario import MAX_FILE_BYTES
    big = tmp_path / "big.yaml"
    big.write_text(VALID_YAML + "#" * MAX_FILE_BYTES)
    with pytest.raises(ScenarioError, match=r"too large: \d+ bytes, more than the limit of 1048576 bytes \(1 MiB"):
        Scenario.from_yaml(big)
    with pytest.raises(ScenarioError, match="too large"):
        Scenario.from_text(VALID_YAML + "#" * MAX_FILE_BYTES)
    edge = tmp_path / "edge.yaml"
    edge.write_text(VALID_YAML + "#" * (MAX_FILE_BYTES - len(VALID_YAML) - 1) + "\n")
    assert edge.stat().st_size == MAX_FILE_BYTES and Scenario.from_yaml(edge).stem == "edge"
    if Path("/dev/zero").exists():  # a file that never ends is read only up to the limit
        with pytest.raises(ScenarioError, match="too large"):
            Scenario.from_yaml("/dev/zero")


def test_numbers_beyond_the_floats_or_the_limits_name_the_field():
    big = "9" * 400
    for extra, field, fragment in (
            ("limits: {max_velocity: 1e308, max_acceleration: 5.0, max_jerk: 50.0}", "limits.max_velocity", "<= 1e+09"),
            (f"limits: {{max_velocity: 1.0, max_acceleration: 5.0, max_jerk: {big}}}", "limits.max_jerk", "<= 1e+09"),
            (f"limits: {{max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0, stroke: [-{big}, 1]}}",
             "limits.stroke", "finite"),
            (f"margins: {{det_a: {big}}}", "margins.det_a", "floats' range"),
            ("transitions: {dwell: 1000000}", "transitions.dwell", "3600"),
            ("robot: {l: 1e308}", "robot", "no kinematics model")):
        text = VALID_YAML.replace("limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}\n", "") \
            if extra.startswith("limits") else VALID_YAML
        got = issues(text + extra + "\n")
        assert [f for f, _ in got] == [field] and fragment in got[0][1], got
    s = Scenario.from_text(VALID_YAML.replace("max_velocity: 1.0", "max_velocity: 1e9")
                           + "transitions: {dwell: 3600}\n")
    assert s.limits.max_velocity == (1e9,) * 3 and s.transitions.dwell == 3600


def test_check_rows_names_output_dt_with_the_duration_dt_and_count():
    from planner.edge.scenario import MAX_ROWS, OutputTooLongError, check_rows
    assert check_rows(0.0, 1e-3) == 1 and check_rows(1.0, 1e-3) == 1001 and check_rows(0.5676, 1e-6) == 567601
    assert check_rows((MAX_ROWS - 1) * 1e-3, 1e-3) == MAX_ROWS
    with pytest.raises(OutputTooLongError) as info:
        check_rows(MAX_ROWS * 1e-3, 1e-3, "s.yaml")
    err = info.value
    assert isinstance(err, ScenarioError) and err.rows == MAX_ROWS + 1 and err.dt == 1e-3
    [(field, msg)] = err.issues
    assert field == "output.dt" and str(err).startswith(
        "s.yaml: output.dt: the motion lasts 2000 s: sampled every 0.001 s that is 2,000,001 rows, more than the "
        "limit of 2,000,000")
    assert "output.dt at least 0.0011 s" in msg
    assert "make the motion shorter" in str(pytest.raises(OutputTooLongError, check_rows, 1e8, 1e-3).value)
    for bad in (float("inf"), float("nan"), 1e308):
        with pytest.raises(OutputTooLongError, match="output.dt"):
            check_rows(bad, 1e-6)
    s = Scenario.from_text(VALID_YAML + "output: {dt: 0.01}\n")
    assert s.check_rows(100.0) == 10001
    with pytest.raises(OutputTooLongError, match=r"sampled every 0.01 s that is 100,000,001 rows"):
        s.check_rows(1e6)


def test_docs_state_the_size_limits():
    from planner.edge import scenario as sc
    doc = (Path(__file__).resolve().parents[3] / "docs" / "scenarios.md").read_text()
    section = doc.split("## Size limits", 1)[1].split("\n## ", 1)[0]
    for text in (f"{sc.MAX_FILE_BYTES >> 20} MiB", f"{sc.MAX_YAML_DEPTH} levels",
                 f"{sc.MAX_YAML_NODES:,}".replace(",", " "), f"{sc.MAX_DWELL:g} s",
                 f"{sc.MAX_LIMIT:g}".replace("+0", ""), f"{sc.MAX_ROWS:,}".replace(",", " ")):
        assert text in section, text
