# An aspect change in mode 2 through mode 1 (manifold policy): start and goal lie on both
# sides of mode 2's parallel singularity x = -9/40 (second det A factor). Mode 2 cannot
# cross it, mode 1 is regular there: switch to mode 1 on z = alpha = 0, translate across
# x = -9/40, switch back.
name: aspect-change-mode2
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: manifold, dwell: 0.5}
start: {mode: 2, pose: {x: -0.1, y: 0.0, alpha: 0.1}}
goal:  {mode: 2, pose: {x: -0.35, y: 0.0, alpha: 0.1}}
