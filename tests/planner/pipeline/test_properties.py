"""Seeded random problems (tests/support/property_cases.py), in the style of Ruckig's randomised tests:
every plan's rows verified, certified and independently checked, and its stops and replans
from about 3 of its states spliced, certified and continuous.

MMPR_PROPERTY_CASES (default CASES) cases are drawn from the seeds MMPR_PROPERTY_SEED (default
BASE_SEED), +1, ...; a failure lists every failing case with its seed and replay text (a
scenario YAML), and `MMPR_PROPERTY_SEED=<seed> MMPR_PROPERTY_CASES=1 pytest
tests/planner/pipeline/test_properties.py` replays one. benchmarks/property_bench.py runs 10,000.
"""

from __future__ import annotations

import os
import time
from collections import Counter

import numpy as np
import pytest

from planner.edge.scenario import Scenario
from property_cases import MODE_PAIRS, case_for_seed, run_case

BASE_SEED = 20_240_000
CASES = 64  # about 70 s on the 2-core machine under load (0.75 s CPU a case): 4 of each of the 16 mode pairs
MAX_REFUSED = 0.05
"""Share of motions whose written rows mmpr-plan may refuse (exit 3, nothing written)."""
REGRESSIONS = {
    20_248_888: "a 1 -> 2 switch next to a mode-2 singularity: the grid's node state, the mode-1 "
                "end, was 1e-10 from the mode-2 start in rho and 1.1e-7 rad off the manifold in alpha",
}
"""Seeds that once failed in benchmarks/property_bench.py, and why."""
MIN_MOTION = 0.6
MIN_WORKING_MODES = 4


def _settings() -> tuple[int, int]:
    return int(os.environ.get("MMPR_PROPERTY_SEED", BASE_SEED)), int(os.environ.get("MMPR_PROPERTY_CASES", CASES))


@pytest.mark.slow
def test_random_cases_keep_every_property():
    base, n = _settings()
    failures, pairs, sigmas, motion_pairs = [], Counter(), Counter(), Counter()
    counts = Counter()
    t0 = time.perf_counter()
    for seed in range(base, base + n):
        try:
            case = case_for_seed(seed)
        except Exception as exc:  # noqa: BLE001 (the generator itself failing is a failure)
            failures.append(f"seed {seed}: draw_case: {type(exc).__name__}: {exc}")
            continue
        out = run_case(case)
        pair = (int(case.request.start.mode), int(case.request.goal.mode))
        pairs[pair] += 1
        sigmas[case.request.working_mode] += 1
        counts["motion"] += out.motion
        motion_pairs[pair] += out.motion
        for k in ("uncertified", "stops", "replans", "no_stop", "no_replan"):
            counts[k] += getattr(out, k)
        counts["refused"] += bool(out.grid_rejected)
        if out:
            failures.append(f"seed {seed}:\n" + "\n".join(f"  - {line}" for line in out)
                            + f"\n  replay: MMPR_PROPERTY_SEED={seed} MMPR_PROPERTY_CASES=1 pytest tests/planner/pipeline/test_properties.py"
                            + "\n  " + str(case).replace("\n", "\n  "))
    summary = (f"{n} cases from seed {base} in {time.perf_counter() - t0:.0f} s: {counts['motion']} motions "
               f"({counts['uncertified']} uncertified), {n - counts['motion']} no motion, {len(failures)} failing, "
               f"{counts['refused']} with rows mmpr-plan refuses (the motion on the grid crosses a margin or bound); "
               f"{counts['stops']} stops and {counts['replans']} replans checked, {counts['no_stop']} no stop found, "
               f"{counts['no_replan']} no replan found; working modes {dict(sigmas)}; "
               f"motions per mode pair {dict(motion_pairs)}")
    assert not failures, f"{len(failures)} of {n} cases fail ({summary}):\n\n" + "\n\n".join(failures)
    if n >= len(MODE_PAIRS):  # the generator does not degenerate (not for a replay of one case)
        assert counts["motion"] >= MIN_MOTION * n, f"too few motions: {summary}"
        assert counts["refused"] <= MAX_REFUSED * counts["motion"], f"too many refused rows: {summary}"
        assert set(pairs) == set(MODE_PAIRS), f"mode pairs missing: {set(MODE_PAIRS) - set(pairs)}; {summary}"
        assert len(sigmas) >= MIN_WORKING_MODES, f"too few working modes: {summary}"


@pytest.mark.slow
@pytest.mark.parametrize("seed", sorted(REGRESSIONS))
def test_seeds_that_once_failed_keep_every_property(seed):
    out = run_case(case_for_seed(seed))
    assert out.motion and not out, f"seed {seed} ({REGRESSIONS[seed]}):\n" + "\n".join(out)


def test_the_replay_text_is_the_case():
    """str(case) is a scenario that mmpr-plan reads as the same problem (replayable by hand)."""
    base, n = _settings()
    for seed in range(base, base + min(n, 32)):
        case = case_for_seed(seed)
        robot, req = Scenario.from_text(str(case)).to_request()
        want = case.request
        assert robot == case.robot, seed
        assert req.working_mode == want.working_mode and req.transitions == want.transitions, seed
        assert req.pose_bounds == want.pose_bounds, seed
        for name in ("max_velocity", "max_acceleration", "max_jerk"):
            np.testing.assert_array_equal(getattr(req.limits, name), getattr(want.limits, name))
        if want.limits.stroke is None:
            assert req.limits.stroke is None, seed
        else:
            np.testing.assert_array_equal(np.array(req.limits.stroke), np.array(want.limits.stroke))
        assert len(req.waypoints) == len(want.waypoints), seed
        for a, b in zip(req.stops, want.stops):
            assert a.mode == b.mode, seed
            np.testing.assert_allclose(a.pose, b.pose, rtol=0, atol=1e-9, err_msg=str(seed))
        for name in ("rho", "velocity", "acceleration"):
            if hasattr(want.start, name):
                np.testing.assert_array_equal(getattr(req.start, name), getattr(want.start, name))
