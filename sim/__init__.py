"""Playing a plan on a simulated robot: the MuJoCo model of the 3-PRPiR (closed chains by
equality constraints, the modes' locks switched at the CSV's mode changes) and its playback
(docs/simulation.md). `sim.model` writes the MJCF text without mujoco; `sim.playback.play`
imports mujoco when it runs.

Public API: `build_mjcf`, `assemble`, `Inertia`, `Servo`, `effective_masses`, `mode_locks`,
`platform_targets` (the model); `play`, `mjcf_for`, `SimResult`, `Failure`,
`DEFAULT_TOLERANCE`, `DEFAULT_TIMESTEP` (the playback).
"""

from sim.model import (LOCKABLE, PLATFORM_JOINTS, Inertia, Servo, assemble, build_mjcf, effective_masses, mode_locks,
                       platform_targets)
from sim.playback import DEFAULT_TIMESTEP, DEFAULT_TOLERANCE, Failure, SimResult, mjcf_for, play

__all__ = ["DEFAULT_TIMESTEP", "DEFAULT_TOLERANCE", "LOCKABLE", "PLATFORM_JOINTS", "Failure", "Inertia", "Servo",
           "SimResult", "assemble", "build_mjcf", "effective_masses", "mjcf_for", "mode_locks", "platform_targets",
           "play"]
