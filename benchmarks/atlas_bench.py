"""Reach atlas throughput on Dask: plans per second with 1 and 2 workers, and the cost of a task.

    .venv/bin/python benchmarks/atlas_bench.py [--mode 2] [--grid 16x16] [--chunk 8] [--reps 3]
                                               [--tasks 400] [--json]

1. Plans per second. The same atlas (`analysis.atlas`, from home, chunk tasks) on a local
   Dask cluster of 1 and of 2 worker processes, and on a plain `ProcessPoolExecutor` of 2
   (spawn) with the same chunk function, all in this process. Each pool is started (start:
   until its workers answer) and plans the atlas once (cold: the workers build their NLPs);
   then the three plan it `--reps` times more in turn (warm, interleaved so that other load
   on the machine falls on each alike); the medians of the warm runs are compared. The pool's
   workers get one thread each (OMP/MKL/OPENBLAS_NUM_THREADS=1), as Dask's nanny gives its
   workers, so that the comparison is of the executors and not of thread oversubscription. Scaling efficiency = rate(2 workers) / (2 x rate(1 worker)).
   Every run's table must equal the first one's (timing column aside), else the run fails.
   Also per executor: busy workers (sum of the in-worker time of every pose / wall time) and
   the median in-worker time of a reached pose; on a machine whose cores are taken by other
   processes the second grows with the workers and the first stays below their number.
2. Overhead per task: `--tasks` no-op tasks (they return their argument) through the Dask
   executor and through the ProcessPoolExecutor, 2 workers each, median wall time per task
   over `--reps` rounds, and their ratio.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import ExitStack
from multiprocessing import get_context
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from analysis.atlas import COMPARED, AtlasSpec, plan_chunk, run_atlas  # noqa: E402
from kinematics import Robot  # noqa: E402
from planner import Waypoint  # noqa: E402
from planner.edge.executor import Executor  # noqa: E402
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)


SINGLE_THREAD = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


def _noop(x):
    return x


class _PoolExecutor:
    """The `Executor.imap_unordered` interface over a ProcessPoolExecutor (the baseline)."""

    def __init__(self, workers: int):
        self.workers = workers
        # One thread per worker, as Dask's nanny sets for its workers (the children read the
        # environment when their BLAS / OpenMP runtimes load).
        saved = {k: os.environ.get(k) for k in SINGLE_THREAD}
        os.environ.update(SINGLE_THREAD)
        try:
            self.pool = ProcessPoolExecutor(workers, mp_context=get_context("spawn"))
            list(self.imap_unordered(_noop, list(range(2 * workers))))  # spawn them now
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v

    @property
    def n_workers(self) -> int:
        return self.workers

    def imap_unordered(self, fn, items, key_prefix: str = ""):
        from planner.edge.executor import Done

        futures = {self.pool.submit(fn, item): i for i, item in enumerate(items)}
        for fut in as_completed(futures):
            yield Done(futures[fut], fut.result())

    def close(self) -> None:
        self.pool.shutdown(wait=True)


def _same(a, b) -> bool:
    for c in COMPARED:
        x, y = a.table[c], b.table[c]
        if not (np.array_equal(x, y, equal_nan=True) if x.dtype == float else (x == y).all()):
            return False
    return True


def _atlas_run(ex, spec: AtlasSpec, ref, tmp: Path, tag: str):
    atlas = run_atlas(spec, tmp / tag, ex, progress=False)
    if ref is not None and not _same(atlas, ref):
        raise SystemExit("the atlas table differs between runs: results are not deterministic")
    return atlas


def _overhead(ex, tasks: int, reps: int) -> float:
    per = []
    for _ in range(reps):
        t0 = time.perf_counter()
        n = sum(1 for _ in ex.imap_unordered(_noop, list(range(tasks))))
        per.append((time.perf_counter() - t0) / n)
    return statistics.median(per)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--mode", type=int, default=2)
    p.add_argument("--grid", default="16x16")
    p.add_argument("--chunk", type=int, default=8)
    p.add_argument("--reps", type=int, default=3)
    p.add_argument("--tasks", type=int, default=400)
    p.add_argument("--json", action="store_true")
    _results.add_argument(p)
    a = p.parse_args(argv)
    with _results.recorded(a.results, "atlas_bench", 'Reach atlas on Dask', doc=__doc__):
        robot = Robot()
        grid = tuple(int(g) for g in a.grid.split("x"))
        spec = AtlasSpec(a.mode, Waypoint(a.mode, robot.home_pose(a.mode)), grid=grid, chunk=a.chunk,
                         robot=robot)
        res: dict = {"mode": a.mode, "grid": list(grid), "chunk": a.chunk, "poses": spec.n,
                     "tasks_per_atlas": spec.n_chunks, "reps": a.reps, "cpus": os.cpu_count(),
                     "python": platform.python_version()}
        names = ("dask_1", "dask_2", "pool_2")
        res["load_before"] = os.getloadavg()[0]
        with tempfile.TemporaryDirectory() as d, ExitStack() as stack:
            tmp = Path(d)
            pools, ref = {}, None
            for name in names:  # start each pool and plan the atlas once on it (cold)
                t0 = time.perf_counter()
                if name == "pool_2":
                    ex = _PoolExecutor(2)
                    stack.callback(ex.close)
                else:
                    ex = stack.enter_context(Executor(workers=int(name[-1])))
                start = time.perf_counter() - t0
                atlas = _atlas_run(ex, spec, ref, tmp, f"{name}-cold")
                ref = ref or atlas
                pools[name] = ex
                res[name] = {"start_s": start, "cold_s": atlas.wall, "warm": [], "busy": [], "plan_ms": []}
            # Warm runs interleaved, so that the load of other processes on the machine falls
            # on every executor alike.
            for r in range(a.reps):
                for name in names:
                    atlas = _atlas_run(pools[name], spec, ref, tmp, f"{name}-{r}")
                    res[name]["warm"].append(atlas.wall)
                    # in-worker wall time: its sum over the run's wall is how many workers were
                    # busy on average; its growth with the workers shows CPU contention
                    res[name]["busy"].append(float(atlas.table["plan_s"].sum()) / atlas.wall)
                    res[name]["plan_ms"].append(1e3 * float(np.median(atlas.table["plan_s"][atlas.table["reachable"] == 1])))
            for name in names:
                for k in ("busy", "plan_ms"):
                    res[name][k] = statistics.median(res[name][k])
                res[name]["warm_s"] = statistics.median(res[name]["warm"])
                res[name]["plans_per_s"] = spec.n / res[name]["warm_s"]
            res["overhead_dask_ms"] = 1e3 * _overhead(pools["dask_2"], a.tasks, a.reps)
            res["overhead_pool_ms"] = 1e3 * _overhead(pools["pool_2"], a.tasks, a.reps)
        res["load_after"] = os.getloadavg()[0]
        res["scaling_efficiency"] = res["dask_2"]["plans_per_s"] / (2 * res["dask_1"]["plans_per_s"])
        res["dask_vs_pool_rate"] = res["dask_2"]["plans_per_s"] / res["pool_2"]["plans_per_s"]
        res["overhead_ratio"] = res["overhead_dask_ms"] / res["overhead_pool_ms"]
        counts = {c: int((ref.table["cause"] == c).sum()) for c in set(ref.table["cause"])}
        res["counts"] = counts
        print(f"atlas mode {a.mode}, {grid[0]} x {grid[1]} = {spec.n} poses in {spec.n_chunks} chunks "
              f"of {a.chunk}, from home ({counts}); {os.cpu_count()} CPUs, load average "
              f"{res['load_before']:.1f} before, {res['load_after']:.1f} after; warm = median of {a.reps}, interleaved")
        print("| executor | workers | start (s) | cold atlas (s) | warm atlas (s) | plans/s (warm) | "
              "busy workers | in-worker ms per reached pose |")
        print("|---|---|---|---|---|---|---|---|")
        for name, label, w in (("dask_1", "Dask LocalCluster", 1), ("dask_2", "Dask LocalCluster", 2),
                               ("pool_2", "ProcessPoolExecutor", 2)):
            r = res[name]
            print(f"| {label} | {w} | {r['start_s']:.2f} | {r['cold_s']:.2f} | {r['warm_s']:.2f} | "
                  f"{r['plans_per_s']:.1f} | {r['busy']:.2f} | {r['plan_ms']:.0f} |")
        print(f"scaling efficiency (Dask, 2 vs 1 worker): {res['scaling_efficiency']:.2f}; "
              f"Dask / ProcessPool plans/s with 2 workers: {res['dask_vs_pool_rate']:.2f}")
        print(f"overhead per no-op task ({a.tasks} tasks, 2 workers, median of {a.reps}): Dask "
              f"{res['overhead_dask_ms']:.2f} ms, ProcessPoolExecutor {res['overhead_pool_ms']:.2f} ms "
              f"(ratio {res['overhead_ratio']:.1f})")
    if a.json:  # not part of the section of RESULTS.md
        print(json.dumps(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
