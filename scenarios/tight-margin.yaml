# A tight-margin motion near a singularity: in mode 2 towards x = -9/40 (where det A = 0),
# with |det A| >= 0.01 required in mode 2 (default 0.002); the goal's |det A| is ~0.013.
name: tight-margin
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
margins: {det_a: {2: 0.01}}
start: {mode: 2, pose: {x: 0.0, y: 0.0, alpha: 0.0}}
goal:  {mode: 2, pose: {x: -0.19, y: 0.1, alpha: 0.0}}
