# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 13.8, min |det B|/eps_B 91.9.
name: m2-random-08
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.06553797966645009, y: -0.1417978962970352, alpha: -0.9516713620793029}}
goal:  {mode: 2, pose: {x: -0.08552919343946475, y: 0.08751338417043353, alpha: -0.8206620090834049}}
