"""The seeded problem set of the comparison, written as YAML scenarios.

    .venv/bin/python benchmarks/compare_bench.py --generate        # rewrites benchmarks/problems/

Every problem is feasible in the sense of issue 7: start and goal are reachable in working
mode (1, 1, 1) and clear of the default margins three times over (|det A| >= 3 eps_A,
|det B| >= 3 eps_B); a single-mode pair has the same aspect label (`planner.search.route.label`); a
cross-mode pair has a route through the home pose (`planner.search.route.find_routes`, home policy).
Limits: max_velocity 1, max_acceleration 5, max_jerk 50 (the issue's defaults), no stroke.

Per mode (1-4), 50 pairs in three families:
- `random` (24): both poses uniform in the box the planner tests use (tests/support/feasible_pairs.py);
- `singular` (14): the straight line in pose space between them (alpha the short way round,
  as the planner's initial guess) crosses det A = 0 (a det A factor changes sign on it) or
  grazes it (|det A| drops below the margin eps_A on it); such lines are rare, they are
  drawn from a wide box (x, z +-l, alpha +-pi). Mode 1 has none: in working mode (1, 1, 1) |det A| >= 3.6 eps_A wherever
  it reaches (checked on 1e5 poses), and its reachable set is convex enough that no line
  between two clear poses comes closer to the serial boundary than its ends (3000 pairs), so
  mode 1 has 26 `boundary` pairs instead;
- `boundary` (12): at least one of the two poses is near the workspace boundary, a serial
  singularity: |det B| < 6 eps_B (at the home pose |det B| = 4.69 = 94 eps_B).
And 24 cross-mode pairs, two per ordered pair of modes (`cross`).
Each file's header comment says its family and what the straight line does.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from kinematics import Mode, Robot, spec, wrap
from planner import Margins
from planner.search.route import find_routes, label

ROBOT = Robot()
SIGMA = (1, 1, 1)
MARGINS = Margins()
CLEAR = 3.0  # endpoints clear of the margins this many times over
BOUNDARY_DET_B = 6.0  # "near the boundary": |det B| below this many eps_B
LIMITS = {"max_velocity": 1.0, "max_acceleration": 5.0, "max_jerk": 50.0}
SEED = 7
COUNTS = {"random": 24, "singular": 14, "boundary": 12}
CROSS_PER_PAIR = 2
PROBLEMS_DIR = Path(__file__).resolve().parents[1] / "problems"

# The planner tests' boxes (tests/support/feasible_pairs.py BOX), in each mode's coordinate order.
BOX = {1: ([-0.25, -0.3, -0.25], [0.25, 0.3, 0.25]),
       2: ([-0.2, -0.3, -1.0], [0.3, 0.3, 1.0]),
       3: ([-0.2, -0.3, -0.6], [0.2, 0.3, 0.6]),
       4: ([-0.3, -0.2, -0.8], [0.3, 0.3, 0.8])}
# A wider box for singular lines and boundary poses (x, z +-l, y +-0.4 l, alpha +-1.5 rad).
WIDE = {m: ([{"x": -1.0, "y": -0.4, "z": -1.0, "alpha": -1.5}[c] for c in spec(m).coords],
            [{"x": 1.0, "y": 0.4, "z": 1.0, "alpha": 1.5}[c] for c in spec(m).coords]) for m in range(1, 5)}

SING = {m: ([-np.pi if c == "alpha" else v for c, v in zip(spec(m).coords, WIDE[m][0])],
            [np.pi if c == "alpha" else v for c, v in zip(spec(m).coords, WIDE[m][1])]) for m in range(1, 5)}


@dataclass(frozen=True)
class Problem:
    name: str
    family: str  # random | singular | boundary | cross
    start: tuple[int, np.ndarray]
    goal: tuple[int, np.ndarray]
    note: str


def feasible(mode: int, poses: np.ndarray):
    """Mask of poses reachable and clear of the margins x CLEAR; |det A|/eps_A, |det B|/eps_B."""
    rho = ROBOT.ik(mode, poses, SIGMA)
    ok = np.isfinite(rho).all(axis=1)
    da = np.full(len(poses), np.nan)
    db = np.full(len(poses), np.nan)
    if ok.any():
        a, b = ROBOT.margins(mode, poses[ok], rho[ok])
        da[ok] = a / MARGINS.det_a[Mode(mode)]
        db[ok] = b / MARGINS.det_b[Mode(mode)]
    with np.errstate(invalid="ignore"):
        ok &= (da >= CLEAR) & (db >= CLEAR)
    return ok, da, db


def line_stats(mode: int, a: np.ndarray, b: np.ndarray, n: int = 401) -> dict:
    """What the straight pose-space line a -> b (alpha the short way) does."""
    d = np.asarray(b - a, float).copy()
    ai = spec(mode).angle_index
    if ai is not None:
        d[ai] = wrap(d[ai])
    line = a + np.linspace(0.0, 1.0, n)[:, None] * d
    rho = ROBOT.ik(mode, line, SIGMA)
    reach = np.isfinite(rho).all(axis=1)
    out = {"leaves_workspace": bool(not reach.all()), "crosses": False, "min_det_a": np.nan,
           "min_det_b": np.nan}
    if reach.any():
        fac = ROBOT.det_a_factors(mode, line[reach], rho[reach])
        sgn = np.sign(fac)
        out["crosses"] = bool((sgn != sgn[0]).any())
        da, db = ROBOT.margins(mode, line[reach], rho[reach])
        out["min_det_a"] = float(da.min() / MARGINS.det_a[Mode(mode)])
        out["min_det_b"] = float(db.min() / MARGINS.det_b[Mode(mode)])
    return out


def _note(mode: int, a: np.ndarray, b: np.ndarray) -> str:
    s = line_stats(mode, a, b)
    parts = ["crosses det A = 0" if s["crosses"] else
             ("grazes det A = 0 (below the margin)" if s["min_det_a"] < 1 else "clear of det A = 0"),
             f"min |det A|/eps_A {s['min_det_a']:.3g}, min |det B|/eps_B {s['min_det_b']:.3g}"]
    if s["leaves_workspace"]:
        parts.append("leaves the workspace")
    return "straight line in pose space: " + "; ".join(parts)


def _pool(mode: int, box, rng: np.random.Generator, n: int = 20000):
    lo, hi = (np.asarray(v, float) for v in box)
    X = rng.uniform(lo, hi, (n, 3))
    ok, da, db = feasible(mode, X)
    X, db = X[ok], db[ok]
    signs = ROBOT.aspect_signs(mode, X, ROBOT.ik(mode, X, SIGMA))
    labels = [tuple(int(v) for v in row) for row in signs]
    return X, db, labels


def single_mode(mode: int, rng: np.random.Generator) -> list[Problem]:
    out: list[Problem] = []
    base, _, base_lab = _pool(mode, BOX[mode], rng)
    wide, wide_db, wide_lab = _pool(mode, WIDE[mode], rng)

    def pick(X, labs, cond, count, family, first=None, max_tries=100000):
        got, tries = 0, 0
        while got < count:
            tries += 1
            if tries > max_tries:
                return got
            i = int(rng.integers(len(X))) if first is None else int(first[rng.integers(len(first))])
            j = int(rng.integers(len(X)))
            if i == j or labs[i] != labs[j] or not cond(X[i], X[j]):
                continue
            a, b = X[i], X[j]
            if rng.random() < 0.5:
                a, b = b, a
            out.append(Problem(f"m{mode}-{family}-{got:02d}", family, (mode, a), (mode, b),
                               _note(mode, a, b)))
            got += 1
        return got

    if pick(base, base_lab, lambda a, b: np.linalg.norm(a - b) > 0.05, COUNTS["random"], "random") < COUNTS["random"]:
        raise RuntimeError(f"mode {mode}: not enough random pairs")

    def singular(a, b):
        s = line_stats(mode, a, b)
        return s["crosses"] or s["min_det_a"] < 1.0

    n_boundary = COUNTS["boundary"]
    if mode == 1:
        # No parallel singularity in reach (see the module docstring): boundary pairs instead.
        n_boundary += COUNTS["singular"]
    else:
        # Such lines are rare (about 0.5 % of same-aspect pairs, none in the tests' box):
        # drawn from the wide box with alpha in +-pi.
        sing, _, sing_lab = _pool(mode, SING[mode], rng)
        if pick(sing, sing_lab, singular, COUNTS["singular"], "singular", max_tries=400000) < COUNTS["singular"]:
            raise RuntimeError(f"mode {mode}: not enough singular pairs")
    near = np.nonzero(wide_db < BOUNDARY_DET_B)[0]
    if pick(wide, wide_lab, lambda a, b: np.linalg.norm(a - b) > 0.05, n_boundary, "boundary",
            first=near) < n_boundary:
        raise RuntimeError(f"mode {mode}: not enough boundary pairs")
    return out


def cross_mode(rng: np.random.Generator) -> list[Problem]:
    out: list[Problem] = []
    pools = {m: _pool(m, BOX[m], rng, 4000)[0] for m in range(1, 5)}
    k = 0
    for a, b in itertools.permutations(range(1, 5), 2):
        got = 0
        while got < CROSS_PER_PAIR:
            pa = pools[a][rng.integers(len(pools[a]))]
            pb = pools[b][rng.integers(len(pools[b]))]
            if not find_routes(ROBOT, (Mode(a), pa), goal=(Mode(b), pb), sigma=SIGMA, margins=MARGINS,
                               policy="home", limit=1):
                continue
            out.append(Problem(f"x{a}{b}-{got:02d}", "cross", (a, pa), (b, pb),
                               f"mode {a} -> mode {b} through the home pose"))
            got += 1
            k += 1
    return out


def generate(seed: int = SEED) -> list[Problem]:
    rng = np.random.default_rng(seed)
    problems: list[Problem] = []
    for mode in range(1, 5):
        problems += single_mode(mode, rng)
    problems += cross_mode(rng)
    return problems


def _pose_yaml(mode: int, pose: np.ndarray) -> str:
    return "{mode: %d, pose: {%s}}" % (mode, ", ".join(
        f"{c}: {float(v)!r}" for c, v in zip(spec(mode).coords, pose)))


def to_yaml(p: Problem, seed: int = SEED) -> str:
    lim = LIMITS
    return "\n".join([
        f"# Comparison benchmark problem (benchmarks/compare/generator.py, seed {seed}).",
        f"# family: {p.family}; {p.note}.",
        f"name: {p.name}",
        "working_mode: [1, 1, 1]",
        f"limits: {{max_velocity: {lim['max_velocity']}, max_acceleration: {lim['max_acceleration']}, "
        f"max_jerk: {lim['max_jerk']}}}",
        "transitions: {policy: home, dwell: 0.5}",
        "objective: time",
        f"start: {_pose_yaml(*p.start)}",
        f"goal:  {_pose_yaml(*p.goal)}",
        "",
    ])


def write(problems: list[Problem], directory: Path = PROBLEMS_DIR, seed: int = SEED) -> list[Path]:
    directory.mkdir(parents=True, exist_ok=True)
    for old in directory.glob("*.yaml"):
        old.unlink()
    paths = []
    for p in problems:
        path = directory / f"{p.name}.yaml"
        path.write_text(to_yaml(p, seed))
        paths.append(path)
    return paths


def family_of(path: Path) -> str:
    """The family a problem file declares in its header comment."""
    for line in Path(path).read_text().splitlines()[:3]:
        if line.startswith("# family:"):
            return line.split(":", 1)[1].split(";", 1)[0].strip()
    return "?"
