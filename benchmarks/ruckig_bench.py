"""Ruckig stage benchmark: time per segment and the optimiser <-> Ruckig deviation.

    .venv/bin/python benchmarks/ruckig_bench.py [--repeats 21] [--dt 1e-3] [--markdown]

For every shipped scenario (scenarios/*.yaml; the ones that must fail are skipped) and the
test scenarios of tests/test_profile.py, the plan is made once, then, each `repeats` times
in the same process:

- ruckig: `ruckig_segment` for every segment (Ruckig's chain of knot-to-knot problems and
  the extraction of its phases), reported per segment;
- profile: the whole stage, `profile_once` (Ruckig + sampling at dt + DK + verification);
- baseline: `Plan.sample(dt)` on the same plan (the optimiser's own sampling with DK, no
  verification): what the stage replaces;
- at_time: sampling Ruckig's trajectories with `Trajectory.at_time` per sample instead of
  the numpy phase evaluation (rho only, no DK), for comparison.

Medians over the repeats. Deviation: max |rho_ruckig - rho_opt| and max |pose_ruckig -
pose_opt| over the samples (lengths in the robot's unit, alpha in rad).
"""

from __future__ import annotations

import argparse
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import ruckig
from ruckig import InputParameter, Ruckig, Synchronization
from ruckig import Trajectory as RuckigTrajectory

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from kinematics import Robot  # noqa: E402
from planner import plan  # noqa: E402
from planner.errors import PlanningError  # noqa: E402
from planner.actuator_profile import profile_once, ruckig_segment  # noqa: E402
from planner.scenario import Scenario, ScenarioError  # noqa: E402


def scenarios():
    for path in sorted((ROOT / "scenarios").glob("*.yaml")):
        try:
            yield path.stem, Scenario.from_yaml(path).to_request()
        except ScenarioError:
            continue
    sys.path.insert(0, str(ROOT / "tests"))
    from test_profile import REQUESTS  # noqa: PLC0415

    robot = Robot()
    for name, req in REQUESTS.items():
        yield f"test:{name}", (robot, req)


def at_time_sampling(p, phases, dt):
    """rho at every sample via Ruckig's own Trajectory.at_time (re-solving each interval)."""
    otg, lim = Ruckig(3), p.request.limits
    t_sample = 0.0
    for seg, ph in zip(p.segments, phases):
        trajs = []
        for k in range(seg.N):
            inp = InputParameter(3)
            r0, v0, a0, _ = ph.evaluate(ph.t_knots[k:k + 1])
            inp.current_position, inp.current_velocity, inp.current_acceleration = r0[0], v0[0], a0[0]
            last = k + 1 == seg.N
            inp.target_position = seg.rho[k + 1]
            inp.target_velocity = np.zeros(3) if last else seg.v[k + 1]
            inp.target_acceleration = np.zeros(3) if last else seg.a[k + 1]
            inp.max_velocity, inp.max_acceleration, inp.max_jerk = lim.max_velocity, lim.max_acceleration, lim.max_jerk
            inp.minimum_duration = seg.t[k + 1] - seg.t[k]
            inp.synchronization = Synchronization.Time
            tr = RuckigTrajectory(3)
            otg.calculate(inp, tr)
            trajs.append(tr)
        ts = np.arange(0.0, ph.T, dt)
        t0 = time.perf_counter()
        k = np.clip(np.searchsorted(ph.t_knots, ts, side="right") - 1, 0, seg.N - 1)
        out = np.empty((len(ts), 3))
        for q, (kk, t) in enumerate(zip(k.tolist(), ts.tolist())):
            out[q] = trajs[kk].at_time(t - ph.t_knots[kk])[0]
        t_sample += time.perf_counter() - t0
    return t_sample


def med(f, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=21)
    ap.add_argument("--dt", type=float, default=1e-3)
    ap.add_argument("--markdown", action="store_true", help="print the RESULTS.md table")
    args = ap.parse_args(argv)
    rows = []
    for name, (robot, req) in scenarios():
        try:
            p = plan(robot, req)
        except PlanningError as exc:
            print(f"{name}: plan failed ({type(exc).__name__}), skipped", file=sys.stderr)
            continue
        try:
            prof = profile_once(p, args.dt)
        except PlanningError as exc:
            print(f"{name}: PROFILE FAILED: {exc}", file=sys.stderr)
            rows.append((name, p, None, {}))
            continue
        otg = Ruckig(3)
        per_seg = []
        for s, seg in enumerate(p.segments):
            per_seg.append(med(lambda: ruckig_segment(seg, req.limits, s, otg), args.repeats))
        t = {
            "ruckig_seg": per_seg,
            "profile": med(lambda: profile_once(p, args.dt), args.repeats),
            "baseline": med(lambda: p.sample(args.dt), args.repeats),
            "at_time": statistics.median(at_time_sampling(p, prof.segments, args.dt)
                                         for _ in range(max(3, args.repeats // 4))),
        }
        rows.append((name, p, prof, t))
        print(f"{name:28s} segs {len(p.segments)} knots {p.segments[0].N:3d} samples {len(prof.trajectory):5d} "
              f"ruckig/seg {1e3 * statistics.median(per_seg):6.3f} ms (max {1e3 * max(per_seg):6.3f}) "
              f"profile {1e3 * t['profile']:7.2f} ms  Plan.sample {1e3 * t['baseline']:7.2f} ms  "
              f"at_time sampling {1e3 * t['at_time']:7.2f} ms  dev rho {prof.max_deviation:.3g} "
              f"pose {prof.max_pose_deviation:.3g}  ratios v {prof.max_ratio['velocity']:.4f} "
              f"a {prof.max_ratio['acceleration']:.4f} j {prof.max_ratio['jerk']:.4f}", flush=True)
    ok = [r for r in rows if r[2] is not None]
    all_seg = [x for r in ok for x in r[3]["ruckig_seg"]]
    print(f"\nRuckig stage per segment: median {1e3 * statistics.median(all_seg):.3f} ms, "
          f"max {1e3 * max(all_seg):.3f} ms over {len(all_seg)} segments; "
          f"max deviation rho {max(r[2].max_deviation for r in ok):.3g}, "
          f"pose {max(r[2].max_pose_deviation for r in ok):.3g}; "
          f"{len(rows) - len(ok)} profile failure(s)")
    if args.markdown:
        print(f"\nx86_64 ({platform.machine()}), python {platform.python_version()}, ruckig "
              f"{getattr(ruckig, '__version__', '?')}, numpy {np.__version__}; dt = {args.dt:g} s; "
              f"median of {args.repeats} runs.\n")
        print("| scenario | segments | knots/seg | samples | Ruckig / segment (ms) | stage: profile_once (ms) "
              "| baseline: Plan.sample (ms) | at_time sampling (ms) | max dev rho | max dev pose "
              "| max v/vmax | max a/amax | max j/jmax |")
        print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for name, p, prof, t in rows:
            if prof is None:
                print(f"| {name} | {len(p.segments)} | | | PROFILE FAILED | | | | | | | | |")
                continue
            print(f"| {name} | {len(p.segments)} | {p.segments[0].N} | {len(prof.trajectory)} "
                  f"| {1e3 * statistics.median(t['ruckig_seg']):.3f} | {1e3 * t['profile']:.2f} "
                  f"| {1e3 * t['baseline']:.2f} | {1e3 * t['at_time']:.2f} | {prof.max_deviation:.2e} "
                  f"| {prof.max_pose_deviation:.2e} | {prof.max_ratio['velocity']:.4f} "
                  f"| {prof.max_ratio['acceleration']:.4f} | {prof.max_ratio['jerk']:.4f} |")
    return 0 if len(ok) == len(rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())
