# Must exit 3: the start is on mode 2's parallel singularity x = -9/40 (det A = 0, within
# any margin).
name: singular-start
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 2, pose: {x: -0.225, y: 0.0, alpha: 0.0}}
goal:  {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.0}}
