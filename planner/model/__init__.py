"""The problem statement and the motion data model: what flows between the rooms (numpy and `kinematics` only)."""
