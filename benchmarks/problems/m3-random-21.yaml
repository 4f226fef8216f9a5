# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 11, min |det B|/eps_B 88.8.
name: m3-random-21
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.11574152686324016, y: -0.04020486167219728, alpha: 0.4318036187049551}}
goal:  {mode: 3, pose: {x: -0.12704406523868267, y: 0.18125857759342234, alpha: 0.2617201552526581}}
