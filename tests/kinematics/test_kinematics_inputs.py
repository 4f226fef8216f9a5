"""Bad inputs are refused with a ValueError naming the field; strict IK names the leg."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kinematics import Geometry, KinematicsError, Robot, UnreachableError

robot = Robot()
POSE = [0.05, 0.1, 0.02]
RHO = robot.ik(1, POSE)


@pytest.mark.parametrize(
    "call",
    [
        lambda: robot.ik(1, [0.0, 0.0]),
        lambda: robot.ik(1, 0.5),
        lambda: robot.ik(1, np.zeros((4, 2))),
        lambda: robot.constraints(1, np.zeros((2, 4)), RHO),
        lambda: robot.jacobians(2, POSE, [1.0, 2.0]),
        lambda: robot.dk(3, [[1.0, 1.0]]),
        lambda: robot.dk_nearest(2, RHO, (1, 1, 1), [0.0, 0.0]),
    ],
    ids=["ik-2", "ik-scalar", "ik-4x2", "F-pose-2x4", "jac-rho-2", "dk-1x2", "nearest-ref-2"],
)
def test_wrong_shape_raises_value_error_naming_the_argument(call):
    with pytest.raises(ValueError, match=r"(pose|rho|reference): expected an array of shape \(\.\.\., 3\)"):
        call()


@pytest.mark.parametrize("mode", [0, 5, -1, True, False, np.True_, 1.5, None, "five", float("nan")])
def test_invalid_mode_raises_value_error_naming_mode(mode):
    for call in (lambda: robot.ik(mode, POSE), lambda: robot.dk(mode, RHO),
                 lambda: robot.model(mode), lambda: robot.home_pose(mode)):
        with pytest.raises(ValueError, match=r"^mode: must be one of 1, 2, 3, 4"):
            call()


def test_integral_mode_numbers_are_accepted():
    assert np.array_equal(robot.ik(2.0, POSE), robot.ik(2, POSE))
    assert np.array_equal(robot.ik(np.int64(2), POSE), robot.ik(2, POSE))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_pose_or_rho_raises_value_error_naming_it(bad):
    with pytest.raises(ValueError, match="^pose: contains NaN"):
        robot.ik(1, [0.0, bad, 0.0])
    with pytest.raises(ValueError, match="^pose: contains NaN"):
        robot.constraints(2, [[0.0, 0.0, 0.0], [bad, 0.0, 0.0]], RHO)
    with pytest.raises(ValueError, match="^rho: contains NaN"):
        robot.dk(1, [bad, 0.0, 0.0])
    with pytest.raises(ValueError, match="^reference: contains NaN"):
        robot.dk_nearest(1, RHO, (1, 1, 1), [0.0, bad, 0.0])


@pytest.mark.parametrize(
    "sigma", [(1, 0, 1), (1, 1), (1, 1, 1, 1), (2, 1, 1), (1, -1, 0.5), (True, True, True), "abc",
              (1, np.nan, 1)],
)
def test_invalid_working_mode_raises_value_error_naming_working_mode(sigma):
    with pytest.raises(ValueError, match="^working_mode: "):
        robot.ik(1, POSE, sigma)
    with pytest.raises(ValueError, match="^working_mode: "):
        robot.dk_nearest(1, RHO, sigma, POSE)


@pytest.mark.parametrize(
    "field, value",
    [("d1", -1.0), ("d1", 0.0), ("d2", -0.5), ("l", math.nan), ("l", math.inf), ("d3", "a"),
     ("d4", None), ("d2", True), ("l", 1j), ("d3", [0.1])],
)
def test_bad_geometry_raises_value_error_naming_the_field(field, value):
    with pytest.raises(ValueError, match=rf"^{field}: "):
        Robot(**{field: value})
    with pytest.raises(ValueError, match=rf"^{field}: "):
        Geometry(**{field: value})


def test_geometry_accepts_numpy_and_integer_numbers():
    g = Robot(d1=np.float64(0.5), d2=1, l=np.int64(1)).geometry
    assert g == Geometry() and isinstance(g.l, float)


def test_kinematics_errors_are_value_errors():
    assert issubclass(UnreachableError, KinematicsError) and issubclass(KinematicsError, ValueError)


@pytest.mark.parametrize(
    "mode, pose, leg",
    [
        # mode 1, leg 3: (z - 4/5)^2 = 1.21 > 1, legs 1, 2: (x +- 3/20)^2 + z^2 < 1
        (1, [0.0, 0.0, -0.3], 3),
        # mode 1, leg 1 only: (x + 3/20)^2 + z^2 = 1.2904; leg 2: 0.7684; leg 3: 0.8469
        (1, [0.87, 0.0, 0.5], 1),
        # mode 1, leg 2 only (mirror image)
        (1, [-0.87, 0.0, 0.5], 2),
        # mode 2, leg 3: x^2 = 0.49 > 9/25; legs 1, 2 reach
        (2, [-0.7, 0.0, 0.0], 3),
        # mode 4, leg 2 (and 1): z^2 = 0.98 > 391/400; the first leg is named
        (4, [0.0, 0.99, 0.0], 1),
    ],
)
def test_strict_ik_raises_unreachable_error_naming_the_leg(mode, pose, leg):
    assert np.isnan(robot.ik(mode, pose)).all()  # not strict: a NaN row
    with pytest.raises(UnreachableError, match=rf"out of reach of leg {leg} in mode {mode}") as info:
        robot.ik(mode, pose, strict=True)
    assert info.value.leg == leg and info.value.discriminant < 0


def test_strict_ik_names_the_batch_index_and_passes_reachable_batches():
    poses = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, -0.3]])
    with pytest.raises(UnreachableError, match=r"leg 3 in mode 1 at batch index \(2,\)"):
        robot.ik(1, poses, strict=True)
    assert np.array_equal(robot.ik(1, poses[:2], strict=True), robot.ik(1, poses[:2]))


def test_robot_with_d2_minus_2d4_equal_to_l_is_degenerate_in_modes_2_and_3():
    """Robot(d1=0.7, d2=1.3, d3=0.15, d4=0.05, l=1.2) has d2 - 2 d4 = l: leg 3 hangs straight
    down at the home pose (a serial singularity, rho3 = y in every working mode) and modes 2
    and 3 reach only x = 0 (mode 2: x^2 + (y - rho3)^2 = 0; mode 3 also alpha = 0)."""
    odd = Robot(d1=0.7, d2=1.3, d3=0.15, d4=0.05, l=1.2)
    for mode in (1, 2, 3, 4):
        home = odd.home_pose(mode, 0.4)
        disc = odd.model(mode).numpy["ik_discriminant"](home)[0]
        assert abs(disc[2]) <= 1e-12 and disc[:2].min() > 0.1  # leg 3 on its reach boundary
    rng = np.random.default_rng(0)
    X = rng.uniform([-1, -1, -np.pi], [1, 1, np.pi], (1000, 3))
    X = X[np.abs(X[:, 0]) > 1e-6]
    assert np.isnan(odd.ik(2, X)).all() and np.isnan(odd.ik(3, X)).all()
