"""`aspect_of`: which aspect a pose is in, cheaply, for route search.

The label is read from a cached `AspectMap` (one per mode, working mode, model and
resolution; built once, ~0.1-1 s at the default 400 x 400) and checked against the exact signs
of the det A factors at the pose:

- the grid cell nearest to the pose is used if its aspect has the pose's sign pattern;
- otherwise (the pose is within about one cell of a singularity curve) the nearest cell with
  that sign pattern within `SEARCH_RADIUS` cells is used;
- a pose on a singularity (a factor with |value| <= `SINGULAR_TOL`) or with no such cell in
  reach gets component 0.

Resolution limits: two aspects joined by a neck thinner than one cell, or an aspect smaller
than the sliver threshold of `aspect_map`, are not told apart; a pose within one cell of a
singularity curve is resolved by sign pattern, which is exact unless two aspects with the same
pattern are within SEARCH_RADIUS cells of it. The default grid has cells of about 0.004 length
units by 0.016 rad.
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple, Sequence

import numpy as np

from kinematics import Mode, as_mode
from kinematics.modes import as_working_mode

from .variants import robot_for
from .workspace import PLANE, AspectMap, aspect_map

DEFAULT_RESOLUTION = 400
SEARCH_RADIUS = 3
SINGULAR_TOL = 1e-12


class Aspect(NamedTuple):
    """Hashable aspect label: mode, working mode, component id on the cached grid (ordered by
    sign pattern, then area, as in `AspectMap`; 0 = on a singularity or unresolved) and the
    det A factor signs."""

    mode: int
    working_mode: tuple[int, int, int]
    component: int
    signs: tuple[int, ...]


@lru_cache(maxsize=64)
def cached_map(mode: Mode, working_mode: tuple[int, int, int], model: str = "corrected",
               resolution: int = DEFAULT_RESOLUTION) -> AspectMap:
    """The `AspectMap` behind `aspect_of` (built on first use, then cached)."""
    return aspect_map(mode, working_mode, resolution, model=model, progress=False)


def _key(mode, working_mode) -> tuple[Mode, tuple[int, int, int]]:
    m = as_mode(mode)
    wm = tuple(int(s) for s in as_working_mode(working_mode))
    return m, wm  # type: ignore[return-value]


def aspect_components(mode: int | Mode, poses, working_mode: Sequence[int] = (1, 1, 1),
                      model: str = "corrected", resolution: int = DEFAULT_RESOLUTION
                      ) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised `aspect_of`: (component ids (...), det A factor signs (..., k)) of mode
    poses (..., 3). Unreachable poses get component -1 and signs 0."""
    m, wm = _key(mode, working_mode)
    poses = np.asarray(poses, dtype=float)
    if poses.ndim == 0 or poses.shape[-1] != 3 or not np.isfinite(poses).all():
        raise ValueError(f"pose: expected finite values of shape (..., 3), got shape {poses.shape}")
    amap = cached_map(m, wm, model, resolution)
    robot = robot_for(m, model)
    rho = robot.ik(m, poses, wm)
    reachable = np.isfinite(rho).all(axis=-1)
    with np.errstate(invalid="ignore"):
        f = robot.model(m).numpy["det_a_factors"](poses, np.where(reachable[..., None], rho, 0.0))[0]
    f = f.reshape(poses.shape[:-1] + (-1,))
    signs = np.where(np.abs(f) <= SINGULAR_TOL, 0, np.sign(f)).astype(int)
    signs[~reachable] = 0
    iu, iv = PLANE[m][1]
    i, j = amap.index_of(poses[..., iu], poses[..., iv])
    comp = amap.labels[i, j]
    label_signs = np.array([(0,) * signs.shape[-1]] + amap.aspect_signs, dtype=int)
    ok = (label_signs[comp] == signs).all(axis=-1) & (comp > 0)
    out = np.where(ok, comp, 0)
    n0, n1 = amap.labels.shape
    todo = np.argwhere(~ok & reachable & (signs != 0).all(axis=-1))
    for idx in map(tuple, todo):
        out[idx] = _search(amap, int(i[idx]), int(j[idx]), signs[idx], label_signs, n0, n1)
    out[~reachable] = -1
    return out, signs


def _search(amap: AspectMap, i: int, j: int, signs: np.ndarray, label_signs: np.ndarray,
            n0: int, n1: int) -> int:
    """Nearest cell within SEARCH_RADIUS of (i, j) whose aspect has `signs`; 0 if none."""
    r = SEARCH_RADIUS
    di, dj = np.meshgrid(np.arange(-r, r + 1), np.arange(-r, r + 1), indexing="ij")
    ii = i + di
    jj = (j + dj) % n1 if amap.periodic[1] else j + dj
    inside = (ii >= 0) & (ii < n0) & (jj >= 0) & (jj < n1)
    ii, jj, dist = ii[inside], jj[inside], (di**2 + dj**2)[inside]
    comp = amap.labels[ii, jj]
    match = (comp > 0) & (label_signs[comp] == signs).all(axis=-1)
    if not match.any():
        return 0
    return int(comp[match][np.argmin(dist[match])])


def aspect_of(mode: int | Mode, pose, working_mode: Sequence[int] = (1, 1, 1),
              model: str = "corrected", resolution: int = DEFAULT_RESOLUTION) -> Aspect:
    """The aspect of one mode pose (3,) in `working_mode`: a hashable `Aspect`.

    Two poses with equal labels are in the same aspect (up to the resolution limits in the
    module docstring); y is irrelevant (only rho - y enters). Raises ValueError (naming
    `pose`) for a pose the working mode cannot reach."""
    m, wm = _key(mode, working_mode)
    pose = np.asarray(pose, dtype=float)
    if pose.shape != (3,):
        raise ValueError(f"pose: expected shape (3,), got {pose.shape}")
    comp, signs = aspect_components(m, pose, wm, model, resolution)
    if int(comp) < 0:
        raise ValueError(f"pose: {pose.tolist()} is outside the mode {int(m)} workspace")
    return Aspect(int(m), wm, int(comp), tuple(int(s) for s in signs))
