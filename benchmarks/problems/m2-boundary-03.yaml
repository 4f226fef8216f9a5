# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 60.5, min |det B|/eps_B 3.24.
name: m2-boundary-03
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.5990253091705129, y: 0.15655732492244612, alpha: -0.0543893887606286}}
goal:  {mode: 2, pose: {x: 0.1596935383533895, y: 0.3375121710000436, alpha: 0.12599249127128864}}
