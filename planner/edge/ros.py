"""The files a ROS 2 user needs next to the trajectory (`mmpr-plan --ros DIR`):

- `<stem>.segment<k>.yaml` per segment: its `trajectory_msgs/JointTrajectory` (as in
  `trajectory_yaml_bytes`: index, mode, t_start, trajectory) and a `constraints` block in
  ros2_control's joint_trajectory_controller parameter names (`goal_time`,
  `stopped_velocity_tolerance`, per joint `trajectory` and `goal`), also given as a
  FollowJointTrajectory goal's `goal_tolerance` / `goal_time_tolerance`;
- `<stem>.joint_limits.yaml`: MoveIt's joint limits (`joint_limits:` per joint with the
  `has_*` flags: position = the stroke, velocity, acceleration, jerk, effort = limits.max_force)
  and `default_velocity_scaling_factor` / `default_acceleration_scaling_factor` = the
  scenario's scalings (the limits are written unscaled, as MoveIt reads them);
- `<stem>.README.md`: how a lock controller sequences the segments at each mode switch.

The tolerances (docs/scenarios.md, "ROS 2 files"): the goal and path tolerance of every joint is
`POSITION_TOLERANCE` x l, the tolerance within which mmpr-sim plays the plan (a fraction of the
leg length); stopped_velocity_tolerance = that length per `goal_time`; goal_time = half the
dwell (the other half is the lock change's), or one output.dt without a dwell.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from planner.edge.writers import JOINT_NAMES, _time_from_start, _yaml_float, _yaml_list, check_trajectory, segment_runs
from planner.model.trajectory import Trajectory

__all__ = ["POSITION_TOLERANCE", "RosTolerances", "joint_limits_yaml_bytes", "ros_files", "ros_readme_bytes",
           "segment_yaml_bytes"]

POSITION_TOLERANCE = 2e-3
"""The joints' goal and path tolerance, a fraction of the leg length l: mmpr-sim's default
tolerance (sim.playback.DEFAULT_TOLERANCE), within which the simulated robot follows the plan."""


class RosTolerances:
    """goal (length unit, per joint), goal_time (s), stopped_velocity (length unit/s)."""

    def __init__(self, l: float, dwell: float, dt: float, fraction: float = POSITION_TOLERANCE):
        self.goal = fraction * float(l)
        self.goal_time = float(dwell) / 2 if dwell > 0 else float(dt)
        self.stopped_velocity = self.goal / self.goal_time


def _duration(t: float) -> str:
    sec, nanosec = _time_from_start(t)
    return f"{{sec: {sec}, nanosec: {nanosec}}}"


def segment_yaml_bytes(traj: Trajectory, run: tuple[int, int, int, int], tol: RosTolerances,
                       joint_names: Sequence[str] = JOINT_NAMES) -> bytes:
    """One segment's file (module docstring); `run` one of `segment_runs(traj)`."""
    seg, mode, lo, hi = run
    t0 = float(traj.t[lo])
    out = [f"index: {seg}", f"mode: {mode}", f"t_start: {_duration(t0)}",
           "constraints:  # joint_trajectory_controller parameters (ros2_control)",
           f"  goal_time: {_yaml_float(tol.goal_time)}",
           f"  stopped_velocity_tolerance: {_yaml_float(tol.stopped_velocity)}"]
    out += [f"  {n}: {{trajectory: {_yaml_float(tol.goal)}, goal: {_yaml_float(tol.goal)}}}" for n in joint_names]
    out += [f"goal_time_tolerance: {_duration(tol.goal_time)}  # control_msgs/FollowJointTrajectory goal",
            "goal_tolerance:"]
    out += [f"- {{name: {n}, position: {_yaml_float(tol.goal)}, velocity: {_yaml_float(tol.stopped_velocity)}, "
            f"acceleration: 0.0}}" for n in joint_names]
    out += ["path_tolerance:"]
    out += [f"- {{name: {n}, position: {_yaml_float(tol.goal)}, velocity: 0.0, acceleration: 0.0}}"
            for n in joint_names]
    out += ["trajectory:", "  header:", "    stamp: {sec: 0, nanosec: 0}", "    frame_id: ''",
            "  joint_names: [" + ", ".join(joint_names) + "]", "  points:"]
    for k in range(lo, hi):
        out.append(f"  - positions: {_yaml_list(traj.rho[k])}")
        out.append(f"    velocities: {_yaml_list(traj.v[k])}")
        out.append(f"    accelerations: {_yaml_list(traj.a[k])}")
        out.append("    effort: []")
        out.append(f"    time_from_start: {_duration(float(traj.t[k]) - t0)}")
    return ("\n".join(out) + "\n").encode("ascii")


def joint_limits_yaml_bytes(limits, velocity_scaling: float = 1.0, acceleration_scaling: float = 1.0,
                            max_force=None, joint_names: Sequence[str] = JOINT_NAMES) -> bytes:
    """MoveIt's joint_limits.yaml of `limits`, the unscaled limits: a scenario's `limits`
    (`LimitsSpec`) or a `planner.model.problem.Limits` (max_velocity, max_acceleration,
    max_jerk per actuator, the stroke); the scalings as MoveIt's default factors; max_force
    (a number or 3) or None."""
    vel = np.broadcast_to(np.asarray(limits.max_velocity, dtype=float), (3,))
    acc = np.broadcast_to(np.asarray(limits.max_acceleration, dtype=float), (3,))
    jerk = np.broadcast_to(np.asarray(limits.max_jerk, dtype=float), (3,))
    stroke = limits.stroke
    if stroke is not None:
        if hasattr(limits, "stroke_bounds"):  # Limits: (lo (3,), hi (3,))
            lo, hi = limits.stroke_bounds()
            pairs = list(zip(lo.tolist(), hi.tolist()))
        else:  # LimitsSpec: ((min, max),) or one (min, max) per actuator
            pairs = [stroke[0]] * 3 if len(stroke) == 1 else list(stroke)
    force = None if max_force is None else np.broadcast_to(np.asarray(max_force, dtype=float), (3,))
    out = ["# MoveIt joint limits (moveit_core joint_limits.yaml) of the scenario; velocity and",
           "# acceleration unscaled, the scenario's scalings as MoveIt's default factors",
           f"default_velocity_scaling_factor: {_yaml_float(velocity_scaling)}",
           f"default_acceleration_scaling_factor: {_yaml_float(acceleration_scaling)}",
           "joint_limits:"]
    for i, n in enumerate(joint_names):
        out.append(f"  {n}:")
        if stroke is None:
            out += ["    has_position_limits: false"]
        else:
            out += ["    has_position_limits: true", f"    min_position: {_yaml_float(pairs[i][0])}",
                    f"    max_position: {_yaml_float(pairs[i][1])}"]
        out += ["    has_velocity_limits: true", f"    max_velocity: {_yaml_float(vel[i])}",
                "    has_acceleration_limits: true", f"    max_acceleration: {_yaml_float(acc[i])}",
                "    has_jerk_limits: true", f"    max_jerk: {_yaml_float(jerk[i])}"]
        out += (["    has_effort_limits: false"] if force is None else
                ["    has_effort_limits: true", f"    max_effort: {_yaml_float(force[i])}"])
    return ("\n".join(out) + "\n").encode("ascii")


def ros_readme_bytes(stem: str, traj: Trajectory, switches: Sequence[dict], tol: RosTolerances) -> bytes:
    """The README of how a lock controller plays the segments, with the plan's switch events
    (`Plan.report()["switches"]`: from_mode, to_mode, t_stop, t_resume)."""
    runs = segment_runs(traj)
    out = [f"# {stem}: ROS 2 files", "",
           f"Segments, in order: {', '.join(f'{stem}.segment{s}.yaml (mode {m})' for s, m, _, _ in runs)}.",
           f"Joint limits for MoveIt: {stem}.joint_limits.yaml.", "",
           "Each segment file holds one trajectory_msgs/JointTrajectory (`trajectory`), which begins and",
           "ends at rest, the joint_trajectory_controller `constraints` it was made for and the same as a",
           "FollowJointTrajectory goal's `goal_tolerance` / `goal_time_tolerance`. Play them in order:", "",
           "1. lock the segment's `mode` (its locks must hold before it moves);",
           "2. send its trajectory at its `t_start` (from the start of the plan) and wait for the goal",
           f"   (every joint within {tol.goal:.6g} of its last point, slower than {tol.stopped_velocity:.6g}/s,",
           f"   at most {tol.goal_time:.6g} s after the trajectory's end);",
           "3. when the next segment's mode differs, that is a mode switch (below): the robot rests on",
           "   the transition manifold; change the locks between t_stop and t_resume, then go on at 1.", "",
           "Mode switches (the plan report's `switches`):", ""]
    if not switches:
        out.append("- none: every segment is in one mode.")
    for sw in switches:
        out.append(f"- mode {sw['from_mode']} -> {sw['to_mode']}: at rest from t_stop = {sw['t_stop']:.6f} s "
                   f"to t_resume = {sw['t_resume']:.6f} s; release the locks of mode {sw['from_mode']} and "
                   f"engage those of mode {sw['to_mode']} in between.")
    return ("\n".join(out) + "\n").encode("utf-8")


def ros_files(directory, stem: str, traj: Trajectory, limits, switches: Sequence[dict], *, l: float,
              dwell: float, dt: float, velocity_scaling: float = 1.0, acceleration_scaling: float = 1.0,
              max_force=None) -> list[tuple[object, bytes]]:
    """(path, bytes) of every ROS file of one plan in `directory` (module docstring), to write
    with `atomic_write_many`."""
    from pathlib import Path
    check_trajectory(traj)
    d = Path(directory)
    tol = RosTolerances(l, dwell, dt)
    files: list[tuple[object, bytes]] = [(d / f"{stem}.segment{run[0]}.yaml", segment_yaml_bytes(traj, run, tol))
                                         for run in segment_runs(traj)]
    files.append((d / f"{stem}.joint_limits.yaml",
                   joint_limits_yaml_bytes(limits, velocity_scaling, acceleration_scaling, max_force)))
    files.append((d / f"{stem}.README.md", ros_readme_bytes(stem, traj, switches, tol)))
    return files
