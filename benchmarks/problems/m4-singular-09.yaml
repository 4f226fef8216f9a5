# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: grazes det A = 0 (below the margin); min |det A|/eps_A 0.476, min |det B|/eps_B 16.2.
name: m4-singular-09
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.2289614340279636, z: 0.9127718075533815, alpha: 2.1985839434544943}}
goal:  {mode: 4, pose: {y: 0.23897047594890997, z: 0.2236716738114155, alpha: 1.363550453510146}}
