# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.7, min |det B|/eps_B 4.87.
name: m1-boundary-22
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.1324525660184579, y: -0.002451054270336095, z: 0.9536748700323316}}
goal:  {mode: 1, pose: {x: 0.05458558587875073, y: -0.39256601280530445, z: 0.6813718093599399}}
