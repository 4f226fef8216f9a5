# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 35.4, min |det B|/eps_B 85.4.
name: m1-random-13
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.04318647982622825, y: -0.08276151636454779, z: 0.22651592374636992}}
goal:  {mode: 1, pose: {x: 0.07344543621408894, y: -0.10928219474757042, z: -0.031887868924846074}}
