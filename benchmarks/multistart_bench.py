"""The local-optimum trap: on the problems that need the NLP, the plan against the best of 10 multistarts.

    .venv/bin/python benchmarks/multistart_bench.py [--starts 10] [--limit N]

For every problem of `benchmarks/problems_hard/` (and the cross-mode problems of
`benchmarks/problems/`, whose switch height is a decision), the default plan is compared with
plans whose NLP starts from random initial guesses: every segment's duration scaled by
U(0.6, 2.0) and its pose path bent by a random smooth bump (a sine arch of amplitude up to
0.05 l per coordinate, 0.3 rad on alpha), through a `PlannerOptions.backend` that perturbs
the initial point before the default solver. Reported: duration / best of the starts (the
default plan's duration against the best found), worst and median, and how many starts failed.
"""

from __future__ import annotations

import argparse
import sys
import zlib
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from planner import PlannerOptions, PlanningError, plan  # noqa: E402
from planner.optimiser.solve import NumericNLP, fatrop_backend  # noqa: E402
from planner.edge.scenario import Scenario  # noqa: E402
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)

ROOT = Path(__file__).resolve().parent


class Perturbed:
    """A backend: the default solver from a randomly perturbed initial point."""

    def __init__(self, rng: np.random.Generator, l: float):
        self.rng, self.l = rng, l

    def __call__(self, problem, nlp: NumericNLP):
        x0 = nlp.x0.copy()
        xs = problem.x.slices
        for seg in problem.segments:
            key = seg.key
            x0[xs[key + "T"]] *= self.rng.uniform(0.6, 2.0)
            X = x0[xs[key + "X"]].reshape(-1, 3)
            s = np.linspace(0.0, 1.0, len(X))[:, None]
            amp = self.rng.uniform(-1, 1, 3) * np.array([0.05 * self.l, 0.05 * self.l, 0.3])
            X += np.sin(np.pi * s) * amp
            x0[xs[key + "X"]] = X.ravel()
        for name, sl in xs.items():  # the switch poses' free coordinates (y at home)
            if name.startswith("switch"):
                x0[sl] += self.rng.uniform(-0.15, 0.15, sl.stop - sl.start) * self.l
        return fatrop_backend(problem, NumericNLP(np.clip(x0, nlp.lbx, nlp.ubx), nlp.lbx, nlp.ubx, nlp.p,
                                                  nlp.lbg, nlp.ubg))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--starts", type=int, default=10)
    ap.add_argument("--limit", type=int, default=0)
    _results.add_argument(ap)
    args = ap.parse_args()
    with _results.recorded(args.results, "multistart_bench", 'Multistarts: the plan against the best of random starts', doc=__doc__):
        files = sorted((ROOT / "problems_hard").glob("*.yaml")) + sorted((ROOT / "problems").glob("x*.yaml"))
        files = files[: args.limit] if args.limit else files
        rows = []
        for f in files:
            robot, req = Scenario.from_yaml(f).to_request()
            base = plan(robot, req, PlannerOptions(certify=False))
            if f.name.startswith("x"):  # against the NLP's own default start
                nlp = plan(robot, req, PlannerOptions(certify=False, shortcut=False))
                print(f"{f.name}: shortcut plan {base.duration:.4f} s, NLP from its default start "
                      f"{nlp.duration:.4f} s", file=sys.stderr, flush=True)
                base = nlp
            if base.status.value == "shortcut" and not f.name.startswith("x"):
                continue
            rng = np.random.default_rng(zlib.crc32(f.name.encode()))  # the same starts in every run
            durations, failed = [base.duration], 0
            for _ in range(args.starts):
                try:
                    # cross-mode problems the shortcut solves are timed through the NLP here: the
                    # question is whether the NLP's switch height can sit in a worse basin
                    p = plan(robot, req, PlannerOptions(certify=False, shortcut=False,
                                                        backend=Perturbed(rng, robot.geometry.l)))
                    durations.append(p.duration)
                except PlanningError:
                    failed += 1
            rows.append((f.name, base.duration / min(durations), failed))
            print(f"{f.name}: default {base.duration:.4f} s, best {min(durations):.4f} s, "
                  f"ratio {rows[-1][1]:.4f}, {failed} of {args.starts} starts failed", file=sys.stderr, flush=True)
        r = np.array([x[1] for x in rows])
        worst = rows[int(np.argmax(r))]
        print(f"\n{len(rows)} problems: duration / best of {args.starts} multistarts (and the default): "
              f"median {np.median(r):.4f}, worst {r.max():.4f} ({worst[0]}); "
              f"{sum(x[2] for x in rows)} of {len(rows) * args.starts} perturbed starts failed")
        worse = [f"{name} {q:.4f}" for name, q, _ in rows if q > 1.001]
        print(f"\nProblems whose default plan is more than 0.1 % longer than the best start: {len(worse)}"
              + (f" ({', '.join(worse)})" if worse else "") + ".")


if __name__ == "__main__":
    main()
