"""Workspace slices of one working mode and their aspects.

The slice of mode m is a plane of two pose coordinates with y = 0 (every constraint depends on
y only through rho_i - y, so any y gives the same picture shifted in rho):

    mode 1: (x, z)      mode 2: (x, alpha)      mode 3: (x, alpha)      mode 4: (z, alpha)

alpha is sampled on [-pi, pi) without its end point and is periodic. In a working mode sigma
each pose of the workspace has exactly one rho = IK(pose, sigma), so the aspects of sigma
(connected components of {det A != 0} in W x Q) are the connected components, in this plane,
of the reachable cells whose det A factors have one sign pattern. Components that meet across
alpha = +-pi are one.

Resolution: a singularity curve is seen only through the sign change of a factor between two
neighbouring cells, so two aspects joined by a neck thinner than one cell, or an aspect smaller
than a few cells, can be missed; `min_cells` drops components smaller than that (they are
counted in `n_slivers`). Tests show every count at two resolutions.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from kinematics import Mode, Robot, as_mode
from kinematics.modes import as_working_mode

from ._progress import chunked
from .components import label_classes
from .variants import robot_for

PLANE: dict[Mode, tuple[tuple[str, str], tuple[int, int]]] = {
    Mode.TRANSLATION: (("x", "z"), (0, 2)),
    Mode.PLANAR_XY: (("x", "alpha"), (0, 2)),
    Mode.PPR_X: (("x", "alpha"), (0, 2)),
    Mode.PLANAR_YZ: (("z", "alpha"), (1, 2)),
}
"""Per mode: names of the slice's two axes and their indices in the mode pose."""

Y_INDEX = {Mode.TRANSLATION: 1, Mode.PLANAR_XY: 1, Mode.PPR_X: 1, Mode.PLANAR_YZ: 0}


def plane_pose(mode: int | Mode, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Mode poses (..., 3) with y = 0 of slice coordinates u, v (broadcast)."""
    m = as_mode(mode)
    u, v = np.broadcast_arrays(np.asarray(u, float), np.asarray(v, float))
    pose = np.zeros(u.shape + (3,))
    iu, iv = PLANE[m][1]
    pose[..., iu] = u
    pose[..., iv] = v
    return pose


@lru_cache(maxsize=32)
def translation_bounds(robot: Robot, mode: Mode) -> tuple[tuple[float, float], ...]:
    """Bounds of the translational slice axes over the workspace (all working modes share
    it: the IK discriminants do not depend on sigma), padded by 3 %. Found on a 401 x 401
    sampling of [-3, 3] (x [-pi, pi) for alpha), refined to the nearest 1e-3."""
    m = as_mode(mode)
    names, _ = PLANE[m]
    a = np.linspace(-3.0, 3.0, 401)
    b = np.linspace(-3.0, 3.0, 401) if names[1] != "alpha" else np.linspace(-np.pi, np.pi, 401)
    U, V = np.meshgrid(a, b, indexing="ij")
    disc = robot.model(m).numpy["ik_discriminant"](plane_pose(m, U, V))[0]
    ok = (disc >= 0).all(axis=-1)
    if not ok.any():
        raise ValueError(f"mode {int(m)}: empty workspace for {robot!r}")
    out = []
    for axis, (name, grid) in enumerate(zip(names, (a, b))):
        if name == "alpha":
            out.append((-np.pi, np.pi))
            continue
        idx = np.nonzero(ok.any(axis=1 - axis))[0]
        lo, hi = grid[max(idx[0] - 1, 0)], grid[min(idx[-1] + 1, len(grid) - 1)]
        pad = 0.03 * (hi - lo)
        out.append((float(np.floor((lo - pad) * 1e3) / 1e3), float(np.ceil((hi + pad) * 1e3) / 1e3)))
    return tuple(out)


def axis_samples(lo: float, hi: float, n: int, periodic: bool) -> np.ndarray:
    """n samples of [lo, hi] (periodic: [lo, hi) without the end point)."""
    if periodic:
        return lo + (hi - lo) * np.arange(n) / n
    return np.linspace(lo, hi, n)


@dataclass
class AspectMap:
    """Aspects of one working mode on a slice grid.

    u, v: axis samples (n0,), (n1,); axes: their names; reachable (n0, n1) bool; factors
    (n0, n1, k) det A factor values (NaN where unreachable); serial (n0, n1, 3) det B factors;
    labels (n0, n1) aspect ids 1..n_aspects (0: unreachable, singular, or sliver), ordered by
    sign pattern (lexicographic, + before -), then by decreasing area, so that an id names the
    same aspect at every grid resolution; aspect_signs[i] the det A factor signs of aspect i+1; areas[i] its area
    (slice units, rad for alpha); seconds: time to build the map."""

    mode: Mode
    working_mode: tuple[int, int, int]
    model: str
    axes: tuple[str, str]
    u: np.ndarray
    v: np.ndarray
    periodic: tuple[bool, bool]
    reachable: np.ndarray
    factors: np.ndarray
    serial: np.ndarray
    labels: np.ndarray
    n_aspects: int
    aspect_signs: list[tuple[int, ...]]
    areas: list[float]
    n_slivers: int
    seconds: float
    robot: Robot = field(repr=False)

    @property
    def shape(self) -> tuple[int, int]:
        return self.labels.shape

    def cell_area(self) -> float:
        du = self.u[1] - self.u[0]
        dv = self.v[1] - self.v[0]
        return float(du * dv)

    def label_at(self, u: float, v: float) -> int:
        """Aspect id of the grid cell nearest to (u, v) (0 if none); v wraps if periodic."""
        return int(self.labels[self.index_of(u, v)])

    def index_of(self, u, v) -> tuple[np.ndarray, np.ndarray]:
        """Nearest grid indices (i, j) of slice coordinates (arrays broadcast)."""
        idx = []
        for val, ax, per in ((u, self.u, self.periodic[0]), (v, self.v, self.periodic[1])):
            step = ax[1] - ax[0]
            if per:
                period = step * len(ax)
                k = np.rint(((np.asarray(val, float) - ax[0]) % period) / step).astype(int) % len(ax)
            else:
                k = np.clip(np.rint((np.asarray(val, float) - ax[0]) / step).astype(int), 0, len(ax) - 1)
            idx.append(k)
        return idx[0], idx[1]

    def summary(self) -> dict:
        """Counts and per-aspect signs/areas as plain Python values."""
        return {
            "mode": int(self.mode), "working_mode": list(self.working_mode), "model": self.model,
            "grid": list(self.shape), "aspects": self.n_aspects,
            "signs": [list(s) for s in self.aspect_signs],
            "areas": [round(a, 5) for a in self.areas], "slivers": self.n_slivers,
            "seconds": round(self.seconds, 3),
        }


def aspect_map(mode: int | Mode, working_mode=(1, 1, 1), n: int | tuple[int, int] = 400,
               model: str = "corrected", robot: Robot | None = None,
               min_fraction: float = 1e-3, progress: bool | None = None,
               merge_seam: bool = True) -> AspectMap:
    """Aspect map of `working_mode` in `mode`'s slice on an n x n grid (or n = (n0, n1)).

    Components with fewer than max(4, min_fraction * reachable cells) cells are slivers
    (grid artefacts where a singularity curve runs along the workspace boundary): they get
    label 0 and are counted in `n_slivers`. robot overrides `model` (reported as "custom").
    merge_seam=False does not join components across alpha = +-pi (how a [-pi, pi) picture
    looks; only used to explain the paper's mode-4 count)."""
    t0 = time.perf_counter()
    m = as_mode(mode)
    sigma = as_working_mode(working_mode)
    wm = tuple(int(s) for s in sigma)
    if robot is None:
        robot = robot_for(m, model)
    else:
        model = "custom"
    n0, n1 = (n, n) if isinstance(n, (int, np.integer)) else n
    if n0 < 8 or n1 < 8:
        raise ValueError(f"n: grid must be at least 8 x 8, got {n0} x {n1}")
    names, _ = PLANE[m]
    periodic = tuple(name == "alpha" for name in names)
    (ulo, uhi), (vlo, vhi) = translation_bounds(robot, m)
    u = axis_samples(ulo, uhi, n0, periodic[0])
    v = axis_samples(vlo, vhi, n1, periodic[1])
    U, V = np.meshgrid(u, v, indexing="ij")
    pose = plane_pose(m, U, V)
    mdl = robot.model(m)

    def evaluate(p: np.ndarray) -> np.ndarray:
        with np.errstate(invalid="ignore"):
            rho = mdl.numpy["ik"](p, sigma)[0]
            fa = mdl.numpy["det_a_factors"](p, rho)[0].reshape(len(p), -1)
            fb = mdl.numpy["det_b_factors"](p, rho)[0]
        return np.concatenate([fa, fb], axis=-1)

    vals = chunked(evaluate, pose, desc=f"mode {int(m)} aspects", progress=progress)
    k = mdl.n_det_a_factors
    factors, serial = vals[..., :k], vals[..., k:]
    reachable = np.isfinite(vals).all(axis=-1)
    signs = np.sign(np.where(reachable[..., None], factors, 0.0)).astype(int)
    nonsingular = reachable & (signs != 0).all(axis=-1)
    code = ((signs > 0).astype(int) * (2 ** np.arange(k))).sum(axis=-1)
    classes = np.where(nonsingular, code, -1)
    labels, n_lab = label_classes(classes, periodic=periodic if merge_seam else (False, False),
                                  connectivity=4)
    sizes = np.bincount(labels.ravel(), minlength=n_lab + 1)[1:]
    min_cells = max(4, int(min_fraction * reachable.sum()))
    keep = np.nonzero(sizes >= min_cells)[0] + 1
    area = (u[1] - u[0]) * (v[1] - v[0])
    pattern = {}
    for lab in keep:
        i, j = np.argwhere(labels == lab)[0]
        pattern[int(lab)] = tuple(int(s) for s in signs[i, j])
    # ids by sign pattern (+ before -), then area: the same aspect gets the same id at every
    # resolution (areas of equal-pattern aspects differ enough not to swap between grids)
    order = sorted(keep.tolist(), key=lambda lab: (tuple(-s for s in pattern[lab]), -sizes[lab - 1]))
    remap = np.zeros(n_lab + 1, dtype=np.int64)
    remap[order] = np.arange(1, len(order) + 1)
    labels = remap[labels]
    asp_signs = [pattern[lab] for lab in order]
    areas = [float(sizes[lab - 1] * area) for lab in order]
    return AspectMap(
        mode=m, working_mode=wm, model=model, axes=names, u=u, v=v, periodic=periodic,
        reachable=reachable, factors=np.where(reachable[..., None], factors, np.nan),
        serial=np.where(reachable[..., None], serial, np.nan), labels=labels,
        n_aspects=len(keep), aspect_signs=asp_signs, areas=areas,
        n_slivers=int(n_lab - len(keep)), seconds=time.perf_counter() - t0, robot=robot,
    )
