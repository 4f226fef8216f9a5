"""Attacks on the CSV: every shipped scenario's mmpr-written rows are accepted (`mmpr-verify
--certify`, at 1, 4 and 10 ms), and a corrupted copy of them is rejected, with and without
--certify: exit 1 and a line naming the violated property with its time, value and bound.

Each attack starts from the rows `planner.plan` + `Plan.trajectory(dt)` give (exactly the bytes
`planner.edge.writers.csv_bytes` writes: checked below) and edits them as a table. The motion
between two rows is the cubic of the first row's jerk (the controller contract,
docs/scenarios.md); where an attack needs a violation that exists only between rows, the test
finds it on those cubics itself (dense evaluation, the robot's DK), not with the verifier.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

import numpy as np
import pytest
import yaml

from planner import plan
from planner.edge.scenario import Scenario
from planner.model.trajectory import Trajectory
from planner.checks.verification import verify_trajectory
from mmpr.verify import main as verify
from planner.edge.writers import csv_bytes

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
SHIPPED = sorted(p.stem for p in SCENARIOS.glob("*.yaml"))  # not scenarios/infeasible/
DT = 0.001  # s, the shipped scenarios' output.dt
COARSE = 0.1  # s: rows far enough apart for a violation between them within the other limits
bites = pytest.mark.bites

COLS = Trajectory.CSV_COLUMNS
C = {name: k for k, name in enumerate(COLS)}
T, SEG, MODE, LOCK, DET_A, DET_B = (C[n] for n in ("t", "segment", "mode", "lock_change", "det_a", "det_b"))
RHO, V, A, J = ([C[f"{p}{i}"] for i in (1, 2, 3)] for p in ("rho", "v", "a", "j"))
POSE = [C[n] for n in ("x", "y", "z", "alpha")]
INTS = {SEG, MODE, LOCK}
LINE = re.compile(r"^(\w+) at t = (\S+) s\b.*value (\S+), bound (\S+)$")
"""A violation line of mmpr-verify: check, time, value, bound (`Violation.__str__`)."""


# -- the rows and their files ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def planned():
    """name -> (robot, request, Plan): each scenario planned once for the module."""
    @cache
    def get(name: str):
        robot, request = Scenario.from_yaml(SCENARIOS / f"{name}.yaml").to_request()
        return robot, request, plan(robot, request)
    return get


def rows(planned, name: str, dt: float = DT) -> np.ndarray:
    """The mmpr-written rows of a scenario at output period dt, as an editable table (n, 22)."""
    return planned(name)[2].trajectory(dt).table().copy()


def csv_text(tab: np.ndarray) -> bytes:
    """A table as mmpr writes it (`csv_bytes`: repr floats, integer columns as integers),
    whatever it holds (a fractional segment cell stays fractional)."""
    def cell(k: int, x: float) -> str:
        return repr(int(x)) if k in INTS and x == int(x) else repr(x)
    lines = [",".join(COLS)] + [",".join(cell(k, x) for k, x in enumerate(row)) for row in tab.tolist()]
    return ("\n".join(lines) + "\n").encode("ascii")


def scenario_copy(path: Path, name: str, dt: float | None = None, **changes) -> Path:
    """A copy of a shipped scenario at `path`, with output.dt = dt and each top-level key of
    `changes` updated (a mapping is merged into the scenario's one)."""
    data = yaml.safe_load((SCENARIOS / f"{name}.yaml").read_text())
    for key, value in changes.items():
        data[key] = {**data.get(key, {}), **value} if isinstance(value, dict) else value
    if dt is not None:
        data["output"] = {"dt": dt}
    path.write_text(yaml.safe_dump(data))
    return path


def run(scenario: Path, tab: np.ndarray, tmp_path: Path, capsys, *extra: str) -> tuple[int, str]:
    """mmpr-verify SCENARIO CSV [extra] on the table: (exit status, stdout)."""
    csv = tmp_path / "rows.csv"
    csv.write_bytes(csv_text(tab))
    capsys.readouterr()
    code = verify([str(scenario), str(csv), *extra])
    return code, capsys.readouterr().out


def violations(out: str) -> list[tuple[str, float, float, float]]:
    """(check, t, value, bound) of every violation line of mmpr-verify's output."""
    return [(m[1], float(m[2]), float(m[3]), float(m[4])) for m in map(LINE.match, out.splitlines()) if m]


def rejected(scenario: Path, tab: np.ndarray, tmp_path: Path, capsys, *expected) -> list[tuple]:
    """mmpr-verify rejects the table, with and without --certify: exit 1, and for each of
    `expected` (a check name, or a tuple of alternatives) a line naming it with its time, value
    and bound. Returns the violations of the --certify run."""
    found = []
    for extra in ((), ("--certify",)):
        code, out = run(scenario, tab, tmp_path, capsys, *extra)
        assert code == 1, f"mmpr-verify {' '.join(extra)}: exit {code}, expected 1 (violated):\n{out}"
        found = violations(out)
        for want in expected:
            alts = (want,) if isinstance(want, str) else want
            assert any(c in alts for c, *_ in found), \
                f"mmpr-verify {' '.join(extra)}: no {' or '.join(alts)} line with time, value and bound:\n{out}"
    return found


def shipped(name: str) -> Path:
    return SCENARIOS / f"{name}.yaml"


# -- editing rows ---------------------------------------------------------------------------------------
def splice(tab: np.ndarray, before, after, dt: float, gap: float | None) -> np.ndarray:
    """Rows `before` then rows `after` (index arrays), the segment column renumbered 0, 1, ...
    in order; gap None: every row on the grid (t = k dt), else the `after` rows keep their
    spacing and the first is `gap` s after the last `before` row."""
    out = np.vstack([tab[before], tab[after]])
    if gap is None:
        out[:, T] = np.arange(len(out)) * dt
    else:
        nb = len(before)
        out[nb:, T] += out[nb - 1, T] + gap - out[nb, T]
    out[:, SEG] = np.concatenate([[0], np.cumsum(np.diff(out[:, SEG]) != 0)])
    return out


def step(tab: np.ndarray, k: int) -> None:
    """Row k + 1's rho, v, a where row k's cubic (its jerk held to the next row) leads."""
    h = tab[k + 1, T] - tab[k, T]
    r, v, a, j = (tab[k, c] for c in (RHO, V, A, J))
    tab[k + 1, RHO] = r + h * (v + h * (a / 2 + h * j / 6))
    tab[k + 1, V] = v + h * (a + h * j / 2)
    tab[k + 1, A] = a + h * j


def refresh(planned, name: str, tab: np.ndarray, rows_: list[int]) -> None:
    """The pose, det_a and det_b columns of some rows: the robot's at the row's rho (the DK
    solution nearest to the row's old pose)."""
    robot, request, _ = planned(name)
    for r in rows_:
        m = int(tab[r, MODE])
        X = robot.dk_nearest(m, tab[r, RHO][None], request.working_mode,
                             robot.from_full(m, tab[r, POSE][None], tol=np.inf))
        tab[r, POSE] = robot.to_full(m, X)[0]
        tab[r, DET_A] = robot.det_a(m, X, tab[r, RHO][None])[0]
        tab[r, DET_B] = robot.det_b(m, X, tab[r, RHO][None])[0]


def between(planned, name: str, tab: np.ndarray, per: int = 64):
    """The motion between the rows, on their cubics: `per` instants in each interval [t_k, t_k+1):
    (interval k (m,), times (m,), rho (m, 3), full pose (m, 4) by the DK nearest to the rows' poses)."""
    robot, request, _ = planned(name)
    n = len(tab)
    k = np.repeat(np.arange(n - 1), per)
    h = np.diff(tab[:, T])[k]
    s = (np.tile(np.arange(per), n - 1) / per * h)[:, None]
    rho = tab[k][:, RHO] + s * (tab[k][:, V] + s * (tab[k][:, A] / 2 + s * tab[k][:, J] / 6))
    full = np.empty((len(k), 4))
    for m in np.unique(tab[k, MODE]).astype(int):
        sel = tab[k, MODE] == m
        x0, x1 = (robot.from_full(m, tab[k[sel] + d][:, POSE], tol=np.inf) for d in (0, 1))
        w = s[sel] / h[sel][:, None]
        full[sel] = robot.to_full(m, robot.dk_nearest(m, rho[sel], request.working_mode, x0 + w * (x1 - x0)))
    return k, tab[k, T] + s[:, 0], rho, full


def first_switch(tab: np.ndarray) -> tuple[int, int]:
    """The first and last lock_change row of the first switch."""
    lock = np.flatnonzero(tab[:, LOCK])
    last = lock[0] + int(np.argmax(np.diff(np.append(lock, lock[-1] + 2)) > 1))
    return int(lock[0]), int(last)


def strictly_between(t: float, tab: np.ndarray) -> bool:
    """t (printed to 1 us) is inside an interval of the rows, at no row."""
    return bool(np.abs(tab[:, T] - t).min() > 2e-6)


# -- the untouched rows ------------------------------------------------------------------------------------
@pytest.mark.parametrize("dt", [0.001, 0.004, 0.01])
@pytest.mark.parametrize("name", SHIPPED)
def test_the_untouched_rows_are_accepted_and_certified(name, dt, planned, tmp_path, capsys):
    traj = planned(name)[2].trajectory(dt)
    tab = traj.table()
    assert csv_text(tab) == csv_bytes(traj)  # the attacks below start from mmpr's own bytes
    scn = shipped(name) if Scenario.from_yaml(shipped(name)).output.dt == dt else \
        scenario_copy(tmp_path / "s.yaml", name, dt)
    code, out = run(scn, tab, tmp_path, capsys, "--certify")
    assert code == 0 and out.startswith("ok:") and "certified:" in out, out


# -- attacks on the structure: stops, switches, the grid ---------------------------------------------------
@bites
@pytest.mark.parametrize("timing", ["on-grid", "0.5 s gap"])
@pytest.mark.parametrize("resume", ["mode-2 rows from x = -0.25", "mode-1 rows from x = -0.25"])
def test_the_aspect_change_detour_cut_out(resume, timing, planned, tmp_path, capsys):
    """aspect-change-mode2 crosses mode 2's singularity x = -9/40 by a detour in mode 1 (a
    switch at x = -0.2, a translation to x = -0.25, a switch back). Cut out: the mode-2 rows up
    to the switch, then either the mode-2 motion from x = -0.25 on (from the row where it may
    move, as a plain stop) or the mode-1 rows from x = -0.25 on (the detour's arrival, then the
    switch back): a jump across the singularity."""
    tab = rows(planned, "aspect-change-mode2")
    seg, x = tab[:, SEG], tab[:, C["x"]]
    before = np.flatnonzero(seg == 0)
    if resume.startswith("mode-2"):
        after = np.flatnonzero(seg == 2)[int(tab[seg == 2, LOCK].sum()) - 1:]
        tab[after[0], LOCK] = 0
        expected = ("continuity", "switch")
    else:
        after = np.flatnonzero(((seg == 1) & (x <= -0.25 + 1e-6)) | (seg == 2))
        expected = ("switch", "continuity", "lock_change")
    assert abs(x[before[-1]] + 0.2) < 1e-6 and np.all(x[after] <= -0.25 + 1e-6)  # a jump across x = -9/40
    cut = splice(tab, before, after, DT, None if timing == "on-grid" else 0.5)
    found = rejected(shipped("aspect-change-mode2"), cut, tmp_path, capsys, expected)
    if timing != "on-grid":
        assert "grid" in {c for c, *_ in found}


@bites
@pytest.mark.parametrize("gap", [None, 0.3])
def test_the_whole_first_segment_removed(gap, planned, tmp_path, capsys):
    """mode2-to-mode4: its start row, then (0.3 s later, or on the grid) the mode-4 rows."""
    tab = rows(planned, "mode2-to-mode4")
    cut = splice(tab, [0], np.flatnonzero(tab[:, SEG] == 1), DT, gap)
    rejected(shipped("mode2-to-mode4"), cut, tmp_path, capsys, ("switch", "continuity"),
             *(["grid"] if gap else []))


@bites
def test_a_1_5_s_gap_across_the_switch(planned, tmp_path, capsys):
    """mode2-to-mode4: the row before the switch, then the row after its lock_change rows 1.5 s
    later (the switch's rows dropped)."""
    tab = rows(planned, "mode2-to-mode4")
    first, last = first_switch(tab)
    cut = splice(tab, np.arange(first), np.arange(last + 1, len(tab)), DT, 1.5)
    rejected(shipped("mode2-to-mode4"), cut, tmp_path, capsys, "grid", "lock_change")


@bites
@pytest.mark.parametrize("timing,check", [("on-grid", "dwell"), ("times kept", "grid")])
def test_the_switch_dwell_cut_to_one_interval(timing, check, planned, tmp_path, capsys):
    """mode2-to-mode4: of the switch's lock_change rows only the first and the last are kept,
    the rest of the motion moved earlier (on the grid: a 1 ms dwell) or not (a hole in the grid)."""
    tab = rows(planned, "mode2-to-mode4")
    first, last = first_switch(tab)
    keep = tab[last, T] - tab[first, T]
    cut = splice(tab, np.arange(first + 1), np.arange(last, len(tab)), DT, None if timing == "on-grid" else keep)
    rejected(shipped("mode2-to-mode4"), cut, tmp_path, capsys, check)


@bites
def test_the_last_row_at_the_goal_but_moving(planned, tmp_path, capsys):
    tab = rows(planned, "mode2-move")
    tab[-1, V] = (0.5, 0.32, 0.38)
    rejected(shipped("mode2-move"), tab, tmp_path, capsys, "rest")


@bites
def test_the_first_row_moving_for_a_start_at_rest(planned, tmp_path, capsys):
    tab = rows(planned, "mode2-move")
    tab[0, V] = tab[50, V]
    rejected(shipped("mode2-move"), tab, tmp_path, capsys, "rest")


@bites
def test_a_row_off_the_grid(planned, tmp_path, capsys):
    tab = rows(planned, "mode2-move")
    tab[200, T] += DT / 3
    rejected(shipped("mode2-move"), tab, tmp_path, capsys, ("grid", "continuity"))


@bites
@pytest.mark.parametrize("where", ["one moving row", "a new segment from a moving row"])
def test_a_mode_change_while_moving(where, planned, tmp_path, capsys):
    """mode2-to-mode4: the mode column set to 4 on a moving mode-2 row (alone, or from there
    to the switch as a segment of its own)."""
    tab = rows(planned, "mode2-to-mode4")
    first, _ = first_switch(tab)
    k = first // 2
    assert np.abs(tab[k, V]).max() > 0.1  # moving
    span = slice(k, k + 1) if where == "one moving row" else slice(k, first)
    tab[span, MODE] = 4
    if where != "one moving row":
        tab[k:, SEG] += 1
    rejected(shipped("mode2-to-mode4"), tab, tmp_path, capsys, ("mode_change", "lock_change"))


# -- attacks on the columns ---------------------------------------------------------------------------------
@bites
@pytest.mark.parametrize("col,value", [("det_a", 123.0), ("det_b", -7.0)])
def test_a_determinant_column_made_up(col, value, planned, tmp_path, capsys):
    tab = rows(planned, "mode2-move")
    tab[:, C[col]] = value
    rejected(shipped("mode2-move"), tab, tmp_path, capsys, "column")


@bites
def test_a_jerk_column_of_49(planned, tmp_path, capsys):
    tab = rows(planned, "mode2-move")
    tab[:, J] = 49.0  # within max_jerk = 50, but not the motion's
    rejected(shipped("mode2-move"), tab, tmp_path, capsys, ("continuity", "jerk"))


@bites
def test_a_locked_coordinate_moved(planned, tmp_path, capsys):
    """z = 0.3 on the mode-2 rows of mode2-to-mode4 (mode 2 locks z at 0)."""
    tab = rows(planned, "mode2-to-mode4")
    tab[tab[:, MODE] == 2, C["z"]] = 0.3
    rejected(shipped("mode2-to-mode4"), tab, tmp_path, capsys, "locked_coordinate")


def fractional_segment(planned) -> np.ndarray:
    tab = rows(planned, "mode2-move")
    tab[200, SEG] = 0.7
    return tab


@bites
def test_a_fractional_segment_cell(planned, tmp_path, capsys):
    """segment = 0.7 on one row. mmpr-verify's CSV reader refuses it before the verifier does,
    so the verifier is asked too, on the rows as read (that cell kept)."""
    tab = fractional_segment(planned)
    robot, request, _ = planned("mode2-move")
    traj = Trajectory(*(tab[:, c] for c in (T, SEG, MODE)), tab[:, RHO], tab[:, V], tab[:, A], tab[:, J],
                      tab[:, POSE], tab[:, DET_A], tab[:, DET_B], tab[:, LOCK])
    found = verify_trajectory(robot, request, traj, dt=DT)
    assert [(v.t, v.value) for v in found.violations if v.check == "column"] == [(tab[200, T], 0.7)], str(found)
    for extra in ((), ("--certify",)):
        code, out = run(shipped("mode2-move"), tab, tmp_path, capsys, *extra)
        assert code == 1 and any(line.startswith("column at t = 0.200000 s") for line in out.splitlines()), out


def test_a_fractional_segment_cell_is_reported_with_time_value_and_bound(planned, tmp_path, capsys):
    found = rejected(shipped("mode2-move"), fractional_segment(planned), tmp_path, capsys, "column")
    assert ("column", 0.2, 0.7) in [f[:3] for f in found], found


# -- limits between the rows ------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def coarse(planned, tmp_path_factory):
    """name -> (scenario copy at output.dt = COARSE, a copy of its rows): checked accepted untouched."""
    d = tmp_path_factory.mktemp("coarse")

    @cache
    def get(name: str):
        scn = scenario_copy(d / f"{name}.yaml", name, COARSE)
        tab = rows(planned, name, COARSE)
        csv = d / f"{name}.csv"
        csv.write_bytes(csv_text(tab))
        assert verify([str(scn), str(csv), "--certify"]) == 0  # the premise: mmpr's rows are valid
        return scn, tab

    return lambda name: (get(name)[0], get(name)[1].copy())


@bites
def test_a_velocity_peak_between_two_rows(planned, coarse, tmp_path, capsys):
    """mode2-to-mode4 at 100 ms: at the row of its largest speed (at v_max), the row's
    acceleration and jerk set so that its cubic's velocity peaks at 1.01 v_max halfway to the
    next row, which is where that cubic leads (back at the row's velocity): both rows within
    v_max, the jerk and acceleration within theirs."""
    scn, tab = coarse("mode2-to-mode4")
    lim = planned("mode2-to-mode4")[1].limits
    moving = np.flatnonzero((tab[:-1, LOCK] == 0) & (tab[1:, LOCK] == 0) & (np.diff(tab[:, SEG]) == 0))
    k, i = np.unravel_index(int(np.argmax(np.abs(tab[moving][:, V]))), (len(moving), 3))
    k = int(moving[k])
    h, v = tab[k + 1, T] - tab[k, T], tab[k, V[i]]
    a = np.sign(v) * 4 * (1.01 * lim.max_velocity[i] - abs(v)) / h  # v + a h / 4 at h / 2
    tab[k, A[i]], tab[k, J[i]] = a, -2 * a / h
    step(tab, k)
    refresh(planned, "mode2-to-mode4", tab, [k + 1])
    assert np.abs(tab[[k, k + 1]][:, V]).max() <= lim.max_velocity.max() * (1 + 1e-12)  # the rows are within
    assert abs(a) <= lim.max_acceleration[i] and abs(2 * a / h) <= lim.max_jerk[i]
    found = rejected(scn, tab, tmp_path, capsys, "velocity")
    assert any(c == "velocity" and tab[k, T] < t < tab[k + 1, T] and value > lim.max_velocity[i]
               for c, t, value, _ in found), found  # where it is: between the rows


@bites
def test_an_acceleration_above_its_limit_on_a_row(planned, coarse, tmp_path, capsys):
    """mode2-to-mode4 at 100 ms: a row's acceleration at 1.01 a_max, its neighbours' jerks
    reaching and leaving it (the row and the next where their cubics lead)."""
    scn, tab = coarse("mode2-to-mode4")
    amax = planned("mode2-to-mode4")[1].limits.max_acceleration
    moving = np.flatnonzero((tab[:, LOCK] == 0) & (np.arange(len(tab)) > 0) & (np.arange(len(tab)) < len(tab) - 2))
    k, i = np.unravel_index(int(np.argmax(np.abs(tab[moving][:, A]))), (len(moving), 3))
    k = int(moving[k])
    h = tab[k, T] - tab[k - 1, T]
    target = 1.01 * amax[i] * np.sign(tab[k, A[i]])
    tab[k - 1, J[i]] += (target - tab[k, A[i]]) / h
    step(tab, k - 1)
    tab[k, J[i]] = (tab[k + 1, A[i]] - target) / h
    step(tab, k)
    refresh(planned, "mode2-to-mode4", tab, [k, k + 1])
    found = rejected(scn, tab, tmp_path, capsys, "acceleration")
    assert any(c == "acceleration" and abs(t - tab[k, T]) < 2e-6 and v > amax[i] for c, t, v, _ in found), found


# bounds-and-scaling has a stroke and pose bounds, but its plan keeps them only through the
# verifier: under MMPR_ACCEPT_EVERYTHING (tests/conftest.py) it is another motion, which has no
# rows on a 100 ms grid within its stroke (GridError). The bounds are added to mode2-to-mode4,
# the same start and goal, planned the same either way.
BOUNDED = "mode2-to-mode4"


@bites
def test_a_pose_bound_passed_only_between_rows(planned, coarse, tmp_path, capsys):
    """mode2-to-mode4 at 100 ms with a pose bound just inside the motion's extreme between two
    rows, outside every row (the coordinate and side where the motion passes the rows most)."""
    _, tab = coarse(BOUNDED)
    *_, full = between(planned, BOUNDED, tab)
    gaps = []  # (how far the motion passes the rows, coordinate, side)
    for q, c in enumerate(("x", "y", "z", "alpha")):
        gaps += [(tab[:, POSE[q]].min() - full[:, q].min(), c, 0), (full[:, q].max() - tab[:, POSE[q]].max(), c, 1)]
    gap, c, side = max(gaps)
    assert gap > 1e-5, gaps  # the premise: the motion between the rows goes beyond them
    q = ("x", "y", "z", "alpha").index(c)
    bound = [-np.pi, np.pi] if c == "alpha" else [-10.0, 10.0]
    bound[side] = float(full[:, q].min() + gap / 2 if side == 0 else full[:, q].max() - gap / 2)
    scn = scenario_copy(tmp_path / "s.yaml", BOUNDED, COARSE, pose_bounds={c: bound})
    found = rejected(scn, tab, tmp_path, capsys, "pose_bound")
    assert all(strictly_between(t, tab) for ch, t, *_ in found if ch == "pose_bound"), found


@bites
def test_a_stroke_passed_only_between_rows(planned, coarse, tmp_path, capsys):
    """mode2-to-mode4 at 100 ms: its actuators move monotonically between rests, so an excursion
    is added at the goal (the jerk pattern J (1, -2, 0, 2, -1) from rest back to rest at the
    goal: rho's extreme halfway between two rows), then the stroke of that actuator is moved
    to just inside the excursion's extreme, outside every row."""
    _, tab = coarse(BOUNDED)
    top = tab[-1, RHO] >= tab[:, RHO].max(axis=0) - 1e-12
    bottom = tab[-1, RHO] <= tab[:, RHO].min(axis=0) + 1e-12
    assert np.any(top | bottom)  # the premise: the goal is an actuator's extreme
    i = int(np.argmax(top | bottom))
    up = bool(top[i])
    pattern = np.array([1.0, -2.0, 0.0, 2.0, -1.0]) * (10.0 if up else -10.0)
    n0 = len(tab) - 1
    tab = np.vstack([tab, np.repeat(tab[-1:], len(pattern), axis=0)])
    tab[n0 + 1:, T] += COARSE * np.arange(1, len(pattern) + 1)
    for q, jq in enumerate(pattern):
        tab[n0 + q, J[i]] = jq
        step(tab, n0 + q)
    assert abs(tab[-1, RHO[i]] - tab[n0, RHO[i]]) < 1e-12 and np.abs(tab[-1, V + A]).max() < 1e-12
    tab[-1, RHO[i]] = tab[n0, RHO[i]]  # back at the goal, at rest (to rounding)
    tab[-1, V + A] = 0.0
    refresh(planned, BOUNDED, tab, list(range(n0 + 1, len(tab))))
    _, _, rho, _ = between(planned, BOUNDED, tab)
    beyond = rho[:, i].max() - tab[:, RHO[i]].max() if up else tab[:, RHO[i]].min() - rho[:, i].min()
    assert beyond > 1e-4  # the premise: the excursion passes every row
    unbounded = scenario_copy(tmp_path / "u.yaml", BOUNDED, COARSE)
    assert run(unbounded, tab, tmp_path, capsys, "--certify")[0] == 0  # the premise: a valid motion
    lo, hi = (np.asarray(b, float) for b in planned(BOUNDED)[1].limits.stroke_bounds())
    if up:
        hi[i] = tab[:, RHO[i]].max() + beyond / 2
    else:
        lo[i] = tab[:, RHO[i]].min() - beyond / 2
    scn = scenario_copy(tmp_path / "s.yaml", BOUNDED, COARSE,
                        limits={"stroke": [[float(lo[q]), float(hi[q])] for q in range(3)]})
    found = rejected(scn, tab, tmp_path, capsys, "stroke")
    assert all(strictly_between(t, tab) for ch, t, *_ in found if ch == "stroke"), found


# -- the certificate ----------------------------------------------------------------------------------------
@pytest.mark.bites_certificate
@pytest.mark.parametrize("name,dt,where", [("tight-margin", 0.001, "at the goal"),
                                          ("aspect-change-mode4", 0.01, "between the samples")])
def test_a_margin_the_sampled_check_passes_is_refused_by_the_certificate(name, dt, where, planned, tmp_path,
                                                                         capsys):
    """The det A margin of the mode where the motion comes closest to it, set just above the
    motion's minimum, where the sampled check passes it:

    - tight-margin: the minimum is the goal's |det A| (a row's, the cubics do not dip below it
      by more than rounding); 5e-10 above it, within the sampled check's relative tolerance;
    - aspect-change-mode4 at 10 ms: its mode-4 legs pass |det A|'s minimum between the rows, and
      between the verifier's samples: halfway between that minimum (found densely on the rows'
      cubics here) and the rows' one.

    The claim is false: the certificate must refuse it."""
    robot, _, _ = planned(name)
    tab = rows(planned, name, dt)
    if where == "at the goal":
        mode = int(tab[-1, MODE])
        on_rows = np.abs(tab[tab[:, MODE] == mode, DET_A]).min()
        assert on_rows == abs(tab[-1, DET_A])
        eps, lowest = on_rows * (1 + 5e-10), on_rows
    else:
        k, _, rho, full = between(planned, name, tab)
        lowest = np.empty(len(k))
        for m in np.unique(tab[k, MODE]).astype(int):
            sel = tab[k, MODE] == m
            lowest[sel] = np.abs(robot.det_a(m, robot.from_full(m, full[sel], tol=np.inf), rho[sel]))
        mode = int(tab[k[np.argmin(lowest)], MODE])
        lowest = lowest.min()
        on_rows = np.abs(tab[tab[:, MODE] == mode, DET_A]).min()
        assert lowest < on_rows * (1 - 1e-6), (lowest, on_rows)  # the premise: the cubics dip below the rows
        eps = (lowest + on_rows) / 2
    scn = scenario_copy(tmp_path / "s.yaml", name, dt, margins={"det_a": {mode: float(eps)}})
    code, out = run(scn, tab, tmp_path, capsys)
    assert code == 0, out  # the premise: the sampled check passes it
    code, out = run(scn, tab, tmp_path, capsys, "--certify")
    assert code == 1 and "certificate" in {c for c, *_ in violations(out)}, \
        f"eps {eps!r}, the motion's minimum {lowest!r}, the rows' {on_rows!r}:\n{out}"
