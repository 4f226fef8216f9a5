# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 27.7, min |det B|/eps_B 85.5.
name: m3-random-16
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.03924630692029232, y: -0.05110899349142428, alpha: -0.11151964514470031}}
goal:  {mode: 3, pose: {x: 0.18814510859708217, y: -0.033309750105057434, alpha: 0.13132095007138878}}
