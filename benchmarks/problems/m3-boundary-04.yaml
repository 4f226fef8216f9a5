# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 27.3, min |det B|/eps_B 5.39.
name: m3-boundary-04
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.2813770535668625, y: 0.15778432898705297, alpha: 0.10553387084576915}}
goal:  {mode: 3, pose: {x: 0.4777333707603446, y: -0.018769557243684176, alpha: -1.341898862964268}}
