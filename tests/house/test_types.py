"""What flows between the rooms is named: check names, node kinds and solver outcomes are
enums that refuse a misspelt value, the properties are one table, and errors keep their fields."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import Mode, Robot
from planner import Limits, PlanRequest, UnreachablePoseError, Waypoint, plan
from planner.checks.properties import LIMIT_CHECKS, MARGIN_CHECKS, PROPERTIES, Check, Cure
from planner.checks.verification import Violation, _add
from planner.errors import PlanningError, SolverError, SolverOutcome
from planner.model.motion import Node, NodeKind
from planner.optimiser.solve import outcome_of


def test_every_check_has_one_row_in_the_properties_table():
    assert [p.check for p in PROPERTIES] == list(Check)
    assert all(p.what for p in PROPERTIES)
    assert MARGIN_CHECKS == {p.check for p in PROPERTIES if p.cure is Cure.MARGINS}
    assert LIMIT_CHECKS == {p.check for p in PROPERTIES if p.cure is Cure.LIMITS}
    assert not MARGIN_CHECKS & LIMIT_CHECKS


def test_a_misspelt_check_name_is_refused():
    out: list[Violation] = []
    _add(out, "velocity", 0, 0.0, 2.0, 1.0)
    assert out[0].check is Check.VELOCITY and str(out[0]).startswith("velocity at t = 0.000000 s")
    with pytest.raises(ValueError, match="velocty"):
        _add(out, "velocty", 0, 0.0, 2.0, 1.0)


def test_a_misspelt_node_kind_is_refused():
    full = np.zeros(4)
    assert Node("switch", full, (Mode(1), Mode(2))).kind is NodeKind.SWITCH
    with pytest.raises(ValueError, match="swich"):
        Node("swich", full, (Mode(1), Mode(2)))


def test_solver_outcomes_from_the_backends_words():
    assert outcome_of({"success": True, "return_status": "Solve_Succeeded"}) is SolverOutcome.SOLVED
    assert outcome_of({"success": False, "return_status": "Infeasible_Problem_Detected"}) is SolverOutcome.INFEASIBLE
    assert outcome_of({"success": False, "return_status": "Maximum_Iterations_Exceeded"}) is SolverOutcome.LIMIT
    assert outcome_of({"success": False, "return_status": 3}) is SolverOutcome.FAILED  # fatrop: a number
    assert SolverError("x", outcome=SolverOutcome.INFEASIBLE).infeasible
    assert not SolverError("x", status="Infeasible_Problem_Detected").infeasible  # the text alone decides nothing


def test_a_reworded_error_keeps_its_type_and_fields():
    err = SolverError("first", segment=2, check=Check.CONTINUITY, status="s", outcome=SolverOutcome.LIMIT)
    again = err.reworded("first (3 routes tried)")
    assert type(again) is SolverError and str(again) == "first (3 routes tried)"
    assert (again.segment, again.check, again.status, again.outcome) == (2, Check.CONTINUITY, "s", SolverOutcome.LIMIT)
    assert str(err) == "first" and isinstance(again, PlanningError)


def test_an_unreachable_stop_names_its_leg_and_discriminant():
    robot = Robot()
    far = Waypoint(Mode(1), np.array([0.0, 0.0, 5.0]))
    req = PlanRequest(Waypoint(Mode(1), robot.home_pose(Mode(1))), far, Limits(1.0, 5.0, 50.0))
    with pytest.raises(UnreachablePoseError) as err:
        plan(robot, req)
    assert err.value.leg in (1, 2, 3) and err.value.discriminant < 0
