# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.00107, min |det B|/eps_B 35.4.
name: m2-singular-03
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.5036145860674812, y: 0.3311874886396583, alpha: -0.8541555476058753}}
goal:  {mode: 2, pose: {x: -0.06277553733462726, y: -0.03146765374203364, alpha: 2.251221808237638}}
