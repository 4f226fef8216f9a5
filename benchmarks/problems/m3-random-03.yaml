# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 43, min |det B|/eps_B 85.4.
name: m3-random-03
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.12435778797694247, y: -0.29793679571308646, alpha: -0.18065394959662523}}
goal:  {mode: 3, pose: {x: 0.15288384759466894, y: -0.028908109185026953, alpha: -0.5384536232485708}}
