# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 37, min |det B|/eps_B 70.3.
name: m1-random-18
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.16494837154249548, y: 0.011049620750456735, z: 0.09491414251679853}}
goal:  {mode: 1, pose: {x: 0.2223109662547338, y: 0.023174995823024847, z: -0.05096175732815422}}
