"""`mmpr-analyze report`: regenerate docs/paper_reproduction.md and docs/figures/*.png."""

from __future__ import annotations

import math
import platform
import time
from pathlib import Path

import numpy as np

from kinematics import WORKING_MODES, Mode

from .joint_space import joint_space_map
from .plotting import save_aspect_map, save_joint_space_map, save_transition_figure
from .query import cached_map
from .transitions import (PAPER_SPLITS, all_splits, closed_form_split, reachable_aspects, reachable_interval, split_markers)
from .variants import robot_for
from .workspace import aspect_map

WM_SHOW = ((1, 1, 1), (1, 1, -1))
"""Working modes drawn in the figures (sigma2 = sigma3 and sigma2 != sigma3)."""


def _wm(wm) -> str:
    return "(" + ",".join(f"{s:+d}" for s in wm) + ")"


def _wm_file(wm) -> str:
    return "_".join(("p" if s > 0 else "m") + "1" for s in wm)


def _groups(counts: dict[tuple[int, int, int], object]) -> str:
    """'3 for (+1,+1,+1), (-1,-1,-1); 4 for ...' grouping working modes by value."""
    by: dict[str, list] = {}
    for wm, v in counts.items():
        by.setdefault(str(v), []).append(wm)
    return "; ".join(f"**{v}** for {', '.join(_wm(w) for w in wms)}" for v, wms in by.items())


def write_report(docs: str | Path = "docs", n: int = 1000) -> Path:
    """Compute every quantity, write the figures and the markdown; returns the .md path."""
    docs = Path(docs)
    figs = docs / "figures"
    figs.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    timings: list[tuple[str, str, float]] = []
    figures: list[tuple[str, str]] = []

    # -- joint space ---------------------------------------------------------------------------
    js: dict[tuple[int, str, int], object] = {}
    for model in ("corrected", "paper"):
        for m in (1, 2, 3, 4):
            for res in (n // 2, n):
                if model == "paper" and m in (2, 3):
                    continue
                j = joint_space_map(m, res, model=model)
                js[(m, model, res)] = j
                if res == n:
                    timings.append((f"joint space, mode {m}, {model}", f"{res} x {res}", j.seconds))
                    f = figs / f"joint_space_mode{m}_{model}.png"
                    save_joint_space_map(j, f)
                    figures.append((str(f.relative_to(docs)), f"Joint space of mode {m}, slice rho1 = 0, {model} model"))

    # -- workspace aspects ---------------------------------------------------------------------
    counts: dict[tuple[int, str, int], dict] = {}
    unmerged: dict[tuple[int, str], dict] = {}
    for model in ("corrected", "paper"):
        for m in (1, 2, 3, 4):
            for res in (400, 800):
                counts[(m, model, res)] = {wm: aspect_map(m, wm, res, model=model).n_aspects
                                           for wm in WORKING_MODES}
            unmerged[(m, model)] = {wm: aspect_map(m, wm, 800, model=model, merge_seam=False).n_aspects
                                    for wm in WORKING_MODES}
    for model, m, wm in [("corrected", m, wm) for m in (1, 2, 3, 4) for wm in WM_SHOW] + [("paper", 4, (1, 1, -1)), ("paper", 1, (1, 1, -1))]:
        a = aspect_map(m, wm, n, model=model)
        timings.append((f"workspace, mode {m}, {_wm(wm)}, {model}", f"{n} x {n}", a.seconds))
        f = figs / f"workspace_mode{m}_wm_{_wm_file(wm)}_{model}.png"
        save_aspect_map(a, f)
        figures.append((str(f.relative_to(docs)), f"Aspects of mode {m}, working mode {_wm(wm)}, {model} model"))

    # -- transitions ---------------------------------------------------------------------------
    splits = {(wm, model): all_splits(wm, model) for wm in WORKING_MODES for model in ("corrected", "paper")}
    reach = {wm: reachable_aspects(wm, "corrected") for wm in WORKING_MODES}
    for wm in WM_SHOW:
        t0 = time.perf_counter()
        maps = {m: cached_map(Mode(m), wm, "corrected", 400) for m in (1, 2, 3, 4)}
        f = figs / f"transitions_wm_{_wm_file(wm)}_corrected.png"
        save_transition_figure(maps, reach[wm], split_markers(splits[(wm, "corrected")]), f,
                               f"Transitions from the home pose, working mode {_wm(wm)}, corrected model")
        timings.append((f"transition figure {_wm(wm)}", "4 x 400 x 400", time.perf_counter() - t0))
        figures.append((str(f.relative_to(docs)), f"Transitions, working mode {_wm(wm)} (hatched: not reachable from home)"))

    def split_of(m: int, wm, model: str) -> list[float]:
        return [s.value for s in splits[(wm, model)] if s.mode == m and s.other == 1]

    x_paper = PAPER_SPLITS[2][1]
    z_paper = PAPER_SPLITS[4][1]
    z_corr = 16 * math.sqrt(391) / 9 - 1564 / 45
    wm_s = (1, 1, 1)
    wm_o = (1, 1, -1)
    m2_s = split_of(2, wm_s, "corrected")
    m4_o = split_of(4, wm_o, "corrected")
    m4_o_p = split_of(4, wm_o, "paper")
    m1x_o = [s.value for s in splits[(wm_o, "corrected")] if (s.mode, s.other) == (1, 4)]

    def jsrow(m: int, model: str) -> str:
        a, b = js[(m, model, n // 2)], js[(m, model, n)]
        fmt = lambda j: (f"{j.n_regions} regions, holes per region {[j.region_holes[k] for k in range(1, j.n_regions + 1)]}, "
                         f"solution counts {[j.region_counts[k] for k in range(1, j.n_regions + 1)]}")
        same = a.summary()["holes_per_region"] == b.summary()["holes_per_region"] and a.n_regions == b.n_regions
        return fmt(b) + ("" if same else f" (at {n // 2}: {fmt(a)})")

    c = lambda m, model: counts[(m, model, 800)]
    stable = all(counts[(m, mo, 400)] == counts[(m, mo, 800)] for m in (1, 2, 3, 4) for mo in ("corrected", "paper"))

    # ranges on the transition lines (T5)
    rng = {}
    for m, o in ((1, 2), (1, 4), (2, 1), (3, 1), (4, 1)):
        rng[(m, o)] = reachable_interval(robot_for(m, "corrected"), m, o)

    L: list[str] = []
    w = L.append
    w("# Paper reproduction: joint space, workspace aspects, transitions")
    w("")
    w("Generated by `mmpr-analyze report` (do not edit by hand; rerun it). Paper: Sec. 3.2 "
      "(direct kinematics, joint-space slice rho1 = 0) and Sec. 5 (workspace aspects, transitions).")
    w("")
    w("**Models.** *corrected* = `kinematics.Robot()` (every equation derived from the geometry "
      "with the paper's dimensions). *paper* = the model the paper must have used where its numbers "
      "do not follow from the corrected one (`analysis.variants`, selectable with `--model paper`, "
      "for this comparison only): mode 1 = printed Eq. (c1) with (z - 7/10)^2, i.e. `Robot(d2=0.9)`; "
      "mode 4 = the printed mode-4 IK, whose discriminants are the constraints of legs with guides at "
      "x = -1/2, 1/10, 1/4 instead of -1/4, 3/20, 0 (`PrintedMode4Geometry`); modes 2, 3 = corrected "
      "(their printed equations agree with the geometry).")
    w("")
    w("**Method.** Joint space: number of real DK solutions (`Robot.dk_count`) on an n x n grid of "
      "(rho2, rho3) in [-2.3, 2.3]^2 at rho1 = 0; regions = 8-connected components of {>= 1 solution}, "
      "holes = bounded 4-connected components of the complement. Workspace: y = 0 slice (mode 1 (x, z), "
      "modes 2, 3 (x, alpha), mode 4 (z, alpha)); for one working mode rho = IK(pose, sigma); aspects = "
      "4-connected components of reachable cells with one sign pattern of the det A factors, merged "
      "across alpha = +-pi; components under 0.1 % of the workspace's cells are grid slivers along a "
      "boundary and dropped. Splits: sign changes of a det A factor along the transition lines, by "
      "Brent's method (xtol 1e-15), checked against closed forms (collinearity of P and two guide "
      "points; `analysis.transitions`). Reachable aspects: graph closure from the home pose, switching "
      "modes at the home pose and on the transition lines (z = 0 in mode 1 <-> alpha = 0 in modes 2, 3; "
      "x = 0 in mode 1 <-> alpha = 0 in mode 4), never crossing det A = 0.")
    w("")
    w("The paper studies \"the working modes depicted in Fig. 1\" (figure missing). The sign of "
      "sigma matters, so every count is given for all 8 working modes; no single working mode "
      "reproduces all of the paper's claims (see T2/T3).")
    w("")
    w("## Claims")
    w("")
    w("| # | Paper claim | Paper | Ours (corrected) | Paper variant | Verdict |")
    w("|---|---|---|---|---|---|")
    w(f"| J1 | Mode 1 joint space | 1 region, 2 solutions | {jsrow(1, 'corrected')} | {jsrow(1, 'paper')} | agree |")
    w(f"| J2 | Mode 2 joint space | 4 regions, two with one hole, 2 or 4 solutions | {jsrow(2, 'corrected')} | = corrected | agree |")
    w(f"| J3 | Mode 3 joint space | 4 regions: two with 2 or 4 solutions, two with only 2 | {jsrow(3, 'corrected')} | = corrected | agree |")
    j4 = js[(4, "corrected", n)]
    w(f"| J4 | Mode 4 joint space | 2 regions with one hole (each), 2 or 4 solutions | {jsrow(4, 'corrected')} | {jsrow(4, 'paper')} | "
      f"explained: in the corrected model the two loop-shaped sheets (disjoint in the printed variant) overlap, so they form {j4.n_regions} region with {j4.n_holes} holes; "
      "with the printed mode-4 IK they are disjoint: 2 regions, one hole each |")
    w("| J5 | Except in mode 1 the joint-space regions are not connected | modes 2-4 disconnected | "
      f"regions: mode 2 {js[(2, 'corrected', n)].n_regions}, mode 3 {js[(3, 'corrected', n)].n_regions}, mode 4 {j4.n_regions} | "
      f"mode 4 {js[(4, 'paper', n)].n_regions} | explained (mode 4 as J4) |")
    w(f"| W1 | Mode 1 workspace: a single region; singularities only for mixed working modes | 1 | {_groups(c(1, 'corrected'))} | {_groups(c(1, 'paper'))} | agree (1 aspect when sigma1 = sigma2 = sigma3) |")
    w(f"| W2 | Mode 2 workspace: four regions (alpha periodic) | 4 | {_groups(c(2, 'corrected'))} | {_groups(c(2, 'paper'))} | agree |")
    w(f"| W3 | Mode 3 workspace: two regions | 2 | {_groups(c(3, 'corrected'))} | {_groups(c(3, 'paper'))} | agree for sigma1 = sigma2 |")
    w(f"| W4 | Mode 4 workspace: six aspects, two regions per sign colour | 6 | {_groups(c(4, 'corrected'))}; without merging across alpha = +-pi: {_groups(unmerged[(4, 'corrected')])} | "
      f"{_groups(c(4, 'paper'))}; unmerged {_groups(unmerged[(4, 'paper')])} | explained: 6 is the number of patches of the [-pi, pi) picture for sigma2 != sigma3 "
      "(two aspects cross alpha = +-pi); merged across the seam there are 4 aspects, one per sign pattern, so the signs do distinguish them |")
    r_s, r_o = reach[wm_s], reach[wm_o]
    w(f"| T1 | Mode 3: one aspect reachable for any x along alpha = 0 | 1 | {len(r_s['on_manifold'][3])} for {_wm(wm_s)} (no sign change on the line); "
      f"for sigma1 != sigma2 the line splits at x = 0, the home pose (singular) | same | agree for sigma1 = sigma2 |")
    w(f"| T2 | Mode 2: two aspects reachable, split at x = -9/40 | -9/40 = {x_paper:.12f} | {', '.join(f'{v:.12f}' for v in m2_s)} for sigma2 = sigma3 "
      f"(|diff| = {abs(m2_s[0] - x_paper):.1e}); for sigma2 != sigma3 x = 9/160 = {split_of(2, wm_o, 'corrected')[0]:.12f}; reachable {len(r_s['reachable'][2])} | same | agree for sigma2 = sigma3 |")
    w(f"| T3 | Mode 4: two aspects, split at z = 528/35 - 8 sqrt(165)/7 | {z_paper:.12f} | {', '.join(f'{v:.12f}' for v in m4_o)} = 16 sqrt(391)/9 - 1564/45 = {z_corr:.12f} for sigma2 != sigma3; "
      f"no split for sigma2 = sigma3 | {', '.join(f'{v:.12f}' for v in m4_o_p)} (|diff| = {abs(m4_o_p[0] - z_paper):.1e}) | explained: the paper's value follows from its printed mode-4 IK "
      "(leg radii sqrt(99)/10 and sqrt(15)/4 instead of sqrt(391)/20 and 1) |")
    w(f"| T4 | Mode 4: both aspects (z above / below the split) reachable from home | 2 | on the line {len(r_o['on_manifold'][4])}, reachable from home "
      f"{len(r_o['reachable'][4])} for {_wm(wm_o)}: mode 1's det A vanishes on x = 0 at the same z = {m1x_o[0]:.12f}, so the upper one is reached only from the mode-1 aspect "
      "that the home pose is not in | - | disagrees: only one is reachable without crossing a (mode-1) parallel singularity |")
    w(f"| T5 | Translation ranges of modes 2-4 lie within mode 1's workspace on the x and z axes | within | mode 1 on z = 0: x in [{rng[(1, 2)][0]:.6f}, {rng[(1, 2)][1]:.6f}]; "
      f"mode 2: [{rng[(2, 1)][0]:.6f}, {rng[(2, 1)][1]:.6f}], mode 3: [{rng[(3, 1)][0]:.6f}, {rng[(3, 1)][1]:.6f}] (on alpha = 0); mode 1 on x = 0: z in "
      f"[{rng[(1, 4)][0]:.6f}, {rng[(1, 4)][1]:.6f}], mode 4: [{rng[(4, 1)][0]:.6f}, {rng[(4, 1)][1]:.6f}] | - | agree (equal on the lines) |")
    w("")
    w(f"Counts are on 800 x 800 grids and {'identical' if stable else 'NOT identical'} on 400 x 400 grids; "
      f"joint-space counts on {n} x {n}, checked on {n // 2} x {n // 2}.")
    w("")
    w("## Aspects per working mode (800 x 800, alpha merged across +-pi)")
    w("")
    w("| Mode | model | " + " | ".join(_wm(wm) for wm in WORKING_MODES) + " |")
    w("|---|---|" + "---|" * len(WORKING_MODES))
    for m in (1, 2, 3, 4):
        for model in ("corrected", "paper"):
            w(f"| {m} | {model} | " + " | ".join(str(c(m, model)[wm]) for wm in WORKING_MODES) + " |")
    w("")
    w("## Splits on the transition lines (Brent's method) and closed forms")
    w("")
    w("| working mode | model | mode 1, z = 0 | mode 1, x = 0 | mode 2, alpha = 0 (x) | closed form | mode 3, alpha = 0 (x) | mode 4, alpha = 0 (z) | closed form |")
    w("|---|---|---|---|---|---|---|---|---|")
    for wm in WORKING_MODES:
        for model in ("corrected", "paper"):
            sp = splits[(wm, model)]
            cell = lambda m, o: ", ".join(f"{s.value:.12f}" for s in sp if (s.mode, s.other) == (m, o)) or "none"
            cf = lambda m: closed_form_split(m, wm, robot_for(m, model))
            fmt = lambda v: "none" if v is None else f"{v:.12f}"
            w(f"| {_wm(wm)} | {model} | {cell(1, 2)} | {cell(1, 4)} | {cell(2, 1)} | {fmt(cf(Mode(2)))} | {cell(3, 1)} | {cell(4, 1)} | {fmt(cf(Mode(4)))} |")
    w("")
    w("Paper-variant rows mix two robots on the mode 1 <-> 4 line (mode 1 uses d2 = 0.9, mode 4 the "
      "printed mode-4 legs), so only the mode-4 column of the variant is meaningful there.")
    w("")
    w("## Aspects reachable from the home pose (corrected model)")
    w("")
    w("Component ids are those of the maps (1 = largest). 'home' is the aspect containing the home pose "
      "(0 = the home pose is a parallel singularity, as it is in modes 1 and 3 when sigma1 != sigma2).")
    w("")
    w("| working mode | " + " | ".join(f"mode {m}: aspects / home / on lines / reachable" for m in (1, 2, 3, 4)) + " |")
    w("|---|---|---|---|---|")
    for wm in WORKING_MODES:
        r = reach[wm]
        w(f"| {_wm(wm)} | " + " | ".join(f"{r['all'][m]} / {r['home'][m]} / {r['on_manifold'][m]} / {r['reachable'][m]}" for m in (1, 2, 3, 4)) + " |")
    w("")
    w("## Timings")
    w("")
    w(f"Machine: {platform.machine()}, {platform.python_version()}, numpy {np.__version__}; each map "
      "includes IK/DK, det A factors and labelling (single process, vectorised numpy).")
    w("")
    w("| map | grid | seconds |")
    w("|---|---|---|")
    for name, grid, sec in timings:
        w(f"| {name} | {grid} | {sec:.2f} |")
    w("")
    w(f"Whole report: {time.perf_counter() - t_start:.0f} s.")
    w("")
    w("## Figures")
    w("")
    for rel, cap in figures:
        w(f"### {cap}")
        w("")
        w(f"![{cap}]({rel})")
        w("")
    w("## Reproduce")
    w("")
    w("```")
    w("mmpr-analyze report --docs docs")
    w("mmpr-analyze joint-space --mode 4 --model paper")
    w("mmpr-analyze workspace --mode 4 --working-mode 1,1,-1")
    w("mmpr-analyze transitions --working-mode 1,1,1")
    w("```")
    out = docs / "paper_reproduction.md"
    out.write_text("\n".join(L) + "\n")
    return out
