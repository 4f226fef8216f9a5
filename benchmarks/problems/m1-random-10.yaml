# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36, min |det B|/eps_B 99.2.
name: m1-random-10
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.22274711889354687, y: 0.21718784563285548, z: 0.23794514250713694}}
goal:  {mode: 1, pose: {x: 0.10918688165645135, y: -0.02739697191314666, z: 0.042662662626170356}}
