"""`mmpr-sim`: play a trajectory CSV on a MuJoCo model of the scenario's robot.

    mmpr-sim SCENARIO.yaml TRAJ.csv [--mjcf OUT.xml] [--report OUT.json] [--view OUT.html]
             [--tolerance TOL] [--timestep S] [--bandwidth HZ]

Exit status: 0 the simulated platform stays within the tolerance of the CSV's pose (and the
legs close, and no force exceeds limits.max_force); 1 it does not, one line per failure on
stdout naming the time and the coordinate (leg, actuator); 2 bad input (usage, the scenario,
the CSV, an output that is not a regular file). The model and the playback: `sim`
(docs/simulation.md). mujoco is imported only here and in `sim.playback`.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Sequence

from planner.edge.csv_file import CsvError, read_csv_file
from planner.edge.scenario import Scenario, ScenarioError
from planner.edge.writers import OutputTargetError, atomic_write_many, target_problem
from sim.model import Inertia, Servo
from sim.playback import DEFAULT_TIMESTEP, DEFAULT_TOLERANCE

PROG = "mmpr-sim"
EXIT_OK, EXIT_FAILED, EXIT_INVALID = 0, 1, 2


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be positive and finite, got {text!r}")
    return value


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=PROG, description="Play a trajectory CSV on a MuJoCo model of the scenario's robot (closed "
                               "chains, the modes' locks switched at the CSV's mode changes) and compare.",
        epilog="Exit status: 0 within the tolerance; 1 not (the time and the coordinate on stdout); "
               "2 bad input.")
    p.add_argument("scenario", type=Path, metavar="SCENARIO.yaml")
    p.add_argument("trajectory", type=Path, metavar="TRAJ.csv")
    p.add_argument("--mjcf", type=Path, metavar="OUT.xml",
                   help="also write the MuJoCo model (MJCF), its first row assembled as keyframe 'start'")
    p.add_argument("--report", type=Path, metavar="OUT.json",
                   help="also write the measurements: deviations, closure, peak forces per segment")
    p.add_argument("--view", type=Path, metavar="OUT.html",
                   help="also write the playback page of mmpr-view of the simulated robot (its "
                        "simulated sliders and platform points)")
    p.add_argument("--tolerance", type=_positive, default=DEFAULT_TOLERANCE, metavar="TOL",
                   help=f"largest deviation, a fraction of the leg length l (angles: what moves the "
                        f"platform's points by as much); default {DEFAULT_TOLERANCE:g}")
    p.add_argument("--timestep", type=_positive, default=DEFAULT_TIMESTEP, metavar="S",
                   help=f"largest simulation step, s (default {DEFAULT_TIMESTEP:g})")
    p.add_argument("--bandwidth", type=_positive, default=Servo().bandwidth, metavar="HZ",
                   help=f"the position servos' bandwidth, Hz (default {Servo().bandwidth:g})")
    return p


def _inertia(scenario: Scenario) -> Inertia:
    spec = scenario.robot.inertia
    if spec is None:
        return Inertia()
    return Inertia(spec.platform_mass, spec.leg_mass, spec.slider_mass, spec.platform_inertia, spec.gravity)


def main(argv: Sequence[str] | None = None) -> int:
    p = build_parser()
    try:
        args = p.parse_args(None if argv is None else list(argv))
    except SystemExit as exc:
        return EXIT_OK if exc.code in (0, None) else EXIT_INVALID
    seen = {args.scenario.resolve(): "the scenario", args.trajectory.resolve(): "the trajectory CSV"}
    for option, path in (("--mjcf", args.mjcf), ("--report", args.report), ("--view", args.view)):
        if path is None:
            continue
        if path.resolve() in seen:
            sys.stderr.write(f"{PROG}: {option}: {path} is {seen[path.resolve()]}; not replacing it\n")
            return EXIT_INVALID
        seen[path.resolve()] = f"the {option} output"
        problem = target_problem(path)
        if problem is None and not path.parent.is_dir():
            problem = f"its directory {path.parent} does not exist"
        if problem is not None:
            sys.stderr.write(f"{PROG}: {option}: {path} {problem}\n")
            return EXIT_INVALID
    try:
        scenario = Scenario.from_yaml(args.scenario)
        robot, request = scenario.to_request()
        found = read_csv_file(args.trajectory)
    except ScenarioError as exc:
        for line in exc.lines():
            sys.stderr.write(f"{PROG}: {args.scenario}: {line}\n")
        return EXIT_INVALID
    except CsvError as exc:
        sys.stderr.write(f"{PROG}: {exc}\n")
        return EXIT_INVALID
    if found.problems:
        sys.stderr.write(f"{PROG}: {args.trajectory}: {found.problems[0]}\n")
        return EXIT_INVALID
    traj = found.trajectory
    from sim.playback import mjcf_for, play  # noqa: PLC0415 (mujoco: after the cheap checks)

    servo = Servo(bandwidth=args.bandwidth)
    inertia = _inertia(scenario)
    try:
        result = play(robot, traj, scenario.working_mode, inertia=inertia, servo=servo,
                      tolerance=args.tolerance, max_force=scenario.limits.max_force,
                      timestep=args.timestep, unit=scenario.robot.unit)
        files = []
        if args.mjcf is not None:
            xml, _ = mjcf_for(robot, traj, scenario.working_mode, inertia=inertia, servo=servo,
                              timestep=args.timestep)
            files.append((args.mjcf, xml.encode()))
    except ValueError as exc:  # rows that cannot be played: time not increasing, no rows
        sys.stderr.write(f"{PROG}: {args.trajectory}: {exc}\n")
        return EXIT_INVALID
    if args.report is not None:
        files.append((args.report, (json.dumps(result.report(), indent=2) + "\n").encode()))
    if args.view is not None:
        from dataclasses import replace  # noqa: PLC0415

        from viewer.html import playback_html_bytes  # noqa: PLC0415
        from viewer.scene import Scene  # noqa: PLC0415
        try:
            planned = Scene.from_trajectory(traj, robot)  # the rows' times, modes, dwells, det A, det B
        except ValueError as exc:  # a CSV of another robot: its legs are not this robot's
            sys.stderr.write(f"{PROG}: --view: {exc}\n")
            return EXIT_INVALID
        B, C = result.points
        scene = replace(planned, B=B, C=C)
        files.append((args.view, playback_html_bytes(scene, request.margins.resolve(robot),
                                                     f"{scenario.display_name} (simulated)")))
    try:
        atomic_write_many(files)
    except OutputTargetError as exc:
        sys.stderr.write(f"{PROG}: {exc}\n")
        return EXIT_INVALID
    except OSError as exc:
        sys.stderr.write(f"{PROG}: cannot write: {exc}\n")
        return EXIT_INVALID
    coord, t, value = result.worst
    u = "rad" if coord.split(" ")[0] in ("alpha", "rotation") else scenario.robot.unit
    peaks = [max(f["peak"][i] for f in result.forces) for i in range(3)]
    summary = (f"largest pose deviation {value:.3g} {u} ({coord}, t = {t:.6f} s); largest leg closure "
               f"error {max(c for c, _ in result.closure):.3g} {scenario.robot.unit}; peak forces "
               + ", ".join(f"{f:.4g}" for f in peaks) + f" kg {scenario.robot.unit}/s^2")
    if not result.ok:
        _emit([f.line() for f in result.failures] + [f"failed (tolerance {args.tolerance:g} l): {summary}"])
        return EXIT_FAILED
    _emit([f"ok: {result.rows} rows, {result.steps} steps of at most {args.timestep:g} s; {summary}"]
          + [f"  segment {f['segment']} (mode {f['mode']}, {f['t_start']:.3f} to {f['t_end']:.3f} s): peak "
             "forces " + ", ".join(f"{v:.4g}" for v in f["peak"]) + f" kg {scenario.robot.unit}/s^2"
             for f in result.forces])
    return EXIT_OK


def _emit(lines: list[str]) -> None:
    """The lines on stdout; a reader that went away (`| head -1`) is no error of ours."""
    import os  # noqa: PLC0415
    try:
        sys.stdout.write("\n".join(lines) + "\n")
        sys.stdout.flush()
    except BrokenPipeError:
        # Python's advice: point stdout at devnull so the flush at exit raises nothing
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
