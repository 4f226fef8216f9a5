"""The chain NLP's pass-through nodes (`NodeKind.PASS`): the pose fixed at the waypoint, the
actuators' velocity and acceleration free there and continuous from one segment to the next,
in the chain as built (IPOPT) and in its stage form (fatrop)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from kinematics import Mode, Robot
from planner.edge.scenario import Scenario
from planner.model.motion import NodeKind
from planner.model import jerk_profile
from planner.optimiser.nlp import Signature, build
from planner.optimiser.solve import fatrop_backend, ipopt_backend, prepare, segment_setup, solve

SCENARIO = Path(__file__).resolve().parents[3] / "scenarios" / "mode2-pass-through.yaml"
KNOTS = 24


@pytest.fixture(scope="module")
def chain():
    """(robot, request, the waypoints' poses (5, 3): start, three passes, goal, the built problem)."""
    robot, req = Scenario.from_yaml(SCENARIO).to_request()
    req = replace(req, margins=req.margins.resolve(robot))
    poses = np.array([req.start.pose, *[w.pose for w in req.waypoints], req.goal.pose])
    sig = Signature((Mode(2),) * 4, (NodeKind.PASS,) * 3, (KNOTS,) * 4)
    return robot, req, poses, build(robot, sig)


def _solve(chain, backend, durations=None):
    robot, req, poses, problem = chain
    sigma = np.asarray(req.working_mode, float)
    setups = [segment_setup(robot, Mode(2), poses[s], sigma, req.margins.det_a[Mode(2)], req.margins.det_b[Mode(2)])
              for s in range(4)]
    node_poses = [(None, poses[0])] + [(poses[s + 1], poses[s + 1] if s < 3 else None) for s in range(4)]
    return solve(problem, robot, [poses[0], poses[-1]], [], setups, req.limits.scaled(0.995), sigma=sigma,
                 weight=1e-3, node_poses=node_poses, backend=backend, passes=list(poses[1:-1]),
                 durations=durations).segments


@pytest.mark.parametrize("backend", [fatrop_backend, ipopt_backend], ids=["fatrop", "ipopt"])
def test_the_chain_passes_each_waypoint_at_speed_with_a_continuous_state(chain, backend):
    robot, req, poses, _ = chain
    legs = _solve(chain, backend)
    vmax, amax = req.limits.max_velocity, req.limits.max_acceleration
    for k in range(3):  # each junction: the waypoint's pose, one state on both sides, moving
        before, after = legs[k], legs[k + 1]
        assert np.abs(before.X[-1] - poses[k + 1]).max() < 1e-9
        assert np.abs(after.X[0] - poses[k + 1]).max() < 1e-9
        assert np.abs(before.rho[-1] - after.rho[0]).max() < 1e-8  # by the closure at one pose
        assert np.abs(before.v[-1] - after.v[0]).max() < 1e-8 * vmax.max()
        assert np.abs(before.a[-1] - after.a[0]).max() < 1e-8 * amax.max()
        assert np.linalg.norm(before.v[-1]) > 0.2 * vmax.max()  # passed at speed, not at rest
        rho_wp = robot.ik(Mode(2), poses[k + 1], req.working_mode)
        assert np.abs(before.rho[-1] - rho_wp).max() < 1e-8
    for state in (legs[0].v[0], legs[0].a[0], legs[-1].v[-1], legs[-1].a[-1]):  # from rest, to rest
        assert np.abs(state).max() < 1e-12
    for leg in legs:  # each leg's knots are its own cubic's, within the limits
        rho, v, a, _ = jerk_profile.evaluate(leg.t, leg.rho, leg.v, leg.a, leg.j, leg.t[1:] - 1e-12)
        assert np.abs(rho - leg.rho[1:]).max() < 1e-8
        assert np.all(np.abs(leg.v) <= vmax * (1 + 1e-9)) and np.all(np.abs(leg.j) <= req.limits.max_jerk * (1 + 1e-9))
    # faster than stopping at every waypoint (the rest-to-rest legs' lower bound)
    from planner.search.timing import lower_bound
    rest = sum(lower_bound(robot.ik(Mode(2), poses[s], req.working_mode),
                           robot.ik(Mode(2), poses[s + 1], req.working_mode), req.limits) for s in range(4))
    assert sum(leg.T for leg in legs) < 0.6 * rest


def test_fatrop_and_ipopt_find_the_same_chain(chain):
    a, b = _solve(chain, fatrop_backend), _solve(chain, ipopt_backend)
    assert sum(leg.T for leg in a) == pytest.approx(sum(leg.T for leg in b), rel=1e-5)
    assert np.abs(a[1].v[0] - b[1].v[0]).max() < 1e-3


def test_fixed_durations_are_kept_and_the_last_leg_stays_free(chain):
    free = _solve(chain, fatrop_backend)
    fixed = [np.ceil(leg.T / 4e-3) * 4e-3 for leg in free[:-1]] + [None]
    legs = _solve(chain, fatrop_backend, durations=fixed)
    assert [leg.T for leg in legs[:-1]] == pytest.approx(fixed[:-1], abs=1e-9)
    assert legs[-1].T > 0 and np.abs(legs[1].v[0] - legs[0].v[-1]).max() < 1e-8


def test_a_pass_node_needs_one_pose_each_and_one_mode_on_both_sides(chain):
    robot, req, poses, problem = chain
    sigma = np.asarray(req.working_mode, float)
    setups = [segment_setup(robot, Mode(2), poses[s], sigma, 1e-3, 1e-3) for s in range(4)]
    node_poses = [(None, poses[0])] + [(poses[s + 1], poses[s + 1] if s < 3 else None) for s in range(4)]
    with pytest.raises(ValueError, match="passes: one pose per pass-through node"):
        prepare(problem, robot, [poses[0], poses[-1]], [], setups, req.limits, sigma=sigma, weight=1e-3,
                node_poses=node_poses, passes=list(poses[1:-2]))
    with pytest.raises(ValueError, match="joins segments of one mode"):
        build(Robot(), Signature((Mode(1), Mode(2)), (NodeKind.PASS,), (8, 8)))
    # at a pass node the rest bounds are off on both sides, kept at the chain's ends
    nlp = prepare(problem, robot, [poses[0], poses[-1]], [], setups, req.limits, sigma=sigma, weight=1e-3,
                  node_poses=node_poses, passes=list(poses[1:-1]))
    xs = problem.x.slices
    first, last = xs["s1_v"], xs["s0_v"]  # the two sides of the first pass: within the limits, free
    assert np.all(nlp.lbx[first.start:first.start + 3] == -1.0) and np.all(nlp.ubx[last.stop - 3:last.stop] == 1.0)
    assert np.all(nlp.lbx[xs["s0_v"].start:xs["s0_v"].start + 3] == 0.0)
    assert np.all(nlp.ubx[xs["s3_a"].stop - 3:xs["s3_a"].stop] == 0.0)
