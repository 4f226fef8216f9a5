# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 24.9, min |det B|/eps_B 111.
name: m4-random-07
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.2134428099634889, z: 0.10172815968430354, alpha: -0.439581231724754}}
goal:  {mode: 4, pose: {y: -0.2511885607806413, z: 0.15867122998845534, alpha: -0.06496166013607696}}
