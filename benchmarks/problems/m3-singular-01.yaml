# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.135, min |det B|/eps_B 1.79; leaves the workspace.
name: m3-singular-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.03530488106287, y: -0.10536610797748847, alpha: -2.9001380684941807}}
goal:  {mode: 3, pose: {x: 0.14852893980988902, y: 0.3951722111790533, alpha: 0.41935830824199405}}
