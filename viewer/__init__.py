"""Playback of planned trajectories: the robot in 3D (HTML, plotly) and as a GIF.

Reads only the CSV format (`planner.edge.writers.read_csv`) and `kinematics`; nothing here plans.
"""

from .scene import Scene, dwell_intervals, frame_rows, nearest_rows

__all__ = ["Scene", "dwell_intervals", "frame_rows", "nearest_rows"]
