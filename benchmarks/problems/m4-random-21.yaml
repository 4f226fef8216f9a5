# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 23, min |det B|/eps_B 79.5.
name: m4-random-21
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.06368353491787238, z: 0.10144975903493203, alpha: -0.5382443378455191}}
goal:  {mode: 4, pose: {y: -0.24150929851621478, z: -0.0597933001548252, alpha: -0.238221772864326}}
