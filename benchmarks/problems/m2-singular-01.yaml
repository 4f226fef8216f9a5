# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.101, min |det B|/eps_B 48.4.
name: m2-singular-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.3412914027926848, y: -0.17331200449579473, alpha: -0.9656870072958745}}
goal:  {mode: 2, pose: {x: 0.39724844583231733, y: -0.18511777610570634, alpha: 2.293699470655387}}
