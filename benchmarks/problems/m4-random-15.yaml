# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 20.4, min |det B|/eps_B 48.6.
name: m4-random-15
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.2545801958072678, z: -0.14754673878507685, alpha: -0.7632699212477512}}
goal:  {mode: 4, pose: {y: -0.2878329071916743, z: 0.10252688247389818, alpha: -0.18970982895742616}}
