# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 15.8, min |det B|/eps_B 3.7.
name: m2-boundary-06
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.5987060025450093, y: 0.2110373268360617, alpha: -0.29797945345120347}}
goal:  {mode: 2, pose: {x: 0.3616510527350483, y: -0.18648322602940237, alpha: -0.8376400942379078}}
