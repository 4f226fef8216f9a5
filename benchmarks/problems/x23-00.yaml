# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 2 -> mode 3 through the home pose.
name: x23-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.24406230405444018, y: -0.21546554490844858, alpha: 0.10355392416884679}}
goal:  {mode: 3, pose: {x: 0.18897921881757956, y: -0.13458653070962365, alpha: -0.28697736096222726}}
