# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 3 -> mode 2 through the home pose.
name: x32-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.17884791328007676, y: 0.07376595318240564, alpha: 0.3350400652486627}}
goal:  {mode: 2, pose: {x: 0.1913301347880471, y: -0.041911789613572836, alpha: 0.04261702011637358}}
