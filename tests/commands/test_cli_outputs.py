"""`mmpr-plan` outputs that must not mislead or destroy: an unproved plan is no success
(exit 3, nothing written, unless --allow-uncertified), `-o -` puts only the CSV on stdout,
and --trajectory-yaml never replaces a file that is not one of its own."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import planner
import planner.checks.certify
from mmpr import plan as cli
from planner.checks.certify import Certificate
from planner.edge.scenario import Scenario
from planner.checks.verification import SegmentVerdict, Verification, Violation
from planner.edge.writers import csv_bytes
from cli_helpers import fake, work  # noqa: F401 (fixtures)
from cli_helpers import SCENARIOS, VALID_YAML, fake_planner, synthetic_trajectory, verify_csv

REASON = "det B: lower bound -0.5 below the margin 0.01 (stand-in)"




def files(d: Path) -> list[str]:
    return sorted(str(p.relative_to(d)) for p in d.rglob("*"))


# -- an unproved plan -------------------------------------------------------------------------------
@pytest.fixture
def plans(monkeypatch) -> list:
    """The real planner, recording every plan it returns."""
    real, seen = planner.plan, []

    def recording(robot, request, *args, **kwargs):
        seen.append(real(robot, request, *args, **kwargs))
        return seen[-1]

    monkeypatch.setattr(planner, "plan", recording)
    return seen


@pytest.fixture
def failing_certificate(monkeypatch, plans) -> list:
    """planner.checks.certify.certify_segment (what the verifier of plan() calls) proves nothing."""
    calls = []

    def certify_segment(robot, mode, *args, **kwargs):
        calls.append(int(mode))
        return Certificate(False, np.nan, np.nan, np.zeros(1), 0, (0.25, 0.5), REASON, 1)

    monkeypatch.setattr(planner.checks.certify, "certify_segment", certify_segment)
    return calls


def _really_uncertified(plans: list, calls: list) -> None:
    assert calls, "the stand-in certificate was never asked"
    ver = plans[-1].verification
    assert ver.certify and not ver.certified and ver.ok
    assert any(v.check == "certificate" for v in ver.violations)


OUTPUTS = ["-o", "s.csv", "--report", "r.json", "--trajectory-yaml", "t.yaml", "--plot", "p.png",
           "--view", "v.html"]


def test_uncertified_plan_exits_3_names_segment_and_property_writes_nothing(work, failing_certificate,
                                                                             plans, capsys):
    assert cli.main(["s.yaml", *OUTPUTS]) == cli.EXIT_NO_MOTION
    _really_uncertified(plans, failing_certificate)
    out, err = capsys.readouterr()
    assert out == ""
    lines = [line for line in err.splitlines() if "not certified" in line]
    assert len(lines) == 1, err
    assert lines[0].startswith("s.yaml: no motion: the plan is not certified: segment 0 at t = ")
    assert "certificate" in lines[0] and REASON in lines[0]
    assert files(work) == ["s.yaml"]


def test_allow_uncertified_writes_warns_even_quiet_and_reports_certified_false(work, failing_certificate,
                                                                                 plans, capsys):
    assert cli.main(["s.yaml", "-q", "--allow-uncertified", "-o", "s.csv", "--report", "r.json"]) == 0
    _really_uncertified(plans, failing_certificate)
    out, err = capsys.readouterr()
    assert out == ""
    assert err.startswith("s.yaml: warning: not certified: segment 0 at t = "), err
    assert "certificate" in err and REASON in err and len(err.splitlines()) == 1
    report = json.loads((work / "r.json").read_text())
    assert report["certified"] is False and report["verification"]["certified"] is False
    assert files(work) == ["r.json", "s.csv", "s.yaml"]


def test_the_real_certificate_passes_the_same_scenario(work, plans, capsys):
    # The control: without the stand-in, the plan is certified, written, and says so.
    assert cli.main(["s.yaml", "-q", "--report", "r.json"]) == 0
    assert plans[-1].verification.certified
    assert capsys.readouterr().err == ""
    assert json.loads((work / "r.json").read_text())["certified"] is True


def test_an_unproved_certificate_of_the_written_rows_is_refused_too(work, fake, monkeypatch, capsys):
    # The written trajectory's check (one place, `_verify_written`) may certify: if its
    # certificate fails, nothing is written either.
    real = cli._verify_written

    def certifying(robot, request, traj, certify, dt):
        found = real(robot, request, traj, certify, dt)
        assert not found.certify and found.ok  # the stand-in plan is not certified: neither are its rows
        bad = Violation("certificate", 1, 1.25, 0.0, 0.0, f"not certified: {REASON}")
        return Verification([bad], found.segments, True)

    monkeypatch.setattr(cli, "_verify_written", certifying)
    assert cli.main(["s.yaml", "--report", "r.json"]) == cli.EXIT_NO_MOTION
    err = capsys.readouterr().err
    assert "no motion: the plan is not certified: segment 1 at t = 1.250000 s: certificate" in err
    assert REASON in err and files(work) == ["s.yaml"]


def test_uncertified_without_a_violation_names_the_segments_certificate():
    cert = Certificate(False, np.nan, np.nan, np.zeros(1), 2, (0.125, 0.25), REASON, 3)
    ok = Certificate(True, 1.0, 1.0, np.ones(1), None, None, "", 1)
    ver = Verification([], [SegmentVerdict(2, certificate=ok), SegmentVerdict(1, certificate=cert)], True)
    text = cli._uncertified(ver)
    assert text.startswith("segment 1 between 0.125000 and 0.250000 s into the segment: certificate")
    assert REASON in text
    assert cli._uncertified(Verification([], [SegmentVerdict(2, certificate=ok)], True)) is None
    assert cli._uncertified(Verification([], [SegmentVerdict(2)], False)) is None  # not asked for
    assert "segment 0: certificate: none" in cli._uncertified(Verification([], [SegmentVerdict(2)], True))


# -- -o - -----------------------------------------------------------------------------------------------
def test_dash_output_writes_only_the_csv_to_stdout(work, fake, capsysbinary):
    assert cli.main(["s.yaml", "-o", "-", "-v"]) == 0
    out, err = capsysbinary.readouterr()
    assert out == csv_bytes(synthetic_trajectory(dt=1e-3))  # the scenario's default dt
    assert b"s.yaml: ok:" in err and b"-> stdout" in err and b"t,segment" not in err
    assert files(work) == ["s.yaml"]  # no file named '-'


def test_dash_output_with_other_outputs_and_jobs(work, fake, capsysbinary):
    assert cli.main(["s.yaml", "-o", "-", "--jobs", "2", "--trajectory-yaml", "t.yaml", "-q"]) == 0
    out, err = capsysbinary.readouterr()
    assert out == csv_bytes(synthetic_trajectory(dt=1e-3)) and err == b""
    assert files(work) == ["s.yaml", "t.yaml"]


def test_dash_output_with_several_scenarios_is_refused(work, fake, capsys):
    (work / "t.yaml").write_text(VALID_YAML)
    assert cli.main(["s.yaml", "t.yaml", "-o", "-", "--jobs", "2"]) == cli.EXIT_INVALID
    out, err = capsys.readouterr()
    assert out == "" and "-o -: the CSV goes to stdout for one scenario only" in err
    assert files(work) == ["s.yaml", "t.yaml"]


@pytest.mark.subprocess
def test_dash_output_real_planner_subprocess(tmp_path):
    # Nothing else on stdout, not even from the solvers' C code.
    scen = SCENARIOS / "mode2-move.yaml"
    proc = subprocess.run([str(Path(sys.executable).with_name("mmpr-plan")), str(scen), "-o", "-"],
                          cwd=tmp_path, capture_output=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert b": ok:" in proc.stderr and list(tmp_path.iterdir()) == []
    (tmp_path / "out.csv").write_bytes(proc.stdout)
    verify_csv(tmp_path / "out.csv", Scenario.from_yaml(scen))


# -- --trajectory-yaml ----------------------------------------------------------------------------------
def test_trajectory_yaml_directory_keeps_the_scenario_of_the_same_stem(work, fake):
    d = work / "d"
    d.mkdir()
    (d / "x.yaml").write_text(VALID_YAML)
    assert cli.main([str(d / "x.yaml"), "--trajectory-yaml", str(d), "-q"]) == 0
    assert (d / "x.yaml").read_text() == VALID_YAML
    assert (d / "x.trajectory.yaml").read_text().startswith("segments:\n")
    assert files(d) == ["x.trajectory.yaml", "x.yaml"]
    assert cli.main([str(d / "x.yaml"), "--trajectory-yaml", str(d), "-q"]) == 0  # ours: replaced


@pytest.mark.parametrize("target", ["d/", "d/s.trajectory.yaml", "mine.yaml"])
def test_trajectory_yaml_refuses_to_replace_a_file_not_ours(work, fake, capsys, target):
    (work / "d").mkdir()
    victim = work / (target + "s.trajectory.yaml" if target.endswith("/") else target)
    victim.write_text("name: someone else's scenario\nsegments:\n")
    assert cli.main(["s.yaml", "--trajectory-yaml", target]) == cli.EXIT_INVALID
    err = capsys.readouterr().err
    assert f"--trajectory-yaml: {Path(target) / 's.trajectory.yaml' if target.endswith('/') else target}" \
           f" exists and is not a trajectory YAML" in err
    assert victim.read_text() == "name: someone else's scenario\nsegments:\n"
    assert files(work) == sorted(["d", "s.yaml", str(victim.relative_to(work))])  # no CSV either


# -- the scenario's name is text everywhere ------------------------------------------------------------
def _named(work: Path, name: str) -> None:
    import yaml
    (work / "s.yaml").write_text(VALID_YAML.replace("name: helper", "name: " + yaml.safe_dump(name).split("\n")[0]))
    assert Scenario.from_yaml(work / "s.yaml").name == name


@pytest.mark.parametrize("name", ["$$", "$x", r"cost \$5 $\frac{", "50% $_{"])
def test_a_name_with_dollars_is_plotted_as_text(work, fake, capsys, name):
    """matplotlib read "$...$" in the title as mathtext: "$$" failed to render (exit 1)."""
    _named(work, name)
    assert cli.main(["s.yaml", "-o", "s.csv", "--plot", "p.png", "-q"]) == 0, capsys.readouterr().err
    assert (work / "p.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _script_with_meta(page: str) -> str:
    """The text of the script element that holds the page's `var meta = ...` (up to the first
    "</script" after its opening tag, which is where an HTML parser ends it)."""
    at = page.index("var meta = ")
    start = page.rindex("<script", 0, at)
    start = page.index(">", start) + 1
    return page[start:page.lower().index("</script", start)]


@pytest.mark.parametrize("name", ["<!--<script>", "</script><script>alert(1)</script>", "a</SCRIPT>b",
                                  "<!-- x", "&amp; {plot_id} \u2028 é"])
def test_a_name_with_html_in_it_leaves_the_page_whole(work, fake, capsys, name):
    """In a script element "<!--<script>" keeps "</script>" from closing it (the parser's
    double-escaped state) and "</script" closes it early: the page did not render."""
    _named(work, name)
    assert cli.main(["s.yaml", "-o", "s.csv", "--view", "v.html", "-q"]) == 0, capsys.readouterr().err
    page = (work / "v.html").read_text()
    script = _script_with_meta(page)
    assert "var meta = " in script and "fromHash();\n})();" in script  # our script whole, inside the element
    for bad in ("<!--", "<script", "</script"):
        assert bad not in script.lower()
    meta = json.loads(script[script.index("var meta = ") + len("var meta = "):].split(";\n", 1)[0])
    assert meta["name"] == name
    assert f"<title>{name.replace('&', '&amp;').replace('<', '&lt;').replace('>', '&gt;')} - mmpr-view</title>" in page


# -- the report's timings -----------------------------------------------------------------------------
TIMING_FIELDS = {"stats.t_plan", "stats.t_nlp", "stats.t_verify", "stats.solver.t_wall_total",
                 "stats.solver.t_proc_total"}
"""The report's fields that differ between identical runs (docs/scenarios.md), wall and CPU s."""


def _leaves(value, path=""):
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _leaves(v, f"{path}.{k}" if path else k)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _leaves(v, f"{path}[{i}]")
    else:
        yield path, value


def test_identical_runs_differ_in_the_reports_timings_only_and_not_at_all_without_them(tmp_path, capsys):
    """bounds-and-scaling solves an NLP, so the solver's times are in the report too."""
    scen = SCENARIOS / "bounds-and-scaling.yaml"
    reports = {}
    for run, extra in (("a", []), ("b", []), ("c", ["--no-timings"]), ("d", ["--no-timings"])):
        assert cli.main([str(scen), "-o", str(tmp_path / f"{run}.csv"), "--report", str(tmp_path / f"{run}.json"),
                         "-q", *extra]) == 0, capsys.readouterr().err
        reports[run] = (tmp_path / f"{run}.json").read_bytes()
    a, b = (dict(_leaves(json.loads(reports[r]))) for r in "ab")
    assert a.keys() == b.keys() and TIMING_FIELDS <= a.keys()
    assert {k for k in a if a[k] != b[k]} <= TIMING_FIELDS
    assert reports["c"] == reports["d"]  # byte-identical
    c = dict(_leaves(json.loads(reports["c"])))
    assert c.keys() == a.keys() - TIMING_FIELDS and all(c[k] == a[k] for k in c)
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "c.csv").read_bytes()
