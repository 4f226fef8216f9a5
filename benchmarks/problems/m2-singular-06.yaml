# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.0626, min |det B|/eps_B 24.4.
name: m2-singular-06
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.5486253512029371, y: -0.35072199413729693, alpha: -0.7848506926069154}}
goal:  {mode: 2, pose: {x: 0.16643634559041764, y: -0.026434680145251854, alpha: 2.120641897455278}}
