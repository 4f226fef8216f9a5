# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 35, min |det B|/eps_B 3.25.
name: m1-boundary-23
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.558312528344125, y: -0.07896774034732168, z: 0.534270941357422}}
goal:  {mode: 1, pose: {x: -0.7741034337089352, y: 0.14921275759595076, z: 0.17178714120554228}}
