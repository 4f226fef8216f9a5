"""The verdict on a moving start that cannot be stopped, against an earlier revision.

    .venv/bin/python benchmarks/unstoppable_bench.py [--baseline 16f00a8] [--repeats 5]

Moving starts in mode 2 (limits 1, 5, 50; goal x = 0, y = 0.1, alpha = 0), each moving at 0.9 of
the velocity limit towards a parallel singularity (det A = 0) where its DK branch ends, so that
Ruckig's brake leaves the workspace: two that no motion can stop ("proved": the reach box of
every motion from the state, `planner.checks.reach`) and one for which no proof is found (the
NLP attempts get `PlannerOptions.start_state_budget`, 2 s). And, at the same poses, the same
directions at 0.3 of the velocity limit: stoppable starts, which must still plan, to the same
duration; and at 0.5-0.8 of it, stoppable starts whose brake fails too (the verdict is made and
finds no proof, then the NLP plans): what the verdict costs such a plan.

Times `plan(robot, request)` to its answer (a `StartStateError` or a plan). The baseline
revision's code is checked out with `git worktree` into a temporary directory and run in a
subprocess on the same requests in the same run. A request answered within 1 s is timed
`repeats` times after one warm-up call (the median); a slower one once, on both codes.
Reports the answers, the NLP solves of this code's verdict, and the ratios. Then a scan of
this code alone: its verdict on `draws` random moving starts in modes 1-4 (`scan`).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import _results  # benchmarks/_results.py: the --results flag

ROOT = Path(__file__).resolve().parent.parent
CASES = {  # name: (pose (x, y, alpha), velocity / max_velocity)
    "proved A": ([0.1115, 0.0, -0.4798], [0.9, 0.0251, 0.0288]),
    "proved B": ([0.0343, 0.0, -0.0813], [-0.9, 0.2906, 0.7252]),
    "no proof C": ([0.4408, 0.0, 0.2643], [0.9, -0.4589, 0.1267]),
}
SLOW = 0.3 / 0.9
"""The stoppable twin of each case: the same direction at 0.3 of the velocity limit."""
BRAKE_FAILS = {"proved A": 0.5, "proved B": 0.6, "no proof C": 0.8}
"""And at these fractions of the velocity limit: stoppable starts whose brake still fails (the
verdict is made, finds no proof, and the NLP plans): what the verdict costs a plan."""

RUNNER = r'''
import json, sys, time
import numpy as np
sys.path.insert(0, sys.argv[1])
# only the code under sys.argv[1]: an editable install's finder would otherwise serve the
# modules a baseline lacks from the installed tree
sys.meta_path[:] = [f for f in sys.meta_path if not getattr(f, '__module__', '').startswith('__editable__')]
from kinematics import Robot
from planner import ActuatorStart, Limits, PlanningError, PlanRequest, Waypoint, plan
robot, limits, sigma = Robot(), Limits(1.0, 5.0, 50.0), (1, 1, 1)
repeats = int(sys.argv[3])


def once(req):
    t0 = time.perf_counter()
    try:
        p = plan(robot, req)
        res = {"answer": "plan", "duration": float(p.duration), "certified": bool(p.verification.certified)}
    except PlanningError as exc:
        res = {"answer": type(exc).__name__, "solves": getattr(exc, "nlp_solves", None),
               "proved": getattr(exc, "proved", None), "message": str(exc)}
    return res, time.perf_counter() - t0


out = {}
for name, (pose, v) in json.loads(sys.argv[2]).items():
    pose = np.array(pose)
    start = ActuatorStart.from_rho(robot, 2, robot.ik(2, pose, sigma), sigma, v, [0.0, 0.0, 0.0], hint=pose)
    req = PlanRequest(start, Waypoint(2, [0.0, 0.1, 0.0]), limits)
    res, first = once(req)
    times = [first]
    if first < 1.0:  # a quick answer: that call was the warm-up, the median is of `repeats` more
        times = [once(req)[1] for _ in range(repeats)]
    res["t"] = float(np.median(times))
    out[name] = res
print(json.dumps(out))
'''


def run(code_root: Path, cases: dict, repeats: int) -> dict:
    res = subprocess.run([sys.executable, "-c", RUNNER, str(code_root), json.dumps(cases), str(repeats)],
                         capture_output=True, text=True, cwd=code_root, timeout=3600)
    if res.returncode != 0:
        raise RuntimeError(res.stderr[-2000:])
    return json.loads(res.stdout.strip().splitlines()[-1])


def _answer(r: dict) -> str:
    if r["answer"] == "plan":
        return f"plan, {r['duration']:.6f} s" + (", certified" if r.get("certified") else "")
    extra = []
    if r.get("proved") is not None:
        extra.append("proved" if r["proved"] else "not proved")
    if r.get("solves") is not None:
        extra.append(f"{r['solves']} NLP solves")
    return r["answer"] + (f" ({', '.join(extra)})" if extra else "")


def scan(draws: int, seed: int) -> list[str]:
    """This code's verdict (`start_verdict`) on random moving starts: per mode, how many have a
    brake that passes, how many were proved unstoppable and how many not (and of those, how
    many `plan` stops after all), and the verdict's times (ms). The starts: poses around each
    mode's test move, uniform +-0.6 l (rad), in reach and within the margins; velocity a random
    direction at 0.9 of the limit; the goal at the start pose."""
    sys.path.insert(0, str(ROOT))
    from dataclasses import replace  # noqa: PLC0415
    import numpy as np  # noqa: PLC0415
    from kinematics import Robot  # noqa: PLC0415
    from planner import ActuatorStart, Limits, PlanningError, PlanRequest, Waypoint, plan  # noqa: PLC0415
    from planner.profile.moving_start import start_verdict  # noqa: PLC0415
    robot, limits, sigma = Robot(), Limits(1.0, 5.0, 50.0), (1, 1, 1)
    centre = {1: [0.1, 0.0, 0.05], 2: [0.1, 0.0, 0.2], 3: [0.05, 0.0, 0.1], 4: [0.0, 0.1, 0.1]}
    rng = np.random.default_rng(seed)
    rows: dict = {m: {"brake passes": [], "proved": [], "not proved": []} for m in centre}
    planned = {m: 0 for m in centre}
    for k in range(draws):
        m = 1 + k % 4
        pose = np.array(centre[m]) + rng.uniform(-0.6, 0.6, 3)
        v = rng.uniform(-1, 1, 3)
        v = v / np.abs(v).max() * 0.9
        rho = robot.ik(m, pose, sigma)
        if not np.isfinite(rho).all():
            continue
        start = ActuatorStart.from_rho(robot, m, rho, sigma, v, [0.0, 0.0, 0.0], hint=pose)
        req = PlanRequest(start, Waypoint(m, start.pose), limits)
        req = replace(req, margins=req.margins.resolve(robot))
        da, db = robot.margins(m, start.pose, start.rho)
        if da < req.margins.det_a[m] or db < req.margins.det_b[m]:
            continue
        t0 = time.perf_counter()
        verdict = start_verdict(robot, req)
        dt = time.perf_counter() - t0
        kind = "brake passes" if verdict.stoppable else "proved" if verdict.proof else "not proved"
        rows[m][kind].append(dt)
        if kind == "not proved":  # does a motion stop it after all?
            try:
                plan(robot, req)
                planned[m] += 1
            except PlanningError:
                pass
    out = [f"| mode | {' | '.join(rows[1])} | of those, plan() finds a stop | verdict when proved: median / "
           f"max (ms) | when not: median / max (ms) |", "|---|---:|---:|---:|---:|---:|---:|"]
    for m, r in rows.items():
        def ms(xs):
            return f"{np.median(xs) * 1e3:.0f} / {max(xs) * 1e3:.0f}" if xs else "-"
        out.append(f"| {m} | {' | '.join(str(len(x)) for x in r.values())} | {planned[m]} | {ms(r['proved'])} | "
                   f"{ms(r['not proved'])} |")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--baseline", default="16f00a8")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--draws", type=int, default=600, help="random moving starts of the scan")
    ap.add_argument("--seed", type=int, default=11)
    _results.add_argument(ap)
    args = ap.parse_args(argv)
    with _results.recorded(args.results, "unstoppable_bench", "The verdict on a state that cannot be stopped",
                           doc=__doc__):
        cases = {name: (pose, [x * 1.0 for x in v]) for name, (pose, v) in CASES.items()}
        cases.update({f"{name}, at 0.3 vmax": (pose, [x * SLOW for x in v]) for name, (pose, v) in CASES.items()})
        cases.update({f"{name}, at {f:g} vmax (brake fails)": (CASES[name][0], [x * f / 0.9 for x in CASES[name][1]])
                      for name, f in BRAKE_FAILS.items()})
        t0 = time.time()
        ours = run(ROOT, cases, args.repeats)
        with tempfile.TemporaryDirectory() as tmp:
            base_root = Path(tmp) / "base"
            subprocess.run(["git", "worktree", "add", "--detach", str(base_root), args.baseline], cwd=ROOT,
                           check=True, capture_output=True)
            try:
                base = run(base_root, cases, args.repeats)
            finally:
                subprocess.run(["git", "worktree", "remove", "--force", str(base_root)], cwd=ROOT,
                               capture_output=True)
        print(f"One run ({time.time() - t0:.0f} s); per request the median of {args.repeats} calls after a "
              f"warm-up when it answers within 1 s, else one call; baseline {args.baseline}.\n")
        print(f"| start | this code: answer | ms | baseline {args.baseline}: answer | ms | baseline / this |")
        print("|---|---|---:|---|---:|---:|")
        for name in cases:
            a, b = ours[name], base[name]
            print(f"| {name} | {_answer(a)} | {a['t'] * 1e3:.0f} | {_answer(b)} | {b['t'] * 1e3:.0f} | "
                  f"{b['t'] / a['t']:.1f}x |")
        proved = [n for n in cases if ours[n].get("proved")]
        if proved:
            ratios = [base[n]["t"] / ours[n]["t"] for n in proved]
            print(f"\n- The proved verdicts: {min(ratios):.0f}x to {max(ratios):.0f}x faster than {args.baseline} "
                  f"({', '.join('%.0f ms' % (ours[n]['t'] * 1e3) for n in proved)}), no NLP solve.")
        same = [n for n in cases if ours[n]["answer"] == "plan" and base[n]["answer"] == "plan"]
        if same:
            dd = max(abs(ours[n]["duration"] - base[n]["duration"]) for n in same)
            print(f"- The stoppable starts both plan ({len(same)}): largest duration difference {dd:.3g} s.")
        for n in proved[:1]:
            print(f"- The message of {n!r}: {ours[n]['message']}")
        print(f"\nThis code's verdict on {args.draws} random moving starts (seed {args.seed}; poses within "
              f"+-0.6 of each mode's test move, in reach and within the margins; a random direction at 0.9 of "
              f"the velocity limit; the goal at the start pose), counts and `start_verdict`'s time:\n")
        print("\n".join(scan(args.draws, args.seed)))
        return 0


if __name__ == "__main__":
    sys.exit(main())
