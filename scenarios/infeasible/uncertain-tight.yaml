# The tight-margin motion (scenarios/tight-margin.yaml: mode 2 towards x = -9/40, where
# det A = 0, |det A| >= 0.01 required) with every length known only to +-0.05: over that box
# of robots no pose near the goal is isolated on one DK branch, so no plan can be certified
# on any route. mmpr-plan exits 3 naming the uncertainty and the segment, and writes nothing.
name: uncertain-tight
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
margins: {det_a: {2: 0.01}}
start: {mode: 2, pose: {x: 0.0, y: 0.0, alpha: 0.0}}
goal:  {mode: 2, pose: {x: -0.19, y: 0.1, alpha: 0.0}}
uncertainty: {geometry: 0.05}
