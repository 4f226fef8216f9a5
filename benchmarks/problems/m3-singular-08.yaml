# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.18, min |det B|/eps_B 0.175; leaves the workspace.
name: m3-singular-08
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.06153400338007464, y: -0.2356069451924447, alpha: -2.741700992135541}}
goal:  {mode: 3, pose: {x: -0.36122863057389387, y: -0.24446185739969284, alpha: 0.4587703993666312}}
