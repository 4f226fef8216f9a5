# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 35.1, min |det B|/eps_B 5.5.
name: m1-boundary-09
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.7799087448820736, y: 0.18869550621658704, z: 0.1911898592091621}}
goal:  {mode: 1, pose: {x: 0.01122353061455783, y: 0.11451628945870829, z: 0.47338264617554726}}
