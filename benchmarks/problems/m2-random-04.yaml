# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 18.5, min |det B|/eps_B 86.4.
name: m2-random-04
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.10714203445880116, y: -0.19685640454347347, alpha: -0.25095812737232426}}
goal:  {mode: 2, pose: {x: 0.16414605363758783, y: -0.16294809711497654, alpha: 0.9140631787400637}}
