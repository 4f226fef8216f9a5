"""`mmpr-view`: a planned trajectory (CSV) as a self-contained HTML playback and/or a GIF.

    mmpr-view TRAJ.csv [--scenario SCN.yaml] [-o robot.html] [--gif robot.gif] [--max-frames N]

The scenario gives the robot's dimensions and the margins drawn beside |det A| and |det B|
(default: the paper's robot and `planner.model.problem.Margins()`). Open `robot.html#t=1.25` to
show the instant t = 1.25 s. Exit status 0 on success, 2 on bad input (the message names the
argument or the CSV row); nothing is written unless every output could be made.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

PROG = "mmpr-view"


def _frames(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer between 2 and 2000, got {text!r}") from None
    if not 2 <= n <= 2000:
        raise argparse.ArgumentTypeError(f"must be an integer between 2 and 2000, got {text!r}")
    return n


def _suffixed(suffix: str):
    def parse(text: str) -> Path:
        p = Path(text)
        if p.suffix.lower() != suffix:
            raise argparse.ArgumentTypeError(f"must be a {suffix} file name, got {text!r}")
        return p
    return parse


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    ap.add_argument("trajectory", type=Path, metavar="TRAJ.csv", help="CSV written by mmpr-plan")
    ap.add_argument("--scenario", type=Path, metavar="SCN.yaml",
                    help="scenario the CSV was planned from (robot dimensions, margins)")
    ap.add_argument("-o", "--output", type=_suffixed(".html"), metavar="HTML",
                    help="HTML file to write")
    ap.add_argument("--gif", type=_suffixed(".gif"), metavar="GIF", help="GIF file to write")
    ap.add_argument("--max-frames", type=_frames, default=300,
                    help="most frames in the HTML (default 300; the GIF has at most 120)")
    return ap


def load_inputs(trajectory: Path, scenario: Path | None):
    """(Scene, Margins, title) of a CSV and an optional scenario; ValueError saying what is wrong."""
    from kinematics import Robot
    from planner.model.problem import Margins
    from planner.edge.writers import check_trajectory, read_csv

    from viewer.scene import Scene

    robot, margins, title, request = Robot(), Margins(), trajectory.stem, None
    if scenario is not None:
        from planner.edge.scenario import Scenario
        sc = Scenario.from_yaml(scenario)
        robot, request = sc.to_request()
        margins, title = request.margins, sc.display_name
    if not trajectory.is_file():
        raise ValueError(f"{trajectory}: no such file")
    try:
        traj = read_csv(trajectory)
    except ValueError as exc:
        raise ValueError(f"{trajectory}: {exc}" if str(trajectory) not in str(exc) else str(exc)) from None
    check_trajectory(traj)
    passes = ()
    if request is not None and request.passes_through:  # mark where the rows pass them
        from planner.checks.verification import trajectory_passes
        passes = tuple(p.t for p in trajectory_passes(robot, request, traj) if p.speed > 0 or p.acceleration > 0)
    paths = [p for _, p in request.paths()] if request is not None else []  # drawn where they run
    return Scene.from_trajectory(traj, robot, passes, paths), margins, title


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of `mmpr-view`; returns the exit status."""
    ap = build_parser()
    args = ap.parse_args(argv)
    if args.output is None and args.gif is None:
        ap.error("give -o HTML and/or --gif GIF")
    for opt, p in (("-o", args.output), ("--gif", args.gif)):
        if p is not None and not (p.parent if str(p.parent) else Path(".")).is_dir():
            ap.error(f"{opt}: directory {p.parent} does not exist")
    from planner.edge.writers import atomic_write_many, target_problem
    for opt, p in (("-o", args.output), ("--gif", args.gif)):
        problem = None if p is None else target_problem(p)  # a FIFO, /dev/null: never replaced
        if problem is not None:
            ap.error(f"{opt}: {p} {problem}")

    from viewer.gif import playback_gif_bytes
    from viewer.html import playback_html_bytes
    try:
        scene, margins, title = load_inputs(args.trajectory, args.scenario)
        files = []
        if args.output is not None:
            files.append((args.output, playback_html_bytes(scene, margins, title, args.max_frames)))
        if args.gif is not None:
            files.append((args.gif, playback_gif_bytes(scene, margins, title)))
        atomic_write_many(files)
    except (ValueError, OSError) as exc:
        ap.exit(2, f"{PROG}: error: {exc}\n")
    for path, _ in files:
        print(f"wrote {path}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
