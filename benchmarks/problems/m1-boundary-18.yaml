# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 41.6, min |det B|/eps_B 3.56.
name: m1-boundary-18
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.3969238694526851, y: 0.3910744902701271, z: 0.7170379097896773}}
goal:  {mode: 1, pose: {x: -0.024984899884929357, y: 0.04407007159032439, z: 0.9762460235267871}}
