# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 16.5, min |det B|/eps_B 4.74.
name: m2-boundary-10
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.5979743167382086, y: 0.1564880943430107, alpha: -0.6891224136556559}}
goal:  {mode: 2, pose: {x: -0.38721663944205464, y: 0.22363713901958548, alpha: 0.8272109396591891}}
