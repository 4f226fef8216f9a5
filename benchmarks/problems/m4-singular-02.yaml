# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.000663, min |det B|/eps_B 10.5.
name: m4-singular-02
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.17568409250480146, z: 0.931726736419735, alpha: 2.1238019887073287}}
goal:  {mode: 4, pose: {y: -0.005882215293932291, z: -0.08099893709155692, alpha: 1.5584090699193291}}
