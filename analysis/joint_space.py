"""The joint-space slice rho1 = 0: number of real DK solutions, its regions and their holes.

Fixing rho1 = 0 is the paper's change of variables rho2' = rho2 - rho1, rho3' = rho3 - rho1
(all constraints depend on rho only through rho_i - y). A region is a connected component
(8-connectivity) of {rho : at least one DK solution}; a hole is a bounded component
(4-connectivity) of its complement, assigned to the region around it. Boundaries between
cells with different numbers of solutions are parallel singularities (DK solutions merge).

Resolution: regions joined by a neck thinner than one cell count as two, holes smaller than
a cell are missed; tests show the counts at two resolutions.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from kinematics import Mode, Robot, as_mode

from ._progress import chunked
from .components import regions_and_holes
from .variants import robot_for

BOUND = 2.3
"""Half-width of the (rho2, rho3) window; every leg reaches |rho_i - y| <= l = 1, so the
joint space of the slice lies in [-2, 2]^2."""


@dataclass
class JointSpaceMap:
    """counts (n, n): number of real DK solutions at (rho2[i], rho3[j]) with rho1 = 0;
    regions (n, n): region ids 1..n_regions (0 outside), largest first; holes (n, n): hole
    ids; region_holes {region: number of holes}; region_counts {region: sorted solution
    counts occurring in it}; seconds: time to build."""

    mode: Mode
    model: str
    rho2: np.ndarray
    rho3: np.ndarray
    counts: np.ndarray
    regions: np.ndarray
    n_regions: int
    holes: np.ndarray
    region_holes: dict[int, int]
    region_counts: dict[int, list[int]]
    seconds: float
    robot: Robot = field(repr=False)

    @property
    def n_holes(self) -> int:
        return int(sum(self.region_holes.values()))

    def summary(self) -> dict:
        return {
            "mode": int(self.mode), "model": self.model, "grid": list(self.counts.shape),
            "regions": self.n_regions, "holes": self.n_holes,
            "holes_per_region": [self.region_holes[k] for k in range(1, self.n_regions + 1)],
            "solution_counts_per_region": [self.region_counts[k] for k in range(1, self.n_regions + 1)],
            "seconds": round(self.seconds, 3),
        }


def dk_count_map(robot: Robot, mode: int | Mode, n: int, bound: float = BOUND,
                 progress: bool | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(axis (n,), counts (n, n)) of the number of real DK solutions over
    rho2, rho3 in [-bound, bound]^2 at rho1 = 0."""
    a = np.linspace(-bound, bound, n)
    R2, R3 = np.meshgrid(a, a, indexing="ij")
    rho = np.stack([np.zeros_like(R2), R2, R3], axis=-1)
    m = as_mode(mode)
    with np.errstate(invalid="ignore"):
        counts = chunked(lambda r: robot.dk_count(m, r), rho, desc=f"mode {int(m)} DK count",
                         progress=progress)
    return a, counts.astype(int)


def joint_space_map(mode: int | Mode, n: int = 400, model: str = "corrected",
                    robot: Robot | None = None, progress: bool | None = None) -> JointSpaceMap:
    """Joint-space slice map of `mode` on an n x n grid."""
    t0 = time.perf_counter()
    m = as_mode(mode)
    if n < 16:
        raise ValueError(f"n: grid must be at least 16 x 16, got {n}")
    if robot is None:
        robot = robot_for(m, model)
    else:
        model = "custom"
    a, counts = dk_count_map(robot, m, n, progress=progress)
    mask = counts > 0
    if mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any():
        raise RuntimeError(f"mode {int(m)}: the joint space reaches the window edge |rho| = {BOUND}")
    regions, nreg, holes, per_region = regions_and_holes(mask)
    region_counts = {k: sorted(int(c) for c in np.unique(counts[regions == k])) for k in range(1, nreg + 1)}
    return JointSpaceMap(mode=m, model=model, rho2=a, rho3=a, counts=counts, regions=regions,
                         n_regions=nreg, holes=holes, region_holes=per_region,
                         region_counts=region_counts, seconds=time.perf_counter() - t0, robot=robot)
