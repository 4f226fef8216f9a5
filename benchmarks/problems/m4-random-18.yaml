# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 28.4, min |det B|/eps_B 119.
name: m4-random-18
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.14876361520208342, z: 0.25341079149349893, alpha: 0.09225583441641605}}
goal:  {mode: 4, pose: {y: 0.260607219179482, z: 0.18695903398263802, alpha: 0.3847864162548207}}
