"""Request -> verified actuator profile: what a user waits for, against an earlier revision.

    .venv/bin/python benchmarks/pipeline_bench.py [--baseline 16f00a8] [--limit N] [--repeats 3]

Times `plan(robot, request)` + `result.trajectory(1e-3)` (the verified Ruckig profile, the
same work the contenders of compare_bench.py are timed on) on every problem of
`benchmarks/problems/` (224, issue 7) and `benchmarks/problems_hard/` (the `hard` family:
the straight rest-to-rest motion fails), median of `repeats` warm calls each: this code
with and without the certificate, and the baseline revision's code likewise (checked out with
`git worktree` into a temporary directory and run in a subprocess on the same problems, in the
same run). Reports medians, p90, maxima, the speed-up against the baseline with the same
verification (certified against certified, sampled-only against sampled-only: the ratio of the
medians, of the p90s, and the median of the per-problem ratios, on the problems both solve),
the duration against the jerk-limited lower bound, and the NLP cases on their own.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import _results  # benchmarks/_results.py: the --results flag

ROOT = Path(__file__).resolve().parent.parent
FAMILIES = {"problems": ROOT / "benchmarks" / "problems", "hard": ROOT / "benchmarks" / "problems_hard"}

RUNNER = r'''
import json, sys, time, glob
import numpy as np
sys.path.insert(0, sys.argv[1])
# only the code under sys.argv[1]: an editable install's finder would otherwise serve the
# modules a baseline lacks (planner.edge.scenario) from the installed tree
sys.meta_path[:] = [f for f in sys.meta_path if not getattr(f, '__module__', '').startswith('__editable__')]
from planner import plan
try:
    from planner.edge.scenario import Scenario, ScenarioError
except ImportError:  # a baseline before the planner's rooms (5dd3dc8)
    from planner.scenario import Scenario, ScenarioError
opts = None
if sys.argv[4] != "default":
    from planner import PlannerOptions
    opts = PlannerOptions(certify=sys.argv[4] == "certify")
repeats = int(sys.argv[3])
out = {}
for f in json.loads(sys.argv[2]):
    try:
        robot, req = Scenario.from_yaml(f).to_request()
    except (ScenarioError, ValueError) as exc:  # a baseline without this schema field
        out[f] = {"ok": False, "error": "schema: " + str(exc)[:80]}; continue
    times = []
    try:
        for _ in range(repeats + 1):
            t0 = time.perf_counter()
            p = plan(robot, req) if opts is None else plan(robot, req, opts)
            p.trajectory(1e-3)
            times.append(time.perf_counter() - t0)
        status = getattr(p.status, "value", str(p.status))
        out[f] = {"ok": True, "t": float(np.median(times[1:])), "duration": float(p.duration), "status": status}
    except Exception as exc:
        out[f] = {"ok": False, "error": type(exc).__name__ + ": " + str(exc)[:80]}
print(json.dumps(out))
'''


def run(code_root: Path, files: list[str], repeats: int, mode: str) -> dict:
    res = subprocess.run([sys.executable, "-c", RUNNER, str(code_root), json.dumps(files), str(repeats), mode],
                         capture_output=True, text=True, cwd=code_root, timeout=7200)
    if res.returncode != 0:
        raise RuntimeError(res.stderr[-2000:])
    return json.loads(res.stdout.strip().splitlines()[-1])


def bound(f: str) -> float | None:
    """Jerk-limited lower bound (s) of a single-mode problem (None across modes)."""
    sys.path.insert(0, str(ROOT))
    from planner.edge.scenario import Scenario
    from planner.search.timing import lower_bound
    robot, req = Scenario.from_yaml(f).to_request()
    if req.start.mode != req.goal.mode:
        return None
    rho = robot.ik(req.start.mode, np.stack([req.start.pose, req.goal.pose]), req.working_mode)
    return lower_bound(rho[0], rho[1], req.limits)


def stats(ts) -> str:
    ts = np.asarray(ts) * 1e3
    return f"{np.median(ts):.1f} | {np.percentile(ts, 90):.1f} | {ts.max():.0f}" if len(ts) else "- | - | -"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--baseline", default="16f00a8")
    ap.add_argument("--limit", type=int, default=0, help="first N problems per family (0: all)")
    ap.add_argument("--repeats", type=int, default=3)
    _results.add_argument(ap)
    args = ap.parse_args()
    with _results.recorded(args.results, "pipeline_bench", 'Request to verified actuator profile (the pipeline)', doc=__doc__):
        files = {k: sorted(str(p) for p in d.glob("*.yaml")) for k, d in FAMILIES.items()}
        if args.limit:
            files = {k: v[: args.limit] for k, v in files.items()}
        every = [f for v in files.values() for f in v]
        t0 = time.time()
        ours = run(ROOT, every, args.repeats, "verified")
        cert = run(ROOT, every, args.repeats, "certify")
        with tempfile.TemporaryDirectory() as tmp:
            base_root = Path(tmp) / "base"
            subprocess.run(["git", "worktree", "add", "--detach", str(base_root), args.baseline], cwd=ROOT,
                           check=True, capture_output=True)
            try:
                base = run(base_root, every, args.repeats, "verified")
                base_cert = run(base_root, every, args.repeats, "certify")
            finally:
                subprocess.run(["git", "worktree", "remove", "--force", str(base_root)], cwd=ROOT, capture_output=True)
        lines = [f"One run ({time.time() - t0:.0f} s), "
                 f"{args.repeats} warm calls per problem (median), plan() + trajectory(1e-3).", "",
                 "| family | code | solved | median (ms) | p90 (ms) | max (ms) | duration / bound (median, single-mode) |",
                 "|---|---|---:|---:|---:|---:|---:|"]
        bounds = {f: bound(f) for f in every}
        for fam, fl in files.items():
            for name, res in (("this code (verified)", ours), ("this code (verified + certified)", cert),
                              (f"baseline {args.baseline} (verified)", base),
                              (f"baseline {args.baseline} (verified + certified)", base_cert)):
                ok = [f for f in fl if res[f]["ok"]]
                ratio = [res[f]["duration"] / bounds[f] for f in ok if bounds[f]]
                lines.append(f"| {fam} | {name} | {len(ok)}/{len(fl)} | {stats([res[f]['t'] for f in ok])} | "
                             f"{np.median(ratio):.4f} |" if ratio else f"| {fam} | {name} | {len(ok)}/{len(fl)} | "
                             f"{stats([res[f]['t'] for f in ok])} | - |")
        lines += ["", f"Speed-up against {args.baseline}, same verification, on the problems both solve:", "",
                  "| verification | problems | median ratio | p90 ratio | per-problem ratio: median (p10) | total time |",
                  "|---|---:|---:|---:|---:|---:|"]
        for name, mine, theirs in (("sampled only", ours, base), ("certified", cert, base_cert)):
            both = [f for f in every if mine[f]["ok"] and theirs[f]["ok"]]
            tm, tb = np.array([mine[f]["t"] for f in both]), np.array([theirs[f]["t"] for f in both])
            per = tb / tm
            lines.append(f"| {name} | {len(both)} | {np.median(tb) / np.median(tm):.2f}x | "
                         f"{np.percentile(tb, 90) / np.percentile(tm, 90):.2f}x | {np.median(per):.2f}x "
                         f"({np.percentile(per, 10):.2f}x) | {tb.sum() / tm.sum():.2f}x |")
        both = [f for f in every if cert[f]["ok"] and base_cert[f]["ok"]]
        nlp = [f for f in every if ours[f]["ok"] and ours[f]["status"] != "shortcut"]
        lines += ["", f"- Problems that needed the NLP ({len(nlp)}): {stats([ours[f]['t'] for f in nlp])} ms "
                  f"(median | p90 | max), sampled only.",
                  f"- Durations, this code / baseline (certified), on the problems both solve: median "
                  f"{np.median([cert[f]['duration'] / base_cert[f]['duration'] for f in both]):.4f}, max "
                  f"{max(cert[f]['duration'] / base_cert[f]['duration'] for f in both):.4f}; solved by one "
                  f"only: {sorted(Path(f).name for f in every if cert[f]['ok'] != base_cert[f]['ok'])[:8]}."]
        fails = [(f, r) for res in (ours, cert) for f, r in res.items() if not r["ok"]]
        if fails:
            lines.append(f"- Failures (this code): " + "; ".join(f"{Path(f).name}: {r['error']}" for f, r in fails[:8]))
        bfails = [(f, r) for f, r in base_cert.items() if not r["ok"]]
        if bfails:
            lines.append(f"- Baseline failures: {len(bfails)} (" + "; ".join(
                f"{Path(f).name}: {r['error'][:50]}" for f, r in bfails[:4]) + ")")
        print("\n".join(lines))


if __name__ == "__main__":
    main()
