# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 9.26, min |det B|/eps_B 4.81.
name: m4-boundary-06
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.15475815945603089, z: 0.619362809638645, alpha: -0.8677502851527448}}
goal:  {mode: 4, pose: {y: 0.39056686119189044, z: 0.9647167288438563, alpha: 1.2910469921269492}}
