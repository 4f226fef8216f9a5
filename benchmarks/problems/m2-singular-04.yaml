# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.0046, min |det B|/eps_B 43.6.
name: m2-singular-04
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.07055870770048434, y: 0.28518093948449275, alpha: -0.926281934544873}}
goal:  {mode: 2, pose: {x: 0.42686692403020854, y: 0.0636693762801756, alpha: 2.256646925119137}}
