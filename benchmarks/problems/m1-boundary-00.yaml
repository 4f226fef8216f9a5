# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 45.1, min |det B|/eps_B 4.65.
name: m1-boundary-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.5917326370172091, y: -0.2354494681281989, z: 0.3029143172965496}}
goal:  {mode: 1, pose: {x: 0.7306740203632396, y: 0.25263175976435137, z: 0.4680508567651538}}
