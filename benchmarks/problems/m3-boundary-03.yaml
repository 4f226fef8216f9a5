# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 30.5, min |det B|/eps_B 3.37.
name: m3-boundary-03
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.5440155936042776, y: -0.3543710483368804, alpha: 0.9080231999281141}}
goal:  {mode: 3, pose: {x: 0.0809280026785213, y: 0.013667338714010935, alpha: 1.1894354049523979}}
