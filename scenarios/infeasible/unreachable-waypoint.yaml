# Must exit 3: a waypoint outside the workspace (mode 4 at y = 0, z = -0.3 is out of reach
# in working mode [1, 1, 1]); start and goal are fine.
name: unreachable-waypoint
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 4, pose: {y: 0.0, z: 0.1, alpha: 0.0}}
waypoints:
  - {mode: 4, pose: {y: 0.0, z: -0.3, alpha: 0.0}}
goal:  {mode: 4, pose: {y: 0.2, z: 0.2, alpha: 0.0}}
