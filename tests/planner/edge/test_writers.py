"""Writers: CSV, JointTrajectory YAML, PNG plot, atomic writes (synthetic trajectories)."""

from __future__ import annotations

import os
import stat
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml

from planner.edge import writers
from planner.model.problem import Limits, Margins
from planner.edge.scenario import Scenario
from planner.model.trajectory import Trajectory
from planner.checks.verification import verify_trajectory
from planner.edge.writers import (atomic_write_many, csv_bytes, plot_png_bytes, read_csv,
    trajectory_yaml_bytes, write_csv, write_plot, write_trajectory_yaml)
from synthetic_trajectory import SYNTHETIC_YAML
from synthetic_trajectory import synthetic_trajectory as viewer_trajectory
from cli_helpers import VALID_YAML, synthetic_trajectory
from trajectory_checks import check_trajectory

HEADER = "t,segment,mode,lock_change,rho1,rho2,rho3,v1,v2,v3,a1,a2,a3,j1,j2,j3,x,y,z,alpha,det_a,det_b"

try:
    YAML_LOADER = yaml.CSafeLoader
except AttributeError:  # pragma: no cover
    YAML_LOADER = yaml.SafeLoader


@pytest.fixture(scope="module")
def traj() -> Trajectory:
    return synthetic_trajectory()


WAYPOINT_YAML = VALID_YAML + "waypoints:\n  - {mode: 2, pose: {x: 0.05, y: 0.0, alpha: 0.1}}\n"
NO_SWITCH_YAML = VALID_YAML.replace("goal:  {mode: 1, pose: {x: 0.1, y: 0.1, z: 0.05}}",
                                    "goal:  {mode: 2, pose: {x: 0.0, y: 0.0, alpha: 0.0}}")


@pytest.mark.parametrize("make, yaml_text, dt", [
    (lambda: synthetic_trajectory(), VALID_YAML, 0.01),
    (lambda: synthetic_trajectory(dt=1e-3), VALID_YAML, 1e-3),
    (lambda: synthetic_trajectory(dt=0.003), VALID_YAML, 0.003),   # T/4 rounded up to the grid
    (lambda: synthetic_trajectory(waypoint=True), WAYPOINT_YAML, 0.01),
    (lambda: synthetic_trajectory(switch=False), NO_SWITCH_YAML, 0.01),
    (lambda: viewer_trajectory(), SYNTHETIC_YAML, 1e-3),
], ids=["default", "dt1ms", "dt3ms", "waypoint", "no-switch", "viewer"])
def test_the_hand_built_motions_are_valid_csvs(make, yaml_text, dt):
    """The fixtures are what mmpr writes: the verifier of the controller contract finds nothing,
    the certificate proves their margins, and the planner tests' independent checker agrees."""
    robot, request = Scenario.from_text(yaml_text).to_request()
    traj = make()
    result = verify_trajectory(robot, request, traj, certify=True, dt=dt)
    assert result.ok and not result.violations and result.certified, result
    check_trajectory(robot, request, traj)
    assert traj.t[-1] == pytest.approx((len(traj) - 1) * dt) and np.all(traj.j[-1] == 0.0)


def test_csv_header_and_one_row_per_sample(traj, tmp_path: Path):
    path = write_csv(traj, tmp_path / "a.csv")
    lines = path.read_text().splitlines()
    assert lines[0] == HEADER
    assert len(lines) == len(traj) + 1
    assert all(len(line.split(",")) == 22 for line in lines)
    assert path.read_bytes().endswith(b"\n") and b"\r" not in path.read_bytes()


def test_csv_round_trips_exactly(traj, tmp_path: Path):
    back = read_csv(write_csv(traj, tmp_path / "a.csv"))
    np.testing.assert_array_equal(back.table(), traj.table())
    assert back.segment.dtype.kind == "i" and back.mode.dtype.kind == "i"


def test_csv_integer_columns_and_float_format(traj):
    rows = [r.split(",") for r in csv_bytes(traj).decode().splitlines()[1:]]
    assert {r[1] for r in rows} == {"0", "1"} and {r[2] for r in rows} == {"1", "2"}
    assert {r[3] for r in rows} == {"0", "1"}   # lock_change: the switch's dwell rows
    for r, values in zip(rows, traj.table()):
        for cell, value in zip(r[4:], values[4:]):
            assert cell == repr(float(value))   # the shortest text that reads back exactly


def test_csv_locked_coordinates_are_written_at_zero(traj):
    back = np.array([r.split(",") for r in csv_bytes(traj).decode().splitlines()[1:]], dtype=float)
    mode = back[:, 2]
    assert np.all(back[mode == 2, 18] == 0.0)   # z locked in mode 2
    assert np.all(back[mode == 1, 19] == 0.0)   # alpha locked in mode 1


def test_same_trajectory_gives_byte_identical_files(traj, tmp_path: Path):
    assert csv_bytes(traj) == csv_bytes(synthetic_trajectory())
    assert trajectory_yaml_bytes(traj) == trajectory_yaml_bytes(synthetic_trajectory())
    lim, mar = Limits(1.0, 5.0, 50.0), Margins()
    assert plot_png_bytes(traj, lim, mar, "x") == plot_png_bytes(synthetic_trajectory(), lim, mar, "x")


def test_trajectory_yaml_is_one_joint_trajectory_per_segment(traj, tmp_path: Path):
    path = write_trajectory_yaml(traj, tmp_path / "a.yaml")
    doc = YAML_LOADER(path.read_text()).get_single_data()
    segs = doc["segments"]
    assert [s["index"] for s in segs] == sorted(set(traj.segment.tolist()))
    for s in segs:
        own = np.flatnonzero(traj.segment == s["index"])
        moving = own[traj.lock_change[own] == 0]
        # from where it may move (the last lock_change row of a switch) to the next segment's
        # first row (its stop, or the arrival at the next switch): at rest at both ends
        first = own[0] if moving[0] == own[0] else moving[0] - 1
        last = min(own[-1] + 1, len(traj) - 1)
        rows = np.arange(first, last + 1)
        assert traj.lock_change[first] == int(s["index"] > 0 and traj.mode[own[0]] != traj.mode[own[0] - 1])
        assert np.all(traj.v[[first, last]] == 0.0) and np.all(traj.a[[first, last]] == 0.0)
        assert {s["mode"]} == set(traj.mode[own].tolist())
        t0 = s["t_start"]["sec"] + 1e-9 * s["t_start"]["nanosec"]
        assert abs(t0 - traj.t[rows[0]]) < 1e-9
        msg = s["trajectory"]
        assert msg["joint_names"] == ["rho1", "rho2", "rho3"]
        assert msg["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}
        pts = msg["points"]
        assert len(pts) == len(rows)
        for p, k in zip(pts, rows):
            assert set(p) == {"positions", "velocities", "accelerations", "effort", "time_from_start"}
            assert p["positions"] == traj.rho[k].tolist()
            assert p["velocities"] == traj.v[k].tolist()
            assert p["accelerations"] == traj.a[k].tolist()
            tfs = p["time_from_start"]
            assert isinstance(tfs["sec"], int) and 0 <= tfs["nanosec"] < 1_000_000_000
            assert abs(t0 + tfs["sec"] + tfs["nanosec"] * 1e-9 - traj.t[k]) < 1e-9
        assert pts[0]["time_from_start"] == {"sec": 0, "nanosec": 0}
    assert last == len(traj) - 1
    # a mode switch is where consecutive segments' modes differ, as in the CSV
    modes = [s["mode"] for s in segs]
    assert modes == [2, 1]
    # all values are numbers for a YAML 1.1 reader (PyYAML reads '1e-05' as a string)
    assert all(isinstance(x, float) for s in segs for p in s["trajectory"]["points"] for x in p["velocities"])


@pytest.mark.parametrize("t, expect", [(0.0, (0, 0)), (1.5, (1, 500_000_000)),
                                       (2.9999999999, (3, 0)), (0.001, (0, 1_000_000)),
                                       (12.000000001, (12, 1))])
def test_time_from_start_split(t, expect):
    assert writers._time_from_start(t) == expect


def test_yaml_floats_read_back_as_floats_by_yaml_11():
    for value in (1e-05, -2.5e-10, 1e22, 0.1, -0.0, 3.0):
        text = writers._yaml_float(value)
        assert yaml.safe_load(text) == value and isinstance(yaml.safe_load(text), float)


def test_plot_is_a_png_without_software_stamp(traj, tmp_path: Path):
    path = write_plot(traj, tmp_path / "a.png", limits=Limits([1.0, 0.8, 1.0], 5.0, 50.0, (-3.0, 3.0)),
                      margins=Margins(), title="synthetic")
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"Software" not in data and b"matplotlib" not in data.lower()
    from matplotlib.image import imread
    img = imread(path)
    assert img.shape[0] > img.shape[1] > 500      # stacked panels: taller than wide


def _figure(traj, unit="mm"):
    fig = writers.plot_figure(traj, Limits([1.0, 0.8, 1.0], 5.0, 50.0, [[-3, 3], [-2, 2], [-3, 3]]),
                              Margins(), title="synthetic", unit=unit)
    fig.canvas.draw()
    return fig


def test_plot_legends_lie_right_of_the_panels_inside_the_figure(traj):
    fig = _figure(traj)
    renderer = fig.canvas.get_renderer()
    panels = [ax for ax in fig.axes if ax.get_legend() is not None]
    assert len(panels) == 7
    for ax in panels:
        box, leg = ax.get_window_extent(renderer), ax.get_legend().get_window_extent(renderer)
        assert leg.x0 >= box.x1, f"legend over the data of {ax.get_ylabel()}"
        assert leg.x1 <= fig.bbox.x1 and leg.y0 >= fig.bbox.y0, "legend cut off by the figure"


def test_plot_every_axis_names_its_unit(traj):
    fig = _figure(traj, unit="mm")
    labels = [ax.get_ylabel() for ax in fig.axes]
    for unit in ("(mm)", "(mm/s)", "(mm/s$^2$)", "(mm/s$^3$)", "(mm$^3$)", "x, y, z (mm)", "(rad)"):
        assert any(unit in lab for lab in labels), (unit, labels)
    assert any("mm$^3$" in lab and "mm$^4$" in lab for lab in labels)  # det A: mode 1 and 2-4
    assert all(lab.endswith(")") for lab in labels), labels
    assert fig.axes[6].get_xlabel() == "t (s)"


def _marks(ax, gid):
    out = []
    for artist in [*ax.lines, *ax.patches]:
        if artist.get_gid() == gid:
            xs = artist.get_xdata() if hasattr(artist, "get_xdata") else [artist.get_x(), artist.get_x() + artist.get_width()]
            out.append((float(min(xs)), float(max(xs))))
    return out


def test_plot_marks_switches_dwells_and_waypoints():
    wp = synthetic_trajectory(waypoint=True)
    events = writers.plot_events(wp)
    # the switch is the first row in the new mode: the arrival, where the dwell begins
    assert events == {"switches": [(2.0, 2, 1)], "dwells": [(2.0, 2.5)], "waypoints": [1.0]}
    fig = _figure(wp)
    for ax in fig.axes[:7]:
        assert _marks(ax, "switch") == [(2.0, 2.0)]
        assert _marks(ax, "waypoint") == [(1.0, 1.0)]
        [(a, b)] = _marks(ax, "dwell")
        assert a == pytest.approx(2.0) and b == pytest.approx(2.5)
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert "2\u21921" in texts and "mode 2" in texts and "mode 1" in texts


def test_plot_events_without_switch_or_waypoint():
    assert writers.plot_events(synthetic_trajectory(switch=False)) == {
        "switches": [], "dwells": [], "waypoints": []}
    plain = writers.plot_events(synthetic_trajectory())
    assert plain["switches"] == [(1.0, 2, 1)] and plain["dwells"] == [(1.0, 1.5)] and plain["waypoints"] == []


def test_plot_without_limits_or_margins(traj):
    assert plot_png_bytes(traj)[:4] == b"\x89PNG"


def test_single_sample_trajectory_is_written(traj, tmp_path: Path):
    one = Trajectory(**{f: getattr(traj, f)[:1] for f in ("t", "segment", "mode", "rho", "v", "a",
                                                          "j", "pose", "det_a", "det_b")})
    assert len(csv_bytes(one).splitlines()) == 2
    assert plot_png_bytes(one)[:4] == b"\x89PNG"


@pytest.mark.parametrize("field, value, message", [
    ("rho", np.nan, "non-finite rho1"), ("det_b", np.inf, "non-finite det_b"),
    ("t", None, "t decreases"), ("mode", 1.5, "not integral")])
def test_writers_refuse_bad_trajectories(traj, tmp_path: Path, field, value, message):
    arr = np.array(getattr(traj, field), dtype=float)
    if field == "t":
        arr[5] = arr[3]
        arr[6] = arr[2]
    elif arr.ndim == 2:
        arr[7, 0] = value
    else:
        arr[7] = value
    bad = replace(traj, **{field: arr})
    for write in (write_csv, write_trajectory_yaml, write_plot):
        target = tmp_path / "out.bin"
        with pytest.raises(ValueError, match=message):
            write(bad, target)
        assert not target.exists()
    assert list(tmp_path.iterdir()) == []


def test_empty_trajectory_is_refused(tmp_path: Path):
    empty = Trajectory(np.zeros(0), np.zeros(0, int), np.zeros(0, int), *(np.zeros((0, 3)),) * 4,
                       np.zeros((0, 4)), np.zeros(0), np.zeros(0))
    with pytest.raises(ValueError, match="no samples"):
        write_csv(empty, tmp_path / "e.csv")
    assert not (tmp_path / "e.csv").exists()


# -- atomic writes ------------------------------------------------------------------------------------
def test_atomic_write_replaces_existing_file_and_keeps_its_mode(tmp_path: Path):
    target = tmp_path / "a.csv"
    target.write_text("old")
    os.chmod(target, 0o640)
    writers.atomic_write(target, b"new")
    assert target.read_bytes() == b"new"
    assert stat.S_IMODE(target.stat().st_mode) == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["a.csv"]


def test_new_file_gets_umask_permissions_not_mkstemp_0600(tmp_path: Path):
    old = os.umask(0o022)
    try:
        writers.atomic_write(tmp_path / "n.csv", b"x")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "n.csv").stat().st_mode) == 0o644


def test_failure_while_staging_leaves_nothing_and_existing_untouched(tmp_path: Path, monkeypatch):
    a, b = tmp_path / "a.csv", tmp_path / "b.yaml"
    a.write_text("keep me")
    real_fdopen = os.fdopen
    count = {"n": 0}

    def flaky_fdopen(fd, *args, **kwargs):
        count["n"] += 1
        if count["n"] == 2:
            os.close(fd)
            raise OSError(28, "No space left on device")
        return real_fdopen(fd, *args, **kwargs)

    monkeypatch.setattr(writers.os, "fdopen", flaky_fdopen)
    with pytest.raises(OSError, match="No space"):
        atomic_write_many([(a, b"new a"), (b, b"new b")])
    assert a.read_text() == "keep me" and not b.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv"]


def test_interrupt_during_rename_cleans_up_temporaries(tmp_path: Path, monkeypatch):
    a = tmp_path / "a.csv"
    a.write_text("keep me")

    def interrupted(src, dst):
        raise KeyboardInterrupt

    monkeypatch.setattr(writers.os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        writers.atomic_write(a, b"new")
    assert a.read_text() == "keep me"
    assert [p.name for p in tmp_path.iterdir()] == ["a.csv"]


def test_missing_directory_raises_and_writes_nothing(traj, tmp_path: Path):
    with pytest.raises(FileNotFoundError):
        write_csv(traj, tmp_path / "nope" / "a.csv")
    assert list(tmp_path.iterdir()) == []


def test_a_fifo_target_is_refused_before_anything_is_written(tmp_path: Path):
    """The rename would make a FIFO (or a device node such as /dev/null, as root) a regular file."""
    a, fifo = tmp_path / "a.csv", tmp_path / "pipe.csv"
    a.write_bytes(b"old a")
    os.mkfifo(fifo)
    with pytest.raises(writers.OutputTargetError, match=r"pipe\.csv: is a FIFO \(named pipe\), not a regular file"):
        atomic_write_many([(a, b"new a"), (fifo, b"new")])
    assert stat.S_ISFIFO(os.stat(fifo).st_mode) and a.read_bytes() == b"old a"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "pipe.csv"]
    link = tmp_path / "link.csv"
    link.symlink_to(fifo)  # followed
    assert "FIFO" in writers.target_problem(link)


def test_target_problem_of_a_device_a_directory_and_regular_files(tmp_path: Path):
    """/dev/null is only examined (stat), never written."""
    if Path("/dev/null").exists():
        assert writers.target_problem(Path("/dev/null")).startswith("is a character device, not a regular file")
    assert writers.target_problem(tmp_path).startswith("is a directory")
    (tmp_path / "f").write_text("x")
    assert writers.target_problem(tmp_path / "f") is None and writers.target_problem(tmp_path / "new") is None
    (tmp_path / "dangling").symlink_to(tmp_path / "nowhere")
    assert writers.target_problem(tmp_path / "dangling") is None


def test_write_many_writes_all(tmp_path: Path):
    out = atomic_write_many([(tmp_path / "1", b"one"), (tmp_path / "2", b"two")])
    assert [p.read_bytes() for p in out] == [b"one", b"two"]


def test_relative_target_in_current_directory(traj, tmp_path: Path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write_csv(traj, "rel.csv")
    assert (tmp_path / "rel.csv").read_text().startswith(HEADER)


def test_plot_marks_pass_through_waypoints_where_they_are_passed():
    wp = synthetic_trajectory(waypoint=True)
    fig = writers.plot_figure(wp, passes=(0.4, 1.6))
    for ax in fig.axes[:7]:
        assert _marks(ax, "pass") == [(0.4, 0.4), (1.6, 1.6)]
    assert all(not _marks(ax, "pass") for ax in _figure(wp).axes[:7])  # none without
