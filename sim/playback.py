"""Play a trajectory (the CSV's rows) on the MuJoCo model of `sim.model` and measure it.

The actuators' servos follow the rows' cubics (rho and its velocity, the jerk held from a row
to the next, as the controller contract says: docs/scenarios.md); the modes' locks are
switched at the rows where the CSV's mode changes. At every row the simulated platform (its
six joints) is compared with the row's pose (x, y, z, alpha on the mode's hinge, every other
coordinate 0: a locked coordinate that drifts is a deviation too), each leg's closure (the
distance from its tip to its platform point) is measured, and the actuators' forces are
recorded at every step (peaks per segment). docs/simulation.md says why and how.

mujoco is imported when `play` runs (the other commands never load it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from kinematics import Mode, Robot, as_mode
from kinematics.modes import as_working_mode
from planner.model.trajectory import Trajectory
from sim.model import (LOCKABLE, PLATFORM_JOINTS, Inertia, Servo, assemble, build_mjcf, effective_masses,
                       mode_locks, platform_targets, rotation_joint)

__all__ = ["DEFAULT_TOLERANCE", "DEFAULT_TIMESTEP", "Failure", "SimResult", "coordinate_name", "load_model",
           "mjcf_for", "model_for", "play"]

DEFAULT_TOLERANCE = 2e-3
"""Largest accepted deviation of the simulated platform from the CSV's pose: this fraction of
the leg length l for x, y, z (a robot in mm is the same robot); an angle counts by how far it
moves the platform's points (the farthest is max(d3, d4) from P: 2e-3 l / max(d3, d4) rad);
the closure of each leg as much of l. The default servo (150 Hz) follows the shipped plans to
1.1e-3 l at worst (near the singularity of aspect-change-mode2), 1e-4 l typically; an
actuator off by 0.01 u moves the platform by 5.7e-3 l or more (docs/simulation.md)."""
DEFAULT_TIMESTEP = 1e-4
"""Largest simulation step, s: the rows' interval is cut into equal steps no longer than it.
The equality constraints' time constant is two steps (MuJoCo's least), so the step sets how
stiff the closure is: at 5e-4 s the stiff servos of a heavy pose shook the light sliders."""


def coordinate_name(mode: int | Mode, joint: int) -> str:
    """How a platform joint (index into PLATFORM_JOINTS) is named in a mode: x, y, z, alpha (the
    mode's rotation) or 'rotation about x' ...; '(locked)' when the mode holds it at 0."""
    name = PLATFORM_JOINTS[joint]
    turn = rotation_joint(mode)
    text = name[1] if name[0] == "p" else ("alpha" if turn is not None and turn[0] == joint
                                            else f"rotation about {name[1]}")
    return text + (" (locked)" if name in mode_locks(mode) else "")


@dataclass(frozen=True)
class Failure:
    """A property the simulation broke: `kind` (deviation, closure, force, unstable), at time t (s),
    the value and its bound (length unit, rad or kg u/s^2), and what (coordinate, leg, actuator)."""

    kind: str
    t: float
    what: str
    value: float
    bound: float
    unit: str = ""

    def line(self) -> str:
        u = f" {self.unit}" if self.unit else ""
        if self.kind == "unstable":
            return (f"t = {self.t:.6f} s: unstable: MuJoCo found the accelerations non-finite or huge and "
                    f"reset the state ({self.what}); try a smaller --timestep or --bandwidth")
        words = {"deviation": f"the platform's {self.what} deviates from the CSV's by",
                 "closure": f"{self.what} does not close: its tip is off its platform point by",
                 "force": f"{self.what} pushes with"}[self.kind]
        return f"t = {self.t:.6f} s: {self.kind}: {words} {self.value:.6g}{u}, bound {self.bound:.6g}{u}"


@dataclass
class SimResult:
    """What a playback measured. Lengths in the robot's unit, angles in rad, forces kg u/s^2.

    deviation: per coordinate name (x, y, z, alpha, rotations) the largest |simulated - CSV|
    and its time; closure: per leg the largest |tip_i - C_i| and its time; forces: per
    segment (segment, mode, t_start, t_end, peak |force| (3,), time of each peak (3,));
    failures: every bound exceeded, the worst of each kind and what; points: the simulated
    slider points B_i and platform points C_i at every row, each (n, 3, 3) (rows are legs)."""

    tolerance: float
    l: float
    timestep: float
    rows: int
    steps: int
    deviation: dict[str, tuple[float, float]]
    closure: list[tuple[float, float]]
    forces: list[dict]
    failures: list[Failure] = field(default_factory=list)
    worst: tuple[str, float, float] = ("x", 0.0, 0.0)  # coordinate, t, deviation (its unit)
    points: tuple[np.ndarray, np.ndarray] | None = field(default=None, repr=False)

    @property
    def ok(self) -> bool:
        return not self.failures

    def report(self) -> dict:
        """The measurements as JSON-ready data (`mmpr-sim --report`; a diverged value, inf, is null)."""
        return _json_safe({
            "ok": self.ok, "tolerance": self.tolerance, "l": self.l, "timestep": self.timestep,
            "rows": self.rows, "steps": self.steps,
            "max_deviation": {"coordinate": self.worst[0], "t": self.worst[1], "value": self.worst[2]},
            "deviation": {k: {"value": v, "t": t} for k, (v, t) in self.deviation.items()},
            "closure": [{"leg": i + 1, "value": v, "t": t} for i, (v, t) in enumerate(self.closure)],
            "forces": self.forces,
            "failures": [{"kind": f.kind, "t": f.t, "what": f.what, "value": f.value, "bound": f.bound}
                         for f in self.failures],
        })


def _json_safe(value):
    """`value` with every non-finite float replaced by None (JSON has no inf)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    return value


def load_model(xml: str):
    """mujoco.MjModel of MJCF text (imports mujoco)."""
    import mujoco
    return mujoco.MjModel.from_xml_string(xml)


def mjcf_for(robot: Robot, traj: Trajectory, working_mode=(1, 1, 1), *, inertia: Inertia | None = None,
             servo: Servo | None = None, timestep: float = DEFAULT_TIMESTEP) -> tuple[str, np.ndarray]:
    """The MJCF text for playing `traj` (its first row assembled as keyframe `start`, its first
    mode's locks active, the servos' gains for the first row's `effective_masses`) and the
    masses of every row (n, 3), kg."""
    wm = as_working_mode(working_mode)
    inertia = inertia or Inertia()
    _check_rows(traj)
    modes = [as_mode(int(m)) for m in traj.mode]
    qpos0, qvel0, _ = assemble(robot, wm, modes[0], traj.pose[0], traj.rho[0], traj.v[0])
    chunk = 100_000  # rows at a time: the Jacobians of 2e6 rows would take gigabytes at once
    masses = np.concatenate([effective_masses(robot, inertia, traj.mode[a:a + chunk], traj.pose[a:a + chunk],
                                              traj.rho[a:a + chunk]) for a in range(0, len(traj), chunk)])
    return build_mjcf(robot, wm, inertia=inertia, servo=servo, masses=masses[0], timestep=timestep,
                      mode=modes[0], start=(qpos0, qvel0)), masses


def model_for(robot: Robot, traj: Trajectory, working_mode=(1, 1, 1), **kw):
    """(mujoco.MjModel, masses) of `mjcf_for`."""
    xml, masses = mjcf_for(robot, traj, working_mode, **kw)
    return load_model(xml), masses


def _check_rows(traj: Trajectory) -> np.ndarray:
    t = np.asarray(traj.t, dtype=float)
    if len(t) < 1:
        raise ValueError("trajectory: no rows")
    table = traj.table()
    if not np.isfinite(table).all():
        raise ValueError("trajectory: a cell is not finite")
    dt = np.diff(t)
    if len(dt) and not np.all(dt > 0):
        k = int(np.argmax(~(dt > 0)))
        raise ValueError(f"trajectory: t does not increase from row {k} to row {k + 1} (t = {t[k]!r} s)")
    return dt


def play(robot: Robot, traj: Trajectory, working_mode=(1, 1, 1), *, inertia: Inertia | None = None,
         servo: Servo | None = None, tolerance: float = DEFAULT_TOLERANCE, max_force=None,
         timestep: float = DEFAULT_TIMESTEP, unit: str = "u") -> SimResult:
    """Simulate the rows of `traj` (module docstring) and measure them; ValueError for rows that
    cannot be played (no rows, a non-finite cell, time not increasing, an unknown mode).
    `max_force`: None or per actuator (3,) (kg u/s^2); `tolerance`: relative (DEFAULT_TOLERANCE).
    MuJoCo's warnings are kept from its default handler, which prints them and appends them to
    MUJOCO_LOG.TXT in the current directory: an instability is a failure of the result."""
    import mujoco

    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(lambda message: None)  # counted in data.warning, reported as a failure
    try:
        return _play(mujoco, robot, traj, working_mode, inertia, servo, tolerance, max_force, timestep, unit)
    finally:
        mujoco.set_mju_user_warning(previous)


def _play(mujoco, robot: Robot, traj: Trajectory, working_mode, inertia: Inertia | None, servo: Servo | None,
          tolerance: float, max_force, timestep: float, unit: str) -> SimResult:

    if not (math.isfinite(tolerance) and tolerance > 0):
        raise ValueError(f"tolerance: must be positive and finite, got {tolerance!r}")
    if not (math.isfinite(timestep) and timestep > 0):
        raise ValueError(f"timestep: must be positive and finite, got {timestep!r}")
    wm = as_working_mode(working_mode)
    inertia = inertia or Inertia()
    servo = servo or Servo()
    dts = _check_rows(traj)
    modes = [as_mode(int(m)) for m in traj.mode]
    l = robot.geometry.l
    model, masses = model_for(robot, traj, wm, inertia=inertia, servo=servo, timestep=timestep)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    w = 2 * math.pi * servo.bandwidth
    # ctrl = rho + (kv / kp) v: the servo's force is then kp (rho - q) + kv (v - q_dot); kv / kp
    # = 2 zeta / w whatever the mass, so only the gains follow the mass each actuator carries
    lead = 2 * servo.damping_ratio / w
    lock_eq = {j: model.equality(f"lock_{j}").id for j in LOCKABLE}
    tips = [model.site(f"tip{i}").id for i in (1, 2, 3)]
    bases = [model.site(f"B{i}").id for i in (1, 2, 3)]
    points = [model.site(f"C{i}").id for i in (1, 2, 3)]
    plat = [model.joint(j).qposadr[0] for j in PLATFORM_JOINTS]
    arm = max(robot.geometry.d3, robot.geometry.d4)
    # deviations relative to l: lengths as they are, angles by how far they move the platform's
    # points (the farthest is max(d3, d4) from P), so that both mean a displacement
    scale = np.array([l, l, l, l / arm, l / arm, l / arm])

    n = len(traj)
    sim = np.empty((n, 6))
    gaps = np.empty((n, 3))
    B_sim, C_sim = np.empty((n, 3, 3)), np.empty((n, 3, 3))
    seg = np.asarray(traj.segment, dtype=int)
    runs: dict[int, dict] = {}
    steps = 0
    current = modes[0]
    h_last = None
    unstable_at: float | None = None
    bad_qacc = mujoco.mjtWarning.mjWARN_BADQACC

    def measure(k: int) -> None:
        sim[k] = data.qpos[plat]
        gaps[k] = np.linalg.norm(data.site_xpos[tips] - data.site_xpos[points], axis=1)
        B_sim[k], C_sim[k] = data.site_xpos[bases], data.site_xpos[points]

    measure(0)
    for k in range(n - 1):
        if modes[k] != current:  # the locks of the row's mode hold from this row on
            held = set(mode_locks(modes[k]))
            for j, e in lock_eq.items():
                data.eq_active[e] = j in held
            current = modes[k]
        kp, kv = servo.kp_kv(np.maximum(masses[k], masses[k + 1]))  # the gain schedule
        model.actuator_gainprm[:, 0] = kp
        model.actuator_biasprm[:, 1] = -kp
        model.actuator_biasprm[:, 2] = -kv
        sub = max(1, math.ceil(dts[k] / timestep - 1e-9))
        h = dts[k] / sub
        if h != h_last:
            model.opt.timestep = h
            h_last = h
        tau = h * np.arange(1, sub + 1)[:, None]  # the servo aims at the end of each step
        rho, v, a, j = traj.rho[k], traj.v[k], traj.a[k], traj.j[k]
        ref = rho + v * tau + a * tau ** 2 / 2 + j * tau ** 3 / 6
        vel = v + a * tau + j * tau ** 2 / 2
        ctrl = ref + lead * vel
        run = runs.setdefault(int(seg[k]), {"segment": int(seg[k]), "mode": int(modes[k]),
                                            "t_start": float(traj.t[k]), "peak": np.zeros(3),
                                            "t_peak": np.full(3, float(traj.t[k]))})
        peak, t_peak = run["peak"], run["t_peak"]
        for s in range(sub):
            data.ctrl[:] = ctrl[s]
            mujoco.mj_step(model, data)
            f = np.abs(data.actuator_force)
            up = f > peak
            if up.any():
                peak[up] = f[up]
                t_peak[up] = traj.t[k] + tau[s, 0]
        run["t_end"] = float(traj.t[k + 1])
        steps += sub
        measure(k + 1)
        if unstable_at is None and data.warning[bad_qacc].number > 0:
            unstable_at = float(traj.t[k + 1])
    if not runs:  # one row: nothing moves
        runs[int(seg[0])] = {"segment": int(seg[0]), "mode": int(modes[0]), "t_start": float(traj.t[0]),
                             "t_end": float(traj.t[0]), "peak": np.zeros(3), "t_peak": np.full(3, float(traj.t[0]))}

    t = np.asarray(traj.t, dtype=float)
    expected = np.empty((n, 6))
    mode_arr = np.asarray(traj.mode, dtype=int)
    for m in np.unique(mode_arr):
        sel = mode_arr == m
        expected[sel] = platform_targets(int(m), traj.pose[sel])
    # non-finite (a diverged state) counts as the largest deviation, never as none
    dev = np.nan_to_num(np.abs(sim - expected), nan=np.inf)
    gaps = np.nan_to_num(gaps, nan=np.inf)
    rel = dev / scale
    deviation: dict[str, tuple[float, float]] = {}
    for q in range(6):
        r = int(np.argmax(rel[:, q]))
        name = coordinate_name(modes[r], q).replace(" (locked)", "")
        if name not in deviation or dev[r, q] > deviation[name][0]:
            deviation[name] = (float(dev[r, q]), float(t[r]))
    r, q = np.unravel_index(int(np.argmax(rel)), rel.shape)
    worst_name = coordinate_name(modes[r], int(q))
    worst = (worst_name, float(t[r]), float(dev[r, q]))
    failures: list[Failure] = []
    if unstable_at is not None:
        count = int(data.warning[bad_qacc].number)
        failures.append(Failure("unstable", unstable_at, f"{count} times", float(count), 0.0))
    if rel[r, q] > tolerance:
        failures.append(Failure("deviation", float(t[r]), worst_name, float(dev[r, q]), tolerance * scale[q],
                                unit if q < 3 else "rad"))
    closure = [(float(gaps[:, i].max()), float(t[int(np.argmax(gaps[:, i]))])) for i in range(3)]
    i = int(np.argmax([c[0] for c in closure]))
    if closure[i][0] > tolerance * l:
        failures.append(Failure("closure", closure[i][1], f"leg {i + 1}", closure[i][0], tolerance * l, unit))
    forces = []
    bound = None if max_force is None else np.broadcast_to(np.asarray(max_force, dtype=float), (3,))
    over: tuple[float, int, dict] | None = None
    for key in sorted(runs):
        run = runs[key]
        forces.append({"segment": run["segment"], "mode": run["mode"], "t_start": run["t_start"],
                       "t_end": run["t_end"], "peak": run["peak"].tolist(), "t_peak": run["t_peak"].tolist()})
        if bound is not None:
            ratio = run["peak"] / bound
            a_i = int(np.argmax(ratio))
            if ratio[a_i] > 1 and (over is None or ratio[a_i] > over[0]):
                over = (float(ratio[a_i]), a_i, run)
    if over is not None:
        _, a_i, run = over
        failures.append(Failure("force", float(run["t_peak"][a_i]), f"actuator {a_i + 1}",
                                float(run["peak"][a_i]), float(bound[a_i]), f"kg {unit}/s^2"))
    return SimResult(tolerance, l, float(timestep), n, steps, deviation, closure, forces, failures, worst,
                     (B_sim, C_sim))
