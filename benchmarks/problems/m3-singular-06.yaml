# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.192, min |det B|/eps_B 0.852; leaves the workspace.
name: m3-singular-06
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.18150663484527452, y: 0.3820806913365681, alpha: 0.45825232926811443}}
goal:  {mode: 3, pose: {x: 0.03944267711209504, y: 0.20379950639195177, alpha: -2.9271611975533123}}
