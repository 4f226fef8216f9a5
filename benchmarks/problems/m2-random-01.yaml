# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 34.3, min |det B|/eps_B 85.2.
name: m2-random-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.09412890923443157, y: -0.24002439381877994, alpha: -0.5678980658234827}}
goal:  {mode: 2, pose: {x: 0.1880102371617482, y: 0.1655233988003415, alpha: -0.5574928245906694}}
