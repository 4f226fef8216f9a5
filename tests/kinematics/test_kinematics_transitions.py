"""Mode switches: on every transition manifold the actuators do not move.

A switch locks/releases joints with the robot at rest, so for every working mode the IK in
mode a of a pose on the a<->b manifold must equal the IK in mode b of the same platform
configuration written in b's coordinates (switch_pose). Manifolds: 1<->2 and 1<->3 on
z = alpha = 0, 1<->4 on x = alpha = 0, between two rotating modes only the home pose
x = z = alpha = 0 (any y).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics import FULL_COORDS, WORKING_MODES, NotOnManifoldError, Robot, manifold

ROBOTS = {"paper": Robot(), "other": Robot(d1=0.7, d2=1.1, d3=0.15, d4=0.05, l=1.2)}
PAIRS = list(itertools.permutations((1, 2, 3, 4), 2))

robots = pytest.mark.parametrize("robot", list(ROBOTS.values()), ids=list(ROBOTS))


def test_manifolds_are_the_papers():
    zero = {frozenset(p): set(manifold(*p).zero) for p in PAIRS}
    assert zero[frozenset((1, 2))] == {"z", "alpha"}
    assert zero[frozenset((1, 3))] == {"z", "alpha"}
    assert zero[frozenset((1, 4))] == {"x", "alpha"}
    for p in ((2, 3), (2, 4), (3, 4)):
        assert zero[frozenset(p)] == {"x", "z", "alpha"}


@robots
@pytest.mark.parametrize("pair", PAIRS, ids=[f"{a}->{b}" for a, b in PAIRS])
@settings(max_examples=10, deadline=None)
@given(free=st.lists(st.floats(-0.4, 0.4), min_size=4, max_size=4), y=st.floats(-2.0, 2.0))
def test_rho_is_identical_on_both_sides_of_every_manifold_for_all_working_modes(robot, pair, free, y):
    a, b = pair
    m = manifold(a, b)
    full = np.array(free) * robot.geometry.l
    full[FULL_COORDS.index("y")] = y
    full = m.project(full)  # zero the manifold's locked coordinates
    pose_a = robot.from_full(a, full)
    pose_b = robot.switch_pose(a, b, pose_a)
    assert np.array_equal(robot.to_full(b, pose_b), full)
    for sigma in WORKING_MODES:
        rho_a = robot.ik(a, pose_a, sigma)
        rho_b = robot.ik(b, pose_b, sigma)
        assert np.array_equal(np.isnan(rho_a), np.isnan(rho_b))
        assert np.allclose(rho_a, rho_b, rtol=0, atol=1e-14, equal_nan=True), (sigma, rho_a, rho_b)
        # and the platform points coincide, so the switch is at rest
        if np.isfinite(rho_a).all():
            assert np.allclose(robot.points(a, pose_a, rho_a)[1], robot.points(b, pose_b, rho_b)[1],
                               atol=1e-15)


@robots
@pytest.mark.parametrize("y", [0.0, 0.25, -1.0])
def test_home_pose_in_all_four_modes_gives_the_same_rho_for_every_working_mode(robot, y):
    for sigma in WORKING_MODES:
        rhos = [robot.ik(mode, robot.home_pose(mode, y), sigma) for mode in (1, 2, 3, 4)]
        assert np.isfinite(rhos[0]).all()
        for rho in rhos[1:]:
            assert np.allclose(rho, rhos[0], rtol=0, atol=1e-14), (sigma, rhos)
        # sigma_i = sign(rho_i - y): legs above/below the platform
        assert np.array_equal(np.sign(rhos[0] - y), sigma)


def test_home_pose_has_x_z_alpha_zero_in_each_modes_coordinates():
    robot = Robot()
    assert np.array_equal(robot.home_pose(1, 0.3), [0.0, 0.3, 0.0])  # x, y, z
    assert np.array_equal(robot.home_pose(2, 0.3), [0.0, 0.3, 0.0])  # x, y, alpha
    assert np.array_equal(robot.home_pose(3, 0.3), [0.0, 0.3, 0.0])  # x, y, alpha
    assert np.array_equal(robot.home_pose(4, 0.3), [0.3, 0.0, 0.0])  # y, z, alpha


@pytest.mark.parametrize(
    "a, b, pose, coordinate",
    [
        (1, 2, [0.1, 0.0, 0.2], "z"),
        (1, 3, [0.1, 0.0, -0.2], "z"),
        (1, 4, [0.1, 0.0, 0.2], "x"),
        (2, 1, [0.1, 0.0, 0.3], "alpha"),
        (2, 3, [0.1, 0.0, 0.0], "x"),
        (4, 2, [0.0, 0.2, 0.0], "z"),
        (3, 4, [0.0, 0.0, 0.5], "alpha"),
    ],
)
def test_switch_pose_off_the_manifold_raises_naming_the_coordinate(a, b, pose, coordinate):
    with pytest.raises(NotOnManifoldError, match=rf"\b{coordinate}\b must be 0"):
        Robot().switch_pose(a, b, pose)


def test_manifold_of_a_mode_with_itself_is_an_error():
    with pytest.raises(ValueError, match="modes"):
        manifold(2, 2)
