# A move inside mode 2 certified under uncertainty: every robot whose lengths d1, d2, d3, d4, l
# lie within +-1e-4 of the paper's, following the planned rho(t) within +-1e-4 at every
# instant, keeps the DK branch, the aspect, the working mode and the margins (docs/scenarios.md,
# "uncertainty"). Mode 2's DK is sensitive to the lengths (alpha moves by up to ~40 rad per
# unit of d4 near x = -0.1), so the motion keeps |det A| >= 0.05 (the home pose's is 0.071).
name: mode2-uncertain
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 2, pose: {x: 0.05, y: 0.0, alpha: 0.1}}
goal:  {mode: 2, pose: {x: -0.05, y: 0.1, alpha: 0.0}}
uncertainty: {geometry: 1.0e-4, tracking: 1.0e-4}
