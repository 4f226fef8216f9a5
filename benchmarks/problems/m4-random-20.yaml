# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 24, min |det B|/eps_B 108.
name: m4-random-20
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.0737658690738911, z: 0.0911141932278614, alpha: -0.4980960887531163}}
goal:  {mode: 4, pose: {y: -0.2267079172096888, z: 0.08517512392341225, alpha: 0.6047616912349292}}
