# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.4, min |det B|/eps_B 9.98.
name: m1-random-04
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.05204715424329309, y: 0.13271874110160659, z: 0.10978644794295667}}
goal:  {mode: 1, pose: {x: 0.03454469275007227, y: 0.2009676050509413, z: -0.19718584788541849}}
