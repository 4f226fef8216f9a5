# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.0176, min |det B|/eps_B 23.2.
name: m2-singular-07
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.5193733256029971, y: 0.1787712640735194, alpha: 2.5676776983541822}}
goal:  {mode: 2, pose: {x: 0.48083446017318554, y: -0.3077257666404002, alpha: -0.7223922673463483}}
