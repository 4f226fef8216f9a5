# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.1, min |det B|/eps_B 3.58.
name: m1-boundary-06
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.2781591846232596, y: 0.12175481744610006, z: 0.9019163758360529}}
goal:  {mode: 1, pose: {x: -0.06359471456793964, y: 0.26149580098311687, z: 0.62376927096423}}
