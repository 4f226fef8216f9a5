"""mmpr-sim and the MuJoCo model (sim/): the closure matches kinematics, plans play within the
tolerance, a CSV that the robot cannot follow fails naming the time and the coordinate."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from kinematics import Robot  # noqa: E402
from mmpr.sim import main as sim_main  # noqa: E402
from planner import plan  # noqa: E402
from planner.edge.scenario import Scenario  # noqa: E402
from planner.edge.writers import write_csv  # noqa: E402
from sim.model import LOCKABLE, assemble, build_mjcf, mode_locks  # noqa: E402
from sim.playback import DEFAULT_TOLERANCE, play  # noqa: E402

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"

# A cross-mode scenario the defaults were not tuned on (none of the shipped ones): 3 -> 1.
UNTUNED = """name: untuned-3-to-1
limits: {max_velocity: 0.8, max_acceleration: 4.0, max_jerk: 40.0, max_force: [400, 400, 400]}
robot: {inertia: {platform_mass: 2.0, gravity: [0, -9.81, 0]}}
transitions: {policy: home, dwell: 0.2}
start: {mode: 3, pose: {x: 0.08, y: -0.05, alpha: 0.12}}
goal: {mode: 1, pose: {x: -0.06, y: 0.1, z: 0.08}}
"""


@pytest.fixture(scope="module")
def untuned(tmp_path_factory):
    """(scenario path, CSV path, Trajectory) of UNTUNED planned with the library."""
    d = tmp_path_factory.mktemp("sim")
    scn = d / "untuned.yaml"
    scn.write_text(UNTUNED)
    scenario = Scenario.from_yaml(scn)
    robot, request = scenario.to_request()
    traj = plan(robot, request).trajectory(scenario.output.dt)
    csv = d / "untuned.csv"
    write_csv(traj, csv)
    return scn, csv, traj


def _sites(m, d, prefix):
    return np.array([d.site(f"{prefix}{i}").xpos for i in (1, 2, 3)])


@pytest.mark.parametrize("robot", [Robot(), Robot(0.6, 1.2, 0.15, 0.08, 1.1)], ids=["paper", "other"])
def test_the_mjcf_closure_matches_kinematics_at_random_poses_of_every_mode(robot):
    """Assembled at a random pose of each mode, the model's B_i, C_i are kinematics' points and
    every leg's tip meets its platform point (leg length l to 1e-9 l); the equality
    constraints' residuals (positions and velocities) are 0 there."""
    rng = np.random.default_rng(3)
    wm = (1, 1, 1)
    model = None
    for mode in (1, 2, 3, 4):
        done = 0
        while done < 5:
            X = rng.uniform([-0.15, -0.3, -0.3], [0.15, 0.3, 0.3])
            rho = robot.ik(mode, X, wm)
            if not np.isfinite(rho).all():  # outside the workspace
                continue
            done += 1
            full = robot.to_full(mode, X)
            qpos, qvel, lengths = assemble(robot, wm, mode, full, rho, rng.uniform(-0.5, 0.5, 3))
            if model is None:
                model = mujoco.MjModel.from_xml_string(build_mjcf(robot, wm, mode=mode))
                data = mujoco.MjData(model)
            for j in LOCKABLE:  # this mode's locks
                data.eq_active[model.equality(f"lock_{j}").id] = j in mode_locks(mode)
            data.qpos[:], data.qvel[:] = qpos, qvel
            mujoco.mj_forward(model, data)
            B, C = robot.points(mode, X, rho)
            l = robot.geometry.l
            np.testing.assert_allclose(_sites(model, data, "B"), B, atol=1e-12 * l)
            np.testing.assert_allclose(_sites(model, data, "C"), C, atol=1e-12 * l)
            legs = np.linalg.norm(_sites(model, data, "tip") - _sites(model, data, "B"), axis=1)
            np.testing.assert_allclose(legs, l, atol=1e-9 * l)
            assert np.abs(_sites(model, data, "tip") - C).max() <= 1e-9 * l
            assert np.abs(lengths - l).max() <= 1e-9 * l
            # every active equality (legs and locks) holds, in position and velocity
            assert data.ne == 9 + 3 and np.abs(data.efc_pos[:data.ne]).max() <= 1e-9 * l
            assert np.abs(data.efc_vel[:data.ne]).max() <= 1e-9


def test_mode_locks_hold_what_the_modes_table_locks():
    assert mode_locks(1) == ("rx", "ry", "rz")  # translation: no rotation
    assert mode_locks(2) == ("pz", "rx", "ry")  # z = 0, alpha about z
    assert mode_locks(3) == ("pz", "ry", "rz")  # z = 0, alpha about -x
    assert mode_locks(4) == ("px", "rx", "ry")  # x = 0, alpha about z
    assert all(len(mode_locks(m)) == 3 for m in (1, 2, 3, 4))  # 6 - 3 free coordinates


def test_mjcf_writes_a_model_mujoco_loads_with_three_actuators_and_the_legs_equalities(untuned, tmp_path, capsys):
    scn, csv, traj = untuned
    xml = tmp_path / "robot.xml"
    assert sim_main([str(scn), str(csv), "--mjcf", str(xml)]) == 0
    m = mujoco.MjModel.from_xml_path(str(xml))
    assert m.nu == 3 and [m.actuator(i).name for i in range(3)] == ["rho1", "rho2", "rho3"]
    connect = [i for i in range(m.neq) if m.eq_type[i] == mujoco.mjtEq.mjEQ_CONNECT]
    assert [m.equality(i).name for i in connect] == ["leg1", "leg2", "leg3"]
    assert m.nkey == 1  # the CSV's first row assembled: the legs close there
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    assert np.abs(_sites(m, d, "tip") - _sites(m, d, "C")).max() <= 1e-9
    active = {m.equality(i).name for i in range(m.neq) if m.eq_active0[i]}
    assert active == {"leg1", "leg2", "leg3", "lock_pz", "lock_ry", "lock_rz"}  # mode 3 first


def test_an_untuned_cross_mode_plan_plays_within_the_tolerance(untuned, tmp_path, capsys):
    scn, csv, traj = untuned
    assert sorted(set(traj.mode.tolist())) == [1, 3]
    report = tmp_path / "sim.json"
    assert sim_main([str(scn), str(csv), "--report", str(report)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("ok:") and "largest pose deviation" in out
    rep = json.loads(report.read_text())
    assert rep["ok"] and rep["max_deviation"]["value"] <= DEFAULT_TOLERANCE
    assert max(c["value"] for c in rep["closure"]) <= DEFAULT_TOLERANCE
    # peak forces per segment, with gravity on (2 kg platform): none is zero, all under 400
    assert len(rep["forces"]) == int(traj.segment.max()) + 1
    peaks = np.array([f["peak"] for f in rep["forces"]])
    assert (peaks > 0).all() and (peaks < 400).all()


def _write_like(csv: Path, traj, tmp_path: Path, **changes) -> Path:
    out = tmp_path / "changed.csv"
    write_csv(dataclasses.replace(traj, **changes), out)
    return out


@pytest.mark.parametrize("actuator", [0, 2])
def test_one_actuator_offset_by_a_hundredth_of_l_from_a_row_on_fails(untuned, tmp_path, capsys, actuator):
    scn, csv, traj = untuned
    rho = traj.rho.copy()
    k = len(traj) // 3
    rho[k:, actuator] += 0.01 * Robot().geometry.l
    bad = _write_like(csv, traj, tmp_path, rho=rho)
    assert sim_main([str(scn), str(bad)]) == 1
    out = capsys.readouterr().out
    first = out.splitlines()[0]
    assert first.startswith("t = ") and "deviation: the platform's" in first
    t = float(first.split()[2])
    assert t >= traj.t[k]  # not before the offset


def test_a_rho_jump_at_one_row_fails(untuned, tmp_path, capsys):
    scn, csv, traj = untuned
    rho = traj.rho.copy()
    k = len(traj) // 2
    rho[k, 1] += 0.02
    assert sim_main([str(scn), str(_write_like(csv, traj, tmp_path, rho=rho))]) == 1
    assert "deviation" in capsys.readouterr().out


def test_a_wrong_locked_coordinate_fails_naming_it(untuned, tmp_path, capsys):
    """Mode 3 locks z: a CSV whose z is 0.01 l there is not what the locked robot does."""
    scn, csv, traj = untuned
    pose = traj.pose.copy()
    sel = np.flatnonzero(traj.mode == 3)[10:]
    pose[sel, 2] = 0.01
    assert sim_main([str(scn), str(_write_like(csv, traj, tmp_path, pose=pose))]) == 1
    out = capsys.readouterr().out
    assert "z (locked)" in out.splitlines()[0]


def test_the_force_limit_is_checked_on_the_simulated_forces(untuned, tmp_path, capsys):
    scn, csv, traj = untuned
    low = tmp_path / "low.yaml"
    low.write_text(UNTUNED.replace("max_force: [400, 400, 400]", "max_force: [400, 1.0, 400]"))
    assert sim_main([str(low), str(csv)]) == 1
    assert "force: actuator 2 pushes with" in capsys.readouterr().out


def test_bad_input_exits_2(untuned, tmp_path, capsys):
    scn, csv, traj = untuned
    broken = tmp_path / "broken.csv"
    broken.write_text("t,rho\n0,1\n")
    assert sim_main([str(scn), str(broken)]) == 2
    bad = tmp_path / "bad.yaml"
    bad.write_text(UNTUNED.replace("platform_mass: 2.0", "platform_mass: -2.0"))
    assert sim_main([str(bad), str(csv)]) == 2
    assert "robot.inertia.platform_mass" in capsys.readouterr().err
    assert sim_main([str(scn), str(csv), "--tolerance", "0"]) == 2
    assert sim_main([str(scn), str(csv), "--mjcf", "/dev/null"]) == 2


def test_the_planner_ignores_inertia_and_max_force():
    """The same motion with and without the simulation's fields."""
    with_fields = Scenario.from_text(UNTUNED)
    without = Scenario.from_text(UNTUNED.replace(", max_force: [400, 400, 400]", "").replace(
        "robot: {inertia: {platform_mass: 2.0, gravity: [0, -9.81, 0]}}\n", ""))
    assert repr(with_fields.to_request()[1]) == repr(without.to_request()[1])


def _all_scenarios():
    return sorted(p.stem for p in SCENARIOS.glob("*.yaml"))


@pytest.mark.parametrize("name", _all_scenarios())
def test_every_shipped_scenario_plays_within_the_tolerance(name):
    """Planned with the library and played with the defaults."""
    scenario = Scenario.from_yaml(SCENARIOS / f"{name}.yaml")
    robot, request = scenario.to_request()
    traj = plan(robot, request).trajectory(scenario.output.dt)
    result = play(robot, traj, scenario.working_mode)
    assert result.ok, [f.line() for f in result.failures]
    assert result.worst[2] > 0 and max(c for c, _ in result.closure) > 0  # it measured something


def test_view_writes_the_page_of_the_simulated_robot(untuned, tmp_path, capsys):
    scn, csv, traj = untuned
    page = tmp_path / "sim.html"
    assert sim_main([str(scn), str(csv), "--view", str(page)]) == 0
    text = page.read_text()
    assert "untuned-3-to-1 (simulated)" in text and "<html" in text.lower()


def test_an_output_on_an_input_is_refused(untuned, capsys):
    scn, csv, traj = untuned
    before = csv.read_bytes()
    assert sim_main([str(scn), str(csv), "--report", str(csv)]) == 2
    assert "is the trajectory CSV" in capsys.readouterr().err and csv.read_bytes() == before


def test_the_quaternion_of_an_opposite_leg_is_a_half_turn():
    from sim.model import _quat_between, _rotate
    a = np.array([0.0, -1.0, 0.0])
    for b in (np.array([0.0, 1.0, 0.0]), np.array([0.6, 0.0, 0.8]), a):
        q = _quat_between(a, b)
        assert abs(np.linalg.norm(q) - 1) < 1e-12 and np.allclose(_rotate(q, a), b, atol=1e-12)


def _python_blocks(path: Path) -> list[str]:
    import re
    return re.findall(r"^```python[ \t]*\n(.*?)^```", path.read_text(), re.S | re.M)


def test_the_docs_python_blocks_run(untuned, tmp_path, monkeypatch):
    """docs/simulation.md: the library use (from the repository root) and the replay in MuJoCo's
    viewer (in a directory with robot.xml and plan.csv; the viewer window replaced by a stub)."""
    import contextlib
    import types
    library, replay = _python_blocks(Path(__file__).resolve().parents[2] / "docs" / "simulation.md")
    monkeypatch.chdir(Path(__file__).resolve().parents[2])
    exec(compile(library, "simulation.md", "exec"), {})
    scn, csv, traj = untuned
    monkeypatch.chdir(tmp_path)
    assert sim_main([str(scn), str(csv), "--mjcf", "robot.xml"]) == 0
    (tmp_path / "plan.csv").write_bytes(csv.read_bytes())
    synced = []
    stub = types.SimpleNamespace(launch_passive=lambda m, d: contextlib.nullcontext(
        types.SimpleNamespace(sync=lambda: synced.append(d.qpos[:3].copy()))))
    monkeypatch.setitem(__import__("sys").modules, "mujoco.viewer", stub)
    monkeypatch.setattr(mujoco, "viewer", stub, raising=False)
    exec(compile(replay, "simulation.md", "exec"), {})
    assert len(synced) == len(traj)
    assert np.abs(synced[-1] - traj.pose[-1, :3]).max() < 5e-3  # it followed the plan to its end


def test_an_interrupt_during_the_simulation_writes_nothing(untuned, tmp_path, monkeypatch):
    """^C while stepping unwinds (mmpr._entry turns it into exit 130): no output, no temporary."""
    scn, csv, traj = untuned
    calls = []
    real = mujoco.mj_step

    def step(m, d):
        calls.append(1)
        if len(calls) == 500:
            raise KeyboardInterrupt
        real(m, d)

    monkeypatch.setattr(mujoco, "mj_step", step)
    with pytest.raises(KeyboardInterrupt):
        sim_main([str(scn), str(csv), "--report", str(tmp_path / "r.json"), "--mjcf", str(tmp_path / "m.xml")])
    assert list(tmp_path.iterdir()) == []


def test_a_robot_in_mm_is_the_same_robot():
    """The paper's robot in mm (every length x 1000): the same deviation relative to l."""
    text = """limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
goal: {mode: 2, pose: {x: -0.1, y: 0.2, alpha: -0.1}}
"""
    mm = ("robot: {d1: 500, d2: 1000, d3: 100, d4: 100, l: 1000, unit: mm}\nlimits: {max_velocity: 1000.0, "
          "max_acceleration: 5000.0, max_jerk: 50000.0}\nstart: {mode: 2, pose: {x: 100, y: 0.0, alpha: 0.2}}\n"
          "goal: {mode: 2, pose: {x: -100, y: 200, alpha: -0.1}}\n")
    out = []
    for t in (text, mm):
        s = Scenario.from_text(t)
        robot, request = s.to_request()
        r = play(robot, plan(robot, request).trajectory(s.output.dt))
        lengths = {c: v / robot.geometry.l for c, (v, _) in r.deviation.items() if c in ("x", "y", "z")}
        angles = {c: v for c, (v, _) in r.deviation.items() if c not in ("x", "y", "z")}
        out.append(({**lengths, **angles}, r.ok))
    assert out[0][1] and out[1][1] and out[0][0].keys() == out[1][0].keys()
    for c in ("x", "y", "alpha"):  # the free coordinates (the locked ones are solver noise)
        assert out[1][0][c] == pytest.approx(out[0][0][c], rel=0.02), c


def test_an_unstable_simulation_fails_rather_than_passes(untuned, capsys, tmp_path, monkeypatch):
    """A step far too long for the servos: MuJoCo resets the state; that is a failure (and its
    warning handler, which writes MUJOCO_LOG.TXT in the current directory, is not used)."""
    scn, csv, traj = untuned
    monkeypatch.chdir(tmp_path)
    assert sim_main([str(scn), str(csv), "--timestep", "0.001", "--bandwidth", "2000"]) == 1
    out = capsys.readouterr().out
    assert "unstable: MuJoCo found the accelerations" in out.splitlines()[0]
    assert list(tmp_path.iterdir()) == []
