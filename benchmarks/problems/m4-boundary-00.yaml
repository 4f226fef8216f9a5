# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 6.35, min |det B|/eps_B 4.43.
name: m4-boundary-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.07618195997234273, z: 0.605735062846261, alpha: -1.0092709120620804}}
goal:  {mode: 4, pose: {y: 0.14371752803152593, z: 0.9743651511727422, alpha: 0.02046351039446037}}
