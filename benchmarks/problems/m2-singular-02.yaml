# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.0964, min |det B|/eps_B 19.9.
name: m2-singular-02
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.020524592633623717, y: 0.09412523201299106, alpha: -1.1809688796976534}}
goal:  {mode: 2, pose: {x: 0.5365606892107835, y: -0.029422514960330992, alpha: 2.4567597224563773}}
