# Must exit 3: the goal is in another mode-2 aspect (across x = -9/40) and the home policy
# allows switches only at the home pose, which is in the start's aspect: no route (with
# policy: manifold this is scenarios/aspect-change-mode2.yaml and succeeds).
name: other-aspect-home-policy
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home}
start: {mode: 2, pose: {x: -0.1, y: 0.0, alpha: 0.1}}
goal:  {mode: 2, pose: {x: -0.35, y: 0.0, alpha: 0.1}}
