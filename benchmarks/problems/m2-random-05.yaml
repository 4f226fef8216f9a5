# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 14.7, min |det B|/eps_B 91.
name: m2-random-05
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.1092696143818298, y: -0.185220666216239, alpha: -0.2441447020908638}}
goal:  {mode: 2, pose: {x: -0.04084278977277905, y: -0.1514865777093437, alpha: -0.9036549851017552}}
