# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 2 -> mode 4 through the home pose.
name: x24-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.2643965672283727, y: -0.28966897733269553, alpha: 0.6102554534089997}}
goal:  {mode: 4, pose: {y: 0.13163972258267803, z: 0.021856117762050153, alpha: 0.1587873328117808}}
