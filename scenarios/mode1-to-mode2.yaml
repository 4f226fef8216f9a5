# Cross-mode plan: mode 1 as the start, mode 2 as the goal; the switch happens at rest at
# the home pose (x = z = alpha = 0) with the default home policy and dwell.
name: mode1-to-mode2
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 1, pose: {x: 0.1, y: 0.1, z: 0.1}}
goal:  {mode: 2, pose: {x: -0.1, y: 0.0, alpha: 0.2}}
