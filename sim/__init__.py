"""Playing a plan on a simulated robot: the MuJoCo model of the 3-PRPiR (closed chains by
equality constraints, the modes' locks switched at the CSV's mode changes) and its playback
(docs/simulation.md). `sim.model` writes the MJCF text without mujoco; `sim.play` imports
mujoco when it runs.
"""

from sim.model import LOCKABLE, PLATFORM_JOINTS, Inertia, Servo, assemble, build_mjcf, mode_locks, platform_targets

__all__ = ["LOCKABLE", "PLATFORM_JOINTS", "Inertia", "Servo", "assemble", "build_mjcf", "mode_locks",
           "platform_targets"]
