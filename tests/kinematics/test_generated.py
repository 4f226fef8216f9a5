"""The generators of committed C say when the committed file is stale, and the shipped ones are
up to date (what `pip install` compiles is what the models give)."""

from __future__ import annotations

import pytest

from kinematics import interval_c, point_c
from kinematics.generated import generator_main


def test_check_refuses_a_stale_file_and_accepts_the_generators_output(tmp_path, capsys):
    path = tmp_path / "k.c"
    path.write_text("/* old */\n")
    assert generator_main(path, lambda: "/* new */\n", "kinematics.x", "a test", ["--check"]) == 1
    assert "STALE: run python -m kinematics.x" in capsys.readouterr().out
    assert path.read_text() == "/* old */\n"  # --check writes nothing
    assert generator_main(path, lambda: "/* new */\n", "kinematics.x", "a test", []) == 0
    assert path.read_text() == "/* new */\n"
    assert generator_main(path, lambda: "/* new */\n", "kinematics.x", "a test", ["--check"]) == 0


@pytest.mark.parametrize("generator", [interval_c, point_c], ids=["interval", "point"])
def test_the_committed_kernels_are_the_generators_output(generator):
    assert generator.C_FILE.read_text() == generator.generate()
