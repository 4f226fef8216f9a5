# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.0658, min |det B|/eps_B 31.4.
name: m2-singular-09
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.48690077582678537, y: 0.13200853369333743, alpha: 2.3089196008150434}}
goal:  {mode: 2, pose: {x: -0.03347287733418458, y: 0.3079746389039608, alpha: -0.9343541066797534}}
