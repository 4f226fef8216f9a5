# Must exit 3: start and goal are in the same mode-3 aspect (straight-line-singular's stops),
# but the straight line between them crosses a parallel singularity (the first det A factor
# vanishes on alpha ~ 0.61 at x = 0, ~0.48 at |x| = 0.4), so no motion can follow
# `path: line`. The refusal names the path parameter s, the pose there and the margin
# (the det A margin, crossed before det A itself vanishes).
name: line-across-singularity
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 3, pose: {x: -0.45, y: 0.0, alpha: 0.55}}
goal: {mode: 3, pose: {x: 0.45, y: 0.0, alpha: 0.55}, path: line}
