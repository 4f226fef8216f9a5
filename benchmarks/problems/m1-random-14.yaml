# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.9, min |det B|/eps_B 5.4.
name: m1-random-14
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.04107049987455369, y: 0.20014160417109256, z: 0.0672821808344044}}
goal:  {mode: 1, pose: {x: -0.08831267307181534, y: 0.12128380688423379, z: -0.19543297313402452}}
