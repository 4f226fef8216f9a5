# Mode 2 through three waypoints passed at speed (stop: false): no stop between start and goal.
# The same scenario with every waypoint at rest is the fallback: this motion is never slower.
name: mode2-pass-through
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
waypoints:
  - {mode: 2, pose: {x: 0.06, y: 0.08, alpha: 0.1}, stop: false}
  - {mode: 2, pose: {x: 0.0, y: 0.1, alpha: 0.05}, stop: false}
  - {mode: 2, pose: {x: -0.06, y: 0.14, alpha: -0.02}, stop: false}
goal:  {mode: 2, pose: {x: -0.1, y: 0.2, alpha: -0.1}}
