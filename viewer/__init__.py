"""Playback of planned trajectories: the robot in 3D (HTML, plotly) and as a GIF.

Reads a `Trajectory` and `Margins` (the data model, `planner.model`) and `kinematics` only;
`mmpr-view` (`mmpr.view`) reads the CSV for it. Nothing here plans.
"""

from .scene import Scene, dwell_intervals, frame_rows, nearest_rows

__all__ = ["Scene", "dwell_intervals", "frame_rows", "nearest_rows"]
