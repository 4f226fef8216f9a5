"""Aspect splits along the transition manifolds, and the aspects reachable from the home pose.

Transition lines in the y = 0 slices (paper, Sec. 5):

- mode 1 line z = 0 (coordinate x) is mode 2's and mode 3's line alpha = 0;
- mode 1 line x = 0 (coordinate z) is mode 4's line alpha = 0.

A split is a point of such a line where a det A factor of the working mode changes sign.
Splits are found by bracketing sign changes on a dense sampling and refining with Brent's
method (xtol 1e-15), and checked against closed forms: on alpha = 0 the factor that involves
the two alpha-free legs vanishes where the platform point P and the two guide points B_j, B_k
are collinear (the two legs are aligned), which gives

    mode 2:  x* = -b r3 / (r2 - r3) (B2, B3 on the same side, sigma2 = sigma3)
             x* = +b r3 / (r2 + r3) (opposite sides, sigma2 != sigma3)
             b = x of guide 2, r2 = l, r3 = sqrt(l^2 - (d2 - 2 d4)^2)
    mode 4:  z* = h r2 / (r2 + r3) (sigma2 != sigma3; the same-side root lies outside the
             workspace), h = d2 - 2 d4, r_i = sqrt(l^2 - b_i,x^2)
    mode 3:  x* = 0 (sigma1 != sigma2: P midway between B1 and B2; the home pose itself).

With the paper's dimensions mode 2 gives x* = -9/40 exactly (sigma2 = sigma3) and mode 4
gives z* = 16 sqrt(391)/9 - 1564/45 ~ 0.39773 (corrected model) or
528/35 - 8 sqrt(165)/7 ~ 0.40545 (the paper's printed mode-4 IK, see `variants`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from kinematics import Mode, Robot, as_mode
from kinematics.modes import as_working_mode

from .query import cached_map
from .variants import robot_for
from .workspace import PLANE, plane_pose

LINES: dict[tuple[int, int], tuple[str, str]] = {
    (1, 2): ("x", "z"), (1, 3): ("x", "z"), (1, 4): ("z", "x"),
    (2, 1): ("x", "alpha"), (3, 1): ("x", "alpha"), (4, 1): ("z", "alpha"),
}
"""(mode, other mode) -> (coordinate along the transition line, coordinate held at 0)."""


@dataclass(frozen=True)
class Split:
    """A sign change of det A factor `factor` (0-based) at `value` of `coordinate` on mode
    `mode`'s transition line to `other`, in `working_mode`."""

    mode: int
    other: int
    working_mode: tuple[int, int, int]
    coordinate: str
    value: float
    factor: int


def line_poses(mode: int | Mode, other: int | Mode, s: np.ndarray) -> np.ndarray:
    """Mode poses (n, 3) at y = 0 on mode's transition line to `other`, at coordinates s (n,)."""
    m = as_mode(mode)
    along, _ = LINES[(int(m), int(as_mode(other)))]
    names, _ = PLANE[m]
    s = np.asarray(s, float)
    zero = np.zeros_like(s)
    return plane_pose(m, s, zero) if names[0] == along else plane_pose(m, zero, s)


def line_factors(robot: Robot, mode: int | Mode, other: int | Mode, working_mode, s: np.ndarray) -> np.ndarray:
    """det A factors (n, k) along the transition line (NaN where unreachable)."""
    m = as_mode(mode)
    pose = line_poses(m, other, s)
    rho = robot.ik(m, pose, working_mode)
    with np.errstate(invalid="ignore"):
        f = robot.model(m).numpy["det_a_factors"](pose, rho)[0]
    return f.reshape(len(s), -1)


def reachable_interval(robot: Robot, mode: int | Mode, other: int | Mode, n: int = 20001) -> tuple[float, float]:
    """Interval of the line coordinate where the mode's workspace meets the line (its ends are
    serial singularities, refined by bisection to 1e-13)."""
    m = as_mode(mode)
    disc = robot.model(m).numpy["ik_discriminant"]

    def inside(v: float) -> bool:
        return bool((disc(line_poses(m, other, np.array([v])))[0] >= 0).all())

    s = np.linspace(-3.0, 3.0, n)
    ok = (disc(line_poses(m, other, s))[0] >= 0).all(axis=-1)
    idx = np.nonzero(ok)[0]
    if len(idx) == 0:
        raise ValueError(f"mode {int(m)}: the transition line to mode {int(other)} misses the workspace")
    ends = []
    for a, b in ((s[idx[0] - 1], s[idx[0]]), (s[idx[-1]], s[idx[-1] + 1])):
        good_is_b = inside(b)
        for _ in range(60):
            c = 0.5 * (a + b)
            if inside(c) == good_is_b:
                b = c
            else:
                a = c
        ends.append(b)
    return float(ends[0]), float(ends[1])


def find_splits(mode: int | Mode, other: int | Mode, working_mode, model: str = "corrected",
                robot: Robot | None = None, n: int = 20001) -> list[Split]:
    """Every sign change of a det A factor along the transition line, refined by Brent's
    method to xtol 1e-15 (sorted by position)."""
    m, o = as_mode(mode), as_mode(other)
    wm = tuple(int(v) for v in as_working_mode(working_mode))
    robot = robot or robot_for(m, model)
    lo, hi = reachable_interval(robot, m, o)
    eps = 1e-9 * (hi - lo)
    s = np.linspace(lo + eps, hi - eps, n)
    f = line_factors(robot, m, o, wm, s)
    along = LINES[(int(m), int(o))][0]
    out = []
    for k in range(f.shape[1]):
        sg = np.sign(f[:, k])
        for i in np.nonzero(sg[:-1] * sg[1:] < 0)[0]:
            root = brentq(lambda v: float(line_factors(robot, m, o, wm, np.array([v]))[0, k]),
                          s[i], s[i + 1], xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)
            out.append(Split(int(m), int(o), wm, along, float(root), k))
        for i in np.nonzero(sg == 0)[0]:
            out.append(Split(int(m), int(o), wm, along, float(s[i]), k))
    return sorted(out, key=lambda sp: sp.value)


def closed_form_split(mode: int | Mode, working_mode, robot: Robot) -> float | None:
    """The closed-form split of the factor of the two alpha-free legs on alpha = 0 (module
    docstring), or None when that root is outside the workspace or does not exist."""
    m = as_mode(mode)
    s = as_working_mode(working_mode)
    g = robot.geometry
    b = g.base_points()
    same = None
    if m == Mode.PLANAR_XY:
        r2, r3 = g.l, math.sqrt(g.l**2 - (g.d2 - 2 * g.d4) ** 2)
        bx = b[1, 0]
        value = -bx * r3 / (r2 - r3) if s[1] == s[2] else bx * r3 / (r2 + r3)
        other = Mode.TRANSLATION
    elif m == Mode.PLANAR_YZ:
        h = g.d2 - 2 * g.d4
        r2, r3 = math.sqrt(g.l**2 - b[1, 0] ** 2), math.sqrt(g.l**2 - b[2, 0] ** 2)
        same = s[1] == s[2]
        value = -h * r2 / (r3 - r2) if same else h * r2 / (r2 + r3)
        other = Mode.TRANSLATION
    elif m == Mode.PPR_X:
        if s[0] == s[1]:
            return None
        value, other = 0.0, Mode.TRANSLATION
    else:
        return None
    lo, hi = reachable_interval(robot, m, other)
    return float(value) if lo < value < hi else None


PAPER_SPLITS = {
    2: ("x", -9.0 / 40.0, "-9/40"),
    4: ("z", 528.0 / 35.0 - 8.0 * math.sqrt(165.0) / 7.0, "528/35 - 8 sqrt(165)/7"),
}
"""The paper's split values along alpha = 0 (Sec. 5): mode -> (coordinate, value, as printed)."""


def home_aspects(working_mode, model: str = "corrected") -> dict[int, tuple[int, tuple[int, ...]]]:
    """Per mode, (component, signs) of the home pose's aspect (component 0: singular)."""
    from .query import aspect_components

    out = {}
    for m in (1, 2, 3, 4):
        home = Robot.home_pose(m)
        comp, signs = aspect_components(m, home, working_mode, model)
        out[m] = (int(comp), tuple(int(v) for v in signs))
    return out


def reachable_aspects(working_mode, model: str = "corrected", resolution: int = 400,
                      n_line: int = 4001) -> dict:
    """Aspects reachable from the home pose without crossing a parallel singularity, allowing
    mode switches at the home pose and on the transition lines (graph closure).

    Nodes are (mode, component); mode 1's aspect meets mode m's aspect where a non-singular
    point of the transition line lies in both. Returns {"home": {mode: component},
    "edges": [...], "reachable": {mode: sorted components}, "on_manifold": {mode: components
    meeting a transition line to/from mode 1 (whatever mode 1's aspect)}, "all": {mode:
    n_aspects}}."""
    from .query import aspect_components

    wm = tuple(int(v) for v in as_working_mode(working_mode))
    edges: set[tuple[tuple[int, int], tuple[int, int]]] = set()
    home = home_aspects(wm, model)
    home_nodes = [(m, c) for m, (c, _) in home.items() if c > 0]
    for a in home_nodes:
        for b in home_nodes:
            if a < b:
                edges.add((a, b))
    for other in (2, 3, 4):
        r1, ro = robot_for(1, model), robot_for(other, model)
        lo1, hi1 = reachable_interval(r1, 1, other)
        lo2, hi2 = reachable_interval(ro, other, 1)
        lo, hi = max(lo1, lo2), min(hi1, hi2)
        s = np.linspace(lo, hi, n_line)[1:-1]
        c1, _ = aspect_components(1, line_poses(1, other, s), wm, model, resolution)
        co, _ = aspect_components(other, line_poses(other, 1, s), wm, model, resolution)
        ok = (c1 > 0) & (co > 0)
        for a, b in set(zip(c1[ok].tolist(), co[ok].tolist())):
            edges.add(((1, a), (other, b)))
    on_manifold = {m: sorted({b for (a, b) in ((e[0], e[1][1]) for e in edges if e[0][0] == 1
                                                 and e[1][0] == m)})
                   for m in (2, 3, 4)}
    on_manifold[1] = sorted({e[0][1] for e in edges if e[0][0] == 1})
    adj: dict[tuple[int, int], set] = {}
    for a, b in edges:
        adj.setdefault(a, set()).add(b)
        adj.setdefault(b, set()).add(a)
    seen = set(home_nodes)
    stack = list(home_nodes)
    while stack:
        node = stack.pop()
        for nb in adj.get(node, ()):
            if nb not in seen:
                seen.add(nb)
                stack.append(nb)
    return {
        "working_mode": wm,
        "home": {m: c for m, (c, _) in home.items()},
        "edges": sorted(edges),
        "reachable": {m: sorted(c for mm, c in seen if mm == m) for m in (1, 2, 3, 4)},
        "on_manifold": {m: on_manifold[m] for m in (1, 2, 3, 4)},
        "all": {m: cached_map(as_mode(m), wm, model, resolution).n_aspects for m in (1, 2, 3, 4)},
    }


TRANSITION_LINES: tuple[tuple[int, int, str], ...] = (
    (1, 2, "z"), (1, 3, "z"), (1, 4, "x"), (2, 1, "alpha"), (3, 1, "alpha"), (4, 1, "alpha"))
"""(mode, other mode, coordinate held at 0) of every transition line."""


def all_splits(working_mode, model: str = "corrected") -> list[Split]:
    """The splits on every transition line of `TRANSITION_LINES`, in that order."""
    out: list[Split] = []
    for m, o, _ in TRANSITION_LINES:
        out += find_splits(m, o, working_mode, model)
    return out


def split_markers(splits: list[Split]) -> dict[int, list[tuple[float, float, str]]]:
    """Slice coordinates (u, v, text) of splits, per mode, for `save_transition_figure`."""
    marks: dict[int, list[tuple[float, float, str]]] = {}
    for s in splits:
        pt = (0.0, s.value) if (s.mode, s.other) == (1, 4) else (s.value, 0.0)
        marks.setdefault(s.mode, []).append(pt + (f"split at {s.coordinate} = {s.value:.6f}",))
    return marks
