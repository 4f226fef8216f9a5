"""Throughput of batch IK and DK (all solutions), per operation mode.

    .venv/bin/python benchmarks/kinematics_bench.py [--sizes 100000 1000000] [--runs 5]

For every mode and batch size n it times, on the same batch, `Robot.ik` (poses/s, working
mode (1, 1, 1)) and `Robot.dk` (rho/s, every solution, polished where needed), and as the
baseline the very same CasADi Functions (`ik`, and the closed-form DK `dk_solve`, without
polishing) evaluated by CasADi with `.map(n)` in this process. Each figure is the median of
`--runs` runs. Poses are drawn uniformly in a box around the mode's workspace and kept if
reachable; the DK's rho are their IK in all 8 working modes (n/8 each).
Prints a Markdown table; targets on the 2-core reference machine: IK >= 1e7 poses/s, DK >= 1e6
rho/s.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import casadi as ca
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from kinematics import WORKING_MODES, Robot, spec  # noqa: E402
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)

IK_TARGET = 1e7
DK_TARGET = 1e6


def reachable_poses(robot: Robot, mode: int, n: int, rng: np.random.Generator) -> np.ndarray:
    """n poses in every working mode's reach (x, z in +-0.6 l, y in +-1, alpha in +-pi)."""
    out, have = [], 0
    while have < n:
        lo = [{"x": -0.6, "y": -1.0, "z": -0.6, "alpha": -np.pi}[c] for c in spec(mode).coords]
        hi = [{"x": 0.6, "y": 1.0, "z": 0.6, "alpha": np.pi}[c] for c in spec(mode).coords]
        X = rng.uniform(lo, hi, (2 * n, 3))
        ok = np.isfinite(robot.ik(mode, X)).all(axis=-1)
        out.append(X[ok])
        have += int(ok.sum())
    return np.concatenate(out)[:n]


def bench(robot: Robot, mode: int, n: int, runs: int, rng: np.random.Generator) -> dict:
    X = reachable_poses(robot, mode, n, rng)
    sigma = (1, 1, 1)
    parts = np.array_split(X, len(WORKING_MODES))
    rho = np.concatenate([robot.ik(mode, p, s) for p, s in zip(parts, WORKING_MODES)])
    fun = robot.casadi(mode)
    ik_map = fun["ik"].map(n)
    dk_map = fun["dk_solve"].map(n)
    X_dm, rho_dm = ca.DM(X.T), ca.DM(rho.T)
    sigma_dm = ca.repmat(ca.DM(sigma), 1, n)

    robot.ik(mode, X[:10], sigma), robot.dk(mode, rho[:10])  # warm-up (derivation, caches)
    t_ik = _results.median_seconds(lambda: robot.ik(mode, X, sigma), runs)
    t_dk = _results.median_seconds(lambda: robot.dk(mode, rho), runs)
    t_ik_ca = _results.median_seconds(lambda: ik_map(X_dm, sigma_dm), runs)
    t_dk_ca = _results.median_seconds(lambda: dk_map(rho_dm), runs)
    # sanity: same results as the baseline
    ik_ref = np.array(ik_map(X_dm, sigma_dm)).T
    assert np.allclose(robot.ik(mode, X, sigma), ik_ref, atol=1e-12, equal_nan=True)
    sols = robot.dk(mode, rho)
    return {
        "mode": mode, "n": n,
        "ik": n / t_ik, "ik_ca": n / t_ik_ca,
        "dk": n / t_dk, "dk_ca": n / t_dk_ca,
        "solutions": float(np.isfinite(sols).all(axis=-1).sum(axis=-1).mean()),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[100_000, 1_000_000])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--modes", type=int, nargs="+", default=[1, 2, 3, 4])
    parser.add_argument("--seed", type=int, default=0)
    _results.add_argument(parser)
    args = parser.parse_args(argv)
    with _results.recorded(args.results, "kinematics_bench", 'Kinematics', doc=__doc__):
        robot = Robot()
        rng = np.random.default_rng(args.seed)
        rows = [bench(robot, m, n, args.runs, rng) for m in args.modes for n in args.sizes]

        print(f"Kinematics throughput, median of {args.runs} runs; {platform.processor() or platform.machine()}, "
              f"{os.cpu_count()} CPUs, numpy {np.__version__}, casadi {ca.__version__}, "
              f"python {platform.python_version()}.")
        print()
        print("| mode | n | IK poses/s | CasADi map IK | ratio | DK rho/s (all solutions) | CasADi map DK | ratio | mean #solutions |")
        print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for r in rows:
            print(f"| {r['mode']} | {r['n']:.0e} | {r['ik']:.3g} | {r['ik_ca']:.3g} | {r['ik'] / r['ik_ca']:.1f}x "
                  f"| {r['dk']:.3g} | {r['dk_ca']:.3g} | {r['dk'] / r['dk_ca']:.1f}x | {r['solutions']:.2f} |")
        ik_ok = all(r["ik"] >= IK_TARGET for r in rows)
        dk_ok = all(r["dk"] >= DK_TARGET for r in rows)
        print()
        print(f"Targets: IK >= {IK_TARGET:.0e} poses/s: {'met' if ik_ok else 'MISSED'}; "
              f"DK >= {DK_TARGET:.0e} rho/s: {'met' if dk_ok else 'MISSED'} "
              f"(slowest IK {min(r['ik'] for r in rows):.3g}, slowest DK {min(r['dk'] for r in rows):.3g}).")
        return 0


if __name__ == "__main__":
    raise SystemExit(main())
