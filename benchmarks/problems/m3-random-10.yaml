# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 6.72, min |det B|/eps_B 90.
name: m3-random-10
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.0500304252645499, y: -0.296148881420638, alpha: 0.2961440966438944}}
goal:  {mode: 3, pose: {x: 0.07072739293501756, y: -0.02779745200540734, alpha: 0.5053460350629159}}
