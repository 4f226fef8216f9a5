# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 21.7, min |det B|/eps_B 115.
name: m4-random-17
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.2268424322124007, z: 0.2746030407835251, alpha: 0.6824834305336287}}
goal:  {mode: 4, pose: {y: 0.11796052489934084, z: 0.14590847919717487, alpha: -0.5806039349799363}}
