# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 39.2, min |det B|/eps_B 93.
name: m3-random-11
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.03792011855277044, y: -0.1651669323047698, alpha: -0.23128266520101093}}
goal:  {mode: 3, pose: {x: 0.031985891273090206, y: -0.25486191144548104, alpha: -0.07983689964955776}}
