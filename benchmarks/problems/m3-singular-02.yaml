# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.204, min |det B|/eps_B 0.31; leaves the workspace.
name: m3-singular-02
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.0020709695897380698, y: -0.08671583804558602, alpha: 0.4611136218182521}}
goal:  {mode: 3, pose: {x: -0.005490419991599715, y: 0.3823018044315192, alpha: -2.9970153665222075}}
