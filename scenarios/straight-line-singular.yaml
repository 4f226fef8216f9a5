# Start and goal in the same mode-3 aspect whose straight line crosses a parallel
# singularity: the first det A factor vanishes on alpha ~ 0.61 at x = 0 (~0.48 at
# |x| = 0.4), so the segment from (-0.45, 0, 0.55) to (0.45, 0, 0.55) leaves the aspect
# at x = 0. The planner must go around (through larger alpha).
name: straight-line-singular
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 3, pose: {x: -0.45, y: 0.0, alpha: 0.55}}
goal:  {mode: 3, pose: {x: 0.45, y: 0.0, alpha: 0.55}}
