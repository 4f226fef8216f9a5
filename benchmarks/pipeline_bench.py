"""Request -> verified actuator profile: what a user waits for, against an earlier revision.

    .venv/bin/python benchmarks/pipeline_bench.py [--baseline 16f00a8] [--limit N] [--repeats 3]

Times `plan(robot, request)` + `result.trajectory(1e-3)` (the verified Ruckig profile, the
same work the contenders of compare_bench.py are timed on) on every problem of
`benchmarks/problems/` (224, issue 7) and `benchmarks/problems_hard/` (the `hard` family:
the straight rest-to-rest motion fails), median of `repeats` warm calls each: this code
with and without the certificate, and the baseline revision's code likewise (checked out with
`git worktree` into a temporary directory, its compiled extensions built: `_baseline.py`). Each
code tree runs in its own persistent process (its imports and first calls paid once, outside
the timings), and the two take turns on every problem and verification, in alternating
order, so that both are timed under the same load of a shared machine: the ratios do not depend on when each ran. Reports medians, p90, maxima,
the speed-up against the baseline with the same verification (certified against certified,
sampled-only against sampled-only: the ratio of the medians, of the p90s, and the median of
the per-problem ratios, on the problems both solve), the duration against the jerk-limited
lower bound, and the NLP cases on their own.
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

import _baseline  # benchmarks/_baseline.py: the baseline's worktree
import _results  # benchmarks/_results.py: the --results flag

ROOT = Path(__file__).resolve().parent.parent
FAMILIES = {"problems": ROOT / "benchmarks" / "problems", "hard": ROOT / "benchmarks" / "problems_hard"}

WORKER = r"""
import json, sys, time
import numpy as np
sys.path.insert(0, sys.argv[1])
# only the code under sys.argv[1]: an editable install's finder would otherwise serve the
# modules a baseline lacks (planner.edge.scenario) from the installed tree
sys.meta_path[:] = [f for f in sys.meta_path if not getattr(f, '__module__', '').startswith('__editable__')]
from planner import plan, PlannerOptions
try:
    from planner.edge.scenario import Scenario, ScenarioError
except ImportError:  # a baseline before the planner's rooms (5dd3dc8)
    from planner.scenario import Scenario, ScenarioError
print(json.dumps({"ready": True}), flush=True)
for line in sys.stdin:  # one job a line: {"file", "mode", "repeats"}; one JSON answer a line
    job = json.loads(line)
    opts = PlannerOptions(certify=job["mode"] == "certify")
    try:
        robot, req = Scenario.from_yaml(job["file"]).to_request()
    except (ScenarioError, ValueError) as exc:  # a baseline without this schema field
        print(json.dumps({"ok": False, "error": "schema: " + str(exc)[:80]}), flush=True); continue
    times = []
    try:
        for _ in range(job["repeats"] + 1):
            t0 = time.perf_counter()
            p = plan(robot, req, opts)
            p.trajectory(1e-3)
            times.append(time.perf_counter() - t0)
        status = getattr(p.status, "value", str(p.status))
        out = {"ok": True, "t": float(np.median(times[1:])), "duration": float(p.duration), "status": status}
    except Exception as exc:
        out = {"ok": False, "error": type(exc).__name__ + ": " + str(exc)[:80]}
    print(json.dumps(out), flush=True)
"""


class Worker:
    """A persistent process timing one code tree's pipeline (`WORKER`): `time(file, mode)` runs
    one problem there (the first of repeats + 1 calls untimed, the median of the rest) and
    returns its answer. Two of them, taking turns problem by problem, see the same load."""

    def __init__(self, code_root: Path, repeats: int):
        self.repeats = repeats
        self.proc = subprocess.Popen([sys.executable, "-c", WORKER, str(code_root)], cwd=code_root, text=True,
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self._answer()

    def _answer(self) -> dict:
        while True:
            line = self.proc.stdout.readline()
            if not line:
                raise RuntimeError(f"pipeline worker died: {self.proc.stderr.read()[-2000:]}")
            if line.startswith("{"):  # anything else a worker prints is not an answer
                return json.loads(line)

    def time(self, file: str, mode: str) -> dict:
        self.proc.stdin.write(json.dumps({"file": file, "mode": mode, "repeats": self.repeats}) + "\n")
        self.proc.stdin.flush()
        return self._answer()

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait(timeout=60)


def interleaved(workers: dict[str, "Worker"], files: list[str]) -> dict[tuple[str, str], dict]:
    """{(worker name, mode): {file: answer}} for both modes ("verified": sampled only,
    "certify"), the workers taking turns on each problem and mode, in alternating order (so
    that neither always runs first after a change of load)."""
    out = {(name, mode): {} for name in workers for mode in ("verified", "certify")}
    names = list(workers)
    for k, f in enumerate(files):
        for mode in ("verified", "certify"):
            for name in (names if k % 2 == 0 else names[::-1]):
                out[name, mode][f] = workers[name].time(f, mode)
        if k % 20 == 19:
            print(f"  {k + 1}/{len(files)} problems", file=sys.stderr, flush=True)
    return out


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
        with tempfile.TemporaryDirectory() as tmp, \
                _baseline.checked_out(args.baseline, Path(tmp) / "base") as base_root:
            workers = {}
            try:
                workers = {"ours": Worker(ROOT, args.repeats), "base": Worker(base_root, args.repeats)}
                res = interleaved(workers, every)
            finally:
                for w in workers.values():
                    w.close()
        ours, cert = res["ours", "verified"], res["ours", "certify"]
        base, base_cert = res["base", "verified"], res["base", "certify"]
        lines = [f"One run ({time.time() - t0:.0f} s), "
                 f"{args.repeats} warm calls per problem (median), plan() + trajectory(1e-3); this code and "
                 f"the baseline in two persistent processes taking turns on every problem.", "",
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
