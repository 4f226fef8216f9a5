# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: grazes det A = 0 (below the margin); min |det A|/eps_A 0.254, min |det B|/eps_B 7.44.
name: m4-singular-03
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.32790673229112105, z: 0.9364691836888266, alpha: 2.3177544925293523}}
goal:  {mode: 4, pose: {y: -0.2632911901989725, z: 0.0616233001908828, alpha: 0.7700652891924977}}
