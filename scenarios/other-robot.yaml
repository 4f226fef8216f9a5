# A robot with other dimensions (not the paper's), cross-mode from mode 2 to mode 1.
name: other-robot
robot: {d1: 0.6, d2: 1.2, d3: 0.12, d4: 0.08, l: 1.1}
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.15}}
goal:  {mode: 1, pose: {x: -0.1, y: 0.15, z: 0.1}}
