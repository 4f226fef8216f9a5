# A move inside mode 2 (planar x, y with a rotation alpha about z; z locked at 0).
name: mode2-move
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
goal:  {mode: 2, pose: {x: -0.1, y: 0.2, alpha: -0.1}}
