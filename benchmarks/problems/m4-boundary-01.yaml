# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 9.02, min |det B|/eps_B 5.4.
name: m4-boundary-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.17142527141641284, z: 0.9693119628471696, alpha: 0.673492442427519}}
goal:  {mode: 4, pose: {y: 0.05966039787562882, z: 0.32756845493811726, alpha: 0.5502676659368522}}
