# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 7.8, min |det B|/eps_B 80.6.
name: m2-random-07
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.17548139451476413, y: -0.17122924678140922, alpha: 0.3383432773465844}}
goal:  {mode: 2, pose: {x: 0.2352184918313357, y: 0.14261120504320546, alpha: -0.5901698865786156}}
