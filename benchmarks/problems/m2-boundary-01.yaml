# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 12.8, min |det B|/eps_B 4.33.
name: m2-boundary-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.5982946969280429, y: -0.016802046964167094, alpha: -0.5644591537330057}}
goal:  {mode: 2, pose: {x: -0.31148029951399936, y: 0.09956626175893019, alpha: -0.7712736602958182}}
