"""Run every contender on the problems, in one process, and report in Markdown."""

from __future__ import annotations

import datetime
import json
import os
import platform
import re
import sys
import time
from dataclasses import asdict
from pathlib import Path

from _results import cpu_name  # benchmarks/ is on the path of compare_bench.py, the only user

import numpy as np

from .contenders import (Mmpr, OmplRrt, Outcome, Problem, Slsqp, StraightLine, ompl_available,
                         time_lower_bound)
from .generator import PROBLEMS_DIR

BENCH_DIR = Path(__file__).resolve().parents[1]
ROOT = BENCH_DIR.parent

FAMILIES = ("random", "singular", "boundary", "cross")
MMPR, COLD, SLSQP, LINE, OMPL = "mmpr", "mmpr cold", "SLSQP", "straight line + Ruckig", "OMPL RRTConnect + Ruckig"


# -- configuration ------------------------------------------------------------------------------
class Config:
    def __init__(self, quick: bool):
        self.quick = quick
        self.slsqp_cap = 5.0 if quick else 30.0
        self.slsqp_maxiter = 200
        self.ompl_time = 1.0 if quick else 5.0
        self.warm_repeats = 1 if quick else 3
        self.kin_sizes = (10_000,) if quick else (100_000,)
        self.kin_runs = 1 if quick else 5
        self.cli_runs = 1 if quick else 5


def load_problems(directory: Path = PROBLEMS_DIR) -> list[Problem]:
    paths = sorted(directory.glob("*.yaml"))
    if not paths:
        from .generator import generate, write

        paths = write(generate(), directory)
    return [Problem.load(p) for p in paths]


def _key(pb: Problem) -> tuple:
    m = re.match(r"(m\d|x\d\d)-", pb.name)
    return (m.group(1) if m else pb.name, pb.family)


def stratified(problems: list[Problem], per_group: int, per_cross: int) -> list[Problem]:
    """The first `per_group` problems of every (mode, family) and `per_cross` cross-mode ones
    (spread over the ordered mode pairs): the subset that SLSQP is run on."""
    out, seen = [], {}
    cross = [p for p in problems if p.family == "cross"]
    for pb in problems:
        if pb.family == "cross":
            continue
        k = _key(pb)
        if seen.get(k, 0) < per_group:
            seen[k] = seen.get(k, 0) + 1
            out.append(pb)
    step = max(1, len(cross) // max(per_cross, 1))
    return out + cross[::step][:per_cross]


def quick_problems(problems: list[Problem]) -> list[Problem]:
    return stratified(problems, 1, 1)


# -- running ----------------------------------------------------------------------------------
def git_state() -> str:
    """HEAD, and the uncommitted changes to tracked .py files (what was measured)."""
    import _results  # noqa: PLC0415 (benchmarks/_results.py, on the path of compare_bench.py)

    return _results.commit()


def run(problems: list[Problem], cfg: Config, log=print) -> dict:
    state = git_state()
    slsqp_set = stratified(problems, 1, 2) if cfg.quick else stratified(problems, 2, 6)  # 28 of 224
    if cfg.quick:
        slsqp_set = slsqp_set[:2]
    contenders = [(COLD, Mmpr(cold=True), problems),
                  (MMPR, Mmpr(repeats=cfg.warm_repeats), problems),
                  (LINE, StraightLine(), problems)]
    if ompl_available():
        contenders.append((OMPL, OmplRrt(time_limit=cfg.ompl_time), problems))
    contenders.append((SLSQP, Slsqp(maxiter=cfg.slsqp_maxiter, time_cap=cfg.slsqp_cap), slsqp_set))
    lb = {pb.name: time_lower_bound(pb.robot, pb.request) for pb in problems}
    results: dict[str, dict[str, Outcome]] = {}
    t_all = time.perf_counter()
    for name, fn, pbs in contenders:
        t0 = time.perf_counter()
        res = results[name] = {}
        for pb in pbs:
            res[pb.name] = fn(pb)
        ok = sum(o.success for o in res.values())
        log(f"{name}: {ok}/{len(pbs)} in {time.perf_counter() - t0:.1f} s")
    return {"results": results, "lower_bound": lb, "problems": problems, "slsqp_set": [p.name for p in slsqp_set],
            "ompl": ompl_available(), "wall": time.perf_counter() - t_all, "config": cfg, "git": state}


def kinematics_throughput(cfg: Config) -> list[dict]:
    sys.path.insert(0, str(BENCH_DIR))
    import kinematics_bench  # noqa: PLC0415

    from kinematics import Robot  # noqa: PLC0415

    rng = np.random.default_rng(0)
    return [kinematics_bench.bench(Robot(), m, n, cfg.kin_runs, rng) for m in (1, 2, 3, 4) for n in cfg.kin_sizes]


def cli_cold_wall(cfg: Config) -> dict:
    sys.path.insert(0, str(BENCH_DIR))
    import tempfile  # noqa: PLC0415

    import cli_bench  # noqa: PLC0415

    with tempfile.TemporaryDirectory() as tmp:
        cmd = [str(cli_bench.SCRIPT), str(cli_bench.SCENARIO), "-q", "-o", "out.csv"]
        env = dict(os.environ)
        cli_bench._time(cmd, Path(tmp), env)  # file cache
        walls = [cli_bench._time(cmd, Path(tmp), env) for _ in range(cfg.cli_runs)]
    return {"scenario": cli_bench.SCENARIO.name, "median": float(np.median(walls)), "runs": len(walls),
            "min": min(walls), "max": max(walls)}


# -- report ---------------------------------------------------------------------------------
def _versions() -> str:
    import casadi
    import ruckig
    import scipy

    v = [f"python {platform.python_version()}", f"numpy {np.__version__}", f"scipy {scipy.__version__}",
         f"casadi {casadi.__version__}", f"ruckig {getattr(ruckig, '__version__', '?')}"]
    try:
        from importlib.metadata import version

        v.append(f"ompl {version('ompl')}" if ompl_available() else "ompl not importable")
    except Exception:  # noqa: BLE001
        v.append("ompl not installed")
    return ", ".join(v)


def _ms(x: float) -> str:
    if not np.isfinite(x):
        return "-"
    return f"{x * 1e3:.0f}" if x >= 0.1 else f"{x * 1e3:.1f}"


def _pct(a, q):
    return float(np.percentile(a, q)) if len(a) else float("nan")


def _fmt(x, spec=".3f", suffix=""):
    return f"{x:{spec}}{suffix}" if np.isfinite(x) else "-"


def margins_active(o: Outcome) -> bool:
    """mmpr's solution has a margin binding (its optimiser keeps 1.1x the margin, more after a
    refinement): the smallest |det A|/eps_A or |det B|/eps_B along the motion is within 5 % of it."""
    refined = o.extra.get("status") == "refined"
    return o.extra.get("margin_ratio", np.inf) < 1.05 * 1.1 * (1.65 if refined else 1.0)


def report(out: dict, kin: list[dict] | None, cli: dict | None, command: str) -> str:
    res, lb, problems, cfg = out["results"], out["lower_bound"], out["problems"], out["config"]
    byname = {p.name: p for p in problems}
    names = [MMPR, COLD, SLSQP, LINE] + ([OMPL] if OMPL in res else [])
    mm = res[MMPR]
    L = []
    fam_count = {f: sum(p.family == f for p in problems) for f in FAMILIES}
    L.append(f"Run of {datetime.date.today().isoformat()}: {platform.machine()} ({cpu_name()}), {os.cpu_count()} CPUs, "
             f"{platform.system()} {platform.release()}; {_versions()}; BLAS threads "
             f"{os.environ.get('OPENBLAS_NUM_THREADS', 'default')} (set for every contender). "
             f"Code measured: {out.get('git', 'unknown')}. "
             f"Whole run {out['wall'] / 60:.1f} min{' (--quick)' if cfg.quick else ''}.")
    L.append("")
    L.append(f"Problems: {len(problems)} from `benchmarks/problems/` ({', '.join(f'{n} {f}' for f, n in fam_count.items())}); "
             f"SLSQP on {len(out['slsqp_set'])} of them (the first of each mode and family, "
             f"cross-mode spread over the mode pairs), time cap {cfg.slsqp_cap:g} s and maxiter "
             f"{cfg.slsqp_maxiter} per problem; OMPL time limit {cfg.ompl_time:g} s per piece.")
    L.append("")
    L.append("| contender | problems | success | planning time median (ms) | p90 (ms) | duration / lower bound median | p90 | "
             "mmpr faster by (median time, same problems) | mmpr duration / contender's (median, both solved) |")
    L.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for n in names:
        r = res[n]
        times = [o.t_plan for o in r.values()]
        ratios = [o.duration / lb[k] for k, o in r.items() if o.success]
        ok = sum(o.success for o in r.values())
        same = list(r)
        t_mm = float(np.median([mm[k].t_plan for k in same]))
        speed = float(np.median(times)) / t_mm
        both = [k for k in same if r[k].success and mm[k].success]
        dur = float(np.median([mm[k].duration / r[k].duration for k in both])) if both else float("nan")
        L.append(f"| {n} | {len(r)} | {ok}/{len(r)} ({100 * ok / len(r):.0f} %) | {_ms(np.median(times))} | "
                 f"{_ms(_pct(times, 90))} | {_fmt(_pct(ratios, 50))} | {_fmt(_pct(ratios, 90))} | "
                 f"{'-' if n == MMPR else f'{speed:.1f}x'} | {'-' if n == MMPR else _fmt(dur)} |")
    L.append("")
    def family_table(title: str, cell) -> None:
        """One row per contender, one column per family; cell(results, keys of the family)."""
        L.extend([title, "", "| contender | " + " | ".join(FAMILIES) + " |",
                  "|---|" + "---:|" * len(FAMILIES)])
        for n in names:
            r = res[n]
            cells = [cell(r, [k for k in r if byname[k].family == f]) for f in FAMILIES]
            L.append(f"| {n} | " + " | ".join(cells) + " |")
        L.append("")

    def success_cell(r, ks) -> str:
        return f"{sum(r[k].success for k in ks)}/{len(ks)}" if ks else "-"

    def duration_cell(r, ks) -> str:
        rs = [r[k].duration / lb[k] for k in ks if r[k].success]
        return f"{_pct(rs, 50):.3f} ({_pct(rs, 90):.3f})" if rs else "-"

    family_table("Success by family (successes / problems run):", success_cell)
    family_table("Duration / lower bound by family, median over each contender's successes "
                 "(p90 in brackets):", duration_cell)
    # mmpr's duration ratio with and without an active margin
    act = [k for k, o in mm.items() if o.success and margins_active(o)]
    free = [k for k, o in mm.items() if o.success and not margins_active(o)]
    med = lambda ks: float(np.median([mm[k].duration / lb[k] for k in ks])) if ks else float("nan")  # noqa: E731
    L.append(f"mmpr duration / lower bound: median {_fmt(med(free))} on the {len(free)} plans where no margin "
             f"is active, {_fmt(med(act))} on the {len(act)} where one is (smallest |det A|/eps_A or "
             f"|det B|/eps_B along the motion within 5 % of the optimiser's inflated margin); single-mode "
             f"without active margin: {_fmt(med([k for k in free if byname[k].family != 'cross']))}, "
             f"cross-mode: {_fmt(med([k for k in free if byname[k].family == 'cross']))}.")
    L.append("")
    # targets
    sl = res[SLSQP]
    t_sl = float(np.median([o.t_plan for o in sl.values()]))
    t_mm_sl = float(np.median([mm[k].t_plan for k in sl]))
    ok_sl = sum(o.success for o in sl.values()) / len(sl)
    ok_mm_sl = sum(mm[k].success for k in sl) / len(sl)
    ok_mm = sum(o.success for o in mm.values()) / len(mm)
    L.append("Targets (computed in this run):")
    L.append("")
    f20 = t_sl / t_mm_sl
    L.append(f"- mmpr >= 20x faster than SLSQP at equal or better success: {f20:.0f}x "
             f"(median {_ms(t_mm_sl)} ms vs {_ms(t_sl)} ms on SLSQP's {len(sl)} problems), success "
             f"{100 * ok_mm_sl:.0f} % vs {100 * ok_sl:.0f} %: "
             f"{'met' if f20 >= 20 and ok_mm_sl >= ok_sl else 'MISSED'}.")
    L.append(f"- 100 % success on the feasible set: {100 * ok_mm:.1f} % ({sum(o.success for o in mm.values())}/{len(mm)}): "
             f"{'met' if ok_mm == 1 else 'MISSED by ' + str(len(mm) - sum(o.success for o in mm.values())) + ' problems'}.")
    L.append(f"- median duration ratio <= 1.15 where the margins are not active: {_fmt(med(free))}: "
             f"{'met' if med(free) <= 1.15 else 'MISSED'}.")
    if OMPL in res:
        om = res[OMPL]
        t_om = float(np.median([o.t_plan for o in om.values()]))
        t_mmo = float(np.median([mm[k].t_plan for k in om]))
        both = [k for k in om if om[k].success and mm[k].success]
        d_mm = float(np.median([mm[k].duration / lb[k] for k in both])) if both else float("nan")
        d_om = float(np.median([om[k].duration / lb[k] for k in both])) if both else float("nan")
        q = np.array([mm[k].duration / om[k].duration for k in both])
        shorter, longer = int((q < 0.999).sum()), int((q > 1.001).sum())
        ahead = t_mmo < t_om and longer == 0 and shorter > 0
        L.append(f"- ahead of OMPL + Ruckig on planning time and duration: time median {_ms(t_mmo)} vs {_ms(t_om)} ms "
                 f"({t_om / t_mmo:.1f}x); duration / bound median {_fmt(d_mm)} vs {_fmt(d_om)}, mean "
                 f"{_fmt(float(np.mean([mm[k].duration / lb[k] for k in both])))} vs "
                 f"{_fmt(float(np.mean([om[k].duration / lb[k] for k in both])))} on the {len(both)} both solve, "
                 f"mmpr shorter on {shorter}, equal within 0.1 % on {len(both) - shorter - longer}, longer on "
                 f"{longer}; success {sum(o.success for o in mm.values())} vs {sum(o.success for o in om.values())}: "
                 f"{'met' if ahead else 'MISSED'} (met: faster at the median and never longer).")
    else:
        L.append("- ahead of OMPL + Ruckig: not measured (the `ompl` package is not installed here).")
    L.append("")
    if kin:
        L.append("Batch kinematics in the same process (`kinematics_bench.bench`, median of "
                 f"{cfg.kin_runs} runs): " + "; ".join(
                     f"mode {r['mode']}: IK {r['ik']:.3g} poses/s, DK {r['dk']:.3g} rho/s" for r in kin)
                 + f" (n = {kin[0]['n']:.0e}).")
    if cli:
        L.append(f"`mmpr-plan` cold wall time ({cli['scenario']}, fresh process each, `cli_bench`): median "
                 f"{cli['median']:.2f} s over {cli['runs']} runs (min {cli['min']:.2f}, max {cli['max']:.2f}).")
    L.append("")
    # failures
    L.append("Failures (problem: error):")
    L.append("")
    for n in names:
        bad = [(k, o.error) for k, o in res[n].items() if not o.success]
        if not bad:
            L.append(f"- {n}: none.")
            continue
        if n in (MMPR, COLD):
            L.append(f"- {n}: " + "; ".join(f"`{k}`: {e}" for k, e in bad))
        else:
            kinds: dict[str, list[str]] = {}
            for k, e in bad:
                kinds.setdefault(_kind(e), []).append(k)
            L.append(f"- {n}: " + "; ".join(f"{kind} ({len(ks)}): {', '.join(ks)}" for kind, ks in kinds.items()))
    L.append("")
    L.append(f"Command: `{command}`.")
    return "\n".join(L)


def _kind(err: str | None) -> str:
    e = err or "?"
    for pat, kind in (("time cap", "time cap"), ("DK branch", "DK branch lost"), ("det A margin", "det A margin"),
                      ("changes sign", "aspect left"), ("det B margin", "det B margin"), ("no path", "no path found"),
                      ("goal missed", "goal missed"), ("limit exceeded", "limit exceeded"),
                      ("NLP solver failed", "solver failed"), ("dense check failed", "dense check failed")):
        if pat in e:
            return kind
    return e[:80]


def dump_raw(out: dict, path: Path) -> None:
    data = {n: {k: asdict(o) for k, o in r.items()} for n, r in out["results"].items()}
    path.write_text(json.dumps({"results": data, "lower_bound": out["lower_bound"], "wall": out["wall"],
                                "slsqp_set": out["slsqp_set"], "config": vars(out["config"]),
                                "git": out.get("git")},
                               indent=1, default=float))
