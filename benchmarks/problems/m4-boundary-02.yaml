# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 7.28, min |det B|/eps_B 3.1.
name: m4-boundary-02
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.34812702846835075, z: 0.9776961542192091, alpha: 0.49094229742195483}}
goal:  {mode: 4, pose: {y: 0.25375596348674145, z: 0.3629427045754696, alpha: 0.5989724576312412}}
