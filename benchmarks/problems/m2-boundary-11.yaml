# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 56.8, min |det B|/eps_B 4.02.
name: m2-boundary-11
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.47544942359265985, y: 0.3681298616468712, alpha: -0.35367871097568004}}
goal:  {mode: 2, pose: {x: -0.598605906149245, y: -0.002899236429314389, alpha: -1.2804281166537415}}
