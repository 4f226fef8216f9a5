"""A replanning loop: the goal moves on a circle in mode 2 and the robot replans every 10 ms.

Each cycle plays 10 ms of the current plan, then plans again from the state it has reached
(rho, v, a) to where the goal is now (`planner.online.replan`, warm-started). The motion that
was played is therefore pieced together from many plans; the plot shows that it is continuous
where they meet (the jump in rho, v and a at each junction) and that it keeps the singularity
margins all along.

    python examples/replan_circle.py [--replans 60] [--period 0.01] [--plot replan_circle.png]

Prints one line per quantity: the largest junction jump, the smallest margins, the latencies.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from kinematics import Robot
from planner import Limits, PlannerOptions, PlanRequest, Waypoint, plan
from planner.online import replan
from planner.model.trajectory import Trajectory

LIMITS = Limits(1.0, 5.0, 50.0)
CENTRE = np.array([0.0, 0.1])  # x, y of the circle, robot length unit
RADIUS = 0.08
ALPHA = 0.1  # rad, the goal's orientation
SPEED = 2.0  # rad/s of the goal around the circle
OPTIONS = PlannerOptions(warm_start=True, certify=False)  # verified on samples; certify is slower


def goal_at(t: float) -> Waypoint:
    """The goal (mode 2: x, y, alpha) at time t (s)."""
    x, y = CENTRE + RADIUS * np.array([np.cos(SPEED * t), np.sin(SPEED * t)])
    return Waypoint(2, [x, y, ALPHA])


def run(replans: int = 60, period: float = 0.01, plot: Path | None = None) -> dict:
    """Run the loop; returns the played samples and the per-junction jumps and latencies."""
    robot = Robot()
    start = goal_at(0.0).pose + np.array([RADIUS, -RADIUS, 0.0])
    current = plan(robot, PlanRequest(Waypoint(2, start), goal_at(0.0), LIMITS), OPTIONS)
    margins = current.request.margins
    played, jumps, latency = [], [], []
    t_now = 0.0
    wm = current.request.working_mode
    for _ in range(replans):
        grid = np.arange(0.0, period - 1e-12, 1e-3)
        played.append((t_now, current.motion.sample(robot, wm, grid)))
        t_now += period
        t0 = time.perf_counter()
        nxt = replan(current, period, goal_at(t_now), OPTIONS)
        latency.append(time.perf_counter() - t0)
        old = current.motion.state(np.array([period]))
        new = nxt.motion.state(np.array([0.0]))
        jumps.append([float(np.abs(new[q] - old[q]).max()) for q in (1, 2, 3)])
        current = nxt
    played.append((t_now, current.trajectory()))
    # what the controller played: the rows of every plan in turn, as one trajectory
    cat = {name: np.concatenate([getattr(tr, name) for _, tr in played])
           for name in ("rho", "v", "a", "j", "pose", "det_a", "det_b", "mode")}
    t = np.concatenate([t0 + tr.t for t0, tr in played])
    traj = Trajectory(t, np.zeros(len(t), dtype=int), cat["mode"], cat["rho"], cat["v"], cat["a"], cat["j"],
                      cat["pose"], cat["det_a"], cat["det_b"])
    request = PlanRequest(Waypoint(2, start), goal_at(t_now), LIMITS)
    out = {"trajectory": traj, "request": request, "t": t, "rho": cat["rho"], "det_a": cat["det_a"],
           "det_b": cat["det_b"], "jumps": np.array(jumps), "latency": np.array(latency),
           "eps_a": margins.det_a[2], "eps_b": margins.det_b[2], "junctions": period * np.arange(1, replans + 1)}
    if plot is not None:
        _plot(out, plot)
    return out


def _plot(out: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(8, 8), constrained_layout=True)
    for i in range(3):
        ax[0].plot(out["t"], out["rho"][:, i], label=f"rho{i + 1}")
    for tj in out["junctions"]:
        ax[0].axvline(tj, color="0.85", lw=0.5, zorder=0)
    ax[0].set(xlabel="t (s)", ylabel="rho (u)", title="actuators (grey: a replan)")
    ax[0].legend(loc="center left", bbox_to_anchor=(1.0, 0.5))
    floor = 1e-18  # exact zeros on a log axis
    for q, name in enumerate(("rho", "v", "a")):
        ax[1].semilogy(out["junctions"], np.maximum(out["jumps"][:, q], floor), "o", ms=3,
                       label=f"|d{name}| (0 drawn at 1e-18)")
    ax[1].axhline(1e-9, color="k", ls="--", lw=0.8, label="1e-9")
    ax[1].set(xlabel="t (s)", ylabel="jump at the junction", title="continuity where plans meet")
    ax[1].legend(loc="center left", bbox_to_anchor=(1.0, 0.5))
    ax[2].semilogy(out["t"], np.abs(out["det_a"]), label="|det A|")
    ax[2].semilogy(out["t"], np.abs(out["det_b"]), label="|det B|")
    ax[2].axhline(out["eps_a"], color="C0", ls="--", lw=0.8, label="det A margin")
    ax[2].axhline(out["eps_b"], color="C1", ls="--", lw=0.8, label="det B margin")
    ax[2].set(xlabel="t (s)", ylabel="|det| (u^k)", title="singularity margins")
    ax[2].legend(loc="center left", bbox_to_anchor=(1.0, 0.5))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--replans", type=int, default=60)
    p.add_argument("--period", type=float, default=0.01, help="s of motion between replans")
    p.add_argument("--plot", type=Path, default=Path("replan_circle.png"))
    args = p.parse_args(argv)
    if args.replans < 1 or not args.period > 0:
        p.error("--replans must be >= 1 and --period > 0")
    out = run(args.replans, args.period, args.plot)
    j = out["jumps"].max(axis=0)
    print(f"largest jump at a junction: rho {j[0]:.3g}, v {j[1]:.3g}, a {j[2]:.3g}")
    print(f"smallest |det A| {np.abs(out['det_a']).min():.4g} (margin {out['eps_a']:.4g}), "
          f"|det B| {np.abs(out['det_b']).min():.4g} (margin {out['eps_b']:.4g})")
    lat = out["latency"] * 1e3
    print(f"replan latency: median {np.median(lat):.2f} ms, p90 {np.percentile(lat, 90):.2f} ms, "
          f"{len(lat)} replans")
    print(f"plot: {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
