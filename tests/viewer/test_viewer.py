"""mmpr-view without a browser: the scene geometry, frames, dwells, the HTML's content, the
GIF, and the command's errors."""

from __future__ import annotations

import io
import json
import re
from dataclasses import replace

import numpy as np
import pytest

from kinematics import Robot
from planner.model.problem import Margins
from planner.edge.writers import csv_bytes
from synthetic_trajectory import DWELL, synthetic_trajectory
from mmpr import view as cli
from viewer.html import MOVING, _PLATFORM, build_figure, playback_html_bytes
from viewer.scene import Scene, dwell_intervals, frame_rows, nearest_rows


@pytest.fixture(scope="module")
def traj():
    return synthetic_trajectory()


@pytest.fixture(scope="module")
def scene(traj):
    return Scene.from_trajectory(traj, Robot())


def test_scene_points_are_the_robots(scene, traj):
    robot = Robot()
    l = robot.geometry.l
    assert np.allclose(np.linalg.norm(scene.B - scene.C, axis=-1), l, atol=1e-9 * l)
    base = robot.geometry.base_points()
    assert np.allclose(scene.B, base[None] + traj.rho[..., None] * np.array([0.0, 1.0, 0.0]), atol=1e-12)
    assert np.allclose(scene.C[:, 1], traj.pose[:, :3], atol=1e-12)  # C2 = P
    assert scene.guide_y[0] < traj.rho.min() and scene.guide_y[1] > traj.rho.max()
    box = scene.bounds()
    pts = np.concatenate([scene.B.reshape(-1, 3), scene.C.reshape(-1, 3)])
    assert (pts >= box[:, 0]).all() and (pts <= box[:, 1]).all()


def test_dwells_are_the_rests_between_segments(traj):
    (t0, t1), = dwell_intervals(traj)
    assert t0 == pytest.approx(0.6) and t1 - t0 == pytest.approx(DWELL)
    moving = replace(traj, v=traj.v + 1e-3)
    assert dwell_intervals(moving) == ()


def test_frames_subsample_in_time():
    t = np.arange(0, 10001) * 1e-3
    rows = frame_rows(t)
    assert len(rows) <= 300 and rows[0] == 0 and rows[-1] == len(t) - 1
    assert np.all(np.diff(rows) > 0)
    assert len(rows) == 251 and np.diff(t[rows]).max() <= 1 / 25 + 1e-3  # real time, 25 fps
    long = frame_rows(np.arange(0, 100001) * 1e-3)
    assert len(long) == 300
    short = frame_rows(t[:501])  # 0.5 s: real time at 25 frames per second
    assert len(short) == 14
    targets = np.random.default_rng(0).uniform(-1, 11, 500)
    k = nearest_rows(t[rows], targets)
    brute = np.abs(t[rows][None] - targets[:, None]).argmin(axis=1)
    assert np.allclose(np.abs(t[rows][k] - targets), np.abs(t[rows][brute] - targets))


def test_figure_frames_show_the_csv_rows(scene):
    fig, rows = build_figure(scene, Margins())
    assert len(fig.frames) == len(rows) <= 300
    k = len(rows) // 2
    frame = fig.frames[k]
    assert list(frame.traces) == list(MOVING)
    plat = frame.data[MOVING.index(_PLATFORM)]
    assert np.allclose(np.column_stack([plat.x, plat.y, plat.z]), scene.C[rows[k]])
    r = int(rows[k])
    assert f"segment {scene.segment[r]}" in frame.layout.title.text
    assert f"mode {scene.mode[r]}" in frame.layout.title.text
    in_dwell = [f for f, rr in zip(fig.frames, rows) if 0.6 < scene.t[rr] < 0.9]
    assert in_dwell and all("dwell" in f.layout.title.text for f in in_dwell)


def test_html_is_self_contained(scene):
    html = playback_html_bytes(scene, Margins(), "synthetic", max_frames=50).decode()
    assert "<script src=" not in html and "cdn" not in html.lower().split("plotly.js v")[0][-2000:]
    assert len(html) > 3_000_000  # plotly.js itself is embedded
    meta = json.loads(re.search(r"var meta = (\{.*?\});", html).group(1))
    assert len(meta["t"]) <= 50 and meta["name"] == "synthetic"
    assert any(meta["dwell"]) and not all(meta["dwell"])
    assert "location.hash" in html and "hashchange" in html
    odd = playback_html_bytes(scene, Margins(), "a</script><b>&", max_frames=5).decode()
    assert "a</script>" not in odd  # a name cannot end the page's scripts


def test_gif_plays_in_real_time(scene):
    from PIL import Image

    from viewer.gif import playback_gif_bytes

    data = playback_gif_bytes(scene, Margins(), "synthetic", max_frames=20, size=(6.0, 3.2), dpi=50)
    im = Image.open(io.BytesIO(data))
    rows = frame_rows(scene.t, 20, 15.0)
    assert im.n_frames == len(rows)
    total, frames = 0, []
    for k in range(im.n_frames):
        im.seek(k)
        total += im.info["duration"]
        frames.append(np.asarray(im.convert("RGB")).astype(int))
    assert total / 1000 == pytest.approx(scene.duration, abs=0.03 * scene.duration + 0.05)
    assert np.abs(frames[0] - frames[len(frames) // 2]).sum() > 0


def test_a_gif_titled_with_dollars_renders_them_as_text(scene):
    """matplotlib would read "$$" in the frame title as mathtext and fail."""
    from viewer.gif import playback_gif_bytes
    assert playback_gif_bytes(scene, Margins(), "$$", max_frames=2, size=(3.0, 2.0), dpi=30)[:6] == b"GIF89a"


def test_cli_writes_html_and_gif(tmp_path, traj):
    (tmp_path / "t.csv").write_bytes(csv_bytes(traj))
    assert cli.main([str(tmp_path / "t.csv"), "-o", str(tmp_path / "r.html"), "--gif",
                     str(tmp_path / "r.gif"), "--max-frames", "20"]) == 0
    assert (tmp_path / "r.html").stat().st_size > 3_000_000
    assert (tmp_path / "r.gif").read_bytes()[:6] == b"GIF89a"


@pytest.mark.parametrize("case", ["no-output", "suffix", "missing", "header", "robot", "scenario"])
def test_cli_bad_input_names_the_cause_and_writes_nothing(tmp_path, traj, capsys, case):
    csv = tmp_path / "t.csv"
    csv.write_bytes(csv_bytes(traj))
    out = tmp_path / "r.html"
    args = [str(csv), "-o", str(out)]
    expect = {"no-output": "-o HTML", "suffix": ".html", "missing": "no such file",
              "header": "header must be t,segment,mode", "robot": "another robot", "scenario": "robot.l"}[case]
    if case == "no-output":
        args = [str(csv)]
    elif case == "suffix":
        args = [str(csv), "-o", str(tmp_path / "r.htm")]
    elif case == "missing":
        args[0] = str(tmp_path / "nope.csv")
    elif case == "header":
        csv.write_text("t,rho\n0,1\n")
    elif case == "robot":
        scn = tmp_path / "s.yaml"
        scn.write_text("robot: {d1: 0.6, d2: 1.2, d3: 0.12, d4: 0.08, l: 1.1}\n"
                       "limits: {max_velocity: 1, max_acceleration: 5, max_jerk: 50}\n"
                       "start: {mode: 1, pose: {x: 0, y: 0, z: 0}}\ngoal: {mode: 1, pose: {x: 0.1, y: 0, z: 0}}\n")
        args += ["--scenario", str(scn)]
    elif case == "scenario":
        scn = tmp_path / "s.yaml"
        scn.write_text("robot: {l: -1}\nlimits: {max_velocity: 1, max_acceleration: 5, max_jerk: 50}\n"
                       "start: {mode: 1, pose: {x: 0, y: 0, z: 0}}\ngoal: {mode: 1, pose: {x: 0.1, y: 0, z: 0}}\n")
        args += ["--scenario", str(scn)]
    with pytest.raises(SystemExit) as exc:
        cli.main(args)
    assert exc.value.code == 2
    assert expect in capsys.readouterr().err
    assert not out.exists() and not list(tmp_path.glob(".r.html*"))


@pytest.mark.parametrize("option, name", [("-o", "r.html"), ("--gif", "r.gif")])
def test_cli_refuses_a_fifo_as_output_and_leaves_it(tmp_path, traj, capsys, option, name):
    import os
    import stat
    csv = tmp_path / "t.csv"
    csv.write_bytes(csv_bytes(traj))
    os.mkfifo(tmp_path / name)
    with pytest.raises(SystemExit) as exc:
        cli.main([str(csv), option, str(tmp_path / name)])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert f"{option}: {tmp_path / name} is a FIFO (named pipe), not a regular file" in err and "Traceback" not in err
    assert stat.S_ISFIFO(os.stat(tmp_path / name).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["t.csv", name])


def test_mmpr_plan_view_writes_the_page_of_the_planned_csv(tmp_path):
    from pathlib import Path

    from mmpr import plan as plan_cli
    from planner.edge.writers import read_csv

    scenario = Path(__file__).resolve().parents[2] / "scenarios" / "mode2-move.yaml"
    csv, page = tmp_path / "m.csv", tmp_path / "m.html"
    assert plan_cli.main([str(scenario), "-o", str(csv), "--view", str(page), "-q"]) == 0
    traj = read_csv(csv)
    meta = json.loads(re.search(r"var meta = (\{.*?\});", page.read_text()).group(1))
    rows = frame_rows(traj.t)
    assert meta["t"] == traj.t[rows].tolist() and meta["mode"] == [2] * len(rows)


def test_the_page_marks_pass_through_waypoints_at_the_platform(traj):
    plain = Scene.from_trajectory(traj, Robot())
    marked = Scene.from_trajectory(traj, Robot(), passes=(0.3,))
    fig, _ = build_figure(marked, Margins(), max_frames=20)
    (trace,) = [d for d in fig.data if d.name == "pass-through waypoint"]
    k = nearest_rows(marked.t, [0.3])
    assert np.allclose([trace.x[0], trace.y[0], trace.z[0]], marked.platform_centre(k)[0])
    assert list(fig.frames[0].traces) == list(MOVING)  # the moving traces keep their indices
    assert not [d for d in build_figure(plain, Margins(), max_frames=20)[0].data if d.name == "pass-through waypoint"]
