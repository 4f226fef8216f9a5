"""The paper's claims as data, and the verdicts computed by comparing them with our numbers.

Each claim holds the paper's value; `verdicts(data)` compares it with the report's data (see
`analysis.report.compute`) and returns, per claim, a verdict word and a sentence that says
for which working modes (or modes) it holds:

- **agree**: our (corrected) value equals the paper's everywhere the claim applies;
- **agree for ...**: only for the listed working modes (the others are named with their value);
- **explained**: ours differs, but the paper's printed equations (the *paper* variant) give
  the paper's value;
- **not reproduced** / **disagree for ...**: neither model gives it.
"""

from __future__ import annotations

import math
from typing import Any

from kinematics import MODE_NUMBERS

from ._words import plural

__all__ = ["PAPER", "SPLIT_TOL", "plural", "verdicts", "wm_str"]

SPLIT_TOL = 1e-9
"""Two split positions are the same within this (length unit; Brent's method gives ~1e-15)."""

PAPER: dict[str, dict[str, Any]] = {
    "J1": dict(text="Mode 1 joint space", shown="1 region, 2 solutions", mode=1,
               regions=1, holes=[0], counts=[[2]]),
    "J2": dict(text="Mode 2 joint space", shown="4 regions, two with one hole, 2 or 4 solutions",
               mode=2, regions=4, holes=[0, 0, 1, 1], counts=[[2, 4]] * 4),
    "J3": dict(text="Mode 3 joint space", shown="4 regions: two with 2 or 4 solutions, two with only 2",
               mode=3, regions=4, holes=None, counts=[[2], [2], [2, 4], [2, 4]]),
    "J4": dict(text="Mode 4 joint space", shown="2 regions with one hole (each), 2 or 4 solutions",
               mode=4, regions=2, holes=[1, 1], counts=[[2, 4], [2, 4]]),
    "J5": dict(text="Except in mode 1 the joint-space regions are not connected",
               shown="mode 1 connected, modes 2-4 not"),
    "W1": dict(text="Mode 1 workspace: a single region; singularities only for mixed working modes",
               shown="1 (sigma1 = sigma2 = sigma3), more otherwise", mode=1, aspects=None),
    "W2": dict(text="Mode 2 workspace: four regions (alpha periodic)", shown="4", mode=2, aspects=4),
    "W3": dict(text="Mode 3 workspace: two regions", shown="2", mode=3, aspects=2),
    "W4": dict(text="Mode 4 workspace: six aspects, two regions per sign colour", shown="6", mode=4,
               aspects=6),
    "T1": dict(text="Mode 3: one aspect reachable for any x along alpha = 0", shown="1", mode=3,
               on_line=1),
    "T2": dict(text="Mode 2: two aspects reachable, split at x = -9/40", shown="-9/40, 2 reachable",
               mode=2, split=-9.0 / 40.0, reachable=2),
    "T3": dict(text="Mode 4: two aspects, split at z = 528/35 - 8 sqrt(165)/7",
               shown=f"{528 / 35 - 8 * math.sqrt(165) / 7:.12f}", mode=4,
               split=528.0 / 35.0 - 8.0 * math.sqrt(165.0) / 7.0),
    "T4": dict(text="Mode 4: both aspects (z above / below the split) reachable from home",
               shown="2", mode=4, reachable=2),
    "T5": dict(text="Translation ranges of modes 2-4 lie within mode 1's workspace on the x and z axes",
               shown="within"),
}
"""The paper's values (Sec. 3.2 and 5). Joint space: regions, holes per region (sorted; None =
not stated) and DK solution counts per region (sorted). Workspace: number of aspects
(None: W1's rule, see `_w1`). Transitions: aspects on / reachable from the line, split."""


def wm_str(wm) -> str:
    return "(" + ",".join(f"{int(s):+d}" for s in wm) + ")"


def _list(items) -> str:
    return ", ".join(items)


def _js_match(paper: dict, ours: dict) -> bool:
    return (ours["regions"] == paper["regions"]
            and (paper["holes"] is None or sorted(ours["holes"]) == paper["holes"])
            and (paper["counts"] is None or sorted(ours["counts"]) == sorted(paper["counts"])))


def _by_wm(table: dict, ok) -> tuple[list[str], list[str]]:
    yes = [wm for wm, v in table.items() if ok(wm, v)]
    no = [wm for wm in table if wm not in yes]
    return yes, no


def _partial(yes: list[str], no: list[str], table: dict, describe) -> tuple[str, str]:
    """Verdict for a claim that holds for the working modes `yes` only; describe(value) says
    what the others have."""
    if not no:
        return "agree", ""
    if not yes:
        return "not reproduced", "for no working mode (" + _list(f"{describe(table[w])} for {w}" for w in no) + ")"
    return "agree for " + _list(yes), "not for " + _list(f"{w} ({describe(table[w])})" for w in no)


def _w1(wm: str, n: int) -> bool:
    equal = len(set(wm.strip("()").split(","))) == 1
    return n == 1 if equal else n > 1


def verdicts(data: dict) -> dict[str, tuple[str, str]]:
    """{claim id: (verdict, explanation)} from the report's data."""
    out: dict[str, tuple[str, str]] = {}
    js = data["joint_space"]
    for cid in ("J1", "J2", "J3", "J4"):
        p = PAPER[cid]
        ours = js[f"{p['mode']}/corrected"]
        variant = js.get(f"{p['mode']}/paper")
        if _js_match(p, ours):
            out[cid] = ("agree", "")
        elif variant is not None and _js_match(p, variant):
            out[cid] = ("explained", f"the printed equations give {plural(variant['regions'], 'region')} "
                        f"with holes {sorted(variant['holes'])}; the corrected model "
                        f"{plural(ours['regions'], 'region')} with holes {sorted(ours['holes'])}")
        else:
            out[cid] = ("not reproduced", "")
    bad = [m for m in MODE_NUMBERS if (js[f"{m}/corrected"]["regions"] > 1) != (m != 1)]
    explained = [m for m in bad if f"{m}/paper" in js and (js[f"{m}/paper"]["regions"] > 1) == (m != 1)]
    if not bad:
        out["J5"] = ("agree", "")
    elif explained == bad:
        out["J5"] = ("explained", "mode " + _list(str(m) for m in bad) + " (as " +
                     _list(f"J{m}" for m in bad) + ") is connected in the corrected model, not with "
                     "the printed equations")
    else:
        out["J5"] = ("not reproduced", "mode " + _list(str(m) for m in bad))
    asp = data["aspects"]
    for cid in ("W1", "W2", "W3", "W4"):
        p = PAPER[cid]
        ours = asp[f"{p['mode']}/corrected"]
        ok = (lambda wm, v: _w1(wm, v)) if p["aspects"] is None else (lambda wm, v, n=p["aspects"]: v == n)
        yes, no = _by_wm(ours, ok)
        verdict = _partial(yes, no, ours, lambda v: plural(v, "aspect"))
        variant = asp.get(f"{p['mode']}/paper")
        if not yes and variant is not None and _by_wm(variant, ok)[0]:
            verdict = ("explained", "the printed equations give it for " + _list(_by_wm(variant, ok)[0]))
        out[cid] = verdict
    # W4: say where the paper's 6 can come from, and why that is not it
    if not out["W4"][0].startswith(("agree", "explained")):
        um4, um2 = data["unmerged"]["4/corrected"], data["unmerged"]["2/corrected"]
        six = [wm for wm, v in um4.items() if v == 6]
        counts = sorted(set(asp["4/corrected"].values()))
        m2_six = sorted({v for v in um2.values()})
        out["W4"] = ("not reproduced",
                     f"ours: {' or '.join(str(c) for c in counts)} aspects (alpha merged across +-pi). "
                     f"6 is the number of patches of the [-pi, pi) picture without that merge (for "
                     f"{_list(six) if six else 'no working mode'}), but mode 2 without the merge has "
                     f"{' or '.join(str(c) for c in m2_six)} where the paper says 4, so the paper's "
                     "counts do not follow one rule")
    reach = data["reach"]
    on3 = {wm: len(r["on_lines"]["3"]) for wm, r in reach.items()}
    yes, no = _by_wm(on3, lambda wm, v: v == PAPER["T1"]["on_line"])
    out["T1"] = _partial(yes, no, on3, lambda v: plural(v, "aspect") + " on the line")
    splits = data["splits"]
    p = PAPER["T2"]
    t2 = {wm: (splits[f"{wm}/corrected"]["2-1"], len(reach[wm]["reachable"]["2"])) for wm in reach}
    yes, no = _by_wm(t2, lambda wm, v: len(v[0]) == 1 and abs(v[0][0] - p["split"]) <= SPLIT_TOL
                     and v[1] == p["reachable"])
    out["T2"] = _partial(yes, no, t2, lambda v: "split at " + (_list(f"{x:.6f}" for x in v[0]) or "none")
                         + f", {v[1]} reachable")
    p = PAPER["T3"]
    near = lambda vals: any(abs(x - p["split"]) <= SPLIT_TOL for x in vals)
    ours = [wm for wm in reach if near(splits[f"{wm}/corrected"]["4-1"])]
    var = [wm for wm in reach if near(splits[f"{wm}/paper"]["4-1"])]
    if ours:
        out["T3"] = ("agree for " + _list(ours), "")
    elif var:
        out["T3"] = ("explained", "the paper's value follows from its printed mode-4 IK (for " +
                     _list(var) + ")")
    else:
        out["T3"] = ("not reproduced", "")
    # T4 applies where mode 4's line splits into two aspects
    t4 = {wm: len(r["reachable"]["4"]) for wm, r in reach.items() if len(r["on_lines"]["4"]) == 2}
    yes, no = _by_wm(t4, lambda wm, v: v == PAPER["T4"]["reachable"])
    why_yes = [wm for wm in yes if reach[wm]["home"]["1"] is None and reach[wm]["home"]["3"] is None
               and len(reach[wm]["reachable"]["1"]) == reach[wm]["all"]["1"]]
    # where mode 1's det A changes sign on x = 0 at the mode-4 split, the two mode-4 aspects
    # meet different mode-1 aspects there
    same_z = [wm for wm in no if any(abs(a - b) <= SPLIT_TOL for a in splits[f"{wm}/corrected"]["1-4"]
                                     for b in splits[f"{wm}/corrected"]["4-1"])]
    word, _ = _partial(yes, no, t4, str)
    if no:
        word = ("agree for " + _list(yes) + "; disagree for " + _list(no)) if yes else "disagree"
    text = []
    if why_yes:
        text.append(f"{_list(why_yes)}: the home pose is singular in modes 1 and 3, and every "
                    "mode-1 aspect is reachable through the transition lines; on x = 0 they meet "
                    "both mode-4 aspects")
    if no:
        text.append(f"{_list(no)}: only {plural(min(t4[w] for w in no), 'aspect')} is reachable")
    if same_z:
        beyond = _list(f"{'/'.join(a for a in reach[wm]['on_lines']['1'] if a not in reach[wm]['reachable']['1'])}"
                       f" for {wm}" for wm in same_z)
        text.append(f"mode 1's det A vanishes on x = 0 at the same z as the mode-4 split, and the "
                    f"mode-1 aspect beyond it ({beyond}) is not reachable from home")
    out["T4"] = (word, "; ".join(text))
    r = data["ranges"]
    inside = (r["1-2"][0] - SPLIT_TOL <= min(r["2-1"][0], r["3-1"][0])
              and max(r["2-1"][1], r["3-1"][1]) <= r["1-2"][1] + SPLIT_TOL
              and r["1-4"][0] - SPLIT_TOL <= r["4-1"][0] and r["4-1"][1] <= r["1-4"][1] + SPLIT_TOL)
    equal = all(abs(a - b) <= 1e-9 for a, b in zip(r["1-2"] + r["1-4"], r["2-1"] + r["4-1"]))
    out["T5"] = ("agree", "equal on the lines" if equal else "") if inside else ("not reproduced", "")
    return out
