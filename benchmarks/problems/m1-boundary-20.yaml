# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 35.9, min |det B|/eps_B 3.81.
name: m1-boundary-20
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.727749137484591, y: -0.30179498430305896, z: 0.4754311318217883}}
goal:  {mode: 1, pose: {x: -0.17695421806380773, y: 0.16466229946092092, z: 0.2539069196052335}}
