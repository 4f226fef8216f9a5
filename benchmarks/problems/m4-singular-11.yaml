# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: grazes det A = 0 (below the margin); min |det A|/eps_A 0.645, min |det B|/eps_B 5.35.
name: m4-singular-11
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.24862816788371314, z: 0.056367987279773324, alpha: -2.330220618346853}}
goal:  {mode: 4, pose: {y: 0.10149226646473442, z: 0.9664658433252118, alpha: -1.0308760317187087}}
