# Must exit 3: the goal is outside the workspace (mode 1, z = -0.5: leg 3 cannot reach).
name: unreachable-goal
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 1, pose: {x: 0.0, y: 0.0, z: 0.1}}
goal:  {mode: 1, pose: {x: 0.0, y: 0.0, z: -0.5}}
