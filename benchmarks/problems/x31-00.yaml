# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 3 -> mode 1 through the home pose.
name: x31-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.019779390868236657, y: -0.1769537698518637, alpha: -0.5666016756130033}}
goal:  {mode: 1, pose: {x: -0.10994295201635595, y: -0.11625612020307644, z: 0.015903416832500072}}
