# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 27.9, min |det B|/eps_B 4.34.
name: m2-boundary-08
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.5982831875508245, y: 0.11740671644033907, alpha: -0.5953421202205534}}
goal:  {mode: 2, pose: {x: -0.3876010434536752, y: 0.16677060297769775, alpha: 0.29101731237619854}}
