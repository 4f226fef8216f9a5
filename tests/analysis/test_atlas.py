"""Reach atlas: deterministic whatever the workers (1, 2, a worker killed mid-run), resumable,
every reached cell's motion verified, every unreachable cause agreeing with the kinematics."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from analysis.atlas import COLUMNS, COMPARED, AtlasSpec, PartsDir, ResumeError, run_atlas
from mmpr.analyze import main as analyze
from analysis.query import aspect_of
from kinematics import Mode, Robot
from planner import Margins, Waypoint, plan, verify_motion
from planner.checks.verification import verify_trajectory
from planner.edge.executor import Executor

pytestmark = [pytest.mark.dask]

ROBOT = Robot()
MODE = Mode.PLANAR_XY
SPEC = AtlasSpec(MODE, Waypoint(MODE, ROBOT.home_pose(MODE)), grid=(8, 8), chunk=4, robot=ROBOT)


def assert_same(a, b) -> None:
    for c in COMPARED:
        x, y = a.table[c], b.table[c]
        same = np.array_equal(x, y, equal_nan=True) if x.dtype == float else bool((x == y).all())
        assert same, f"column {c} differs"


@pytest.fixture(scope="module")
def two():
    with Executor(workers=2) as ex:
        yield ex


@pytest.fixture(scope="module")
def reference(two, tmp_path_factory):
    return run_atlas(SPEC, tmp_path_factory.mktemp("ref") / "parts", two, progress=False)


def test_reference_has_every_kind_of_cell(reference):
    counts = reference.counts()
    # the comparisons below mean something only if reached and unreachable cells both occur
    assert counts["ok"] >= 8 and counts["outside"] >= 8 and counts["aspect"] >= 8
    assert sum(counts.values()) == SPEC.n
    assert list(reference.table["index"]) == list(range(SPEC.n))
    assert reference.planned == SPEC.n_chunks and reference.resumed == 0


def test_one_worker_gives_the_same_table(reference, tmp_path):
    with Executor(workers=1) as ex:
        assert ex.n_workers == 1
        one = run_atlas(SPEC, tmp_path / "parts", ex, progress=False)
    assert_same(one, reference)


def test_killed_worker_loses_no_chunk(two, reference, tmp_path):
    killed: list[int] = []

    def kill_a_busy_worker(k, rows):
        # the scheduler may hold the next chunk for a moment between two chunks, so a busy
        # worker is looked for over a short while, and again at the next finished chunk
        if killed:
            return
        deadline = time.monotonic() + 1.0
        while time.monotonic() < deadline:
            busy = [w for w, keys in two.client.processing().items() if keys]
            if busy:
                pid = two.worker_pids()[busy[0]]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
                return
            time.sleep(0.005)

    after = run_atlas(SPEC, tmp_path / "parts", two, progress=False, on_chunk=kill_a_busy_worker)
    assert killed, "no chunk was ever in flight to lose"
    assert killed[0] not in two.worker_pids().values()  # its nanny restarted it
    assert after.planned == SPEC.n_chunks
    assert_same(after, reference)


def test_interrupted_atlas_resumes_from_its_chunks(two, reference, tmp_path):
    parts = tmp_path / "parts"

    def stop_after_three(k, rows):
        if len(list(parts.glob("chunk-*.json"))) >= 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_atlas(SPEC, parts, two, progress=False, on_chunk=stop_after_three)
    saved = len(list(parts.glob("chunk-*.json")))
    assert 3 <= saved < SPEC.n_chunks
    resumed = run_atlas(SPEC, parts, two, progress=False)
    assert resumed.resumed == saved and resumed.planned == SPEC.n_chunks - saved
    assert_same(resumed, reference)


def test_resume_refuses_other_parameters(tmp_path):
    PartsDir(tmp_path, SPEC.params()).open()
    other = AtlasSpec(MODE, SPEC.start, grid=(8, 6), chunk=4, robot=ROBOT)
    with pytest.raises(ResumeError, match=r"grid: \[8, 8\] there, \[8, 6\] now"):
        PartsDir(tmp_path, other.params()).open()


def test_causes_agree_with_the_kinematics(reference):
    t = reference.table
    goals = SPEC.goals()
    margins = Margins(robot=ROBOT)
    home = aspect_of(MODE, SPEC.start.pose, SPEC.working_mode)
    for n, goal in enumerate(goals):
        rho = ROBOT.ik(MODE, goal, SPEC.working_mode)
        if not np.isfinite(rho).all():
            expect = "outside"
        else:
            da, db = ROBOT.margins(MODE, goal, rho)
            if da < margins.det_a[MODE] or db < margins.det_b[MODE]:
                expect = "margin"
            elif aspect_of(MODE, goal, SPEC.working_mode) != home:
                expect = "aspect"  # the home policy cannot change the aspect within a mode
            else:
                expect = "ok"
        assert t["cause"][n] == expect, f"cell {n} at {goal.tolist()}: {t['message'][n]}"
        assert t["reachable"][n] == (expect == "ok")


def test_reached_cells_pass_the_verifier(reference):
    t = reference.table
    ok = np.flatnonzero(t["reachable"] == 1)
    assert np.isfinite(t["duration"][ok]).all() and (t["route"][ok] == "2").all()
    assert (t["margin_a"][ok] >= 1.0).all() and (t["margin_b"][ok] >= 1.0).all()
    assert np.isnan(t["duration"][t["reachable"] == 0]).all()
    l = ROBOT.geometry.l
    margins = Margins(robot=ROBOT)
    order = ok[np.argsort(t["duration"][ok])]
    for n in (order[0], order[len(order) // 2], order[-1]):
        goal = SPEC.goals([n])[0]
        request = SPEC.request(goal)
        result = plan(ROBOT, request)
        assert result.duration == t["duration"][n]
        assert verify_motion(ROBOT, request, result.motion).ok
        traj = result.trajectory(1e-3)
        assert verify_trajectory(ROBOT, request, traj).ok  # the 1 ms samples, on their own
        pose = ROBOT.from_full(MODE, traj.pose)
        assert np.abs(ROBOT.constraints(MODE, pose, traj.rho)).max() < 1e-8 * l ** 2
        assert np.abs(pose[-1] - goal).max() < 1e-6 * l
        # the table's margin is the verifier's (its own dense samples): close to the 1 ms ones
        ratio = np.abs(traj.det_a).min() / margins.det_a[MODE]
        assert ratio >= 1.0 and np.isclose(ratio, t["margin_a"][n], rtol=1e-2)


def test_cli_writes_table_and_map(tmp_path, capsys):
    out = tmp_path / "atlas"
    assert analyze(["atlas", "--mode", "4", "--grid", "5x4", "--workers", "1", "-o", str(out),
                    "--json"]) == 0
    stdout = capsys.readouterr().out
    csv = (out / "atlas_mode4_wm1_1_1.csv").read_text().splitlines()
    assert csv[0].split(",") == list(COLUMNS) and len(csv) == 1 + 20
    assert (out / "atlas_mode4_wm1_1_1.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not (out / "atlas_mode4_wm1_1_1.parts").exists()
    summary = json.loads(stdout.strip().splitlines()[-1])
    assert summary["poses"] == 20 and sum(summary["counts"].values()) == 20
    assert "atlas mode 4 from home" in stdout


@pytest.mark.parametrize("args, field", [
    (["--grid", "1x5"], "--grid"),
    (["--grid", "8x"], "--grid"),
    (["--from", "0.9,0,0"], "--from"),
    (["--from", "7:0,0,0"], "--from"),
    (["--limits", "1,2"], "--limits"),
    (["--workers", "0"], "--workers"),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "--workers"),
])
def test_cli_bad_input(tmp_path, capsys, args, field):
    with pytest.raises(SystemExit) as exc:
        analyze(["atlas", "--mode", "2", "-o", str(tmp_path / "o"), *args])
    assert exc.value.code == 2
    assert field in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_unreachable_scheduler_is_named():
    with pytest.raises(OSError, match="--scheduler tcp://127.0.0.1:1: cannot connect"):
        with Executor(scheduler="tcp://127.0.0.1:1", connect_timeout=0.5):
            pass


@pytest.mark.slow
@pytest.mark.subprocess
def test_cli_interrupted_exits_130_and_the_rerun_resumes(tmp_path):
    root = Path(__file__).resolve().parents[2]
    cmd = [sys.executable, "-m", "mmpr.analyze", "atlas", "--mode", "2", "--grid", "6x6", "--chunk", "2",
           "--workers", "1", "-o", str(tmp_path), "--json"]
    parts = tmp_path / "atlas_mode2_wm1_1_1.parts"
    proc = subprocess.Popen(cmd, cwd=root, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while len(list(parts.glob("chunk-*.json"))) < 2 and proc.poll() is None \
                and time.monotonic() < deadline:
            time.sleep(0.05)
        assert proc.poll() is None, proc.communicate()
        os.killpg(proc.pid, signal.SIGINT)  # what a terminal's ^C does
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "run the same command again to resume" in err
    saved = len(list(parts.glob("chunk-*.json")))
    assert 2 <= saved < 18 and not (tmp_path / "atlas_mode2_wm1_1_1.csv").exists()
    again = subprocess.run(cmd, cwd=root, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0, again.stderr
    summary = json.loads(again.stdout.strip().splitlines()[-1])
    assert summary["chunks_resumed"] == saved and summary["chunks_planned"] == 18 - saved
    assert len((tmp_path / "atlas_mode2_wm1_1_1.csv").read_text().splitlines()) == 1 + 36
    assert not parts.exists()


@pytest.mark.slow
def test_stop_ends_the_workers_without_waiting_for_their_tasks(tmp_path):
    def sleeper(path: str) -> str:  # marks its start, then takes a minute
        Path(path).touch()
        time.sleep(60)
        return "finished"

    import psutil

    paths = [str(tmp_path / f"task{i}.started") for i in range(2)]
    with Executor(workers=2) as ex:
        futures = [ex.client.submit(sleeper, p, pure=False) for p in paths]
        deadline = time.monotonic() + 30
        while not all(Path(p).exists() for p in paths) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert all(f.status == "pending" for f in futures)  # both running
        procs = [psutil.Process(pid) for pid in ex.worker_pids().values()]
        t0 = time.monotonic()
        ex.stop()
        took = time.monotonic() - t0
    assert took < 10.0  # not the tasks' 60 s
    assert not any(p.is_running() and p.status() != psutil.STATUS_ZOMBIE for p in procs)
