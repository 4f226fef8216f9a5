# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 42.2, min |det B|/eps_B 87.6.
name: m2-random-14
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.14026369199687067, y: -0.09801168372060592, alpha: -0.12261812219297141}}
goal:  {mode: 2, pose: {x: 0.15974877365971785, y: 0.08321955770608114, alpha: -0.4898987163743551}}
