# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 22.7, min |det B|/eps_B 75.7.
name: m2-random-10
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.2733543952902787, y: 0.0588274642926247, alpha: 0.7526674128246529}}
goal:  {mode: 2, pose: {x: -0.05250367412658169, y: -0.13053248172297718, alpha: -0.508949099544397}}
