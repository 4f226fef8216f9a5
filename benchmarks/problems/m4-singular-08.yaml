# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.00439, min |det B|/eps_B 5.53.
name: m4-singular-08
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.08077677516302317, z: 0.4738034017509778, alpha: 1.7360597893005174}}
goal:  {mode: 4, pose: {y: 0.1664835825543517, z: 0.9373756944620648, alpha: 2.501046059081033}}
