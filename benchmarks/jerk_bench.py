"""RMS jerk / j_max of the written profile against the optimiser's, on the shipped scenarios.

    .venv/bin/python benchmarks/jerk_bench.py [--baseline c9d0646]

For every shipped scenario, planned with the optimiser forced (`shortcut=False`, so that the
Ruckig stage follows an NLP on every segment) and as planned by default: the RMS jerk per
actuator of the written 1 ms profile and of the optimiser's own piecewise-constant jerk (over
the moving time), as a fraction of j_max, and the jerk jumps of >= j_max per actuator. The
baseline revision's written profile (`git worktree`, a subprocess, same run) is the "before".
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

import _results  # benchmarks/_results.py: the --results flag

ROOT = Path(__file__).resolve().parent.parent

BASE = r'''
import json, sys, glob
import numpy as np
sys.path.insert(0, sys.argv[1])
# only the code under sys.argv[1]: an editable install's finder would otherwise serve the
# modules a baseline lacks (planner.edge.scenario) from the installed tree
sys.meta_path[:] = [f for f in sys.meta_path if not getattr(f, '__module__', '').startswith('__editable__')]
from planner import plan, PlannerOptions
try:
    from planner.edge.scenario import Scenario
except ImportError:  # a baseline before the planner's rooms (5dd3dc8)
    from planner.scenario import Scenario
out = {}
for f in json.loads(sys.argv[2]):
    try:
        robot, req = Scenario.from_yaml(f).to_request()
    except Exception:  # a baseline without this schema's newer keys
        continue
    res = {}
    for name, opts in (("nlp", PlannerOptions(shortcut=False)), ("default", PlannerOptions())):
        try:
            tr = plan(robot, req, opts).trajectory(1e-3)
        except Exception as exc:
            res[name] = None; continue
        moving = np.abs(tr.v).max(axis=1) > 0
        jm = np.asarray(req.limits.max_jerk)
        res[name] = {"rms": (np.sqrt((tr.j[moving] ** 2).mean(axis=0)) / jm).max(),
                     "jumps": int((np.abs(np.diff(tr.j, axis=0)) >= jm * (1 - 1e-9)).sum(axis=0).max())}
    out[f] = res
print(json.dumps(out))
'''


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--baseline", default="c9d0646")
    _results.add_argument(ap)
    args = ap.parse_args()
    with _results.recorded(args.results, "jerk_bench", 'Jerk of the written profile', doc=__doc__):
        files = sorted(str(p) for p in (ROOT / "scenarios").glob("*.yaml"))
        ours = json.loads(subprocess.run([sys.executable, "-c", BASE, str(ROOT), json.dumps(files)], capture_output=True,
                                         text=True, check=True, cwd=ROOT).stdout.strip().splitlines()[-1])
        with tempfile.TemporaryDirectory() as tmp:
            base_root = Path(tmp) / "base"
            subprocess.run(["git", "worktree", "add", "--detach", str(base_root), args.baseline], cwd=ROOT,
                           check=True, capture_output=True)
            try:
                res = subprocess.run([sys.executable, "-c", BASE, str(base_root), json.dumps(files)],
                                     capture_output=True, text=True, cwd=base_root)
                base = json.loads(res.stdout.strip().splitlines()[-1]) if res.returncode == 0 else {}
            finally:
                subprocess.run(["git", "worktree", "remove", "--force", str(base_root)], cwd=ROOT, capture_output=True)
        sys.path.insert(0, str(ROOT))
        from planner import PlannerOptions, plan
        from planner.edge.scenario import Scenario
        print("| scenario | optimiser's RMS jerk (NLP) | written, this code (NLP) | written, baseline (NLP) | "
              "jumps >= j_max, this code / baseline (NLP) | written, default plan: this code / baseline |")
        print("|---|---:|---:|---:|---:|---:|")
        for f in files:
            robot, req = Scenario.from_yaml(f).to_request()
            try:
                p = plan(robot, req, PlannerOptions(shortcut=False, certify=False))
            except Exception:
                continue
            jm = req.limits.max_jerk
            num = sum(((s.j / jm) ** 2 * np.diff(s.t)[:, None]).sum(axis=0) for s in p.optimised if s is not None)
            den = sum(s.T for s in p.optimised if s is not None)
            opt = float(np.sqrt(num / den).max()) if den else float("nan")
            o, b = ours.get(f, {}), base.get(f, {})

            def cell(r, key, fmt="{:.3f}"):
                return fmt.format(r[key]) if r else "failed"
            print(f"| {Path(f).stem} | {opt:.3f} | {cell(o.get('nlp'), 'rms')} | {cell(b.get('nlp'), 'rms')} | "
                  f"{cell(o.get('nlp'), 'jumps', '{}')} / {cell(b.get('nlp'), 'jumps', '{}')} | "
                  f"{cell(o.get('default'), 'rms')} / {cell(b.get('default'), 'rms')} |")


if __name__ == "__main__":
    main()
