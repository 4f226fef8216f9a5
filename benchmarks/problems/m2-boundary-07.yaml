# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 58.8, min |det B|/eps_B 4.82.
name: m2-boundary-07
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.5321040496213916, y: -0.11610734897712865, alpha: -1.079968415066407}}
goal:  {mode: 2, pose: {x: -0.5978884724082498, y: -0.3428000693146876, alpha: -0.5904062157923957}}
