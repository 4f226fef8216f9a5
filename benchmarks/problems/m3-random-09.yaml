# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 27.7, min |det B|/eps_B 91.8.
name: m3-random-09
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.019131849768324688, y: -0.05679630208609959, alpha: 0.155483193763721}}
goal:  {mode: 3, pose: {x: -0.08698221390221735, y: 0.06723691321380626, alpha: -0.16064583325797038}}
