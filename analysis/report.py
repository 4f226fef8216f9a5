"""`mmpr-analyze report`: regenerate docs/paper_reproduction.md, its data and docs/figures/*.png.

`compute` measures every quantity (counts, splits, reachable aspects, ranges) into plain
JSON-able data; `render` turns data into the markdown, with every verdict computed by
`analysis.paper_claims.verdicts` from the paper's values. The data is committed next to the
markdown (`paper_reproduction.json`), so a test can check that the committed page is what the
code renders from it, and that the numbers regenerated on a coarse grid are the same.
"""

from __future__ import annotations

import json
import math
import platform
import time
from pathlib import Path

import numpy as np

from kinematics import MODE_NUMBERS, WORKING_MODES, Mode

from .joint_space import joint_space_map
from .paper_claims import PAPER, plural, verdicts, wm_str
from .plotting import save_aspect_map, save_joint_space_map, save_transition_figure
from .query import cached_map
from .transitions import (LINES, all_splits, closed_form_split, reachable_aspects, reachable_interval,
                          split_markers)
from .variants import robot_for
from .workspace import aspect_map

WM_SHOW = ((1, 1, 1), (1, 1, -1))
"""Working modes drawn in the figures (sigma2 = sigma3 and sigma2 != sigma3)."""

RESOLUTION_FREE = ("joint_space", "aspects", "unmerged", "splits", "closed_form", "reach", "ranges")
"""Data that must not depend on the grid (the currency test compares them at a coarse grid)."""


def _wm_file(wm) -> str:
    return "_".join(("p" if s > 0 else "m") + "1" for s in wm)


def _signs(sig) -> str:
    return "".join("+" if s > 0 else "-" for s in sig)


def _js_data(j) -> dict:
    s = j.summary()
    return {"regions": s["regions"], "holes": sorted(s["holes_per_region"]),
            "counts": sorted(s["solution_counts_per_region"])}


def compute(n: int = 1000, ws_res: tuple[int, int] = (400, 800), reach_res: int = 400,
            docs: Path | None = None) -> dict:
    """Every number of the report (JSON-able). Joint-space maps at n and n // 2, aspect counts
    at both `ws_res` (the larger is reported), reachability on `reach_res` grids. With `docs`,
    also write the figures (maps at n) into docs/figures and time them."""
    t_start = time.perf_counter()
    timings: list[list] = []
    figures: list[list[str]] = []
    figs = None
    if docs is not None:
        figs = Path(docs) / "figures"
        figs.mkdir(parents=True, exist_ok=True)
    js: dict[str, dict] = {}
    js_stable = True
    for model in ("corrected", "paper"):
        for m in MODE_NUMBERS:
            if model == "paper" and m in (2, 3):
                continue  # the variant is the corrected model there
            half, full = joint_space_map(m, n // 2, model=model), joint_space_map(m, n, model=model)
            js[f"{m}/{model}"] = _js_data(full)
            js_stable &= _js_data(half) == _js_data(full)
            if figs is not None:
                timings.append([f"joint space, mode {m}, {model}", f"{n} x {n}", full.seconds])
                f = figs / f"joint_space_mode{m}_{model}.png"
                save_joint_space_map(full, f)
                figures.append([str(f.relative_to(docs)), f"Joint space of mode {m}, slice rho1 = 0, {model} model"])
    aspects: dict[str, dict] = {}
    unmerged: dict[str, dict] = {}
    ws_stable = True
    lo_res, hi_res = ws_res
    for model in ("corrected", "paper"):
        for m in (1, 2, 3, 4):
            c = {wm_str(wm): aspect_map(m, wm, hi_res, model=model).n_aspects for wm in WORKING_MODES}
            c_lo = {wm_str(wm): aspect_map(m, wm, lo_res, model=model).n_aspects for wm in WORKING_MODES}
            ws_stable &= c == c_lo
            aspects[f"{m}/{model}"] = c
            unmerged[f"{m}/{model}"] = {wm_str(wm): aspect_map(m, wm, hi_res, model=model, merge_seam=False).n_aspects
                                        for wm in WORKING_MODES}
    if figs is not None:
        shown = [("corrected", m, wm) for m in (1, 2, 3, 4) for wm in WM_SHOW] + [("paper", 4, (1, 1, -1)), ("paper", 1, (1, 1, -1))]
        for model, m, wm in shown:
            a = aspect_map(m, wm, n, model=model)
            timings.append([f"workspace, mode {m}, {wm_str(wm)}, {model}", f"{n} x {n}", a.seconds])
            f = figs / f"workspace_mode{m}_wm_{_wm_file(wm)}_{model}.png"
            save_aspect_map(a, f)
            figures.append([str(f.relative_to(docs)), f"Aspects of mode {m}, working mode {wm_str(wm)}, {model} model"])
    split_objs = {(wm, model): all_splits(wm, model) for wm in WORKING_MODES for model in ("corrected", "paper")}
    splits = {f"{wm_str(wm)}/{model}": {f"{m}-{o}": [s.value for s in sp if (s.mode, s.other) == (m, o)]
                                        for (m, o) in LINES}
              for (wm, model), sp in split_objs.items()}
    closed = {f"{wm_str(wm)}/{model}": {str(m): closed_form_split(m, wm, robot_for(m, model)) for m in (2, 4)}
              for wm in WORKING_MODES for model in ("corrected", "paper")}
    reach_raw = {wm: reachable_aspects(wm, "corrected", resolution=reach_res) for wm in WORKING_MODES}
    reach = {}
    for wm, r in reach_raw.items():
        sig = {m: cached_map(Mode(m), wm, "corrected", reach_res).aspect_signs for m in (1, 2, 3, 4)}
        name = lambda m, ids: [_signs(sig[m][i - 1]) for i in ids]
        reach[wm_str(wm)] = {
            "all": {str(m): r["all"][m] for m in (1, 2, 3, 4)},
            "home": {str(m): (name(m, [r["home"][m]])[0] if r["home"][m] > 0 else None) for m in (1, 2, 3, 4)},
            "on_lines": {str(m): name(m, r["on_manifold"][m]) for m in (1, 2, 3, 4)},
            "reachable": {str(m): name(m, r["reachable"][m]) for m in (1, 2, 3, 4)},
        }
    if figs is not None:
        for wm in WM_SHOW:
            t0 = time.perf_counter()
            maps = {m: cached_map(Mode(m), wm, "corrected", reach_res) for m in (1, 2, 3, 4)}
            f = figs / f"transitions_wm_{_wm_file(wm)}_corrected.png"
            save_transition_figure(maps, reach_raw[wm], split_markers(split_objs[(wm, "corrected")]), f,
                                   f"Transitions from the home pose, working mode {wm_str(wm)}, corrected model")
            timings.append([f"transition figure {wm_str(wm)}", f"4 x {reach_res} x {reach_res}", time.perf_counter() - t0])
            figures.append([str(f.relative_to(docs)), f"Transitions, working mode {wm_str(wm)} (hatched: not reachable from home)"])
    ranges = {f"{m}-{o}": list(reachable_interval(robot_for(m, "corrected"), m, o))
              for m, o in ((1, 2), (1, 4), (2, 1), (3, 1), (4, 1))}
    return {
        "grids": {"joint_space": n, "workspace": list(ws_res), "reach": reach_res},
        "stable": {"joint_space": bool(js_stable), "workspace": bool(ws_stable)},
        "joint_space": js, "aspects": aspects, "unmerged": unmerged, "splits": splits,
        "closed_form": closed, "reach": reach, "ranges": ranges, "figures": figures,
        "timings": [[a, b, round(float(c), 2)] for a, b, c in timings],
        "machine": f"{platform.machine()}, {platform.python_version()}, numpy {np.__version__}",
        "seconds": round(time.perf_counter() - t_start),
    }


def _groups(counts: dict[str, int]) -> str:
    """'**1** for (+1,+1,+1), (-1,-1,-1); **2** for ...' grouping working modes by value."""
    by: dict[int, list[str]] = {}
    for wm, v in counts.items():
        by.setdefault(v, []).append(wm)
    return "; ".join(f"**{v}** for {', '.join(wms)}" for v, wms in by.items())


def _js_text(d: dict) -> str:
    return (f"{plural(d['regions'], 'region')}, holes per region {d['holes']}, "
            f"DK solution counts per region {d['counts']}")


def _fmt(v) -> str:
    return "none" if v is None else f"{v:.12f}"


def render(data: dict) -> str:
    """The markdown page of the report's data."""
    V = verdicts(data)
    js, asp, um, sp, reach = data["joint_space"], data["aspects"], data["unmerged"], data["splits"], data["reach"]
    g = data["grids"]
    n = g["joint_space"]
    L: list[str] = []
    w = L.append

    def cell(cid: str) -> str:
        word, why = V[cid]
        return f"**{word}**" + (f": {why}" if why else "")

    w("# Paper reproduction: joint space, workspace aspects, transitions")
    w("")
    w("Generated by `mmpr-analyze report` (do not edit by hand; rerun it). Paper: Sec. 3.2 "
      "(direct kinematics, joint-space slice rho1 = 0) and Sec. 5 (workspace aspects, transitions). "
      "The numbers are in [`paper_reproduction.json`](paper_reproduction.json).")
    w("")
    w("**Models.** *corrected* = `kinematics.Robot()` (every equation derived from the geometry "
      "with the paper's dimensions). *paper* = the printed equations where they differ from the "
      "corrected ones (`analysis.variants`, selectable with `--model paper`, for this comparison "
      "only): in mode 1, `Robot(d2=0.9)` reproduces only the printed Eq. (c1) (leg 3 with "
      "(z - 7/10)^2) and the printed mode-1 singularity polynomial that follows from it, not a "
      "robot the paper describes; mode 4 = the printed mode-4 IK, whose discriminants are the "
      "constraints of legs with guides at x = -1/2, 1/10, 1/4 instead of -1/4, 3/20, 0 "
      "(`PrintedMode4Geometry`); modes 2, 3 = corrected (their printed equations agree with the geometry).")
    w("")
    w("**Method.** Joint space: number of real DK solutions (`Robot.dk_count`) on an n x n grid of "
      "(rho2, rho3) in [-2.3, 2.3]^2 at rho1 = 0; regions = 8-connected components of {>= 1 solution}, "
      "holes = bounded 4-connected components of the complement. Workspace: y = 0 slice (mode 1 (x, z), "
      "modes 2, 3 (x, alpha), mode 4 (z, alpha)); for one working mode rho = IK(pose, sigma); aspects = "
      "4-connected components of reachable cells with one sign pattern of the det A factors, merged "
      "across alpha = +-pi; components under 0.1 % of the workspace's cells are grid slivers along a "
      "boundary and dropped. Aspect ids are ordered by sign pattern (+ before -), then area, so an id "
      "names the same aspect at every resolution; below, aspects are named by their det A factor "
      "signs. Splits: sign changes of a det A factor along the transition lines, by Brent's method "
      "(xtol 1e-15), checked against closed forms (collinearity of P and two guide points; "
      "`analysis.transitions`). Reachable aspects: graph closure from the home pose, switching "
      "modes at the home pose and on the transition lines (z = 0 in mode 1 <-> alpha = 0 in modes 2, 3; "
      "x = 0 in mode 1 <-> alpha = 0 in mode 4), never crossing det A = 0.")
    w("")
    w("**Verdicts** are computed (`analysis.paper_claims`): the paper's values are data, compared "
      "with ours; *agree* = equal for every working mode the claim applies to, *agree for ...* = only "
      "for those, *explained* = ours differs but the printed equations give the paper's value, "
      "*not reproduced* / *disagree* = neither model gives it.")
    w("")
    w("The paper studies \"the working modes depicted in Fig. 1\" (figure missing). The sign of "
      "sigma matters, so every count is given for all 8 working modes; no single working mode "
      "reproduces all of the paper's claims.")
    w("")
    w("## Claims")
    w("")
    w("| # | Paper claim | Paper | Ours (corrected) | Paper variant | Verdict |")
    w("|---|---|---|---|---|---|")
    for cid in ("J1", "J2", "J3", "J4"):
        m = PAPER[cid]["mode"]
        var = _js_text(js[f"{m}/paper"]) if f"{m}/paper" in js else "= corrected"
        w(f"| {cid} | {PAPER[cid]['text']} | {PAPER[cid]['shown']} | {_js_text(js[f'{m}/corrected'])} | {var} | {cell(cid)} |")
    regions = ", ".join(f"mode {m} {js[f'{m}/corrected']['regions']}" for m in (1, 2, 3, 4))
    w(f"| J5 | {PAPER['J5']['text']} | {PAPER['J5']['shown']} | regions: {regions} | "
      f"mode 4 {js['4/paper']['regions']} | {cell('J5')} |")
    for cid in ("W1", "W2", "W3", "W4"):
        m = PAPER[cid]["mode"]
        ours = _groups(asp[f"{m}/corrected"])
        var = _groups(asp[f"{m}/paper"])
        if cid == "W4":
            ours += f"; without merging across alpha = +-pi: {_groups(um['4/corrected'])} (mode 2: {_groups(um['2/corrected'])})"
            var += f"; unmerged {_groups(um['4/paper'])}"
        w(f"| {cid} | {PAPER[cid]['text']} | {PAPER[cid]['shown']} | {ours} | {var} | {cell(cid)} |")
    on3 = {wm: len(r["on_lines"]["3"]) for wm, r in reach.items()}
    w(f"| T1 | {PAPER['T1']['text']} | 1 | aspects on the line: {_groups(on3)} | same | {cell('T1')} |")
    m2 = {wm: ", ".join(f"{x:.12f}" for x in sp[f"{wm}/corrected"]["2-1"]) or "none" for wm in reach}
    r2 = {wm: len(r["reachable"]["2"]) for wm, r in reach.items()}
    w(f"| T2 | {PAPER['T2']['text']} | -9/40 = {PAPER['T2']['split']:.12f}, 2 reachable | split {_groups(m2)}; "
      f"reachable: {_groups(r2)} | same | {cell('T2')} |")
    m4 = {wm: ", ".join(f"{x:.12f}" for x in sp[f"{wm}/corrected"]["4-1"]) or "none" for wm in reach}
    m4p = {wm: ", ".join(f"{x:.12f}" for x in sp[f"{wm}/paper"]["4-1"]) or "none" for wm in reach}
    z_corr = 16 * math.sqrt(391) / 9 - 1564 / 45
    w(f"| T3 | {PAPER['T3']['text']} | {PAPER['T3']['shown']} | split {_groups(m4)} "
      f"(16 sqrt(391)/9 - 1564/45 = {z_corr:.12f}) | split {_groups(m4p)} | {cell('T3')} |")
    r4 = {wm: f"{len(r['on_lines']['4'])} on the line, {len(r['reachable']['4'])} reachable" for wm, r in reach.items()}
    w(f"| T4 | {PAPER['T4']['text']} | 2 | {_groups(r4)} | - | {cell('T4')} |")
    rg = data["ranges"]
    w(f"| T5 | {PAPER['T5']['text']} | within | mode 1 on z = 0: x in [{rg['1-2'][0]:.6f}, {rg['1-2'][1]:.6f}]; "
      f"mode 2: [{rg['2-1'][0]:.6f}, {rg['2-1'][1]:.6f}], mode 3: [{rg['3-1'][0]:.6f}, {rg['3-1'][1]:.6f}] "
      f"(on alpha = 0); mode 1 on x = 0: z in [{rg['1-4'][0]:.6f}, {rg['1-4'][1]:.6f}], mode 4: "
      f"[{rg['4-1'][0]:.6f}, {rg['4-1'][1]:.6f}] | - | {cell('T5')} |")
    w("")
    lo, hi = g["workspace"]
    st = data["stable"]
    w(f"Aspect counts are on {hi} x {hi} grids and {'identical' if st['workspace'] else 'NOT identical'} "
      f"on {lo} x {lo} grids; joint-space counts on {n} x {n}, "
      f"{'identical' if st['joint_space'] else 'NOT identical'} on {n // 2} x {n // 2}.")
    w("")
    w(f"## Aspects per working mode ({hi} x {hi}, alpha merged across +-pi)")
    w("")
    wms = list(next(iter(asp.values())))
    w("| Mode | model | " + " | ".join(wms) + " |")
    w("|---|---|" + "---|" * len(wms))
    for m in (1, 2, 3, 4):
        for model in ("corrected", "paper"):
            w(f"| {m} | {model} | " + " | ".join(str(asp[f'{m}/{model}'][wm]) for wm in wms) + " |")
    w("")
    w("## Splits on the transition lines (Brent's method) and closed forms")
    w("")
    w("| working mode | model | mode 1, z = 0 | mode 1, x = 0 | mode 2, alpha = 0 (x) | closed form | mode 3, alpha = 0 (x) | mode 4, alpha = 0 (z) | closed form |")
    w("|---|---|---|---|---|---|---|---|---|")
    for wm in wms:
        for model in ("corrected", "paper"):
            s = sp[f"{wm}/{model}"]
            c = lambda key: ", ".join(f"{v:.12f}" for v in s[key]) or "none"
            cf = data["closed_form"][f"{wm}/{model}"]
            w(f"| {wm} | {model} | {c('1-2')} | {c('1-4')} | {c('2-1')} | {_fmt(cf['2'])} | {c('3-1')} | {c('4-1')} | {_fmt(cf['4'])} |")
    w("")
    w("Paper-variant rows mix two robots on the mode 1 <-> 4 line (mode 1 uses d2 = 0.9, mode 4 the "
      "printed mode-4 legs), so only the mode-4 column of the variant is meaningful there.")
    w("")
    w(f"## Aspects reachable from the home pose (corrected model, {g['reach']} x {g['reach']} maps)")
    w("")
    w("Aspects are named by their det A factor signs. 'home' is the aspect containing the home pose "
      "('singular' where the home pose is a parallel singularity, as in modes 1 and 3 when sigma1 != sigma2).")
    w("")
    w("| working mode | " + " | ".join(f"mode {m}: aspects / home / on lines / reachable" for m in (1, 2, 3, 4)) + " |")
    w("|---|---|---|---|---|")
    for wm, r in reach.items():
        cells = []
        for m in ("1", "2", "3", "4"):
            home = r["home"][m] or "singular"
            cells.append(f"{r['all'][m]} / {home} / {', '.join(r['on_lines'][m])} / {', '.join(r['reachable'][m])}")
        w(f"| {wm} | " + " | ".join(cells) + " |")
    w("")
    w("## Timings")
    w("")
    w(f"Machine: {data['machine']}; each map includes IK/DK, det A factors and labelling (single "
      "process, vectorised numpy).")
    w("")
    w("| map | grid | seconds |")
    w("|---|---|---|")
    for name, grid, sec in data["timings"]:
        w(f"| {name} | {grid} | {sec:.2f} |")
    w("")
    w(f"Whole report: {data['seconds']} s.")
    w("")
    w("## Figures")
    w("")
    for rel, cap in data["figures"]:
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
    return "\n".join(L) + "\n"


def data_json(data: dict) -> str:
    """The data as the committed JSON text (sorted keys, floats as repr)."""
    return json.dumps(data, indent=1, sort_keys=True) + "\n"


def write_report(docs: str | Path = "docs", n: int = 1000) -> Path:
    """Compute every quantity, write the figures, the data and the markdown; returns the .md path."""
    docs = Path(docs)
    data = json.loads(data_json(compute(n, docs=docs)))  # exactly what the JSON file holds
    (docs / "paper_reproduction.json").write_text(data_json(data))
    out = docs / "paper_reproduction.md"
    out.write_text(render(data))
    return out
