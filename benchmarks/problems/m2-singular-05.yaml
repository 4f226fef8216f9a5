# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.0394, min |det B|/eps_B 49.2.
name: m2-singular-05
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.407416485815842, y: -0.3711021809145814, alpha: 1.9113687004568476}}
goal:  {mode: 2, pose: {x: -0.1404291487443985, y: 0.35789122570551524, alpha: -1.255843824343253}}
