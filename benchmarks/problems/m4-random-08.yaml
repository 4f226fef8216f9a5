# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 24.5, min |det B|/eps_B 36.7.
name: m4-random-08
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.10855340792088539, z: -0.17010040980291868, alpha: -0.6381258337925289}}
goal:  {mode: 4, pose: {y: 0.048216252771421664, z: 0.009853332898272615, alpha: 0.09963543734390701}}
