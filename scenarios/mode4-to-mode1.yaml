# Cross-mode plan: mode 4 as the start, mode 1 as the goal, with the manifold policy: modes
# 4 and 1 share the poses with x = alpha = 0, so the switch need not be at the home pose.
name: mode4-to-mode1
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: manifold, dwell: 0.5}
start: {mode: 4, pose: {y: 0.0, z: 0.2, alpha: 0.2}}
goal:  {mode: 1, pose: {x: 0.1, y: 0.2, z: 0.2}}
