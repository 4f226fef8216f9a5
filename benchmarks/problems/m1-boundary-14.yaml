# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 39.3, min |det B|/eps_B 3.62.
name: m1-boundary-14
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.41196407240846145, y: -0.025178609787798678, z: 0.4090650486706737}}
goal:  {mode: 1, pose: {x: 0.5225152438192724, y: 0.3245091600232647, z: 0.7385641223942112}}
