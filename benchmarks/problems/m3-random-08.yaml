# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 39.2, min |det B|/eps_B 84.7.
name: m3-random-08
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.0658399406666319, y: 0.25171800224226865, alpha: -0.08125965692544646}}
goal:  {mode: 3, pose: {x: -0.18813684706854203, y: -0.14281539783443956, alpha: -0.3046907357452256}}
