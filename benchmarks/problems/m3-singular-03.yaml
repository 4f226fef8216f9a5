# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.0654, min |det B|/eps_B 0.678; leaves the workspace.
name: m3-singular-03
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.34570519118514564, y: 0.13650043468309048, alpha: 0.45204820661324696}}
goal:  {mode: 3, pose: {x: -0.10258784734204651, y: -0.25994874323314204, alpha: -2.7198016710162167}}
