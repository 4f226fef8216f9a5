"""`mmpr-analyze`: outputs, PNG files, argument errors, progress bar."""

from __future__ import annotations

import io
import json
import subprocess
import sys

import matplotlib
import numpy as np
import pytest

from analysis._progress import chunked
from mmpr.analyze import main


def test_backend_is_agg() -> None:
    import analysis.plotting  # noqa: F401

    assert matplotlib.get_backend().lower() == "agg"


def test_workspace_command(tmp_path, capsys) -> None:
    out = tmp_path / "w.png"
    assert main(["workspace", "--mode", "4", "--working-mode", "1,1,-1", "--n", "120",
                 "--out", str(out), "--json"]) == 0
    text = capsys.readouterr().out
    assert "4 aspects" in text
    assert json.loads(text.strip().splitlines()[-1])["aspects"] == 4
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000


def test_joint_space_command(tmp_path, capsys) -> None:
    out = tmp_path / "j.png"
    assert main(["joint-space", "--mode", "2", "--n", "200", "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert summary["regions"] == 4 and summary["holes"] == 2 and out.exists()


def test_transitions_command(tmp_path, capsys) -> None:
    out = tmp_path / "t.png"
    assert main(["transitions", "--working-mode", "1,1,1", "--n", "120", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "x = -0.225000000000" in text and out.exists()


@pytest.mark.parametrize("argv, name", [
    (["workspace", "--mode", "5"], "--mode"),
    (["workspace", "--mode", "two"], "--mode"),
    (["workspace", "--mode", "2", "--working-mode", "1,0,1"], "--working-mode"),
    (["workspace", "--mode", "2", "--working-mode", "1,1"], "--working-mode"),
    (["joint-space", "--mode", "1", "--n", "3"], "--n"),
    (["joint-space", "--mode", "1", "--out", "x.jpg"], "--out"),
    (["joint-space", "--mode", "1", "--model", "printed"], "--model"),
    (["frobnicate"], "COMMAND"),
])
def test_bad_arguments_exit_2(argv, name, capsys) -> None:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert name in err and "Traceback" not in err


def test_a_fifo_as_out_is_refused_before_computing(tmp_path, capsys) -> None:
    """matplotlib wrote into it ("File or stream is not seekable") after the whole computation."""
    import os
    import stat
    fifo = tmp_path / "f.png"
    os.mkfifo(fifo)
    with pytest.raises(SystemExit) as exc:
        main(["joint-space", "--mode", "2", "--n", "50", "--out", str(fifo)])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "argument --out" in err and "is a FIFO (named pipe), not a regular file" in err and "Traceback" not in err
    assert stat.S_ISFIFO(os.stat(fifo).st_mode) and [p.name for p in tmp_path.iterdir()] == ["f.png"]


@pytest.mark.subprocess
def test_console_script_no_traceback() -> None:
    p = subprocess.run([sys.executable, "-m", "mmpr.analyze", "workspace", "--mode", "9"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "--mode" in p.stderr and "Traceback" not in p.stderr


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_bar_only_on_tty(monkeypatch) -> None:
    pts = np.zeros((10, 3))
    fake = _Tty()
    monkeypatch.setattr(sys, "stderr", fake)
    res = chunked(lambda p: p.sum(axis=-1), pts, desc="t", chunk=3)
    assert res.shape == (10,) and "100.0%" in fake.getvalue()
    plain = io.StringIO()
    monkeypatch.setattr(sys, "stderr", plain)
    chunked(lambda p: p.sum(axis=-1), pts, desc="t", chunk=3)
    assert plain.getvalue() == ""
