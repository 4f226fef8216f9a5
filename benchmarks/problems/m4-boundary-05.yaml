# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 7.45, min |det B|/eps_B 5.33.
name: m4-boundary-05
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.1527028634371781, z: 0.7833048642116369, alpha: -0.8653541652067954}}
goal:  {mode: 4, pose: {y: -0.07058699730979867, z: 0.9713720888574988, alpha: 0.126871550050198}}
