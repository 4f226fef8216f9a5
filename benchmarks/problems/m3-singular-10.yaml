# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.000985, min |det B|/eps_B 34.
name: m3-singular-10
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.49580067202451517, y: -0.06534002175809828, alpha: 0.5772547477065482}}
goal:  {mode: 3, pose: {x: 0.4410579337737157, y: -0.19217024595827745, alpha: 0.6278328531132722}}
