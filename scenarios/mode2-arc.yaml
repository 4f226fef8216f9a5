# A task-space arc in mode 2 (planar x, y with a rotation alpha about z; z locked at 0): the
# platform's position (x, y) follows the circle through the start, the via point and the goal
# (here the half circle of radius 0.1 about the origin), alpha turning linearly in the arc
# length from 0.2 to -0.1 rad; every row within path_tolerance of it.
name: mode2-arc
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
goal:
  mode: 2
  pose: {x: -0.1, y: 0.0, alpha: -0.1}
  path: {arc: {via: {x: 0.0, y: 0.1}}}
