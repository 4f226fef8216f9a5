# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 35.8, min |det B|/eps_B 93.6.
name: m1-random-05
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.14545646257974698, y: 0.11554641546841093, z: 0.022944429941063826}}
goal:  {mode: 1, pose: {x: 0.12354401104134793, y: -0.24871083906237715, z: 0.21342503242566785}}
