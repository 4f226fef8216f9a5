# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.000105, min |det B|/eps_B 10.5.
name: m4-singular-05
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.17568409250480146, z: 0.931726736419735, alpha: 2.1238019887073287}}
goal:  {mode: 4, pose: {y: -0.1533554734063455, z: 0.07450964178157515, alpha: 1.6280470655202857}}
