# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: grazes det A = 0 (below the margin); min |det A|/eps_A 0.949, min |det B|/eps_B 15.9.
name: m4-singular-13
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.18950414192520368, z: 0.1798511791794657, alpha: 1.4838529629301034}}
goal:  {mode: 4, pose: {y: 0.3049964955771486, z: 0.9148795972792461, alpha: 2.1207915964477815}}
