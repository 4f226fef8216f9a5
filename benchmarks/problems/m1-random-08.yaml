# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.9, min |det B|/eps_B 89.9.
name: m1-random-08
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.1613966937167684, y: 0.19002469954893858, z: 0.10498500120273913}}
goal:  {mode: 1, pose: {x: 0.08879823779381951, y: -0.13522542983944197, z: -0.01011891661768588}}
