"""benchmarks/pipeline_bench.py: this code and the baseline take turns on every problem and
verification (so that both are timed under the same load), alternating which goes first."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))

import pipeline_bench  # noqa: E402


class _Fake:
    """A worker that logs what it is asked, in one log shared by all."""

    def __init__(self, name: str, log: list):
        self.name, self.log = name, log

    def time(self, file: str, mode: str) -> dict:
        self.log.append((self.name, file, mode))
        return {"ok": True, "t": len(self.log), "duration": 1.0, "status": "shortcut"}


def test_the_workers_take_turns_on_every_problem_and_mode_alternating_who_goes_first():
    log: list = []
    files = [f"p{k}.yaml" for k in range(5)]
    res = pipeline_bench.interleaved({"ours": _Fake("ours", log), "base": _Fake("base", log)}, files)
    assert len(log) == 4 * len(files)
    for k, f in enumerate(files):
        turn = log[4 * k: 4 * k + 4]  # one problem's four timings, next to each other
        first, second = ("ours", "base") if k % 2 == 0 else ("base", "ours")
        assert turn == [(first, f, "verified"), (second, f, "verified"), (first, f, "certify"),
                        (second, f, "certify")], k
    for name in ("ours", "base"):
        for mode in ("verified", "certify"):
            assert sorted(res[name, mode]) == sorted(files)
            assert all(res[name, mode][f]["t"] == 1 + log.index((name, f, mode)) for f in files)
