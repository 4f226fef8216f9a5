# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 27.1, min |det B|/eps_B 85.3.
name: m4-random-06
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.28605047828418434, z: 0.06257981407832369, alpha: 0.66539184722504}}
goal:  {mode: 4, pose: {y: -0.12459185706985781, z: -0.037459037299477804, alpha: 0.11892837481821361}}
