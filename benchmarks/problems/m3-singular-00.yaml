# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.13, min |det B|/eps_B 1.27; leaves the workspace.
name: m3-singular-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.3802294608262622, y: -0.0033537143782815804, alpha: 0.35224511075071563}}
goal:  {mode: 3, pose: {x: -0.03997493753092596, y: -0.06761414824849926, alpha: -2.9908829544378253}}
