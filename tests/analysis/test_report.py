"""docs/paper_reproduction.md is current, and its verdicts are computed from the paper's values."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import pytest

from analysis.paper_claims import PAPER, plural, verdicts
from analysis.report import RESOLUTION_FREE, compute, data_json, render

DOCS = Path(__file__).resolve().parents[2] / "docs"


@pytest.fixture(scope="module")
def committed() -> dict:
    return json.loads((DOCS / "paper_reproduction.json").read_text())


def _close(a, b, path="") -> None:
    """Equal data, floats within 1e-9 (splits, ranges: exact roots, not grid values)."""
    if isinstance(a, float) or isinstance(b, float):
        assert a is not None and b is not None and math.isclose(a, b, abs_tol=1e-9), (path, a, b)
    elif isinstance(a, dict):
        assert a.keys() == b.keys(), path
        for k in a:
            _close(a[k], b[k], f"{path}/{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), (path, a, b)
        for k, (x, y) in enumerate(zip(a, b)):
            _close(x, y, f"{path}[{k}]")
    else:
        assert a == b, (path, a, b)


def test_committed_page_is_rendered_from_the_committed_data(committed):
    assert (DOCS / "paper_reproduction.md").read_text() == render(committed)
    for rel, _ in committed["figures"]:
        assert (DOCS / rel).is_file(), rel


@pytest.mark.slow
def test_committed_numbers_are_regenerated_on_a_coarse_grid(committed):
    coarse = json.loads(data_json(compute(200, ws_res=(200, 300), reach_res=200)))
    for key in RESOLUTION_FREE:
        _close(coarse[key], committed[key], key)
    assert verdicts(coarse) == verdicts(committed)


def test_the_two_corrected_verdicts(committed):
    v = verdicts(committed)
    word, why = v["T4"]
    assert word == "agree for (+1,-1,+1), (-1,+1,-1); disagree for (+1,+1,-1), (-1,-1,+1)"
    assert "only 1 aspect is reachable" in why
    assert v["W4"][0] == "not reproduced" and "mode 2 without the merge has 6" in v["W4"][1]


def test_verdicts_follow_the_data(committed):
    data = copy.deepcopy(committed)
    assert verdicts(data)["W2"] == ("agree", "")
    data["aspects"]["2/corrected"]["(+1,+1,+1)"] = 3
    word, why = verdicts(data)["W2"]
    assert word.startswith("agree for (+1,+1,-1)") and "(+1,+1,+1) (3 aspects)" in why
    data["aspects"]["4/corrected"] = {wm: 6 for wm in data["aspects"]["4/corrected"]}
    assert verdicts(data)["W4"] == ("agree", "")
    data["joint_space"]["4/corrected"] = dict(regions=2, holes=[1, 1], counts=[[2, 4], [2, 4]])
    assert verdicts(data)["J4"] == ("agree", "")
    data["joint_space"]["4/paper"] = dict(regions=3, holes=[0, 0, 0], counts=[[2]] * 3)
    data["joint_space"]["4/corrected"] = dict(regions=5, holes=[0] * 5, counts=[[2]] * 5)
    assert verdicts(data)["J4"][0] == "not reproduced"
    data["splits"]["(+1,+1,-1)/corrected"]["4-1"] = [PAPER["T3"]["split"]]
    assert verdicts(data)["T3"][0] == "agree for (+1,+1,-1)"


def test_plural_forms(committed):
    assert plural(1, "region") == "1 region" and plural(2, "region") == "2 regions"
    page = render(committed)
    assert "1 regions" not in page and " 1 aspects" not in page
