# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 60.1, min |det B|/eps_B 87.6.
name: m2-random-16
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.15436272152127833, y: -0.10998621009156764, alpha: 0.4463084012965104}}
goal:  {mode: 2, pose: {x: 0.16421015804142164, y: 0.21550572531937212, alpha: 0.049031619164195295}}
