# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 10.9, min |det B|/eps_B 86.6.
name: m3-random-02
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.1528880433564298, y: 0.17376136377843804, alpha: 0.4266482969933362}}
goal:  {mode: 3, pose: {x: -0.13940629950931605, y: 0.15311103455174474, alpha: -0.40399709288515795}}
