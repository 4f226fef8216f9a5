# Must exit 3: the actuator stroke [-0.5, 0.5] does not contain the start's rho (about 1).
name: stroke-too-short
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0, stroke: [-0.5, 0.5]}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
goal:  {mode: 2, pose: {x: -0.1, y: 0.2, alpha: -0.1}}
