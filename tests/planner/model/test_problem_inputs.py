"""Every public constructor and function of the planner validates its arguments: a bad value is a
ValueError (or a documented PlanningError) naming the argument, never a TypeError, an
AttributeError, an IndexError or an assertion from inside, and never accepted; the library
applies the scenario layer's rules (planner/edge/scenario.py) to the same values."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from argument_fuzz import Target, fuzz
from kinematics import Robot
from planner import (ActuatorStart, Limits, Margins, PlannerOptions, PlanRequest, SegmentProblem,
                     Transitions, Waypoint, plan, verify_motion, verify_trajectory)
from planner.online import replan, splice, state_at, stop, stopped

ROBOT = Robot()
POSE = [0.1, 0.0, 0.2]
GOAL = [-0.1, 0.2, -0.1]
RHO = ROBOT.ik(2, np.array(POSE), (1, 1, 1)).tolist()
LIMITS = Limits(1.0, 5.0, 50.0)
FAST = PlannerOptions(certify=False)


@pytest.fixture(scope="module")
def plans():
    first = plan(ROBOT, PlanRequest(Waypoint(2, POSE), Waypoint(2, GOAL), LIMITS), FAST)
    t = 0.5 * first.duration
    return first, t, stop(first, t, FAST)


def _targets(first, t, braked) -> list[Target]:
    req = PlanRequest(Waypoint(2, POSE), Waypoint(2, GOAL), LIMITS)
    segment = SegmentProblem(ROBOT, 2, knots=4)
    return [
        Target("Waypoint", Waypoint, {"mode": 2, "pose": POSE},
               extra_invalid={"mode": [1.5, 5], "pose": [[0.1, 0.0, 100.0], [0.1, 0.0, -3.2]]}),
        Target("Limits", Limits, {"max_velocity": 1.0, "max_acceleration": [5.0, 5.0, 5.0], "max_jerk": 50.0,
                                  "stroke": [-3.0, 3.0]},
               accepts={"stroke": {"None", "list of 2"}},
               extra_invalid={"max_velocity": [2e9, [1.0, 1.0, 0.0]], "stroke": [[3.0, -3.0], [[0, 1]] * 2]}),
        Target("Margins", Margins, {"det_a": {2: 0.01}, "det_b": {1: 0.1}, "robot": None},
               accepts={"det_a": {"None", "empty dict", "zero", "zero float", "huge"},
                        "det_b": {"None", "empty dict", "zero", "zero float", "huge"}, "robot": {"None"}},
               extra_invalid={"det_a": [{2: math.nan}, {2: -1.0}, {5: 0.1}, {2: "a"}, {True: 0.1}, {2: None}]}),
        Target("Transitions", Transitions, {"policy": "home", "dwell": 0.5},
               accepts={"dwell": {"zero", "zero float"}}, extra_invalid={"dwell": [3601.0], "policy": ["HOME"]}),
        Target("PlanRequest", PlanRequest,
               {"start": req.start, "goal": req.goal, "limits": LIMITS, "waypoints": (), "working_mode": (1, 1, 1),
                "margins": Margins(), "transitions": Transitions(), "objective": "time", "pose_bounds": {"y": (-1, 1)}},
               accepts={"waypoints": {"empty list"}, "margins": {"None"}, "transitions": {"None"}, "goal": {"None"},
                        "pose_bounds": {"None", "empty dict"}},
               extra_invalid={"pose_bounds": [{"alpha": (-4.0, 4.0)}, {"q": (0, 1)}, {"x": (1, 0)}, {"x": None}],
                              "working_mode": [(1, 1, 0)], "waypoints": [(POSE,), req.start],
                              "limits": [{"max_velocity": 1, "max_acceleration": 5, "max_jerk": 50}],
                              "start": [(2, POSE)]}),
        Target("ActuatorStart", ActuatorStart,
               {"mode": 2, "pose": POSE, "rho": RHO, "velocity": [0.1, 0.0, 0.0], "acceleration": [0.0] * 3}),
        Target("ActuatorStart.from_rho", ActuatorStart.from_rho,
               {"robot": ROBOT, "mode": 2, "rho": RHO, "working_mode": (1, 1, 1), "velocity": [0.1, 0.0, 0.0],
                "acceleration": [0.0] * 3, "hint": POSE, "name": "start"},
               accepts={"hint": {"None"}, "name": {"str", "numeric str"}},
               extra_invalid={"hint": [[0.1, 0.0, 100.0]]}),
        Target("PlannerOptions", PlannerOptions,
               {"knots": 40, "refinements": 2, "limit_factor": 0.995, "limit_refinement": 0.97,
                "margin_inflation": 1.1, "max_routes": 4, "bound_inset": 2e-3, "backend": None,
                "warm_start": False, "shortcut": True, "certify": True, "output_dt": 1e-3},
               accepts={"refinements": {"zero"}, "max_routes": {"huge int"}, "margin_inflation": {"huge"}, "bound_inset": {"zero", "zero float"},
                        "backend": {"None"}, "warm_start": {"true", "false"}, "shortcut": {"true", "false"},
                        "certify": {"true", "false"}},
               extra_invalid={"knots": [1, 40.0, 10 ** 6], "refinements": [100, 1.5], "output_dt": [1e-7, 2.0],
                              "limit_factor": [1.5], "margin_inflation": [0.5], "bound_inset": [0.5]}),
        Target("plan", plan, {"robot": ROBOT, "request": req, "options": FAST, "warm_starts": None},
               accepts={"options": {"None"}, "warm_starts": {"None", "empty dict", "dict"}}),
        Target("replan", replan, {"result": first, "t": t, "goal": Waypoint(2, POSE), "options": FAST},
               accepts={"t": {"zero", "zero float"}, "options": {"None"}}, extra_invalid={"t": [1e9]}),
        Target("stop", stop, {"result": first, "t": t, "options": FAST},
               accepts={"t": {"zero", "zero float"}, "options": {"None"}}),
        Target("splice", splice, {"result": first, "t": t, "new": braked, "certify": False},
               accepts={"certify": {"None", "true", "false"}}, lenient={"t"}),
        Target("state_at", state_at, {"result": first, "t": t},
               accepts={"t": {"zero", "zero float", "negative", "huge", "huge int"}}),
        Target("stopped", stopped, {"result": first, "t": t},
               accepts={"t": {"zero", "zero float", "huge", "huge int"}}),
        Target("Limits.scaled", LIMITS.scaled, {"factor": 0.5}),
        Target("Margins.uniform", Margins.uniform, {"det_a": 0.01, "det_b": 0.02},
               accepts={"det_a": {"zero", "zero float", "huge"}, "det_b": {"zero", "zero float", "huge"}}),
        Target("Plan.trajectory", first.trajectory, {"dt": 2e-3}, accepts={"dt": {"None"}},
               extra_invalid={"dt": [1e-7, 2.0]}),
        Target("Plan.report", first.report, {"dt": 2e-3}, accepts={"dt": {"None"}}),
        Target("Plan.timeline", first.timeline, {"dt": 2e-3}, accepts={"dt": {"None"}}),
        Target("SegmentProblem", SegmentProblem, {"robot": ROBOT, "mode": 2, "knots": 4, "options": FAST},
               accepts={"options": {"None"}}, extra_invalid={"knots": [1, 4.5]}),
        Target("SegmentProblem.add_constraint", SegmentProblem(ROBOT, 2, knots=4).add_constraint,
               {"expr": segment.T, "lb": 0.0, "ub": 10.0}, lenient={"lb", "ub"},
               extra_invalid={"lb": [None, "x", math.nan, [0.0, 0.0], True, 11.0], "ub": [None, math.nan, -1.0],
                              "expr": [1.0, "T"]}),
        Target("SegmentProblem.add_cost", SegmentProblem(ROBOT, 2, knots=4).add_cost, {"expr": segment.T},
               extra_invalid={"expr": [segment.X]}),
        Target("verify_motion", verify_motion,
               {"robot": ROBOT, "request": first.request, "motion": first.motion, "certify": False},
               accepts={"certify": {"true", "false"}}),
        Target("verify_trajectory", verify_trajectory,
               {"robot": ROBOT, "request": first.request, "traj": first.trajectory(), "certify": False, "dt": None,
                "stop_at": None},
               accepts={"certify": {"true", "false"}, "dt": {"None"}, "stop_at": {"None", "zero", "zero float", "huge"}},
               extra_invalid={"dt": [1e-7, 2.0], "stop_at": [-1.0]}),
        Target("SegmentProblem.solve", segment.solve,
               {"start": POSE, "goal": GOAL, "limits": LIMITS, "working_mode": (1, 1, 1), "margins": None,
                "objective": "time", "warm_start": False},
               accepts={"margins": {"None"}, "warm_start": {"true", "false"}},
               extra_invalid={"goal": [[0.1, 0.0, 100.0]], "objective": ["fast"]}),
    ]


def test_every_bad_argument_is_a_value_error_naming_it(plans, capsys):
    t0 = time.perf_counter()
    out = fuzz(_targets(*plans), seed=24)
    took = time.perf_counter() - t0
    with capsys.disabled():
        print(f"\nargument fuzz: {out.calls} calls, {len(out.leaks)} leaks, {took:.1f} s")
        for line in out.leaks:
            print("  " + line)
    assert not out.leaks, f"{len(out.leaks)} of {out.calls} calls leaked (printed above)"
    assert took < 20


# -- the leaks of issue 24, one by one: a ValueError naming the argument --------------------------
@pytest.mark.parametrize("make, names", [
    (lambda: Waypoint(2, {"x": 1}), "pose"),
    (lambda: Waypoint(2, ["1", "2", "3"]), "pose"),
    (lambda: Waypoint(2, [0.1, 0.0, 100.0]), "pose.alpha"),
    (lambda: Margins({2: None}), "margins.det_a[2]"),
    (lambda: Margins({7: 0.1}), "margins.det_a"),
    (lambda: Margins(det_b="0.1"), "margins.det_b"),
    (lambda: Transitions("home", "0.5"), "transitions.dwell"),
    (lambda: Transitions("home", 3601.0), "transitions.dwell"),
    (lambda: Transitions({}), "transitions.policy"),
    (lambda: Limits(2e9, 5.0, 50.0), "max_velocity"),
    (lambda: Limits(True, 5.0, 50.0), "max_velocity"),
    (lambda: PlanRequest(Waypoint(2, POSE), Waypoint(2, GOAL), {"max_velocity": 1}), "limits"),
    (lambda: PlanRequest((2, POSE), Waypoint(2, GOAL), LIMITS), "start"),
    (lambda: PlanRequest(Waypoint(2, POSE), Waypoint(2, GOAL), LIMITS, waypoints=Waypoint(2, POSE)), "waypoints"),
    (lambda: PlanRequest(Waypoint(2, POSE), Waypoint(2, GOAL), LIMITS, pose_bounds={"alpha": (-4, 4)}),
     "pose_bounds.alpha"),
    (lambda: PlanRequest(Waypoint(2, POSE), Waypoint(2, GOAL), LIMITS, working_mode="abc"), "working_mode"),
    (lambda: PlannerOptions(knots=0), "knots"),
    (lambda: PlannerOptions(knots=40.0), "knots"),
    (lambda: PlannerOptions(refinements=-1), "refinements"),
    (lambda: PlannerOptions(output_dt=0), "output_dt"),
    (lambda: PlannerOptions(output_dt=math.nan), "output_dt"),
    (lambda: PlannerOptions(limit_factor=0), "limit_factor"),
    (lambda: PlannerOptions(certify="yes"), "certify"),
    (lambda: plan(ROBOT, PlanRequest(Waypoint(2, POSE), Waypoint(2, GOAL), LIMITS), {"knots": 4}), "options"),
    (lambda: plan(None, PlanRequest(Waypoint(2, POSE), Waypoint(2, GOAL), LIMITS)), "robot"),
    (lambda: plan(ROBOT, {"start": POSE}), "request"),
    (lambda: plan(ROBOT, PlanRequest(Waypoint(2, POSE), None, LIMITS)), "request.goal"),
    (lambda: SegmentProblem(ROBOT, 2, knots=10 ** 400), "knots"),
    (lambda: SegmentProblem("robot", 2), "robot"),
    (lambda: ActuatorStart.from_rho(ROBOT, 2, RHO, hint=[0.1, 0.0, 100.0]), "start.pose.alpha"),
], ids=lambda v: v if isinstance(v, str) else "")
def test_a_bad_argument_is_a_value_error_that_names_it(make, names):
    with pytest.raises(ValueError) as info:
        make()
    assert str(info.value).startswith(names + ":") or f"{names}:" in str(info.value), str(info.value)


def test_valid_values_are_kept_as_given():
    """The checks convert (ints to floats, a scalar margin to every mode) without changing a value."""
    assert Transitions("manifold", 1).dwell == 1.0
    assert PlannerOptions(knots=np.int64(20)).knots == 20
    assert Margins(0.02).det_a == {m: 0.02 for m in Margins().det_a}
    assert Margins(None, {1: 0}).det_b[1] == 0.0
    req = PlanRequest(Waypoint(2, POSE), Waypoint(2, GOAL), LIMITS, margins=None, transitions=None)
    assert req.margins == Margins() and req.transitions == Transitions()
    assert Waypoint(2, [0.0, 0.0, math.pi]).pose[2] == math.pi
    assert Waypoint(2, [0.0, 0.0, 7.0], unwrapped=True).pose[2] == 7.0  # a state on a motion that turned
    np.testing.assert_array_equal(Limits(np.array(1.0), np.float32(2.0), 3).max_acceleration, [2.0, 2.0, 2.0])
    assert Transitions("home", np.array(0.25)).dwell == 0.25


# -- the library and the scenario layer accept the same values ------------------------------------
_SCENARIO = {"limits": {"max_velocity": 1.0, "max_acceleration": 5.0, "max_jerk": 50.0},
             "start": {"mode": 2, "pose": {"x": 0.1, "y": 0.0, "alpha": 0.2}},
             "goal": {"mode": 2, "pose": {"x": -0.1, "y": 0.2, "alpha": -0.1}}}


@pytest.mark.parametrize("path, value, library", [
    (("goal", "pose", "alpha"), 3.2, lambda v: Waypoint(2, [-0.1, 0.2, v])),
    (("goal", "pose", "alpha"), -math.pi, lambda v: Waypoint(2, [-0.1, 0.2, v])),
    (("transitions", "dwell"), 3600.5, lambda v: Transitions("home", v)),
    (("transitions", "dwell"), 3600.0, lambda v: Transitions("home", v)),
    (("transitions", "dwell"), -0.1, lambda v: Transitions("home", v)),
    (("limits", "max_jerk"), 1e9, lambda v: Limits(1.0, 5.0, v)),
    (("limits", "max_jerk"), 1.5e9, lambda v: Limits(1.0, 5.0, v)),
    (("limits", "max_jerk"), 0.0, lambda v: Limits(1.0, 5.0, v)),
    (("margins", "det_a"), 0.0, lambda v: Margins(v)),
    (("margins", "det_a"), -1e-3, lambda v: Margins(v)),
    (("margins", "det_b"), {2: 0.01}, lambda v: Margins(None, v)),
    (("pose_bounds", "alpha"), [-3.5, 0.5], lambda v: PlanRequest(Waypoint(2, POSE), Waypoint(2, GOAL), LIMITS,
                                                                  pose_bounds={"alpha": v})),
    (("pose_bounds", "alpha"), [-math.pi, math.pi], lambda v: PlanRequest(
        Waypoint(2, POSE), Waypoint(2, GOAL), LIMITS, pose_bounds={"alpha": v})),
])
def test_the_library_and_the_scenario_layer_accept_the_same_values(path, value, library):
    from planner.edge.scenario import Scenario, ScenarioError

    data = {k: dict(v) if isinstance(v, dict) else v for k, v in _SCENARIO.items()}
    node = data
    for key in path[:-1]:
        node[key] = dict(node.get(key, {}))
        node = node[key]
    node[path[-1]] = value
    try:
        Scenario.from_data(data)
        scenario_ok = True
    except ScenarioError:
        scenario_ok = False
    try:
        library(value)
        library_ok = True
    except ValueError:
        library_ok = False
    assert scenario_ok == library_ok, (path, value, scenario_ok, library_ok)
