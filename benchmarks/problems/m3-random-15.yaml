# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 7.59, min |det B|/eps_B 83.7.
name: m3-random-15
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.022949273999021857, y: -0.20263306427084238, alpha: 0.4946371975219158}}
goal:  {mode: 3, pose: {x: -0.19875905131403027, y: 0.06288387756778752, alpha: 0.3229136974626786}}
