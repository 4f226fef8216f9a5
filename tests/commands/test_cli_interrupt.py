"""^C while `mmpr-plan --jobs 2` plans: exit 130, no traceback, no partial or temporary file.

The scenarios sample every 10 us, so each job spends seconds rendering its CSV: the interrupt
lands while every worker is busy, and waiting for the jobs instead of stopping them would
leave their CSVs behind. The later tests interrupt a hopeless scenario's NLP solves (a signal
is taken within a slice of the solve's thread, `mmpr.plan._interruptible`), let its time budget
end it, and SIGKILL a --jobs parent, whose workers must die with it (PR_SET_PDEATHSIG).
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cli_helpers import SCENARIOS

pytestmark = [pytest.mark.subprocess]

SCRIPT = Path(sys.executable).with_name("mmpr-plan")
SLOW = ["four-segments", "mode2-to-mode4", "tour-all-modes"]


def _children(pid: int) -> list[int]:
    """Every descendant process of pid (Linux /proc)."""
    kids: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                ppid = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            kids.setdefault(ppid, []).append(int(entry.name))
    out, todo = [], [pid]
    while todo:
        for k in kids.get(todo.pop(), []):
            out.append(k)
            todo.append(k)
    return out


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
@pytest.mark.parametrize("target", ["process group", "main process"])
def test_interrupt_with_jobs_exits_130_and_leaves_no_files(tmp_path: Path, target: str):
    names = []
    for stem in SLOW:
        text = (SCENARIOS / f"{stem}.yaml").read_text()
        text = "\n".join(l for l in text.splitlines() if not l.startswith("output:"))
        (tmp_path / f"{stem}.yaml").write_text(text + "\noutput: {dt: 0.00001}\n")
        names.append(f"{stem}.yaml")
    out = tmp_path / "out"
    proc = subprocess.Popen([str(SCRIPT), *names, "-o", "out/", "--plot", "out/", "--jobs", "2"],
                            cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        # Wait for the forkserver and both workers, then give the workers time to start a job.
        deadline = time.monotonic() + 60
        while len(_children(proc.pid)) < 3 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        assert proc.poll() is None, proc.communicate()
        time.sleep(1.5)
        assert proc.poll() is None, "finished before the interrupt: the scenarios are too fast"
        if target == "process group":  # what a terminal's ^C does
            os.killpg(proc.pid, signal.SIGINT)
        else:
            proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr, stderr
    assert "mmpr-plan: interrupted" in stderr and stdout == ""
    left = sorted(p.name for p in out.iterdir()) if out.exists() else []
    assert left == [], f"files left behind: {left}"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names + ["out"])
    time.sleep(0.2)
    assert _children(proc.pid) == [], "worker processes outlived mmpr-plan"


# -- signals during a solve, the solve budget, and workers of a killed parent -----------------------
def _hopeless(tmp_path: Path, name: str = "hopeless") -> str:
    """four-segments with max_velocity 1e-6: every NLP solve fails slowly (route after route,
    knots doubling), for minutes without the plan's time budget. At the default output.dt its
    least duration (about 3 days) has too many rows, exit 2 before planning; at output.dt 1 s
    it is planned."""
    text = (SCENARIOS / "four-segments.yaml").read_text()
    text = text.replace("max_velocity: 1.0,", "max_velocity: 1.0e-6,")
    assert "1.0e-6" in text and "output:" not in text
    text += "\noutput: {dt: 1.0}\n"
    (tmp_path / f"{name}.yaml").write_text(text.replace("name: four-segments", f"name: {name}"))
    return f"{name}.yaml"


def _without_blas_noise(stdout: str) -> str:
    """stdout without OpenBLAS's own warnings ("BLAS : Bad memory unallocation! ..."), which it
    prints to stdout when the process ends beside a solve that a signal interrupted in BLAS:
    not output of mmpr's, and nothing a controller reads (nothing is written on an interrupt)."""
    return "\n".join(ln for ln in stdout.splitlines() if not ln.startswith("BLAS : "))


def _alive(pid: int) -> bool:
    """Whether pid is a live process (a zombie is not)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state not in ("Z", "X")


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
@pytest.mark.parametrize("sig, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)], ids=["SIGINT", "SIGTERM"])
def test_a_signal_during_the_nlp_ends_mmpr_plan_within_two_seconds(tmp_path: Path, sig, status):
    """CasADi's solve runs in a thread: the main thread takes the signal at once."""
    name = _hopeless(tmp_path)
    proc = subprocess.Popen([str(SCRIPT), name, "-o", "out.csv"], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(6.0)  # imports (~2 s), then the solves of the first route
        assert proc.poll() is None, proc.communicate()
        sent = time.monotonic()
        proc.send_signal(sig)
        stdout, stderr = proc.communicate(timeout=30)
        took = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == status, stderr
    assert took < 2.0, f"exited {took:.2f} s after the signal"
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr, stderr
    assert "mmpr-plan: interrupted" in stderr and _without_blas_noise(stdout) == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == [name], "an output or temporary file was left"


@pytest.mark.slow
def test_a_hopeless_scenario_ends_within_two_minutes_naming_the_budget(tmp_path: Path):
    name = _hopeless(tmp_path)
    t0 = time.monotonic()
    proc = subprocess.run([str(SCRIPT), name, "-o", "out.csv"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=150)
    took = time.monotonic() - t0
    assert proc.returncode == 3, proc.stderr
    assert "time budget" in proc.stderr and "PlannerOptions.plan_time_budget" in proc.stderr, proc.stderr
    assert took < 120, f"took {took:.0f} s"
    assert not (tmp_path / "out.csv").exists()


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
def test_jobs_workers_die_with_a_sigkilled_parent(tmp_path: Path):
    """PR_SET_PDEATHSIG in the forkserver and the workers: a SIGKILLed mmpr-plan, which can stop
    nothing, leaves no process behind."""
    names = [_hopeless(tmp_path, "hopeless-a"), _hopeless(tmp_path, "hopeless-b")]
    proc = subprocess.Popen([str(SCRIPT), *names, "-o", "out/", "--jobs", "2"], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    kids: list[int] = []
    try:
        deadline = time.monotonic() + 60
        while len(kids) < 3 and proc.poll() is None and time.monotonic() < deadline:
            kids = _children(proc.pid)
            time.sleep(0.05)
        assert proc.poll() is None and len(kids) >= 3, proc.communicate()
        time.sleep(1.5)  # the workers are in their solves
        kids = _children(proc.pid)
        proc.kill()
        proc.wait()
        deadline = time.monotonic() + 5
        while any(_alive(k) for k in kids) and time.monotonic() < deadline:
            time.sleep(0.05)
        left = [k for k in kids if _alive(k)]
    finally:
        for k in kids:  # never leave them running, even when the test fails
            with contextlib.suppress(OSError):
                os.kill(k, signal.SIGKILL)
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert left == [], f"processes outlived their SIGKILLed parent: {left}"


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
def test_interrupt_with_jobs_during_the_nlp_exits_130_within_two_seconds(tmp_path: Path):
    names = [_hopeless(tmp_path, "hopeless-a"), _hopeless(tmp_path, "hopeless-b")]
    proc = subprocess.Popen([str(SCRIPT), *names, "-o", "out/", "--jobs", "2"], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while len(_children(proc.pid)) < 3 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(3.0)  # both workers in their solves
        assert proc.poll() is None, proc.communicate()
        kids = _children(proc.pid)
        sent = time.monotonic()
        os.killpg(proc.pid, signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=30)
        took = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130, stderr
    assert took < 2.0, f"exited {took:.2f} s after ^C"
    assert "Traceback" not in stderr and "mmpr-plan: interrupted" in stderr and _without_blas_noise(stdout) == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names + ["out"])
    assert list((tmp_path / "out").iterdir()) == []
    deadline = time.monotonic() + 3  # the forkserver ends on its own once mmpr-plan has gone
    while any(_alive(k) for k in kids) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert [k for k in kids if _alive(k)] == [], "worker processes outlived mmpr-plan"


# -- a signal while the console script still imports its modules -----------------------------------
EARLY = [("mmpr-plan", signal.SIGINT, 0.1, 130), ("mmpr-plan", signal.SIGINT, 0.2, 130),
         ("mmpr-plan", signal.SIGTERM, 0.15, 143), ("mmpr-plan", signal.SIGTERM, 0.3, 143),
         ("mmpr-verify", signal.SIGINT, 0.2, 130), ("mmpr-verify", signal.SIGTERM, 0.2, 143),
         ("mmpr-sim", signal.SIGINT, 0.2, 130)]


def _catches_sigterm(pid: int) -> bool:
    """Whether the process has a handler for SIGTERM (Linux /proc: the SigCgt mask)."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("SigCgt:"):
                return bool(int(line.split()[1], 16) >> (signal.SIGTERM - 1) & 1)
    except OSError:
        pass
    return False


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs Linux /proc")
@pytest.mark.parametrize("script, sig, delay, status", EARLY,
                         ids=[f"{s}-{g.name}-{d}s" for s, g, d, _ in EARLY])
def test_a_signal_while_importing_exits_promptly_without_a_traceback(tmp_path: Path, script, sig, delay, status):
    """^C (or SIGTERM) 0.1 to 0.3 s after the start, while the modules load (mmpr._entry's
    handlers): exit 130 (143) at once, "interrupted", no KeyboardInterrupt traceback, nothing
    written. Before, ^C there printed a traceback of the import and SIGTERM killed the
    process (-2, -15). The modules but the few before the handlers are compiled from source
    (a bytecode cache holding only those): the import then takes about a second here, so the
    signal lands inside it; on a slow start the signal waits (up to 0.5 s) for the handlers."""
    (tmp_path / "s.yaml").write_text((SCENARIOS / "mode1-move.yaml").read_text())
    args = ["s.yaml", "-o", "out.csv"] if script == "mmpr-plan" else ["s.yaml", "t.csv"]
    cache = tmp_path.parent / f"{tmp_path.name}-pycache"
    subprocess.run([sys.executable, "-c", "import re, mmpr._entry"], check=True,
                   env=dict(os.environ, PYTHONPYCACHEPREFIX=str(cache)))
    env = dict(os.environ, PYTHONPYCACHEPREFIX=str(cache), PYTHONDONTWRITEBYTECODE="1")
    t0 = time.monotonic()
    proc = subprocess.Popen([str(SCRIPT.with_name(script)), *args], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(delay)
        deadline = time.monotonic() + 0.5  # still importing then (without the handlers too)
        while not _catches_sigterm(proc.pid) and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.005)
        proc.send_signal(sig)
        stdout, stderr = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == status, stderr
    assert time.monotonic() - t0 < 5.0
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr, stderr
    assert f"{script}: interrupted" in stderr and stdout == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]


def test_the_entry_module_imports_only_the_standard_library():
    """mmpr._entry installs the handlers before anything slow is imported."""
    code = ("import sys; before = set(sys.modules); import mmpr._entry; "
            "print(sorted(m for m in set(sys.modules) - before if not m.startswith('mmpr')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert set(eval(out)) <= {"signal", "_signal", "enum", "gc"}, out  # os and sys are loaded at startup; gc is built in


def test_the_console_scripts_are_the_entry_modules():
    import tomllib
    scripts = tomllib.loads((Path(__file__).resolve().parents[2] / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts == {f"mmpr-{c}": f"mmpr._entry:{c}" for c in ("plan", "verify", "analyze", "view", "sim")}
