"""`mmpr-plan --scheduler ADDRESS`: the batch runs on a Dask cluster (planner.edge.executor), the
outputs come back as bytes and are written here, the same bytes as a run in this process."""

from __future__ import annotations

from pathlib import Path

import pytest

from mmpr import plan as cli

pytestmark = [pytest.mark.dask]

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=":0") as c:
        yield c.scheduler_address


def test_a_batch_on_a_cluster_writes_what_a_local_run_writes(cluster, tmp_path, capsys):
    names = ["mode1-move", "mode2-to-mode4"]
    paths = [str(SCENARIOS / f"{n}.yaml") for n in names]
    assert cli.main(paths + ["-o", str(tmp_path / "remote"), "--report", str(tmp_path / "remote"),
                             "--scheduler", cluster, "-q"]) == 0
    assert cli.main(paths + ["-o", str(tmp_path / "local"), "-q"]) == 0
    for n in names:
        assert (tmp_path / "remote" / f"{n}.csv").read_bytes() == (tmp_path / "local" / f"{n}.csv").read_bytes()
        assert (tmp_path / "remote" / f"{n}.json").stat().st_size > 0


@pytest.mark.slow
def test_an_unreachable_scheduler_is_an_error_and_writes_nothing(tmp_path, capsys):
    out = tmp_path
    status = cli.main([str(SCENARIOS / "mode1-move.yaml"), "-o", str(out / "x.csv"),
                       "--scheduler", "tcp://127.0.0.1:9"])
    assert status == cli.EXIT_INVALID
    assert "127.0.0.1:9" in capsys.readouterr().err
    assert not (out / "x.csv").exists()
