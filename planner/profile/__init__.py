"""Profiles in time: Ruckig's time-optimal motions, motions from a moving start, the motion on the output grid."""
