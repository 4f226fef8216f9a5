# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.00194, min |det B|/eps_B 8.79.
name: m4-singular-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.06528812396618922, z: 0.9312588902809507, alpha: 2.402113668194307}}
goal:  {mode: 4, pose: {y: 0.32901875661695656, z: 0.5227830504370614, alpha: 1.6598024060084136}}
