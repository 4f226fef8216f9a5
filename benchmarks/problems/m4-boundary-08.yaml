# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 9.17, min |det B|/eps_B 5.96.
name: m4-boundary-08
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.18881783601184648, z: 0.9679059359896729, alpha: 0.6008625031071766}}
goal:  {mode: 4, pose: {y: 0.26941834684150534, z: -0.0040085644659424435, alpha: 0.6620634858662902}}
