# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 19.1, min |det B|/eps_B 87.1.
name: m4-random-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.043097421343549824, z: -0.030089183987132784, alpha: 0.07475703372838782}}
goal:  {mode: 4, pose: {y: -0.042813384736609394, z: 0.011850657406540788, alpha: -0.7424358352579858}}
