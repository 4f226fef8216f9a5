# A move inside mode 1 (pure translation x, y, z; alpha locked at 0), rest to rest.
name: mode1-move
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 1, pose: {x: 0.1, y: 0.0, z: 0.05}}
goal:  {mode: 1, pose: {x: -0.1, y: 0.2, z: 0.15}}
output: {dt: 0.001}
