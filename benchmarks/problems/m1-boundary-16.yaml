# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 38.1, min |det B|/eps_B 4.78.
name: m1-boundary-16
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.3567936705209054, y: -0.26704213445005154, z: 0.2064594834455431}}
goal:  {mode: 1, pose: {x: 0.5453178167399133, y: -0.25085208785360946, z: 0.7160023870304839}}
