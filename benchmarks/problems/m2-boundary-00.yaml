# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 86.4, min |det B|/eps_B 5.94.
name: m2-boundary-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.5967485973635052, y: -0.33534941911828053, alpha: -0.007760076978052144}}
goal:  {mode: 2, pose: {x: 0.31409093826079615, y: 0.13697900835177346, alpha: 0.8169922711475337}}
