"""What flows between the rooms is named: check names, node kinds and solver outcomes are
enums that refuse a misspelt value, the properties are one table, and errors keep their fields."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import Mode, Robot
from planner import Limits, PlanRequest, UnreachablePoseError, Waypoint, plan
from planner.model.properties import LIMIT_CHECKS, MARGIN_CHECKS, PROPERTIES, Check, Cure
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


def _kinematic_table_without(monkeypatch, check):
    """KINEMATIC_BOUNDS without the row of `check`, in every room that reads it."""
    from planner.checks import certify, verification
    from planner.model import properties
    from planner.optimiser import nlp

    rows = tuple(r for r in properties.KINEMATIC_BOUNDS if r.check is not check)
    for module in (properties, verification, certify, nlp):
        monkeypatch.setattr(module, "KINEMATIC_BOUNDS", rows)


@pytest.mark.parametrize("mode", [1, 2])
def test_the_nlp_rows_are_the_kinematic_bounds(mode, monkeypatch):
    from planner.model.properties import KINEMATIC_BOUNDS
    from planner.optimiser.nlp import Signature, build

    robot = Robot()
    names = set(build(robot, Signature((Mode(mode),), (), (4,), ())).g_slices)
    factored = robot.model(Mode(mode)).n_det_a_factors > 1
    want = {f"s0_{r.quantity}" for r in KINEMATIC_BOUNDS if factored or r.check is not Check.ASPECT}
    assert want <= names
    _kinematic_table_without(monkeypatch, Check.DET_B_MARGIN)
    assert "s0_det_b" not in set(build(robot, Signature((Mode(mode),), (), (4,), ())).g_slices)


def test_the_sampled_check_and_the_certificate_read_the_kinematic_bounds(monkeypatch):
    """A det B margin above the motion's |det B| fails both; without its row in the table,
    neither looks at it (so the table is what they check)."""
    import dataclasses

    from planner import Margins
    from planner.checks.verification import Context, verify_segment

    robot = Robot()
    mode = Mode(2)
    x0, x1 = robot.home_pose(mode), robot.home_pose(mode) + np.array([0.05, 0.02, 0.1])
    p = plan(robot, PlanRequest(Waypoint(mode, x0), Waypoint(mode, x1), Limits(1.0, 5.0, 50.0)))
    seg = p.segments[0]
    high = float(p.verification.min_margins()[1]) * 2
    req = dataclasses.replace(p.request, margins=Margins(det_b={2: high}).resolve(robot))
    found = verify_segment(Context.of(robot, req), seg, seg.X[0], certify=True)
    assert Check.DET_B_MARGIN in {v.check for v in found.violations}
    cert = verify_segment(Context.of(robot, req), seg, seg.X[0], certify=True)
    _kinematic_table_without(monkeypatch, Check.DET_B_MARGIN)
    again = verify_segment(Context.of(robot, req), seg, seg.X[0], certify=True)
    assert again.ok and again.verdict.certificate.certified, again.violations
    assert cert.violations and not again.violations
