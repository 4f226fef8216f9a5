# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 21.4, min |det B|/eps_B 89.5.
name: m2-random-02
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.1207371051913409, y: -0.04455482580096659, alpha: -0.8614600066940727}}
goal:  {mode: 2, pose: {x: 0.03506795810085461, y: 0.11365218927736898, alpha: -0.4738393787397168}}
