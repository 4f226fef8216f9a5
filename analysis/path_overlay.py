"""A planned path in a mode's workspace slice, for drawing it over the aspect map.

The slice of mode m is the plane of its two non-y coordinates (`workspace.PLANE`). Every
constraint depends on y only through rho_i - y, so the slice at any y is the same picture:
the map drawn at y = 0 *is* the slice at the path's own y, sample by sample. A sample's
position (u, v) on the map is therefore exact, not a projection, and the aspect it is in is
the map's aspect at (u, v). alpha is wrapped to [-pi, pi); a path crossing the seam is cut there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics import Robot, as_mode, spec, wrap

from .workspace import PLANE

FIT_TOL = 1e-6
"""Largest accepted max |F_i| / l^2 of a path sample: a CSV of another robot fails it."""


@dataclass(frozen=True)
class SlicePath:
    """One segment's samples in the slice: u, v (k,) slice coordinates (NaN where the path is
    cut at alpha = +-pi), signs (k, n_factors) det A factor signs, working_mode (3,)."""

    segment: int
    u: np.ndarray
    v: np.ndarray
    signs: np.ndarray
    working_mode: tuple[int, int, int]

    def aspects(self) -> list[str]:
        """Distinct det A sign patterns visited, in order ('+-', ...)."""
        out: list[str] = []
        for s in self.signs:
            p = "".join("+" if x > 0 else ("-" if x < 0 else "0") for x in s)
            if not out or out[-1] != p:
                out.append(p)
        return out


def path_in_slice(robot: Robot, mode: int, segment: np.ndarray, modes: np.ndarray,
                  rho: np.ndarray, full_pose: np.ndarray) -> list[SlicePath]:
    """The segments of a sampled path that are in `mode`, in that mode's slice.

    segment, modes (n,) ints; rho (n, 3); full_pose (n, 4) = (x, y, z, alpha). ValueError if
    no sample is in `mode` or the samples do not fit `robot` (another robot's path)."""
    m = as_mode(mode)
    rows = np.flatnonzero(np.asarray(modes) == int(m))
    if rows.size == 0:
        present = ", ".join(str(v) for v in sorted(set(np.asarray(modes).tolist())))
        raise ValueError(f"--path: no sample is in mode {int(m)} (the path's modes: {present})")
    pose = np.asarray(full_pose, float)[rows][:, list(spec(m).index)]
    r = np.asarray(rho, float)[rows]
    F = np.abs(robot.constraints(m, pose, r)).max(axis=-1)
    l2 = robot.geometry.l ** 2
    if F.max() > FIT_TOL * l2:
        raise ValueError(f"--path: the samples do not fit {robot!r} (max |F| = {F.max():.3g}): the "
                         "path was planned for another robot (give it with --robot or --scenario)")
    iu, iv = PLANE[m][1]
    names = PLANE[m][0]
    signs = robot.aspect_signs(m, pose, r)
    sigma = robot.working_mode(m, pose, r)
    out = []
    seg = np.asarray(segment)[rows]
    for s in np.unique(seg):
        k = seg == s
        u, v = pose[k, iu].copy(), pose[k, iv].copy()
        if names[1] == "alpha":
            v = wrap(v)
            jump = np.flatnonzero(np.abs(np.diff(v)) > np.pi) + 1
            u, v = np.insert(u, jump, np.nan), np.insert(v, jump, np.nan)
        wm = tuple(int(x) for x in sigma[k][0])
        out.append(SlicePath(int(s), u, v, signs[k], wm))  # type: ignore[arg-type]
    return out
