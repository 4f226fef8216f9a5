# A move inside mode 3 (x, y with a rotation alpha about -x; z locked at 0), minimising
# jerk instead of time (objective: smooth).
name: mode3-move
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
objective: smooth
start: {mode: 3, pose: {x: 0.05, y: 0.0, alpha: 0.1}}
goal:  {mode: 3, pose: {x: -0.1, y: 0.15, alpha: -0.2}}
