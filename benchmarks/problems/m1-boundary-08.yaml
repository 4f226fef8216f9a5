# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 41.9, min |det B|/eps_B 4.99.
name: m1-boundary-08
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.12129046661448473, y: 0.0623661020691646, z: 0.9562685219699958}}
goal:  {mode: 1, pose: {x: -0.20297357096609203, y: -0.17754748433767809, z: 0.8823228197451221}}
