"""The MuJoCo model (MJCF text) of a 3-PRPiR robot, derived from `kinematics` alone.

Bodies (docs/simulation.md):

- three sliders, each at b_i (`Geometry.base_points`) on a slide joint `rho<i>` along
  `ACTUATOR_AXIS`: its joint value is rho_i itself (reference 0 at b_i), so B_i = b_i + rho_i e_y;
- on each slider a leg: a ball joint at B_i and a rigid link of length l (a capsule), whose tip
  site `tip<i>` lies at l d_i, d_i = (0, -sigma_i, 0) in the reference configuration (the leg
  hangs towards its platform point in working mode sigma);
- the platform: one body at the origin with six scalar joints, slides `px`, `py`, `pz` along
  x, y, z and hinges `rx`, `ry`, `rz` about x, y, z (their values are the world coordinates and
  the rotation angles, reference 0), with sites `C<i>` at the offsets c_i
  (`Geometry.platform_offsets`);
- the loops closed by equality constraints `connect` (site-based: tip<i> on C<i>, so the
  closure holds at any reference configuration), and the locks of the operation modes as
  joint equalities holding one platform joint at 0 (`lock_px`, `lock_pz`, `lock_rx`, ...),
  switched on and off per mode (`mode_locks`); the first mode's are active in the file;
- three actuators `rho1..3`: position servos (gain kp, damping kv) on the slides; their
  control is rho_ref + (kv / kp) v_ref, which is a servo with velocity feed-forward.

A keyframe `start` holds an assembled state (`assemble`): `mj_resetDataKeyframe(m, d, 0)`.
This module writes text only; it never imports mujoco.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from xml.sax.saxutils import quoteattr

import numpy as np

from kinematics import FULL_COORDS, SPECS, Mode, Robot, as_mode, spec
from kinematics.geometry import ACTUATOR_AXIS

__all__ = ["Inertia", "Servo", "effective_masses", "PLATFORM_JOINTS", "LOCKABLE", "build_mjcf", "mode_locks", "assemble",
           "platform_targets", "rotation_joint"]

PLATFORM_JOINTS: tuple[str, ...] = ("px", "py", "pz", "rx", "ry", "rz")
"""The platform's joints, in qpos order: positions along x, y, z (length unit), angles about
x, y, z (rad)."""

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


def rotation_joint(mode: int | Mode) -> tuple[int, float] | None:
    """(index into PLATFORM_JOINTS, sign) of the hinge that turns a mode's alpha: alpha =
    sign x q (mode 3 turns about -x: rx = -alpha); None for a mode without rotation."""
    axis = spec(mode).axis
    if axis is None:
        return None
    k = int(np.argmax(np.abs(axis)))
    if sorted(np.abs(axis)) != [0.0, 0.0, 1.0]:
        raise NotImplementedError(f"mode {int(mode)}: rotation axis {axis} is not a coordinate axis")
    return 3 + k, float(np.sign(axis[k]))


def mode_locks(mode: int | Mode) -> tuple[str, ...]:
    """The platform joints a mode holds at 0: its locked position coordinates (SPECS) and every
    rotation but its own (mode 1: all three)."""
    s = spec(mode)
    held = [f"p{c}" for c in s.locked if c != "alpha"]
    turn = rotation_joint(mode)
    held += [PLATFORM_JOINTS[k] for k in (3, 4, 5) if turn is None or k != turn[0]]
    return tuple(sorted(held, key=PLATFORM_JOINTS.index))


LOCKABLE: tuple[str, ...] = tuple(j for j in PLATFORM_JOINTS if any(j in mode_locks(m) for m in SPECS))
"""Platform joints some mode locks (py is never locked), each with one equality `lock_<joint>`."""


@dataclass(frozen=True)
class Inertia:
    """Masses (kg), the platform's principal moments about P (kg u^2; None: a solid sphere of
    radius max(d3, d4)) and gravity (u/s^2, default none: the scenario says nothing of how the
    robot stands, nor how long its unit is)."""

    platform_mass: float = 1.0
    leg_mass: float = 0.1
    slider_mass: float = 0.5
    platform_inertia: tuple[float, float, float] | None = None
    gravity: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        for name in ("platform_mass", "leg_mass", "slider_mass"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name}: must be a positive finite mass (kg), got {v!r}")
        if self.platform_inertia is not None:
            if len(self.platform_inertia) != 3 or not all(math.isfinite(v) and v > 0 for v in self.platform_inertia):
                raise ValueError(f"platform_inertia: must be 3 positive moments, got {self.platform_inertia!r}")
        if len(self.gravity) != 3 or not all(math.isfinite(g) for g in self.gravity):
            raise ValueError(f"gravity: must be 3 finite components, got {self.gravity!r}")

    def moments(self, robot: Robot) -> tuple[float, float, float]:
        """The platform's principal moments (kg u^2)."""
        if self.platform_inertia is not None:
            return tuple(float(v) for v in self.platform_inertia)  # type: ignore[return-value]
        g = robot.geometry
        r = max(g.d3, g.d4)
        i = 0.4 * self.platform_mass * r * r
        return (i, i, i)

    @property
    def moving_mass(self) -> float:
        """The whole moving mass (kg): what one servo's gains are sized for (the most it can carry)."""
        return self.platform_mass + 3 * (self.leg_mass + self.slider_mass)


@dataclass(frozen=True)
class Servo:
    """The actuators' position servos: bandwidth (Hz) and damping ratio on the mass m they
    carry (`effective_masses`, scheduled along the motion by `sim.playback`): kp = m w^2,
    kv = 2 zeta m w (w = 2 pi bandwidth); force in kg u/s^2."""

    bandwidth: float = 150.0
    damping_ratio: float = 1.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.bandwidth) and self.bandwidth > 0):
            raise ValueError(f"bandwidth: must be a positive frequency (Hz), got {self.bandwidth!r}")
        if not (math.isfinite(self.damping_ratio) and self.damping_ratio > 0):
            raise ValueError(f"damping_ratio: must be positive, got {self.damping_ratio!r}")

    def kp_kv(self, mass) -> tuple[np.ndarray, np.ndarray]:
        """Gains (3,) for the mass (kg, `effective_masses`; one value or one per actuator)."""
        w = 2 * math.pi * self.bandwidth
        m = np.broadcast_to(np.asarray(mass, dtype=float), (3,))
        return m * w * w, 2 * self.damping_ratio * m * w


def effective_masses(robot: Robot, inertia: Inertia, modes, poses, rho) -> np.ndarray:
    """(n, 3) the mass each actuator carries at each row (kg), the others held: the diagonal of
    the actuator-space inertia M_rho = m_s I + J^T M_X J (J = -A^-1 B, the pose rates per rho
    rate) at the rows (mode (n,), full poses (n, 4), rho (n, 3)). M_X: the platform's mass on x, y, z and its moment about the mode's
    axis on alpha, and half of each leg's mass at its platform point (the other half rides on
    the slider, m_s = slider_mass + leg_mass / 2)."""
    modes = np.asarray(modes, dtype=int)
    poses, rho = np.asarray(poses, dtype=float), np.asarray(rho, dtype=float)
    moments = inertia.moments(robot)
    out = np.zeros((len(modes), 3))
    for m in np.unique(modes):
        sel = modes == m
        s = spec(int(m))
        X = robot.from_full(int(m), poses[sel], tol=np.inf)
        A, Bj = robot.jacobians(int(m), X, rho[sel])
        J = -np.linalg.solve(A, Bj)  # (k, 3, 3): dX / drho
        _, C = robot.points(int(m), X, rho[sel])
        P = poses[sel][:, :3]
        MX = np.zeros((len(X), 3, 3))
        for q, c in enumerate(s.coords):
            MX[:, q, q] = inertia.platform_mass if c != "alpha" else moments[int(np.argmax(np.abs(s.axis)))]
        for i in range(3):
            G = np.zeros((len(X), 3, 3))  # dC_i / dX
            for q, c in enumerate(s.coords):
                G[:, :, q] = (np.cross(np.asarray(s.axis), C[:, i] - P) if c == "alpha"
                              else np.eye(3)[FULL_COORDS.index(c)])
            MX += 0.5 * inertia.leg_mass * np.einsum("kji,kjl->kil", G, G)
        M = np.einsum("kji,kjl,klm->kim", J, MX, J)
        out[sel] = np.diagonal(M, axis1=1, axis2=2)
    return out + inertia.slider_mass + inertia.leg_mass / 2


def _f(v: float) -> str:
    return repr(float(v))


def _v(values) -> str:
    return " ".join(_f(v) for v in values)


def _quat_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The shortest rotation (w, x, y, z) taking unit vector a to unit vector b (opposite
    vectors: a half turn about an axis normal to a)."""
    w = 1.0 + float(a @ b)
    if w < 1e-12:  # a leg of another working mode than its reference direction's
        normal = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 0.0, 1.0])
        return np.concatenate([[0.0], normal / np.linalg.norm(normal)])
    q = np.concatenate([[w], np.cross(a, b)])
    return q / np.linalg.norm(q)


def _rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    w, u = q[0], q[1:]
    return v + 2.0 * np.cross(u, np.cross(u, v) + w * v)


def platform_targets(mode: int | Mode, full_pose) -> np.ndarray:
    """The platform joints' values (..., 6) of full poses (..., 4) = (x, y, z, alpha) in a mode:
    alpha on the mode's hinge (with its sign), every other rotation 0."""
    full = np.asarray(full_pose, dtype=float)
    out = np.zeros(full.shape[:-1] + (6,))
    out[..., :3] = full[..., :3]
    turn = rotation_joint(mode)
    if turn is not None:
        out[..., turn[0]] = turn[1] * full[..., 3]
    return out


def _leg_reference(working_mode) -> np.ndarray:
    """(3, 3) each leg's direction in the reference configuration: -sigma_i e_y (rho_i - C_i,y
    has the sign sigma_i, so the leg from B_i to C_i points that way in y)."""
    sigma = np.asarray(working_mode, dtype=float)
    return -sigma[:, None] * np.asarray(ACTUATOR_AXIS)[None, :]


def assemble(robot: Robot, working_mode, mode: int | Mode, full_pose, rho,
             rho_velocity=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """qpos, qvel of the model (`build_mjcf`) in the state (mode, full pose (4,), rho (3,),
    rho velocity (3,), default 0), and the leg lengths |C_i - B_i| (3,).

    qpos (the bodies' order in the file): the six platform joints, then per leg its slide (rho_i) and its ball (w, x, y, z: the
    shortest rotation from the leg's reference direction to C_i - B_i). qvel: the platform's
    rates from -A^-1 B rho_dot (kinematics), the slides' rho_dot and each leg's angular velocity
    d x d_dot in its own frame (no spin)."""
    mode = as_mode(mode)
    full = np.asarray(full_pose, dtype=float)
    rho = np.asarray(rho, dtype=float)
    vel = np.zeros(3) if rho_velocity is None else np.asarray(rho_velocity, dtype=float)
    X = robot.from_full(mode, full, tol=np.inf)
    B, C = robot.points(mode, X, rho)
    A, Bj = robot.jacobians(mode, X, rho)
    Xdot = -np.linalg.solve(A, Bj @ vel)
    full_dot = np.zeros(4)
    full_dot[list(spec(mode).index)] = Xdot
    q_plat = platform_targets(mode, full)
    v_plat = platform_targets(mode, full_dot)
    turn = rotation_joint(mode)
    omega = np.zeros(3) if turn is None else np.asarray(spec(mode).axis) * full_dot[3]
    P = full[:3]
    ref = _leg_reference(working_mode)
    qpos, qvel = [q_plat], [v_plat]
    lengths = np.linalg.norm(C - B, axis=1)
    for i in range(3):
        d = (C[i] - B[i]) / lengths[i]
        q = _quat_between(ref[i], d)
        c_dot = full_dot[:3] + np.cross(omega, C[i] - P)
        b_dot = vel[i] * np.asarray(ACTUATOR_AXIS)
        d_dot = (c_dot - b_dot) / lengths[i]
        w_world = np.cross(d, d_dot)
        w_local = _rotate(np.array([q[0], -q[1], -q[2], -q[3]]), w_world)
        qpos += [[rho[i]], q]
        qvel += [[vel[i]], w_local]
    return np.concatenate(qpos), np.concatenate(qvel), lengths


def build_mjcf(robot: Robot, working_mode=(1, 1, 1), *, inertia: Inertia | None = None,
               servo: Servo | None = None, masses=None, timestep: float = 1e-4, mode: int | Mode = 1,
               start: tuple[np.ndarray, np.ndarray] | None = None, name: str = "mmpr") -> str:
    """The MJCF text of the robot (module docstring): `mode`'s locks active, keyframe `start`
    = (qpos, qvel) from `assemble` (None: no keyframe), timestep in s (implicitfast
    integrator), the servos' gains sized for `masses` kg (`effective_masses` at the start;
    None: the whole moving mass)."""
    inertia = inertia or Inertia()
    servo = servo or Servo()
    mode = as_mode(mode)
    if not (math.isfinite(timestep) and timestep > 0):
        raise ValueError(f"timestep: must be positive, got {timestep!r}")
    g = robot.geometry
    l = g.l
    b, c = g.base_points(), g.platform_offsets()
    ref = _leg_reference(working_mode)
    kp, kv = servo.kp_kv(inertia.moving_mass if masses is None else masses)
    r_leg = 0.02 * l
    slider_half = 0.03 * l
    moments = inertia.moments(robot)
    active = set(mode_locks(mode))
    # rods: m l^2 / 12 across, m r^2 / 2 about the axis; the slider a cube of its mass
    i_across = inertia.leg_mass * l * l / 12.0
    i_axis = 0.5 * inertia.leg_mass * r_leg * r_leg
    i_slider = inertia.slider_mass * (2 * slider_half) ** 2 / 6.0
    ax = _v(ACTUATOR_AXIS)
    out = [f"<mujoco model={quoteattr(name)}>",
           f'  <compiler angle="radian" autolimits="true"/>',
           f'  <option timestep="{_f(timestep)}" integrator="implicitfast" gravity="{_v(inertia.gravity)}"/>',
           "  <default>",
           '    <geom contype="0" conaffinity="0"/>',
           f'    <equality solref="{_f(2 * timestep)} 1" solimp="0.99 0.999 {_f(1e-3 * l)}"/>',
           "  </default>",
           "  <worldbody>"]
    out += ['    <body name="platform">']
    for j in PLATFORM_JOINTS:
        kind = "slide" if j[0] == "p" else "hinge"
        out.append(f'      <joint name="{j}" type="{kind}" axis="{_v(_AXES[j[1]])}"/>')
    out += [f'      <inertial pos="0 0 0" mass="{_f(inertia.platform_mass)}" diaginertia="{_v(moments)}"/>']
    for i in range(3):
        out.append(f'      <geom type="capsule" fromto="0 0 0 {_v(c[i])}" size="{_f(r_leg)}" rgba="0.8 0.4 0.1 1"/>'
                   if np.linalg.norm(c[i]) > 0 else f'      <geom type="sphere" size="{_f(1.5 * r_leg)}" rgba="0.8 0.4 0.1 1"/>')
    out += [f'      <site name="C{i + 1}" pos="{_v(c[i])}" size="{_f(0.5 * r_leg)}"/>' for i in range(3)]
    out.append("    </body>")
    for i in range(3):
        n = i + 1
        tip = l * ref[i]
        # the link's principal axes: its own axis is y (the reference direction is +-y)
        out += [f'    <body name="slider{n}" pos="{_v(b[i])}">',
                f'      <joint name="rho{n}" type="slide" axis="{ax}"/>',
                f'      <inertial pos="0 0 0" mass="{_f(inertia.slider_mass)}" diaginertia="{_v([i_slider] * 3)}"/>',
                f'      <geom type="box" size="{_v([slider_half] * 3)}" rgba="0.3 0.3 0.3 1"/>',
                f'      <site name="B{n}" size="{_f(0.5 * r_leg)}"/>',
                f'      <body name="leg{n}">',
                f'        <joint name="ball{n}" type="ball" damping="{_f(1e-6 * kv[i] * l * l)}"/>',
                f'        <inertial pos="{_v(tip / 2)}" mass="{_f(inertia.leg_mass)}" '
                f'diaginertia="{_v([i_across, i_axis, i_across])}"/>',
                f'        <geom type="capsule" fromto="0 0 0 {_v(tip)}" size="{_f(r_leg)}" rgba="0.2 0.5 0.8 1"/>',
                f'        <site name="tip{n}" pos="{_v(tip)}" size="{_f(0.5 * r_leg)}"/>',
                "      </body>",
                "    </body>"]
    out += ["  </worldbody>", "  <equality>"]
    out += [f'    <connect name="leg{i + 1}" site1="tip{i + 1}" site2="C{i + 1}"/>' for i in range(3)]
    out += [f'    <joint name="lock_{j}" joint1="{j}" active="{str(j in active).lower()}"/>' for j in LOCKABLE]
    out += ["  </equality>", "  <actuator>"]
    out += [f'    <general name="rho{i + 1}" joint="rho{i + 1}" gaintype="fixed" biastype="affine" gainprm="{_f(kp[i])}" biasprm="0 {_f(-kp[i])} {_f(-kv[i])}"/>'
            for i in range(3)]
    out.append("  </actuator>")
    if start is not None:
        qpos, qvel = start
        out += ["  <keyframe>", f'    <key name="start" qpos="{_v(qpos)}" qvel="{_v(qvel)}"/>', "  </keyframe>"]
    out.append("</mujoco>")
    return "\n".join(out) + "\n"


assert FULL_COORDS == ("x", "y", "z", "alpha")  # platform_targets reads full poses in this order
