"""`mmpr-plan` with a stand-in planner: outputs, paths, statuses, reporting (in-process)."""

from __future__ import annotations

from pathlib import Path

import pytest

import planner
from mmpr import plan as cli
from planner.errors import NoRouteError, PlanningError, SingularPoseError
from planner.edge.writers import csv_bytes, read_csv
from cli_helpers import fake, work  # noqa: F401 (fixtures)
from cli_helpers import SYNTHETIC_DWELL, VALID_YAML, fake_planner, synthetic_trajectory

HEADER = "t,segment,mode,lock_change,rho1,rho2,rho3,v1,v2,v3,a1,a2,a3,j1,j2,j3,x,y,z,alpha,det_a,det_b"




def files(d: Path) -> list[str]:
    return sorted(str(p.relative_to(d)) for p in d.rglob("*"))


def test_default_output_is_stem_csv_in_current_directory(work, fake, capsys):
    assert cli.main(["s.yaml"]) == 0
    out, err = capsys.readouterr()
    assert out == ""                                       # data never on stdout/stderr
    assert "s.yaml: ok:" in err and HEADER not in err
    assert (work / "s.csv").read_text().splitlines()[0] == HEADER
    assert (work / "s.csv").read_bytes() == csv_bytes(synthetic_trajectory(dt=1e-3))  # the default dt
    assert files(work) == ["s.csv", "s.yaml"]


def test_plan_receives_the_scenarios_request_and_dt(work, fake):
    (work / "s.yaml").write_text(VALID_YAML + "output: {dt: 0.004}\n")
    assert cli.main(["s.yaml"]) == 0
    (_, robot, request), (_, dt) = fake.calls
    assert robot == planner.edge.scenario.Scenario.from_text(VALID_YAML).to_robot()
    assert int(request.start.mode) == 2 and int(request.goal.mode) == 1
    assert dt == 0.004


def test_output_file_plot_and_trajectory_yaml(work, fake):
    assert cli.main(["s.yaml", "-o", "x.csv", "--plot", "x.png", "--trajectory-yaml", "x.yaml", "-q"]) == 0
    assert files(work) == ["s.yaml", "x.csv", "x.png", "x.yaml"]
    assert (work / "x.png").read_bytes()[:4] == b"\x89PNG"
    assert (work / "x.yaml").read_text().startswith("segments:\n- index: 0\n  mode: 2\n")


def test_output_into_existing_directory(work, fake):
    (work / "out").mkdir()
    assert cli.main(["s.yaml", "-o", "out", "--plot", "out"]) == 0
    assert files(work / "out") == ["s.csv", "s.png"]


def test_trailing_slash_names_a_new_directory(work, fake):
    assert cli.main(["s.yaml", "-o", "new/dir/"]) == 0
    assert files(work / "new") == ["dir", "dir/s.csv"]


def test_several_scenarios_into_a_directory(work, fake, capsys):
    (work / "t.yaml").write_text(VALID_YAML)
    assert cli.main(["s.yaml", "t.yaml", "-o", "out", "--trajectory-yaml", "ty"]) == 0
    assert files(work / "out") == ["s.csv", "t.csv"]
    assert files(work / "ty") == ["s.trajectory.yaml", "t.trajectory.yaml"]
    err = capsys.readouterr().err
    assert err.count(": ok:") == 2


def test_same_scenario_twice_gives_identical_files(work, fake):
    assert cli.main(["s.yaml", "-o", "a.csv", "--plot", "a.png", "--trajectory-yaml", "a.yaml"]) == 0
    assert cli.main(["s.yaml", "-o", "b.csv", "--plot", "b.png", "--trajectory-yaml", "b.yaml"]) == 0
    for ext in ("csv", "png", "yaml"):
        assert (work / f"a.{ext}").read_bytes() == (work / f"b.{ext}").read_bytes()


def test_existing_output_is_overwritten_on_success(work, fake):
    (work / "s.csv").write_text("old")
    assert cli.main(["s.yaml"]) == 0
    assert read_csv(work / "s.csv").duration == pytest.approx(2.0 + SYNTHETIC_DWELL)


@pytest.mark.parametrize("error", [NoRouteError("goal is in another aspect"),
                                   SingularPoseError("start: |det A| = 0 below margin"),
                                   PlanningError("segment 2 (mode 4): solver failed")])
def test_planning_error_exits_3_writes_nothing_keeps_existing(work, monkeypatch, capsys, error):
    monkeypatch.setattr(planner, "plan", fake_planner(error=error), raising=False)
    (work / "s.csv").write_text("old")
    assert cli.main(["s.yaml", "--plot", "s.png", "--trajectory-yaml", "t.yaml"]) == 3
    err = capsys.readouterr().err
    assert f"s.yaml: no motion: {type(error).__name__}: {error}" in err
    assert "Traceback" not in err
    assert (work / "s.csv").read_text() == "old"
    assert files(work) == ["s.csv", "s.yaml"]


def test_segment_attribute_is_reported(work, monkeypatch, capsys):
    exc = PlanningError("limits too tight")
    exc.segment = 1  # type: ignore[attr-defined]
    monkeypatch.setattr(planner, "plan", fake_planner(error=exc), raising=False)
    assert cli.main(["s.yaml"]) == 3
    assert "segment 1: limits too tight" in capsys.readouterr().err


def test_internal_error_exits_1_without_traceback_unless_verbose(work, monkeypatch, capsys):
    monkeypatch.setattr(planner, "plan", fake_planner(error=RuntimeError("boom")), raising=False)
    assert cli.main(["s.yaml"]) == 1
    err = capsys.readouterr().err
    assert "internal error: RuntimeError: boom" in err and "Traceback" not in err
    assert cli.main(["s.yaml", "-v"]) == 1
    assert "Traceback" in capsys.readouterr().err
    assert files(work) == ["s.yaml"]


def test_worst_status_of_several(work, monkeypatch, capsys):
    (work / "bad.yaml").write_text(VALID_YAML.replace("mode: 1", "mode: 7"))
    (work / "t.yaml").write_text(VALID_YAML)
    good = fake_planner()
    count = {"n": 0}

    def plan(robot, request):
        count["n"] += 1
        if count["n"] == 2:      # the second scenario planned has no motion
            raise NoRouteError("no route")
        return good(robot, request)

    monkeypatch.setattr(planner, "plan", plan, raising=False)
    assert cli.main(["s.yaml", "t.yaml", "-o", "out"]) == 3
    assert files(work / "out") == ["s.csv"]
    count["n"] = 0
    assert cli.main(["s.yaml", "bad.yaml", "t.yaml", "-o", "out2"]) == 2
    err = capsys.readouterr().err
    assert "bad.yaml: invalid: goal.mode: must be one of 1, 2, 3, 4, got 7" in err
    assert files(work / "out2") == ["s.csv"]


def test_worst_ordering():
    assert cli.worst([0, 3, 0]) == 3
    assert cli.worst([3, 2, 0]) == 2
    assert cli.worst([2, 1, 3]) == 1
    assert cli.worst([]) == 0


def test_quiet_prints_nothing_on_success_verbose_prints_more(work, fake, capsys):
    assert cli.main(["s.yaml", "-q"]) == 0
    assert capsys.readouterr().err == ""
    assert cli.main(["s.yaml", "-v"]) == 0
    err = capsys.readouterr().err
    assert "planned and sampled in" in err and "wrote s.csv" in err


def test_quiet_still_reports_failures(work, monkeypatch, capsys):
    monkeypatch.setattr(planner, "plan", fake_planner(error=NoRouteError("nope")), raising=False)
    assert cli.main(["s.yaml", "-q"]) == 3
    assert "no motion" in capsys.readouterr().err


def test_progress_bar_only_on_a_terminal(work, fake, capsys):
    import io

    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    stream = Tty()
    rep = cli.Reporter(stream, 2, quiet=False, verbose=False)
    rep.start()
    rep.report(cli.Outcome("a.yaml", 0, "ok: fine"))
    rep.finish()
    text = stream.getvalue()
    assert "[" in text and "0/2" in text and "1/2" in text and "a.yaml: ok: fine\n" in text
    plain = io.StringIO()
    rep = cli.Reporter(plain, 2, quiet=False, verbose=False)
    rep.start()
    rep.report(cli.Outcome("a.yaml", 0, "ok: fine"))
    rep.finish()
    assert plain.getvalue() == "a.yaml: ok: fine\n"


def test_run_job_is_a_library_call(work, fake):
    from planner.edge.scenario import Scenario
    job = cli.Job(Scenario.from_yaml(work / "s.yaml"), "s", csv=work / "j.csv")
    outcome = cli.run_job(job)
    assert outcome.status == 0 and (work / "j.csv").exists()


def test_planner_not_importable_is_an_internal_error(work, monkeypatch, capsys):
    import builtins
    real_import = builtins.__import__

    def no_plan(name, globals=None, locals=None, fromlist=(), level=0):
        if name == "planner" and fromlist and "plan" in fromlist:
            raise ImportError("cannot import name 'plan'")
        return real_import(name, globals, locals, fromlist, level)

    monkeypatch.setattr(builtins, "__import__", no_plan)
    assert cli.main(["s.yaml"]) == 1
    assert "the planner is not available" in capsys.readouterr().err
    assert files(work) == ["s.yaml"]


def test_help_exits_0(capsys):
    assert cli.main(["--help"]) == 0
    assert "mmpr-plan" in capsys.readouterr().out


def test_interrupt_swallowed_by_the_planner_still_exits_130_and_writes_nothing(work, monkeypatch, capsys):
    # CasADi catches ^C during IPOPT and reports a solver failure; the planner then goes on.
    import os
    import signal
    good = fake_planner()

    def swallowing(robot, request):
        try:
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(1000):  # the handler runs between bytecodes
                pass
        except KeyboardInterrupt:
            pass
        return good(robot, request)

    monkeypatch.setattr(planner, "plan", swallowing, raising=False)
    (work / "t.yaml").write_text(VALID_YAML)
    assert cli.main(["s.yaml", "t.yaml", "-o", "out", "--plot", "out"]) == 130
    err = capsys.readouterr().err
    assert "mmpr-plan: interrupted" in err and "Traceback" not in err
    assert files(work / "out") == []
    assert [c[0] for c in good.calls].count("plan") == 1, "the second scenario was planned after the interrupt"
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # restored


def test_plot_gets_the_scenarios_length_unit(work, fake, monkeypatch):
    import planner.edge.writers as writers
    seen = {}
    real = writers.plot_png_bytes

    def recording(*args, **kwargs):
        seen.update(kwargs)
        return real(*args, **kwargs)

    monkeypatch.setattr(writers, "plot_png_bytes", recording)
    (work / "s.yaml").write_text(VALID_YAML + "robot: {unit: mm}\n")
    assert cli.main(["s.yaml", "--plot", "s.png", "-q"]) == 0
    assert seen["unit"] == "mm"
