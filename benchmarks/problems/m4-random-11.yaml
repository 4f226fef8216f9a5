# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 27.9, min |det B|/eps_B 97.4.
name: m4-random-11
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.08291442200443128, z: 0.1076156937440203, alpha: 0.0683665351619831}}
goal:  {mode: 4, pose: {y: 0.2430678078230481, z: 0.01827522601889059, alpha: -0.31593511368076704}}
