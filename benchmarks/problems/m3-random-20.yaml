# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 41.5, min |det B|/eps_B 92.4.
name: m3-random-20
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.039678193955311414, y: 0.1184154270919659, alpha: -0.31928242624017344}}
goal:  {mode: 3, pose: {x: 0.04696316978394233, y: 0.26368508400895513, alpha: -0.13448614745411025}}
