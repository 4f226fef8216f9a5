# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 4.98, min |det B|/eps_B 3.34.
name: m4-boundary-10
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.37554096223919964, z: 0.9778733444969412, alpha: -0.07978196494955547}}
goal:  {mode: 4, pose: {y: 0.2974076732054364, z: 0.43935344458406744, alpha: -0.5393680100282616}}
