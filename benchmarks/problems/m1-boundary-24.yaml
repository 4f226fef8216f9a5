# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 35.4, min |det B|/eps_B 4.64.
name: m1-boundary-24
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.2863628265392477, y: 0.11988104693714852, z: 0.15936100778477735}}
goal:  {mode: 1, pose: {x: 0.7613945819504735, y: 0.10578077300943867, z: 0.4030542267982331}}
