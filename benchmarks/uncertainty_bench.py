"""Cost of the certificate under uncertainty against the nominal one, on the same motions.

    .venv/bin/python benchmarks/uncertainty_bench.py [--runs 5] [--results]

The motions: the shipped scenarios that plan and certify under `geometry: 1e-4, tracking: 1e-4`
(scenarios/mode2-uncertain.yaml's uncertainty), each segment of the motion written at 1 ms (its
own pieces on the output grid, the certificate of the CSV). Each segment is certified three
ways in the same process: nominal (no uncertainty), under the uncertainty, and the search for
the largest certified tracking error (planner.checks.tolerance: the figure the report gives).
Figures are medians of `--runs` runs of CPU time (time.process_time: the 2 cores are shared),
per segment; "ratio" is uncertain / nominal; "boxes" the certificate's boxes (nominal /
uncertain); "min det A" the certified lower bounds (nominal / uncertain).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from types import SimpleNamespace
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from kinematics import Uncertainty  # noqa: E402
from planner.checks.certify import certify_result  # noqa: E402
from planner.checks.tolerance import largest_tracking  # noqa: E402
from planner.checks.verification import Context  # noqa: E402
from planner.edge.scenario import Scenario  # noqa: E402
from planner.pipeline import plan  # noqa: E402
import _results  # noqa: E402

UNCERTAINTY = Uncertainty.of(1e-4, 1e-4)
SCENARIOS = ("mode2-uncertain", "mode1-move", "mode3-move", "mode4-move", "mode2-to-mode4", "mode4-to-mode1")


def cpu_ms(fn, runs: int):
    times, out = [], None
    for _ in range(runs):
        t0 = time.process_time()
        out = fn()
        times.append(time.process_time() - t0)
    return 1e3 * statistics.median(times), out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=5)
    _results.add_argument(ap)
    args = ap.parse_args(argv)
    with _results.recorded(args.results, "uncertainty_bench", "The certificate under uncertainty"):
        print(f"uncertainty: geometry +-{UNCERTAINTY.geometry[0]:g}, tracking +-{UNCERTAINTY.tracking:g}; "
              f"medians of {args.runs} runs, CPU ms per segment of the 1 ms motion")
        print()
        print("| scenario | seg | mode | pieces | nominal ms | uncertain ms | ratio | boxes | min det A "
              "(nominal / uncertain) | largest tracking | search ms (certificates) |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        ratios = []
        for name in SCENARIOS:
            robot, req = Scenario.from_yaml(ROOT / "scenarios" / f"{name}.yaml").to_request()
            req = replace(req, uncertainty=UNCERTAINTY)
            p = plan(robot, req)
            if not p.verification.certified:
                print(f"| {name} | not certified under the uncertainty | | | | | | | | | |")
                continue
            ctx = Context.of(robot, req)
            out = p.output(1e-3)
            for s, seg in enumerate(out.segments):
                if seg.N == 0:
                    continue
                sign_f = np.sign(robot.det_a_factors(seg.mode, seg.X[0], seg.rho[0]))

                def cert(u):
                    return certify_result(robot, seg, sigma=ctx.sigma, sign_f=sign_f, eps_a=ctx.eps_a[seg.mode],
                                          eps_b=ctx.eps_b[seg.mode], uncertainty=u)

                t_nom, c_nom = cpu_ms(lambda: cert(None), args.runs)
                t_unc, c_unc = cpu_ms(lambda: cert(UNCERTAINTY), args.runs)
                one = SimpleNamespace(segments=(seg,))  # largest_tracking reads the segments only
                t_search, tol = cpu_ms(lambda: largest_tracking(robot, req, one), max(1, args.runs // 2))
                ratios.append(t_unc / t_nom)
                print(f"| {name} | {s} | {int(seg.mode)} | {seg.N} | {t_nom:.2f} | {t_unc:.2f} | {t_unc / t_nom:.2f} | "
                      f"{c_nom.boxes} / {c_unc.boxes} | {c_nom.min_det_a:.4g} / {c_unc.min_det_a:.4g} | "
                      f"{tol.tracking:.3g} | {t_search:.0f} ({tol.certificates}) |")
        if ratios:
            print()
            print(f"ratio uncertain / nominal: median {statistics.median(ratios):.2f}, range "
                  f"{min(ratios):.2f}-{max(ratios):.2f} over {len(ratios)} segments")
    return 0


if __name__ == "__main__":
    sys.exit(main())
