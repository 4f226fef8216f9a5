# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: grazes det A = 0 (below the margin); min |det A|/eps_A 0.171, min |det B|/eps_B 5.65.
name: m4-singular-12
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.34034312684164003, z: 0.9376503117173658, alpha: 2.472391200652101}}
goal:  {mode: 4, pose: {y: 0.3252460049225414, z: 0.582361077679963, alpha: 1.2850533481441433}}
