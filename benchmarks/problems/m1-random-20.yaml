# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 39.2, min |det B|/eps_B 54.6.
name: m1-random-20
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.21399097099703768, y: 0.16666208365169555, z: -0.024768615571052643}}
goal:  {mode: 1, pose: {x: -0.18662562235472258, y: 0.0741426440705234, z: -0.11100898737053783}}
