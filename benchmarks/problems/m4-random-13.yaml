# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 29.3, min |det B|/eps_B 53.1.
name: m4-random-13
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.14061142291764986, z: 0.10166121566816405, alpha: -0.0923671081529418}}
goal:  {mode: 4, pose: {y: -0.19809609619923718, z: -0.1375734778098872, alpha: 0.7086486882006395}}
