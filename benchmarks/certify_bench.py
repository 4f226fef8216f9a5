"""Cost of the certificate (planner.checks.certify) per second of motion, per operation mode.

    .venv/bin/python benchmarks/certify_bench.py [--runs 7] [--results]

Three motions per mode, each certified with eps_a, eps_b = half the sampled minima:
- csv: a 1 s rest-to-rest pose line (its IK through a C2 cubic spline, exact states) written
  every 1 ms, certified from the samples with the motion's jerk bound (`certify_samples`,
  1000 pieces, J in [-j_max, j_max]);
- nlp: the optimiser's segment (`SegmentProblem`, 40 knots, the exact cubic pieces);
- ruckig: the time-optimal Ruckig segment `plan()` returns for the same start and goal (its
  phases as exact pieces), when the plan takes the shortcut.
The baseline, timed in the same process on the same motion, is a plain point evaluation of
det A and det B on 1 ms samples (which proves nothing between them). "numpy ms" is the same
certificate with the interval Functions on the numpy evaluator (MMPR_KERNELS=numpy, the
fallback without a compiler) instead of the compiled kernels (kinematics.kernels), in the same
process; "numpy / C" is its ratio to "certify ms", and "same" says whether both gave the same
certificate (certified, every bound, boxes: they must). Figures are medians of `--runs` runs
of CPU time (time.process_time: the machine is shared, and wall time then measures the
neighbours); "per 1 s" divides by the motion's duration. Target: <= 50 ms per 1 s of motion.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from kinematics import Robot, kernels  # noqa: E402
from kinematics.krawczyk import newton  # noqa: E402
from planner import Limits, PlanRequest, SegmentProblem, Waypoint, plan  # noqa: E402
from planner.model import jerk_profile
from planner.checks.certify import certify_result, certify_samples  # noqa: E402
import _results  # noqa: E402  (benchmarks/_results.py: the --results flag)

TARGET_MS = 50.0
LIMITS = Limits(max_velocity=1.0, max_acceleration=5.0, max_jerk=50.0)
ENDS = {1: ([0.1, 0.0, 0.3], [-0.1, 0.2, 0.4]), 2: ([0.1, 0.0, 0.2], [-0.1, 0.3, -0.3]),
        3: ([0.1, 0.0, 0.2], [-0.1, 0.2, -0.1]), 4: ([0.1, 0.2, 0.2], [0.3, 0.35, -0.1])}


def median_ms(fn, runs: int) -> float:
    """Median CPU time of fn, ms (CPU, not wall: the 2 cores are shared with other work)."""
    times = []
    for _ in range(runs):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return 1e3 * statistics.median(times)


def csv_motion(robot: Robot, mode: int):
    """(t, rho, v, a, X, j_max) of the 1 s line sampled every 1 ms."""
    p0, p1 = (np.asarray(p) for p in ENDS[mode])
    knots = np.linspace(0.0, 1.0, 51)
    law = lambda s: 35 * s**4 - 84 * s**5 + 70 * s**6 - 20 * s**7  # noqa: E731
    S = CubicSpline(knots, robot.ik(mode, p0 + law(knots)[:, None] * (p1 - p0)), axis=0)
    t = np.linspace(0.0, 1.0, 1001)
    X = newton(robot, mode, p0 + law(t)[:, None] * (p1 - p0), S(t), 8)
    j_max = np.abs(S(knots[:-1], 3)).max(axis=0) * (1 + 1e-9)
    return t, S(t), S(t, 1), S(t, 2), X, j_max


def margins(robot: Robot, mode: int, X, rho):
    sign_f = np.sign(robot.det_a_factors(mode, X[0], rho[0]))
    da = (np.prod(sign_f) * robot.det_a(mode, X, rho)).min()
    db = np.abs(robot.det_b(mode, X, rho)).min()
    return sign_f, 0.5 * da, 0.5 * db, da


def segment_samples(robot: Robot, seg):
    """Exact states every 1 ms of a segment and its poses (Newton from the knot poses)."""
    tt = np.arange(0.0, seg.T, 1e-3)
    rho = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, tt)[0]
    guess = np.stack([np.interp(tt, seg.t, seg.X[:, k]) for k in range(3)], axis=1)
    return newton(robot, seg.mode, guess, rho, 8), rho


def on_numpy(fn):
    """fn() with the interval Functions on the numpy evaluator (MMPR_KERNELS=numpy)."""
    before = os.environ.get(kernels.ENV)
    os.environ[kernels.ENV] = "numpy"
    try:
        return fn()
    finally:
        if before is None:
            del os.environ[kernels.ENV]
        else:
            os.environ[kernels.ENV] = before


def _same(a, b) -> bool:
    return ((a.certified, a.min_det_a, a.min_det_b, a.boxes, a.reason) == (b.certified, b.min_det_a, b.min_det_b,
                                                                          b.boxes, b.reason)
            and np.array_equal(a.min_factor, b.min_factor))


def row(robot, mode, case, pieces, duration, certify, baseline, runs, da_sampled):
    cert = certify()
    ms = median_ms(certify, runs)
    reference = on_numpy(certify)
    ms_numpy = on_numpy(lambda: median_ms(certify, runs))
    base = median_ms(baseline, runs)
    return (f"| {mode} | {case} | {pieces} | {duration:.3f} | {cert.boxes} | {ms:.1f} | "
            f"{ms / duration:.1f} | {ms_numpy:.1f} | {ms_numpy / ms:.2f} | {'yes' if _same(cert, reference) else 'NO'} | "
            f"{base:.2f} | {ms / base:.0f} | "
            f"{'yes' if cert.certified else 'NO: ' + cert.reason[:60]} | "
            f"{cert.min_det_a / da_sampled:.3f} |"), ms / duration


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7)
    _results.add_argument(ap)
    args = ap.parse_args(argv)
    with _results.recorded(args.results, "certify_bench", 'Certificate', doc=__doc__):
        robot = Robot()
        print(f"certify_bench: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
              f"numpy {np.__version__}, median of {args.runs} runs, interval Functions: {kernels.backend()}\n")
        print("| mode | motion | pieces | duration s | boxes | certify ms | ms per 1 s | numpy ms | numpy / C | same | "
              "baseline ms | ratio | certified | min det A / sampled |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        worst = 0.0
        for mode in (1, 2, 3, 4):
            t, rho, v, a, X, j_max = csv_motion(robot, mode)
            sign_f, eps_a, eps_b, da = margins(robot, mode, X, rho)
            line, per = row(robot, mode, "csv 1 ms", len(t) - 1, t[-1] - t[0],
                            lambda: certify_samples(robot, mode, (1, 1, 1), sign_f=sign_f, t=t, rho=rho, v=v,
                                                    a=a, j_max=j_max, poses=X, eps_a=eps_a, eps_b=eps_b),
                            lambda: (robot.det_a(mode, X, rho), robot.det_b(mode, X, rho)), args.runs, da)
            print(line)
            worst = max(worst, per)
            segs = [("nlp", SegmentProblem(robot, mode, knots=40).solve(
                start=ENDS[mode][0], goal=ENDS[mode][1], limits=LIMITS))]
            try:
                result = plan(robot, PlanRequest(start=Waypoint(mode, ENDS[mode][0]),
                                                 goal=Waypoint(mode, ENDS[mode][1]), limits=LIMITS))
                segs += [("ruckig" if getattr(s, "time_optimal", False) else "plan", s)
                         for s in result.segments]
            except Exception as exc:  # noqa: BLE001 - the planner is not what is measured here
                print(f"| {mode} | plan | - | - | - | - | - | - | - | - | - | - | plan failed: {type(exc).__name__} | - |")
            for case, seg in segs:
                Xs, rs = segment_samples(robot, seg)
                sign_f, eps_a, eps_b, da = margins(robot, mode, Xs, rs)
                line, per = row(robot, mode, case, len(seg.j), seg.T,
                                lambda: certify_result(robot, seg, sigma=(1, 1, 1), sign_f=sign_f,
                                                       eps_a=eps_a, eps_b=eps_b),
                                lambda: (robot.det_a(mode, Xs, rs), robot.det_b(mode, Xs, rs)),
                                args.runs, da)
                print(line)
                worst = max(worst, per)
        print(f"\nworst: {worst:.1f} ms per 1 s of motion (target <= {TARGET_MS:.0f} ms): "
              f"{'met' if worst <= TARGET_MS else 'NOT met'}")
        return 0


if __name__ == "__main__":
    raise SystemExit(main())
