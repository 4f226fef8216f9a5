# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.8, min |det B|/eps_B 96.9.
name: m1-random-12
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.22090876469398685, y: 0.1712859048009988, z: 0.08031705983809845}}
goal:  {mode: 1, pose: {x: 0.04525882113449864, y: 0.03984664081812023, z: 0.07154383990735974}}
