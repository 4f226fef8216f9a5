# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 34.7, min |det B|/eps_B 87.4.
name: m3-random-18
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.15176558675425772, y: 0.19398279844518684, alpha: -0.3355719367629138}}
goal:  {mode: 3, pose: {x: 0.06842095391595537, y: 0.22748549405393853, alpha: 0.014897915279457496}}
