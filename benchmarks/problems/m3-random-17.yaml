# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 43.8, min |det B|/eps_B 85.4.
name: m3-random-17
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.17897874454156315, y: -0.11752590510520614, alpha: -0.3220902218073645}}
goal:  {mode: 3, pose: {x: -0.006314649988724608, y: 0.14421608208787873, alpha: -0.19093956156365116}}
