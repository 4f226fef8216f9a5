"""The seeded property cases of tests/support/property_cases.py, many of them.

    .venv/bin/python benchmarks/property_bench.py [--cases 10000] [--seed 20240000] [--jobs 2] [--online-every 1]

Draws `cases` problems from the seeds seed, seed + 1, ... and runs every check of
`run_case` on each (plan, its rows verified, certified and checked independently, stops and
replans from about 3 states spliced, certified, continuous and their rows verified: on every
case, or on every `online-every`-th seed), on a process pool of `jobs` workers. Prints a
progress line every 500 cases and each failing seed as it comes (stderr), then the counts
(stdout): cases, motions, no motion (by error), uncertified plans, failures (with seeds and
their problem lines, and by kind), stops and replans checked, no stop / no replan found, mode
pairs and working modes, time. Writes nothing else (but its section of RESULTS.md with
`--results`). A failing seed replays with
`MMPR_PROPERTY_SEED=<seed> MMPR_PROPERTY_CASES=1 pytest tests/planner/pipeline/test_properties.py`.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from functools import partial
from pathlib import Path
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests" / "support"))

SHOW_FAILURES = 20
BATCH = 500


def run_seed(seed: int, online_every: int = 1) -> dict:
    from property_cases import case_for_seed, run_case  # noqa: PLC0415 (in the worker)

    t0 = time.perf_counter()
    try:
        case = case_for_seed(seed)
    except Exception as exc:  # noqa: BLE001
        return {"seed": seed, "problems": [f"draw_case: {type(exc).__name__}: {exc}"], "motion": False,
                "no_motion": "", "pair": None, "sigma": None, "time": time.perf_counter() - t0}
    out = run_case(case, online=seed % online_every == 0)
    return {"seed": seed, "problems": list(out), "motion": out.motion, "uncertified": out.uncertified,
            "refused": out.grid_rejected[:1],
            "no_motion": out.no_motion.split(":")[0] if out.no_motion else "",
            "stops": out.stops, "replans": out.replans, "no_stop": out.no_stop, "no_replan": out.no_replan,
            "dwell_states": out.dwell_states, "moving": bool(case.note),
            "pair": (int(case.request.start.mode), int(case.request.goal.mode)),
            "sigma": case.request.working_mode, "time": time.perf_counter() - t0}


def kind(line: str) -> str:
    """A problem line without its numbers, times and poses: what kind of failure it is."""
    line = re.sub(r"\{[^}]*\}", "{..}", line)
    line = re.sub(r"\[[^\]]*\]", "[..]", line)
    line = re.sub(r"[-+]?\d+(\.\d+)?(e[-+]?\d+)?", "#", line)
    return line[:160]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=10_000)
    ap.add_argument("--seed", type=int, default=20_240_000)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--online-every", type=int, default=1, help="stops and replans on every k-th seed only")
    _results.add_argument(ap)
    args = ap.parse_args(argv)
    with _results.recorded(args.results, "property_bench", 'The seeded property suite', doc=__doc__, fenced=True):
        seeds = range(args.seed, args.seed + args.cases)
        t0 = time.perf_counter()
        c: Counter = Counter()
        no_motion, kinds, pairs, motion_pairs, sigmas = Counter(), Counter(), Counter(), Counter(), Counter()
        failures: list[tuple[int, list[str]]] = []
        uncertified, no_stop_seeds, refused = [], [], []
        slowest = (0.0, None)
        # a fresh pool every BATCH cases: every random robot geometry builds and caches its own
        # kinematic models and NLPs, which would otherwise grow the workers by gigabytes
        # (ProcessPoolExecutor's max_tasks_per_child hangs when a worker retires on Python 3.11)
        for b0 in range(0, len(seeds), BATCH):
            batch = seeds[b0:b0 + BATCH]
            with ProcessPoolExecutor(max_workers=args.jobs) as pool:
                for r in pool.map(partial(run_seed, online_every=args.online_every), batch, chunksize=4):
                    c["cases"] += 1
                    c["motions"] += r["motion"]
                    for k in ("stops", "replans", "no_stop", "no_replan", "dwell_states", "moving"):
                        c[k] += r.get(k, 0)
                    if r.get("uncertified"):
                        uncertified.append(r["seed"])
                    if r.get("refused"):
                        refused.append((r["seed"], r["refused"][0]))
                    if r.get("no_stop"):
                        no_stop_seeds.append(r["seed"])
                    if r["no_motion"]:
                        no_motion[r["no_motion"]] += 1
                    if r["pair"] is not None:
                        pairs[r["pair"]] += 1
                        motion_pairs[r["pair"]] += r["motion"]
                        sigmas[r["sigma"]] += 1
                    if r["problems"]:
                        print(f"  failing seed {r['seed']}: {r['problems'][0][:400]}", file=sys.stderr, flush=True)
                        failures.append((r["seed"], r["problems"]))
                        for line in set(kind(p) for p in r["problems"]):
                            kinds[line] += 1
                    slowest = max(slowest, (r["time"], r["seed"]))
                    if c["cases"] % 500 == 0:
                        print(f"[{time.perf_counter() - t0:.0f} s] {c['cases']} cases, {c['motions']} motions, "
                              f"{len(failures)} failing", file=sys.stderr, flush=True)
        wall = time.perf_counter() - t0
        n = c["cases"]
        print(f"\nproperty cases: {n} from seed {args.seed}, {args.jobs} workers, stops and replans on every "
              f"{args.online_every}. seed, {wall:.0f} s "
              f"({wall / max(n, 1) * args.jobs:.2f} s per case per worker; slowest {slowest[0]:.1f} s, seed {slowest[1]})")
        print(f"motions: {c['motions']} ({100 * c['motions'] / max(n, 1):.1f} %), of which {c['moving']} cases had a "
              f"moving start drawn; uncertified plans: {len(uncertified)} {uncertified[:20]}")
        print(f"no motion (PlanningError from plan): {sum(no_motion.values())} {dict(no_motion)}")
        print(f"rows mmpr-plan refuses (exit 3, nothing written: the motion on the grid crosses a margin or bound, "
              f"or leaves the workspace): {len(refused)} cases")
        for seed, line in refused[:SHOW_FAILURES]:
            print(f"  seed {seed}: {line[:300]}")
        print(f"stops checked: {c['stops']}, no stop found: {c['no_stop']} (seeds {no_stop_seeds[:20]}); "
              f"replans checked: {c['replans']}, no replan found: {c['no_replan']}; states in a dwell: "
              f"{c['dwell_states']}")
        print(f"failures: {len(failures)} cases")
        for line, count in kinds.most_common():
            print(f"  {count:6d} x {line}")
        for seed, problems in failures[:SHOW_FAILURES]:
            print(f"  seed {seed}:")
            for p in problems[:4]:
                print(f"    - {p[:600]}")
            if len(problems) > 4:
                print(f"    ... {len(problems) - 4} more")
        if len(failures) > SHOW_FAILURES:
            print(f"  failing seeds (all): {[s for s, _ in failures]}")
        print("mode pairs (motions/cases): " + ", ".join(f"{a}->{b}: {motion_pairs[(a, b)]}/{pairs[(a, b)]}"
                                                         for a, b in sorted(pairs)))
        print("working modes: " + ", ".join(f"{list(s)}: {k}" for s, k in sorted(sigmas.items())))
        print(f"machine: {os.cpu_count()} cores")
        return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
