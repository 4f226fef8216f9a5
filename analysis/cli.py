"""`mmpr-analyze`: the paper's joint-space, workspace and transition analysis as commands.

    mmpr-analyze joint-space --mode 2 [--model corrected|paper] [--n 1000] [--out FILE.png]
    mmpr-analyze workspace --mode 4 --working-mode 1,1,-1 [--model ...] [--n 1000] [--out ...]
    mmpr-analyze transitions [--working-mode 1,1,1] [--n 400] [--out FILE.png]
    mmpr-analyze report [--docs docs] [--n 1000]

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

from .variants import MODELS


def _mode(text: str) -> int:
    try:
        m = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be one of 1, 2, 3, 4, got {text!r}") from None
    if m not in (1, 2, 3, 4):
        raise argparse.ArgumentTypeError(f"must be one of 1, 2, 3, 4, got {text!r}")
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
    return p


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
    p = sub.add_parser("workspace", help="aspects of one working mode in the y = 0 slice")
    p.add_argument("--mode", type=_mode, required=True, help="operation mode 1-4")
    p.add_argument("--working-mode", type=_working_mode, default=(1, 1, 1),
                   help="sigma1,sigma2,sigma3 each +1/-1 (default 1,1,1)")
    common(p, 1000)
    p = sub.add_parser("transitions", help="aspect splits on the transition lines, reachable aspects")
    p.add_argument("--working-mode", type=_working_mode, default=(1, 1, 1),
                   help="sigma1,sigma2,sigma3 each +1/-1 (default 1,1,1)")
    common(p, 400)
    p = sub.add_parser("report", help="regenerate docs/paper_reproduction.md and docs/figures/")
    p.add_argument("--docs", type=Path, default=Path("docs"), help="docs directory (default ./docs)")
    p.add_argument("--n", type=_grid, default=1000, help="grid size of the timed maps (default 1000)")
    return ap


def _cmd_joint_space(a: argparse.Namespace) -> int:
    from .joint_space import joint_space_map
    from .plotting import save_joint_space_map

    j = joint_space_map(a.mode, a.n, model=a.model)
    out = a.out or Path(f"joint_space_mode{a.mode}_{a.model}.png")
    save_joint_space_map(j, out)
    print(f"mode {a.mode} joint space (rho1 = 0, {a.model} model, {a.n} x {a.n}): "
          f"{j.n_regions} regions, {j.n_holes} holes; {j.seconds:.2f} s")
    for k in range(1, j.n_regions + 1):
        print(f"  region {k}: {j.region_holes[k]} hole(s), DK solution counts {j.region_counts[k]}")
    print(f"wrote {out}")
    if a.json:
        print(json.dumps(j.summary()))
    return 0


def _cmd_workspace(a: argparse.Namespace) -> int:
    from .plotting import save_aspect_map
    from .workspace import aspect_map

    m = aspect_map(a.mode, a.working_mode, a.n, model=a.model)
    wm = ",".join(str(s) for s in a.working_mode)
    out = a.out or Path(f"workspace_mode{a.mode}_wm{wm.replace(',', '_').replace('-', 'm')}_{a.model}.png")
    save_aspect_map(m, out)
    print(f"mode {a.mode} workspace (y = 0, working mode {wm}, {a.model} model, {a.n} x {a.n}): "
          f"{m.n_aspects} aspects; {m.seconds:.2f} s")
    for k in range(m.n_aspects):
        print(f"  aspect {k + 1}: det A factor signs {m.aspect_signs[k]}, area {m.areas[k]:.4f}")
    print(f"wrote {out}")
    if a.json:
        print(json.dumps(m.summary()))
    return 0


def _cmd_transitions(a: argparse.Namespace) -> int:
    from .plotting import save_transition_figure
    from .query import cached_map
    from kinematics import as_mode

    from .transitions import TRANSITION_LINES, all_splits, reachable_aspects, split_markers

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
    maps = {m: cached_map(as_mode(m), wm, a.model, a.n) for m in (1, 2, 3, 4)}
    wm_s = ",".join(str(s) for s in wm)
    out = a.out or Path(f"transitions_wm{wm_s.replace(',', '_').replace('-', 'm')}_{a.model}.png")
    save_transition_figure(maps, reach, splits, out,
                           f"Transitions from the home pose, working mode ({wm_s}), {a.model} model")
    print(f"transitions (working mode {wm_s}, {a.model} model); {time.perf_counter() - t0:.2f} s")
    print("\n".join(lines))
    for m in (1, 2, 3, 4):
        print(f"  mode {m}: {reach['all'][m]} aspects, home in {reach['home'][m] or 'a singularity'}, "
              f"on the transition lines {reach['on_manifold'][m]}, reachable from home {reach['reachable'][m]}")
    print(f"wrote {out}")
    if a.json:
        print(json.dumps({"working_mode": list(wm), "model": a.model,
                          "reachable": reach["reachable"], "on_manifold": reach["on_manifold"],
                          "splits": {str(k): [p[:2] for p in v] for k, v in splits.items()}}))
    return 0


def _cmd_report(a: argparse.Namespace) -> int:
    from .report import write_report

    path = write_report(a.docs, n=a.n)
    print(f"wrote {path} and its figures in {Path(a.docs) / 'figures'}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of `mmpr-analyze`; returns the exit status (2 for bad arguments)."""
    ap = build_parser()
    args = ap.parse_args(argv)
    handler = {"joint-space": _cmd_joint_space, "workspace": _cmd_workspace,
               "transitions": _cmd_transitions, "report": _cmd_report}[args.command]
    try:
        return handler(args)
    except (ValueError, OSError) as exc:
        ap.exit(2, f"mmpr-analyze: error: {exc}\n")
    return 2


if __name__ == "__main__":
    sys.exit(main())
