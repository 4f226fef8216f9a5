"""The `hard` family: problems where the straight rest-to-rest motion fails, so the NLP must work.

    .venv/bin/python benchmarks/hard_problems.py --generate [--count 64]   # rewrites benchmarks/problems_hard/

Candidates are drawn (seeded) per mode from wide boxes, with an active stroke, pose bounds
the free motion would leave, and other robot dimensions; a candidate is kept when its
Ruckig rest-to-rest motion fails mmpr's verifier (the shortcut is refused) and `plan()`
finds a verified motion. Each file's header says what makes it hard.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from kinematics import Mode, Robot, spec  # noqa: E402
from planner import Limits, PlannerOptions, PlanningError, PlanRequest, PlanStatus, Waypoint, plan  # noqa: E402
from planner.search.route import label  # noqa: E402

OUT = Path(__file__).resolve().parent / "problems_hard"
SIGMA = (1, 1, 1)
BOX = {1: ([-0.3, -0.3, -0.3], [0.3, 0.3, 0.3]), 2: ([-0.35, -0.3, -1.4], [0.35, 0.3, 1.4]),
       3: ([-0.3, -0.3, -0.9], [0.3, 0.3, 0.9]), 4: ([-0.35, -0.3, -1.2], [0.35, 0.3, 1.2])}
ROBOTS = [dict(d1=0.5, d2=1.0, d3=0.1, d4=0.1, l=1.0), dict(d1=0.6, d2=1.1, d3=0.12, d4=0.08, l=1.05),
          dict(d1=0.45, d2=0.95, d3=0.1, d4=0.12, l=0.95)]
LIMITS = dict(max_velocity=1.0, max_acceleration=5.0, max_jerk=50.0)


def _pose(mode: int, x) -> dict:
    return {c: float(v) for c, v in zip(spec(mode).coords, x)}


def candidate(rng: np.random.Generator, k: int):
    """(scenario dict, why) of the k-th draw."""
    mode = int(rng.integers(1, 5))
    dims = ROBOTS[k % len(ROBOTS)]
    robot = Robot(**dims)
    lo, hi = (np.array(b) for b in BOX[mode])
    a, b = rng.uniform(lo, hi), rng.uniform(lo, hi)
    kind = ["wide", "stroke", "pose_bounds"][k % 3]
    data = {"name": f"hard-{k:03d}", "robot": dims, "working_mode": list(SIGMA), "limits": dict(LIMITS),
            "start": {"mode": mode, "pose": _pose(mode, a)}, "goal": {"mode": mode, "pose": _pose(mode, b)}}
    rho = robot.ik(mode, np.stack([a, b]), SIGMA)
    if not np.isfinite(rho).all() or label(robot, Mode(mode), a, SIGMA) != label(robot, Mode(mode), b, SIGMA):
        return None
    if kind == "stroke":  # one actuator's travel capped just beyond the ends
        i = int(np.argmax(np.abs(rho[1] - rho[0])))
        stroke = [[-3.0, 3.0] for _ in range(3)]
        stroke[i] = [float(rho[:, i].min() - 0.01), float(rho[:, i].max() + 0.01)]
        data["limits"]["stroke"] = stroke
    if kind == "pose_bounds":  # a box just around the two stops in x / alpha
        full = robot.to_full(mode, np.stack([a, b]))
        c = "alpha" if mode != 1 else "x"
        j = ["x", "y", "z", "alpha"].index(c)
        data["pose_bounds"] = {c: [float(full[:, j].min() - 0.02), float(full[:, j].max() + 0.02)]}
    return data, kind


def _request(data: dict):
    from planner.edge.scenario import Scenario
    return Scenario.from_data(data).to_request()


def generate(count: int, seed: int = 7) -> list[Path]:
    rng = np.random.default_rng(seed)
    OUT.mkdir(exist_ok=True)
    for old in OUT.glob("hard-*.yaml"):
        old.unlink()
    written, k = [], 0
    while len(written) < count and k < 40 * count:
        k += 1
        found = candidate(rng, k)
        if found is None:
            continue
        data, kind = found
        try:
            robot, req = _request(data)
            p = plan(robot, req, PlannerOptions(certify=False))
        except (PlanningError, ValueError):
            continue
        if p.status is PlanStatus.SHORTCUT:
            continue  # the straight rest-to-rest motion works: not hard
        data["name"] = f"hard-{len(written):02d}"
        path = OUT / f"{data['name']}.yaml"
        head = (f"# hard ({kind}): the Ruckig rest-to-rest motion fails the verifier "
                f"({p.stats.failures[0][:80] if p.stats.failures else 'shortcut refused'}); robot {data['robot']}\n")
        path.write_text(head + yaml.safe_dump(data, sort_keys=False))
        written.append(path)
        print(f"{path.name}: mode {data['start']['mode']}, {kind}, {p.status.value}, {p.duration:.3f} s", flush=True)
    return written


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--generate", action="store_true")
    ap.add_argument("--count", type=int, default=64)
    args = ap.parse_args()
    if args.generate:
        generate(args.count)
