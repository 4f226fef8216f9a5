# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 21.4, min |det B|/eps_B 85.5.
name: m3-random-23
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.18287961527346375, y: 0.2779041285351332, alpha: 0.24619743205661404}}
goal:  {mode: 3, pose: {x: -0.1274960330594514, y: -0.08249282995880927, alpha: 0.24326399971663326}}
