# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 35, min |det B|/eps_B 3.59.
name: m1-boundary-11
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.7653981131109415, y: 0.0016749742371763854, z: 0.16128741343400166}}
goal:  {mode: 1, pose: {x: 0.6633241345572789, y: 0.05816322942661556, z: 0.45834204562367376}}
