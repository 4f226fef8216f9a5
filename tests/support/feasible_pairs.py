"""Random feasible start/goal pairs of one mode (no tests here): the generator of
tests/planner/pipeline/test_planner.py, and of benchmarks/planner_bench.py and nlp_bench.py."""

from __future__ import annotations

import numpy as np

from kinematics import Mode, Robot
from planner import Margins
from planner.search.route import label

ROBOT = Robot()
SIGMA = (1, 1, 1)
# the planner tests' boxes, in each mode's coordinate order (benchmarks/compare/generator.py copies them)
BOX = {1: ([-0.25, -0.3, -0.25], [0.25, 0.3, 0.25]),
       2: ([-0.2, -0.3, -1.0], [0.3, 0.3, 1.0]),
       3: ([-0.2, -0.3, -0.6], [0.2, 0.3, 0.6]),
       4: ([-0.3, -0.2, -0.8], [0.3, 0.3, 0.8])}


def feasible_pair(mode: int, rng: np.random.Generator):
    """A random start/goal pair of one mode, clear of singularities, in the same aspect."""
    margins = Margins()
    while True:
        a, b = (rng.uniform(*BOX[mode]) for _ in range(2))
        ok = True
        for p in (a, b):
            rho = ROBOT.ik(mode, p, SIGMA)
            if not np.isfinite(rho).all():
                ok = False
                break
            da, db = ROBOT.margins(mode, p, rho)
            ok &= bool(da > 3 * margins.det_a[mode] and db > 3 * margins.det_b[mode])
        if ok and label(ROBOT, Mode(mode), a, SIGMA) == label(ROBOT, Mode(mode), b, SIGMA):
            return a, b
