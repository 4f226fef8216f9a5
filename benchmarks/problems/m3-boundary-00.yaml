# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 17.9, min |det B|/eps_B 5.94.
name: m3-boundary-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.5752623263494427, y: 0.29093778245876833, alpha: 0.5697876605116643}}
goal:  {mode: 3, pose: {x: -0.1636259413457204, y: -0.2014448752316529, alpha: 1.0074117912686003}}
