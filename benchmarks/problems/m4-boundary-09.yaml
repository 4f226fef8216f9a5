# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 9.51, min |det B|/eps_B 5.94.
name: m4-boundary-09
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.15754805493968527, z: 0.6005262502723447, alpha: 0.9569765279651516}}
goal:  {mode: 4, pose: {y: -0.027428629510888147, z: 0.9641159756596795, alpha: 1.0758915478011377}}
