"""^C while `mmpr-plan --jobs 2` plans: exit 130, no traceback, no partial or temporary file.

The scenarios sample every 10 us, so each job spends seconds rendering its CSV: the interrupt
lands while every worker is busy, and waiting for the jobs instead of stopping them would
leave their CSVs behind.
"""

from __future__ import annotations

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
