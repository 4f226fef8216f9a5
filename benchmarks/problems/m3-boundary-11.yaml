# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 53.2, min |det B|/eps_B 3.46.
name: m3-boundary-11
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.06342641497030899, y: -0.006051679587177283, alpha: -0.8038924649924561}}
goal:  {mode: 3, pose: {x: -0.5224225968085157, y: 0.11547306904861243, alpha: -1.0713466907388933}}
