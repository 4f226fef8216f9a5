# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 77.2, min |det B|/eps_B 4.71.
name: m2-boundary-04
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.3396666146990128, y: 0.2004316344178837, alpha: 1.2246372745514762}}
goal:  {mode: 2, pose: {x: 0.5969707828606217, y: -0.15015832403989196, alpha: 1.4752855173646964}}
