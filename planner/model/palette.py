"""The colours a trajectory is drawn in, one palette for the PNG plot (`planner.edge.writers`)
and the playback (`viewer`): each mode's band and each actuator's traces (hex RGB)."""

from __future__ import annotations

MODE_COLORS = {1: "#1f77b4", 2: "#2ca02c", 3: "#ff7f0e", 4: "#9467bd"}
"""Operation mode -> colour of its time band."""
ACTUATOR_COLORS = ("#d62728", "#1f77b4", "#2ca02c")
"""rho1, rho2, rho3 (and leg i in the 3D view)."""
POSE_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd")
"""x, y, z, alpha."""
