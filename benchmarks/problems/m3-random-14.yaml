# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 48.4, min |det B|/eps_B 85.8.
name: m3-random-14
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.06991658266252815, y: 0.26478354091629513, alpha: -0.3219749740105051}}
goal:  {mode: 3, pose: {x: -0.1642253612187392, y: -0.278195397629515, alpha: -0.4143781911477641}}
