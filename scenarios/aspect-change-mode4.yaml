# An aspect change in mode 4 through mode 1 (manifold policy), in working mode [1, -1, 1]
# (sigma2 != sigma3): mode 4's det A vanishes on alpha = 0 at z = (80 sqrt(391) - 1564)/45
# ~ 0.3977 (errata E9), while mode 1 is regular along x = 0 there. Start below, goal above.
name: aspect-change-mode4
working_mode: [1, -1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: manifold, dwell: 0.5}
start: {mode: 4, pose: {y: 0.0, z: 0.2, alpha: 0.1}}
goal:  {mode: 4, pose: {y: 0.0, z: 0.55, alpha: 0.1}}
