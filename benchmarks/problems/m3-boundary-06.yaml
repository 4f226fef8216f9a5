# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 29.7, min |det B|/eps_B 5.17.
name: m3-boundary-06
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.5060877370880621, y: -0.39278881117536085, alpha: 1.1730179192930015}}
goal:  {mode: 3, pose: {x: -0.20073492616897592, y: -0.11959945962844004, alpha: 1.051094092793007}}
