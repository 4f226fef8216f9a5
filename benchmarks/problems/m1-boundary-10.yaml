# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 35, min |det B|/eps_B 3.91.
name: m1-boundary-10
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.7971758801991733, y: -0.21201849630320188, z: 0.30426169559599825}}
goal:  {mode: 1, pose: {x: -0.21601914999461425, y: -0.07845747729258684, z: 0.36916310243199835}}
