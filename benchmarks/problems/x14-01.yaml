# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 1 -> mode 4 through the home pose.
name: x14-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.17088693570458796, y: 0.036110423102485356, z: 0.01881945106105848}}
goal:  {mode: 4, pose: {y: -0.053873317452796, z: -0.00043011401507137004, alpha: 0.09910327433109833}}
