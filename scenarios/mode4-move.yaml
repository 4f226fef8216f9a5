# A move inside mode 4 (planar y, z with a rotation alpha about z; x locked at 0), with
# per-actuator limits (a list of 3 values) and an actuator stroke.
name: mode4-move
limits:
  max_velocity: [1.0, 1.0, 0.8]
  max_acceleration: [5.0, 5.0, 4.0]
  max_jerk: 50.0
  stroke: [-2.0, 2.0]
start: {mode: 4, pose: {y: 0.0, z: 0.1, alpha: 0.1}}
goal:  {mode: 4, pose: {y: 0.2, z: 0.2, alpha: -0.2}}
