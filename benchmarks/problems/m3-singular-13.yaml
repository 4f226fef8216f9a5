# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.138, min |det B|/eps_B 1.28; leaves the workspace.
name: m3-singular-13
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.002317931680111851, y: -0.2428279407099587, alpha: -2.846156176459296}}
goal:  {mode: 3, pose: {x: 0.2073285695273288, y: -0.03295129516901818, alpha: 0.47660361955961017}}
