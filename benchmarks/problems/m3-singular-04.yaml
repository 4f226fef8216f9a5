# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.00151, min |det B|/eps_B 12.3.
name: m3-singular-04
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.1399152401524837, y: 0.05707635729822913, alpha: 0.9355864975107284}}
goal:  {mode: 3, pose: {x: 0.5820069248501196, y: -0.0015121857208512113, alpha: 0.2678398826131474}}
