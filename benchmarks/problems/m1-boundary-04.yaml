# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 35.3, min |det B|/eps_B 4.3.
name: m1-boundary-04
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.0632505651258537, y: 0.31095222928277466, z: 0.9696557418172325}}
goal:  {mode: 1, pose: {x: 0.2744748678525204, y: 0.32378758466643665, z: -0.05263002257410876}}
