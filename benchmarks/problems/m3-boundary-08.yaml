# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 37.9, min |det B|/eps_B 5.5.
name: m3-boundary-08
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.48298763470648787, y: -0.1871005021957534, alpha: -1.3114855416510913}}
goal:  {mode: 3, pose: {x: -0.23929245794479992, y: -0.033632964321664294, alpha: -0.09201954048630956}}
