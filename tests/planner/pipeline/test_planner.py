"""The trajectory optimiser, as its users rely on it: every plan is a verified motion."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from kinematics import Mode, Robot, wrap
from planner import (Limits, NoRouteError, PlannerOptions, PlanRequest, PlanStatus, SegmentProblem,
                     SingularPoseError, Transitions, UnreachablePoseError, Waypoint, plan)
from planner.search.route import label
from planner.search.timing import lower_bound
from feasible_pairs import feasible_pair
from trajectory_checks import check_trajectory

ROBOT = Robot()
LIMITS = Limits(1.0, 5.0, 50.0)
SIGMA = (1, 1, 1)


@pytest.mark.parametrize("mode", [1, 2, 3, 4])
def test_random_pairs_in_every_mode_are_verified_motions(mode):
    rng = np.random.default_rng(100 + mode)
    for _ in range(3):
        a, b = feasible_pair(mode, rng)
        req = PlanRequest(Waypoint(mode, a), Waypoint(mode, b), LIMITS)
        p = plan(ROBOT, req)
        check_trajectory(ROBOT, req, p.trajectory(2e-3))
        assert p.modes == [Mode(mode)]


@pytest.mark.parametrize("a,b", list(itertools.product([1, 2, 3, 4], repeat=2)))
def test_every_ordered_pair_of_modes_is_planned_through_the_home_pose(a, b):
    poses = {1: [0.05, 0.0, 0.08], 2: [0.08, 0.05, 0.3], 3: [0.05, -0.05, -0.2], 4: [0.1, 0.1, -0.3]}
    goal = np.array(poses[b]) + 0.05 * (a == b)
    req = PlanRequest(Waypoint(a, poses[a]), Waypoint(b, goal), LIMITS)
    p = plan(ROBOT, req)
    traj = p.trajectory(2e-3)
    check_trajectory(ROBOT, req, traj)
    if a != b:
        assert p.switch_poses, "a mode change needs a switch"
        for q in p.switch_poses:
            assert np.abs(q[[0, 2, 3]]).max() < 1e-8, "home policy: x = z = alpha = 0"
        # The dwell is held at rest.
        dwell = np.abs(traj.v).max(axis=1) == 0
        assert (np.diff(traj.t)[dwell[:-1]].sum()) >= req.transitions.dwell * len(p.switch_poses) - 5e-3


def test_straight_line_across_a_parallel_singularity_is_avoided_with_the_margin_kept():
    a, b = np.array([0.383, -0.028, 2.135]), np.array([0.028, -0.054, -1.239])
    s = np.linspace(0, 1, 400)[:, None]
    line = a + s * np.array([b[0] - a[0], b[1] - a[1], wrap(b[2] - a[2])])
    rho = ROBOT.ik(2, line, SIGMA)
    signs = ROBOT.aspect_signs(2, line, rho)
    assert (signs != signs[0]).any(), "the straight line must cross det A = 0 for this test"
    req = PlanRequest(Waypoint(2, a), Waypoint(2, b), LIMITS)
    p = plan(ROBOT, req)
    check_trajectory(ROBOT, req, p.trajectory(1e-3))


def test_goal_in_another_aspect_needs_mode_1_and_the_manifold_policy():
    start, goal = Waypoint(2, [0.0, 0.0, 0.2]), Waypoint(2, [-0.3, 0.3, -0.3])
    assert label(ROBOT, Mode(2), start.pose, SIGMA) != label(ROBOT, Mode(2), goal.pose, SIGMA)
    with pytest.raises(NoRouteError, match="another aspect"):
        plan(ROBOT, PlanRequest(start, goal, LIMITS))
    with pytest.raises(NoRouteError, match="another aspect"):
        SegmentProblem(ROBOT, 2).solve(start.pose, goal.pose, LIMITS)
    req = PlanRequest(start, goal, LIMITS, transitions=Transitions("manifold", 0.5))
    p = plan(ROBOT, req)
    assert p.modes == [Mode(2), Mode(1), Mode(2)]
    # The aspect changes across x = -9/40: the two switches lie on either side.
    xs = sorted(q[0] for q in p.switch_poses)
    assert xs[0] < -9 / 40 < xs[1]
    check_trajectory(ROBOT, req, p.trajectory(1e-3))


def test_near_singular_start_is_refused_with_the_values():
    start = Waypoint(2, [-9 / 40 + 1e-4, 0.0, 0.1])
    with pytest.raises(SingularPoseError, match=r"start: \|det A\| = .* below the mode-2 margin 0.002"):
        plan(ROBOT, PlanRequest(start, Waypoint(2, [0.1, 0.0, 0.1]), LIMITS))


def test_unreachable_goal_names_the_leg():
    with pytest.raises(UnreachablePoseError, match=r"goal: .*leg 3"):
        plan(ROBOT, PlanRequest(Waypoint(2, [0.0, 0.0, 0.0]), Waypoint(2, [0.7, 0.0, 0.0]), LIMITS))


def test_alpha_and_alpha_plus_two_pi_are_one_pose():
    start = Waypoint(2, [0.05, 0.0, 0.1])
    d1 = plan(ROBOT, PlanRequest(start, Waypoint(2, [0.1, 0.1, 0.4]), LIMITS)).duration
    d2 = plan(ROBOT, PlanRequest(start, Waypoint(2, [0.1, 0.1, 0.4 + 2 * np.pi], unwrapped=True), LIMITS)).duration
    assert d1 == pytest.approx(d2, rel=1e-6)
    with pytest.raises(ValueError, match="pose.alpha"):  # the scenario layer's rule, |alpha| <= pi, by default
        Waypoint(2, [0.1, 0.1, 0.4 + 2 * np.pi])


def test_tour_through_all_four_modes_with_waypoints():
    req = PlanRequest(Waypoint(3, [0.05, 0.0, 0.1]), Waypoint(4, [0.1, 0.1, 0.2]), LIMITS,
                      waypoints=(Waypoint(1, [0.1, 0.1, 0.1]), Waypoint(2, [0.1, 0.2, 0.3])))
    p = plan(ROBOT, req)
    assert [int(m) for m in dict.fromkeys(p.modes)] == [3, 1, 2, 4]
    check_trajectory(ROBOT, req, p.trajectory(2e-3))


def test_smooth_objective_trades_time_for_less_jerk():
    a, b = [0.1, 0.0, 0.2], [-0.1, 0.3, -0.3]
    fast = plan(ROBOT, PlanRequest(Waypoint(2, a), Waypoint(2, b), LIMITS, objective="time"))
    smooth = plan(ROBOT, PlanRequest(Waypoint(2, a), Waypoint(2, b), LIMITS, objective="smooth"))
    jerk = [float(np.sum(s.j**2 * np.diff(s.t)[:, None])) for s in (fast.segments[0], smooth.segments[0])]
    assert smooth.duration >= fast.duration - 1e-9
    assert jerk[1] < jerk[0]


def test_stroke_limits_are_respected():
    a, b = [0.0, -0.2, 0.0], [0.1, 0.25, 0.1]
    lim = Limits(1.0, 5.0, 50.0, stroke=(-1.2, 1.3))
    rho = ROBOT.ik(1, np.array([a, b]), SIGMA)
    assert rho.max() <= 1.3 and rho.min() >= -1.2
    req = PlanRequest(Waypoint(1, a), Waypoint(1, b), lim)
    check_trajectory(ROBOT, req, plan(ROBOT, req).trajectory(2e-3))


def test_segment_problem_takes_a_users_obstacle_constraint():
    seg = SegmentProblem(ROBOT, 2, knots=40)
    start, goal = np.array([0.1, 0.0, 0.2]), np.array([-0.1, 0.3, -0.3])
    free = seg.solve(start, goal, LIMITS)
    # An obstacle disc (in x, y) right on the unconstrained path.
    k = len(free.X) // 2
    centre, r = free.X[k, :2], 0.04
    X = seg.X
    seg.add_constraint((X[0, :] - centre[0]) ** 2 + (X[1, :] - centre[1]) ** 2, lb=r**2)
    sol = seg.solve(start, goal, LIMITS)
    assert sol.check.ok, sol.check.violations
    dist = np.hypot(sol.X[:, 0] - centre[0], sol.X[:, 1] - centre[1])
    assert dist.min() >= r - 1e-6
    assert sol.T > free.T


def test_plan_reports_how_it_was_obtained():
    req = PlanRequest(Waypoint(1, [0, 0, 0]), Waypoint(4, [0.2, 0.1, 0.1]), LIMITS)
    p = plan(ROBOT, req)
    # Both legs' time-optimal rest-to-rest motions pass the verifier: no NLP is solved.
    assert p.status is PlanStatus.SHORTCUT and p.stats.attempts == 0 and p.stats.solver == {}
    assert p.stats.route == [1, 4] and p.stats.shortcuts == [0, 1]
    # the dwell is rounded up to whole output samples, never shorter than asked
    rest = p.duration - sum(s.T for s in p.segments)
    assert 0.5 <= rest < 0.5 + p.dt
    assert p.verification.ok and p.verification.certified
    nlp = plan(ROBOT, req, PlannerOptions(shortcut=False))
    assert nlp.status is PlanStatus.SOLVED and nlp.stats.solver["success"] and nlp.stats.attempts == 1
    assert nlp.duration > p.duration and nlp.verification.certified


def test_pose_bounds_are_kept_where_the_free_motion_leaves_them():
    a, b = [0.1, 0.0, 0.2], [-0.1, 0.3, -0.3]
    free = plan(ROBOT, PlanRequest(Waypoint(2, a), Waypoint(2, b), LIMITS)).trajectory(1e-3)
    assert free.pose[:, 3].min() < -0.3 - 1e-4, "the free motion overshoots alpha"
    req = PlanRequest(Waypoint(2, a), Waypoint(2, b), LIMITS, pose_bounds={"alpha": (-0.3, 0.2)})
    traj = plan(ROBOT, req).trajectory(1e-3)
    check_trajectory(ROBOT, req, traj)
    assert traj.pose[:, 3].min() >= -0.3 - 1e-9 and traj.pose[:, 3].max() <= 0.2 + 1e-9


def test_pose_bounds_that_exclude_a_stop_are_an_error():
    with pytest.raises(UnreachablePoseError, match=r"goal: x = .* outside the pose bounds"):
        plan(ROBOT, PlanRequest(Waypoint(2, [0.0, 0.0, 0.0]), Waypoint(2, [0.2, 0.0, 0.0]), LIMITS,
                                pose_bounds={"x": (-0.1, 0.1)}))



def test_no_route_names_the_singular_home_pose_of_the_working_mode():
    # With sigma1 != sigma2 the home pose is a parallel singularity in modes 1 and 3.
    req = PlanRequest(Waypoint(1, [0.05, 0.0, 0.2]), Waypoint(2, [0.1, 0.0, 0.1]), LIMITS,
                      working_mode=(1, -1, 1))
    with pytest.raises(NoRouteError, match=r"home pose is within the margins of a singularity in mode 1 .*mode 3"):
        plan(ROBOT, req)


def test_warm_start_replans_a_nearby_goal_in_fewer_iterations_to_the_same_optimum():
    seg = SegmentProblem(ROBOT, 2, knots=40)
    start, goal = np.array([0.1, 0.0, 0.2]), np.array([-0.1, 0.3, -0.3])
    seg.solve(start, goal, LIMITS)
    moved = goal + np.array([1e-3, -1e-3, 1e-3])
    cold = seg.solve(start, moved, LIMITS)
    seg.solve(start, goal, LIMITS)
    warm = seg.solve(start, moved, LIMITS, warm_start=True)
    assert warm.stats["warm_start"] and not cold.stats["warm_start"]
    assert warm.check.ok
    assert warm.stats["iter_count"] < cold.stats["iter_count"]
    assert warm.T == pytest.approx(cold.T, rel=1e-7)


def test_time_optimal_shortcut_reaches_the_lower_bound_and_is_verified():
    req = PlanRequest(Waypoint(1, [0.1, 0.0, 0.2]), Waypoint(1, [-0.2, 0.3, -0.1]), LIMITS)
    p = plan(ROBOT, req)
    optimised = plan(ROBOT, req, PlannerOptions(shortcut=False))
    assert p.stats.shortcuts == [0] and p.segments[0].time_optimal
    rho = ROBOT.ik(1, np.array([req.start.pose, req.goal.pose]), SIGMA)
    assert p.duration == pytest.approx(lower_bound(rho[0], rho[1], LIMITS), rel=1e-9)
    assert p.duration < optimised.duration
    for traj in (p.trajectory(1e-3), p.trajectory(1e-3)):
        check_trajectory(ROBOT, req, traj)


def test_smooth_objective_takes_no_shortcut():
    req = PlanRequest(Waypoint(1, [0.1, 0.0, 0.2]), Waypoint(1, [-0.2, 0.3, -0.1]), LIMITS, objective="smooth")
    p = plan(ROBOT, req)
    assert p.stats.shortcuts == [] and p.status in (PlanStatus.SOLVED, PlanStatus.REFINED)
