# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 68.5, min |det B|/eps_B 80.9.
name: m2-random-21
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.19968396980213615, y: -0.03554960508061855, alpha: 0.37605136869421574}}
goal:  {mode: 2, pose: {x: 0.2281115267414786, y: -0.19461327218417068, alpha: 0.7634414347212204}}
