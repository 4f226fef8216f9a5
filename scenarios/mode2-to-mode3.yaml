# Cross-mode plan: mode 2 as the start, mode 3 as the goal (two rotating modes: they meet
# only at the home pose). A short dwell of 0.2 s at the switch.
name: mode2-to-mode3
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.2}
start: {mode: 2, pose: {x: 0.15, y: -0.1, alpha: -0.2}}
goal:  {mode: 3, pose: {x: 0.1, y: 0.1, alpha: 0.2}}
