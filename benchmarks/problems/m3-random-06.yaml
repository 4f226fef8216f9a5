# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 5.56, min |det B|/eps_B 88.
name: m3-random-06
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.1367730920067537, y: -0.26878728638271626, alpha: -0.3856188323283861}}
goal:  {mode: 3, pose: {x: 0.0908522667475703, y: 0.02374841921401405, alpha: 0.5213806674230445}}
