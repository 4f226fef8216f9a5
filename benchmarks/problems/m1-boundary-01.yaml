# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 35, min |det B|/eps_B 5.7.
name: m1-boundary-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.7076325529116752, y: -0.028891439619028847, z: 0.0986194826689959}}
goal:  {mode: 1, pose: {x: -0.10566149104304823, y: 0.36182287340778785, z: 0.4545725978525432}}
