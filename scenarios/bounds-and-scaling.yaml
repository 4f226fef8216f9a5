# Mode 2 to mode 4 through the home pose with the scenario limits of issue 11: a stroke per
# actuator (actuator 3's just below its start: the free motion dips below it at the home
# switch), pose bounds on y and alpha (an arc of [-pi, pi]), velocity and acceleration
# scaled MoveIt-style (the jerk limit is not), lengths in metres (the plot's unit).
name: bounds-and-scaling
robot: {unit: m}
limits:
  max_velocity: 1.0
  max_acceleration: 5.0
  max_jerk: 50.0
  stroke: [[-3.0, 3.0], [-3.0, 3.0], [0.588, 3.0]]
velocity_scaling: 0.8
acceleration_scaling: 0.6
pose_bounds: {y: [-0.02, 0.5], alpha: [-0.25, 0.25]}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
goal:  {mode: 4, pose: {y: 0.3, z: 0.2, alpha: -0.1}}
