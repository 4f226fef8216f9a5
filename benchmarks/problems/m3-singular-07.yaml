# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.184, min |det B|/eps_B 0.48; leaves the workspace.
name: m3-singular-07
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.0691078484504859, y: 0.2771546953904136, alpha: -2.833625099483149}}
goal:  {mode: 3, pose: {x: 0.35447312351862137, y: -0.2769483148379343, alpha: 0.4212083861073701}}
