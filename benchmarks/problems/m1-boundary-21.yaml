# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.2, min |det B|/eps_B 5.42.
name: m1-boundary-21
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.2267604395609959, y: 0.19649648542141596, z: 0.03734723655104677}}
goal:  {mode: 1, pose: {x: 0.7785962988262836, y: 0.16839804292426996, z: 0.3541649594220839}}
