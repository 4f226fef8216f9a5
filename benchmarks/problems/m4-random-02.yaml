# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 28.8, min |det B|/eps_B 73.9.
name: m4-random-02
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.28363060590324296, z: -0.07974812081899085, alpha: 0.0032654091500932125}}
goal:  {mode: 4, pose: {y: -0.1980319800327743, z: 0.11065579834691602, alpha: -0.14766148262466028}}
