# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 26.7, min |det B|/eps_B 100.
name: m4-random-14
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.01959862544674601, z: 0.03558898465372623, alpha: 0.7174779411868406}}
goal:  {mode: 4, pose: {y: -0.015389113953631905, z: 0.11809074306368333, alpha: 0.1360043970814404}}
