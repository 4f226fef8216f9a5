# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 39.6, min |det B|/eps_B 69.
name: m1-random-17
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.17152363689551692, y: 0.22699335270102333, z: -0.04918653366632886}}
goal:  {mode: 1, pose: {x: -0.23353821111410528, y: -0.11863270340086662, z: -0.05125665923504197}}
