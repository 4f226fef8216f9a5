# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 51.8, min |det B|/eps_B 85.
name: m3-random-22
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.09608055429924596, y: 0.2376739201577555, alpha: -0.5082281707618735}}
goal:  {mode: 3, pose: {x: 0.17008905069716596, y: 0.2868911336745275, alpha: -0.45646507477818443}}
