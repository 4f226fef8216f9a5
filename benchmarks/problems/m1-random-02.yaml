# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.5, min |det B|/eps_B 64.3.
name: m1-random-02
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.16764836837354374, y: -0.01332206701080757, z: 0.14881345837314447}}
goal:  {mode: 1, pose: {x: 0.01908125468502392, y: -0.12952805105049287, z: -0.10891868885345729}}
