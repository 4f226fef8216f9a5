# Must exit 3: in working mode [1, -1, 1] (sigma1 != sigma2) the home pose is a parallel
# singularity of mode 1 (and 3), so a mode 1 -> mode 2 switch with the home policy would
# have to happen on a singularity. Start and goal themselves are regular.
name: mixed-working-mode-switch
working_mode: [1, -1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home}
start: {mode: 1, pose: {x: 0.05, y: 0.0, z: 0.2}}
goal:  {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.1}}
