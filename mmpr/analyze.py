"""`mmpr-analyze`: the paper's joint-space, workspace and transition analysis as commands.

    mmpr-analyze joint-space --mode 2 [--model corrected|paper] [--n 1000] [--out FILE.png]
                             [--robot d1=..,d2=.. | --scenario SCN.yaml]
    mmpr-analyze workspace --mode 4 --working-mode 1,1,-1 [--model ...] [--n 1000] [--out ...]
                           [--path TRAJ.csv] [--robot d1=..,d2=.. | --scenario SCN.yaml]
    mmpr-analyze transitions [--working-mode 1,1,1] [--n 400] [--out FILE.png]
    mmpr-analyze report [--docs docs] [--n 1000]
    mmpr-analyze atlas --mode 2 [--from home|POSE] [--grid 60x60] [--working-mode 1,1,1] [--y 0]
                       [-o DIR] [--scheduler ADDRESS | --workers N] [--chunk 16]

Each prints its counts (add --json for a machine-readable line) and writes a PNG map.
Bad arguments give a message naming the argument and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Sequence

from analysis._words import plural
from analysis.variants import MODELS
from kinematics import MODE_NUMBERS
from planner.edge.addresses import scheduler_argument

MODE_LIST = ", ".join(map(str, MODE_NUMBERS))


def _mode(text: str) -> int:
    try:
        m = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be one of {MODE_LIST}, got {text!r}") from None
    if m not in MODE_NUMBERS:
        raise argparse.ArgumentTypeError(f"must be one of {MODE_LIST}, got {text!r}")
    return m


def _working_mode(text: str) -> tuple[int, int, int]:
    parts = [p.strip() for p in text.split(",")]
    try:
        vals = tuple(int(p) for p in parts)
    except ValueError:
        vals = ()
    if len(vals) != 3 or any(v not in (1, -1) for v in vals):
        raise argparse.ArgumentTypeError(f"must be three comma-separated +1/-1 values such as 1,1,-1, got {text!r}")
    return vals  # type: ignore[return-value]


def _grid(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer between 16 and 4000, got {text!r}") from None
    if not 16 <= n <= 4000:
        raise argparse.ArgumentTypeError(f"must be an integer between 16 and 4000, got {text!r}")
    return n


def _png(text: str) -> Path:
    p = Path(text)
    if p.suffix.lower() != ".png":
        raise argparse.ArgumentTypeError(f"must be a .png file name, got {text!r}")
    from planner.edge.writers import target_problem
    problem = target_problem(p)  # a FIFO, /dev/null: refused, never written into or replaced
    if problem is not None:
        raise argparse.ArgumentTypeError(f"{text} {problem}")
    return p


def _atlas_grid(text: str) -> tuple[int, int]:
    parts = text.lower().split("x")
    try:
        vals = tuple(int(p) for p in parts)
    except ValueError:
        vals = ()
    if len(vals) == 1:
        vals = vals * 2
    if len(vals) != 2 or not all(2 <= n <= 1000 for n in vals):
        raise argparse.ArgumentTypeError(f"must be N or N0xN1 with 2..1000 cells per axis, got {text!r}")
    return vals  # type: ignore[return-value]


def _floats(count: int, what: str):
    def parse(text: str) -> tuple[float, ...]:
        try:
            vals = tuple(float(p) for p in text.split(","))
        except ValueError:
            vals = ()
        if len(vals) != count or not all(v == v and abs(v) != float("inf") for v in vals):
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
        return vals
    return parse


def _start(text: str) -> tuple[int | None, tuple[float, float, float] | None]:
    """'home' -> (None, None); 'a,b,c' -> (None, pose); 'M:a,b,c' -> (M, pose)."""
    if text.strip().lower() == "home":
        return None, None
    mode, _, rest = text.rpartition(":")
    m = _mode(mode) if mode else None
    return m, _floats(3, "home, three comma-separated pose values, or MODE:a,b,c")(rest)


def _positive(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return n


ROBOT_KEYS = ("d1", "d2", "d3", "d4", "l")


def _robot(text: str):
    """`d1=0.6,d2=1.2,...` -> Robot (keys not given keep the paper's values)."""
    from kinematics import Robot

    values: dict[str, float] = {}
    for part in (p.strip() for p in text.split(",") if p.strip()):
        key, eq, value = part.partition("=")
        key = key.strip()
        if not eq:
            raise argparse.ArgumentTypeError(f"expected KEY=VALUE pairs such as d1=0.6,l=1.1, got {part!r}")
        if key not in ROBOT_KEYS:
            raise argparse.ArgumentTypeError(f"unknown key {key!r} (use {', '.join(ROBOT_KEYS)})")
        if key in values:
            raise argparse.ArgumentTypeError(f"{key} given twice")
        try:
            values[key] = float(value)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{key}: must be a number, got {value.strip()!r}") from None
    if not values:
        raise argparse.ArgumentTypeError("give at least one of " + ", ".join(f"{k}=..." for k in ROBOT_KEYS))
    try:
        return Robot(**values)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _robot_options(p: argparse.ArgumentParser) -> None:
    g = p.add_mutually_exclusive_group()
    g.add_argument("--robot", type=_robot, default=None, metavar="d1=..,d2=..",
                   help="another robot: any of d1, d2, d3, d4, l (others keep the paper's values)")
    g.add_argument("--scenario", type=Path, default=None, metavar="SCN.yaml",
                   help="the robot of a scenario file")


def _robot_of(a: argparse.Namespace):
    """The robot chosen with --robot / --scenario, or None (the --model's)."""
    robot = a.robot
    if a.scenario is not None:
        from planner.edge.scenario import Scenario
        robot = Scenario.from_yaml(a.scenario).to_request()[0]
    if robot is not None and a.model != "corrected":
        raise ValueError(f"--model {a.model}: the paper variant is the paper's robot; it cannot be "
                         "combined with --robot or --scenario")
    return robot


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="mmpr-analyze", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def common(p: argparse.ArgumentParser, n_default: int) -> None:
        p.add_argument("--model", choices=MODELS, default="corrected",
                       help="corrected geometry (default) or the paper's printed variant")
        p.add_argument("--n", type=_grid, default=n_default, help=f"grid size per axis (default {n_default})")
        p.add_argument("--out", type=_png, default=None, help="PNG file to write")
        p.add_argument("--json", action="store_true", help="also print the counts as one JSON line")

    p = sub.add_parser("joint-space", help="DK solution count over (rho2, rho3) at rho1 = 0")
    p.add_argument("--mode", type=_mode, required=True, help="operation mode 1-4")
    common(p, 1000)
    _robot_options(p)
    p = sub.add_parser("workspace", help="aspects of one working mode in the y = 0 slice")
    p.add_argument("--mode", type=_mode, required=True, help="operation mode 1-4")
    p.add_argument("--working-mode", type=_working_mode, default=None,
                   help="sigma1,sigma2,sigma3 each +1/-1 (default: the path's, else 1,1,1)")
    p.add_argument("--path", type=Path, default=None, metavar="TRAJ.csv",
                   help="draw a planned path (mmpr-plan's CSV): each of its segments in --mode, "
                        "in the slice at the path's own y (the same picture at every y)")
    common(p, 1000)
    _robot_options(p)
    p = sub.add_parser("transitions", help="aspect splits on the transition lines, reachable aspects")
    p.add_argument("--working-mode", type=_working_mode, default=(1, 1, 1),
                   help="sigma1,sigma2,sigma3 each +1/-1 (default 1,1,1)")
    common(p, 400)
    p = sub.add_parser("report", help="regenerate docs/paper_reproduction.md and docs/figures/")
    p.add_argument("--docs", type=Path, default=Path("docs"), help="docs directory (default ./docs)")
    p.add_argument("--n", type=_grid, default=1000, help="grid size of the timed maps (default 1000)")
    p = sub.add_parser("atlas", help="plan from a start to every pose of a mode's slice (reach atlas)")
    p.add_argument("--mode", type=_mode, required=True, help="operation mode 1-4 of the goals")
    p.add_argument("--from", dest="start", type=_start, default=(None, None), metavar="home|POSE",
                   help="start: home (default), a pose a,b,c of --mode, or MODE:a,b,c")
    p.add_argument("--grid", type=_atlas_grid, default=(60, 60), metavar="N0xN1",
                   help="cells along the slice's two axes (default 60x60)")
    p.add_argument("--working-mode", type=_working_mode, default=(1, 1, 1),
                   help="sigma1,sigma2,sigma3 each +1/-1 (default 1,1,1)")
    p.add_argument("--y", type=_floats(1, "a finite number"), default=(0.0,), help="height y of the goals (default 0)")
    p.add_argument("--policy", choices=("home", "manifold"), default="home",
                   help="mode-switch policy (default home)")
    p.add_argument("--limits", type=_floats(3, "three numbers V,A,J"), default=(1.0, 5.0, 50.0),
                   metavar="V,A,J", help="max velocity, acceleration, jerk of every actuator (default 1,5,50)")
    p.add_argument("-o", "--out-dir", type=Path, default=Path("."), metavar="DIR",
                   help="directory of the CSV, the PNG and the resumable parts (default .)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS", type=scheduler_argument,
                   help="Dask scheduler of a running cluster (default: a local cluster)")
    p.add_argument("--workers", type=_positive, default=None, metavar="N",
                   help="worker processes of the local cluster (default: all cores)")
    p.add_argument("--chunk", type=_positive, default=16, metavar="K", help="poses per task (default 16)")
    p.add_argument("--json", action="store_true", help="also print the summary as one JSON line")
    return ap


def _cmd_joint_space(a: argparse.Namespace) -> int:
    from analysis.joint_space import joint_space_map
    from analysis.plotting import save_joint_space_map

    j = joint_space_map(a.mode, a.n, model=a.model, robot=_robot_of(a))
    out = a.out or Path(f"joint_space_mode{a.mode}_{j.model}.png")
    save_joint_space_map(j, out)
    print(f"mode {a.mode} joint space (rho1 = 0, {j.model} model, {a.n} x {a.n}): "
          f"{plural(j.n_regions, 'region')}, {plural(j.n_holes, 'hole')}; {j.seconds:.2f} s")
    for k in range(1, j.n_regions + 1):
        print(f"  region {k}: {plural(j.region_holes[k], 'hole')}, DK solution counts {j.region_counts[k]}")
    print(f"wrote {out}")
    if a.json:
        print(json.dumps(j.summary()))
    return 0


def _cmd_workspace(a: argparse.Namespace) -> int:
    from analysis.plotting import save_aspect_map
    from analysis.variants import robot_for
    from analysis.workspace import aspect_map

    robot = _robot_of(a)
    segments = _path_segments(a.path, robot or robot_for(a.mode, a.model), a.mode) if a.path else []
    working_mode = a.working_mode
    if segments:
        path_wm = segments[0].working_mode
        if working_mode is not None and tuple(working_mode) != path_wm:
            raise ValueError(f"--working-mode {','.join(map(str, working_mode))}: the path is in "
                             f"working mode {','.join(map(str, path_wm))}")
        working_mode = path_wm
    working_mode = working_mode or (1, 1, 1)
    m = aspect_map(a.mode, working_mode, a.n, model=a.model, robot=robot)
    wm = ",".join(str(s) for s in working_mode)
    out = a.out or Path(f"workspace_mode{a.mode}_wm{wm.replace(',', '_').replace('-', 'm')}_{m.model}.png")
    paths = [(s.u, s.v, f"segment {s.segment}: aspect {' -> '.join(s.aspects())}") for s in segments]
    title = None
    if segments:
        title = (f"Mode {a.mode}, working mode ({wm}), {m.model} model: {plural(m.n_aspects, 'aspect')}; "
                 f"{a.path.name}, the slice at the path's y")
    save_aspect_map(m, out, title=title, paths=paths)
    print(f"mode {a.mode} workspace (y = 0, working mode {wm}, {m.model} model, {a.n} x {a.n}): "
          f"{plural(m.n_aspects, 'aspect')}; {m.seconds:.2f} s")
    for k in range(m.n_aspects):
        print(f"  aspect {k + 1}: det A factor signs {m.aspect_signs[k]}, area {m.areas[k]:.4f}")
    for s in segments:
        print(f"  path segment {s.segment}: det A factor signs {' -> '.join(s.aspects())}")
    print(f"wrote {out}")
    if a.json:
        print(json.dumps(m.summary()))
    return 0


def _path_segments(path: Path, robot, mode: int):
    """The CSV's segments in `mode`'s slice (`analysis.path_overlay`); ValueError naming the file."""
    from planner.edge.writers import read_csv

    from analysis.path_overlay import path_in_slice

    if not path.is_file():
        raise ValueError(f"--path: {path}: no such file")
    try:
        traj = read_csv(path)
    except ValueError as exc:
        raise ValueError(f"--path: {path}: {exc}") from None
    return path_in_slice(robot, mode, traj.segment, traj.mode, traj.rho, traj.pose)


def _cmd_transitions(a: argparse.Namespace) -> int:
    from analysis.plotting import save_transition_figure
    from analysis.query import cached_map
    from kinematics import as_mode

    from analysis.transitions import TRANSITION_LINES, all_splits, reachable_aspects, split_markers

    wm = a.working_mode
    t0 = time.perf_counter()
    reach = reachable_aspects(wm, a.model, resolution=a.n)
    sp_all = all_splits(wm, a.model)
    splits = split_markers(sp_all)
    lines = []
    for m, o, held in TRANSITION_LINES:
        sp = [s for s in sp_all if (s.mode, s.other) == (m, o)]
        vals = ", ".join(f"{s.coordinate} = {s.value:.12f} (factor {s.factor + 1})" for s in sp) or "none"
        lines.append(f"  mode {m} line {held} = 0 (to mode {o}): splits {vals}")
    maps = {m: cached_map(as_mode(m), wm, a.model, a.n) for m in MODE_NUMBERS}
    wm_s = ",".join(str(s) for s in wm)
    out = a.out or Path(f"transitions_wm{wm_s.replace(',', '_').replace('-', 'm')}_{a.model}.png")
    save_transition_figure(maps, reach, splits, out,
                           f"Transitions from the home pose, working mode ({wm_s}), {a.model} model")
    print(f"transitions (working mode {wm_s}, {a.model} model); {time.perf_counter() - t0:.2f} s")
    print("\n".join(lines))
    for m in MODE_NUMBERS:
        print(f"  mode {m}: {plural(reach['all'][m], 'aspect')}, home in {reach['home'][m] or 'a singularity'}, "
              f"on the transition lines {reach['on_manifold'][m]}, reachable from home {reach['reachable'][m]}")
    print(f"wrote {out}")
    if a.json:
        print(json.dumps({"working_mode": list(wm), "model": a.model,
                          "reachable": reach["reachable"], "on_manifold": reach["on_manifold"],
                          "splits": {str(k): [p[:2] for p in v] for k, v in splits.items()}}))
    return 0


def _cmd_report(a: argparse.Namespace) -> int:
    from analysis.report import write_report

    path = write_report(a.docs, n=a.n)
    print(f"wrote {path} and its figures in {Path(a.docs) / 'figures'}")
    return 0


def _cmd_atlas(a: argparse.Namespace) -> int:
    import numpy as np

    from kinematics import Robot
    from planner import Limits, Waypoint
    from planner.edge.executor import Executor
    from planner.edge.writers import atomic_write_many

    from analysis._words import plural
    from analysis.atlas import CAUSES, AtlasSpec, PartsDir, csv_bytes, run_atlas
    from analysis.atlas_plot import atlas_png_bytes
    from analysis.query import cached_map

    robot = Robot()
    start_mode, start_pose = a.start
    start_mode = start_mode or a.mode
    if start_pose is None:
        start_pose = robot.home_pose(start_mode)
    spec = AtlasSpec(a.mode, Waypoint(start_mode, start_pose), grid=a.grid,
                     working_mode=a.working_mode, y=a.y[0], limits=Limits(*a.limits),
                     policy=a.policy, chunk=a.chunk, robot=robot)
    spec.check_start()
    executor = Executor(workers=a.workers, scheduler=a.scheduler)
    out = a.out_dir
    if out.exists() and not out.is_dir():
        raise ValueError(f"-o: {out} is a file, not a directory")
    parts = out / f"{spec.stem}.parts"
    try:
        with executor as ex:  # connected: only now is anything created
            out.mkdir(parents=True, exist_ok=True)
            atlas = run_atlas(spec, parts, ex)
    except KeyboardInterrupt:
        sys.stderr.write(f"mmpr-analyze: interrupted; the finished chunks are in {parts}: run the "
                         f"same command again to resume\n")
        return 130
    except RuntimeError as exc:
        sys.stderr.write(f"mmpr-analyze: error: {exc}\n")
        return 1
    csv_path, png_path = out / f"{spec.stem}.csv", out / f"{spec.stem}.png"
    amap = cached_map(spec.mode, spec.working_mode, "corrected", 400)
    atomic_write_many([(csv_path, csv_bytes(atlas)), (png_path, atlas_png_bytes(atlas, amap))])
    PartsDir(parts, spec.params()).remove()
    s = atlas.summary()
    wm = ",".join(str(x) for x in spec.working_mode)
    print(f"atlas mode {int(spec.mode)} from {spec.start_text()} (working mode {wm}, {spec.policy} "
          f"policy), {spec.grid[0]} x {spec.grid[1]} grid over {' x '.join(spec.axes)} at y = {spec.y:g}: "
          f"{spec.n} poses")
    for c, n in s["counts"].items():
        if n:
            print(f"  {c:<8} {n:6d}  {CAUSES[c]}")
    if "duration_min" in s:
        print(f"  duration of the reached poses: min {s['duration_min']:.3f} s, median "
              f"{s['duration_median']:.3f} s, max {s['duration_max']:.3f} s; routes "
              + ", ".join(f"{r}: {n}" for r, n in sorted(s["routes"].items())))
        print(f"  min margin along the motions: |det A| {s['min_margin_a']:.2f} x, |det B| "
              f"{s['min_margin_b']:.2f} x the margin")
    rate = spec.n / atlas.wall if atlas.planned == spec.n_chunks and atlas.wall > 0 else float("nan")
    print(f"  {plural(atlas.planned, 'chunk')} of {spec.chunk} planned ({atlas.resumed} resumed) on "
          f"{plural(atlas.workers, 'worker')} in {atlas.wall:.1f} s"
          + (f" ({rate:.1f} plans/s)" if rate == rate else "")
          + (f"; planning time of a reached pose: median {1e3 * float(np.median(reached)):.0f} ms"
             if len(reached := atlas.table["plan_s"][atlas.table["reachable"] == 1]) else ""))
    print(f"wrote {csv_path} and {png_path}")
    if a.json:
        print(json.dumps(s))
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of `mmpr-analyze`; returns the exit status (2 for bad arguments)."""
    ap = build_parser()
    args = ap.parse_args(argv)
    handler = {"joint-space": _cmd_joint_space, "workspace": _cmd_workspace,
               "transitions": _cmd_transitions, "report": _cmd_report,
               "atlas": _cmd_atlas}[args.command]
    try:
        return handler(args)
    except (ValueError, OSError) as exc:
        ap.exit(2, f"mmpr-analyze: error: {exc}\n")
    return 2


if __name__ == "__main__":
    sys.exit(main())
