# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 27.3, min |det B|/eps_B 62.1.
name: m4-random-04
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.2573936996598725, z: -0.11521401476437654, alpha: -0.47076835720510996}}
goal:  {mode: 4, pose: {y: -0.02629396015836566, z: -0.07675647996767876, alpha: 0.4493244844933968}}
