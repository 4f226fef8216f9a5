# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 42.1, min |det B|/eps_B 5.28.
name: m1-boundary-02
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.35957869423537026, y: -0.15525302404666458, z: 0.8571180157837945}}
goal:  {mode: 1, pose: {x: -0.29690204472814896, y: -0.2976474504660711, z: 0.7642838931424676}}
