# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 35.8, min |det B|/eps_B 105.
name: m1-random-21
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.18590440992915763, y: 0.18070257787301386, z: 0.21120169000975664}}
goal:  {mode: 1, pose: {x: 0.19946228486459133, y: -0.09974272566321465, z: 0.1246327493815822}}
