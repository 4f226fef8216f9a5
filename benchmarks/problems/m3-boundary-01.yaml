# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 13.6, min |det B|/eps_B 3.86.
name: m3-boundary-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.46481653702260073, y: -0.0749757981918126, alpha: -1.4184154176695665}}
goal:  {mode: 3, pose: {x: 0.5369554413408111, y: 0.09819886130496647, alpha: 0.09133332336820965}}
