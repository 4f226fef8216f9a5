# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.2, min |det B|/eps_B 3.57.
name: m1-boundary-05
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.6086179953350761, y: 0.029773579464308864, z: 0.46269380019871575}}
goal:  {mode: 1, pose: {x: 0.34731303536156166, y: -0.27314256633056805, z: -0.13736486517693414}}
