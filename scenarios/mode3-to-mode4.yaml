# Cross-mode plan: mode 3 as the start, mode 4 as the goal, switching at the home pose.
name: mode3-to-mode4
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 3, pose: {x: -0.1, y: 0.0, alpha: -0.15}}
goal:  {mode: 4, pose: {y: 0.2, z: 0.15, alpha: 0.2}}
