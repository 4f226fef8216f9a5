"""Counts, exact splits, aspect labels and variants of the `analysis` package."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analysis import aspect_map, joint_space_map, robot_for
from analysis.components import label_classes, regions_and_holes
from analysis.query import Aspect, aspect_components, aspect_of
from analysis.transitions import (PAPER_SPLITS, closed_form_split, find_splits,
                                  reachable_aspects)
from kinematics import WORKING_MODES, Robot

RES = (200, 300)  # two resolutions: every count must agree on both


# -- components ----------------------------------------------------------------------------------
def test_periodic_seam_merges_only_same_class() -> None:
    classes = -np.ones((5, 8), int)
    classes[1:4, :2] = 0
    classes[1:4, 6:] = 0
    classes[4, :] = -1
    _, n_plain = label_classes(classes)
    _, n_per = label_classes(classes, periodic=(False, True))
    assert (n_plain, n_per) == (2, 1)
    classes[1:4, 6:] = 1  # other class on the far side: no merge
    assert label_classes(classes, periodic=(False, True))[1] == 2


def test_regions_and_holes_on_rings() -> None:
    yy, xx = np.mgrid[-50:50, -50:50]
    r = np.hypot(xx - 25, yy)
    ring = (r > 10) & (r < 18)
    mask = ring | ((np.hypot(xx + 25, yy) < 12))
    _, n, _, per = regions_and_holes(mask)
    assert n == 2 and sorted(per.values()) == [0, 1]


# -- joint space (paper Sec. 3.2) ---------------------------------------------------------------
EXPECTED_JS = {  # (mode, model): (regions, holes per region, solution counts per region)
    (1, "corrected"): (1, [0], [[2]]),
    (2, "corrected"): (4, [1, 1, 0, 0], [[2, 4]] * 4),
    (3, "corrected"): (4, [0, 0, 0, 0], [[2], [2], [2, 4], [2, 4]]),
    (4, "corrected"): (1, [2], [[2, 4]]),
    (4, "paper"): (2, [1, 1], [[2, 4], [2, 4]]),
}


@pytest.mark.parametrize("key", list(EXPECTED_JS))
def test_joint_space_counts_stable(key) -> None:
    mode, model = key
    for n in RES:
        s = joint_space_map(mode, n, model=model).summary()
        assert (s["regions"], s["holes_per_region"], s["solution_counts_per_region"]) == EXPECTED_JS[key], n


# -- workspace aspects (paper Sec. 5) -------------------------------------------------------------
def _aspects(mode: int, model: str, n: int, merge_seam: bool = True) -> list[int]:
    return [aspect_map(mode, wm, n, model=model, merge_seam=merge_seam).n_aspects for wm in WORKING_MODES]


# WORKING_MODES order: +++, ++-, +-+, +--, -++, -+-, --+, ---
EXPECTED_ASPECTS = {
    (1, "corrected"): [1, 2, 2, 2, 2, 2, 2, 1],
    (1, "paper"): [1, 2, 2, 2, 2, 2, 2, 1],
    (2, "corrected"): [4] * 8,
    (3, "corrected"): [2, 2, 4, 4, 4, 4, 2, 2],
    (4, "corrected"): [2, 4, 4, 2, 2, 4, 4, 2],
    (4, "paper"): [2, 4, 4, 2, 2, 4, 4, 2],
}


@pytest.mark.parametrize("key", list(EXPECTED_ASPECTS))
def test_aspect_counts_stable(key) -> None:
    mode, model = key
    for n in RES:
        assert _aspects(mode, model, n) == EXPECTED_ASPECTS[key], n


def test_mode4_six_patches_without_seam_merge() -> None:
    # the paper's "six aspects": the [-pi, pi) picture for sigma2 != sigma3
    for n in RES:
        a = aspect_map(4, (1, 1, -1), n, merge_seam=False)
        assert a.n_aspects == 6
        merged = aspect_map(4, (1, 1, -1), n)
        assert sorted(merged.aspect_signs) == [(-1, -1), (-1, 1), (1, -1), (1, 1)]


def test_aspects_are_separated_by_sign_changes() -> None:
    a = aspect_map(2, (1, 1, 1), 200)
    lab = a.labels
    both = (lab[:-1] > 0) & (lab[1:] > 0) & (lab[:-1] != lab[1:])
    # neighbours in different aspects differ in at least one det A factor sign
    s = np.sign(a.factors)
    assert both.any()
    assert (s[:-1][both] != s[1:][both]).any(axis=-1).all()


# -- exact splits -------------------------------------------------------------------------------
def test_mode2_split_is_minus_9_40_for_equal_sigma23() -> None:
    for wm in [(1, 1, 1), (-1, -1, -1), (1, -1, -1)]:
        sp = find_splits(2, 1, wm)
        assert len(sp) == 1
        assert abs(sp[0].value - PAPER_SPLITS[2][1]) < 1e-9
        assert abs(closed_form_split(2, wm, Robot()) + 9 / 40) < 1e-12
    sp = find_splits(2, 1, (1, 1, -1))
    assert len(sp) == 1 and abs(sp[0].value - 9 / 160) < 1e-9


def test_mode4_split_corrected_vs_paper_variant() -> None:
    z_corr = 16 * math.sqrt(391) / 9 - 1564 / 45
    sp = find_splits(4, 1, (1, 1, -1))
    assert len(sp) == 1 and abs(sp[0].value - z_corr) < 1e-9
    assert abs(sp[0].value - PAPER_SPLITS[4][1]) > 5e-3  # the paper's value does not follow
    sp_p = find_splits(4, 1, (1, 1, -1), model="paper")
    assert len(sp_p) == 1 and abs(sp_p[0].value - (528 / 35 - 8 * math.sqrt(165) / 7)) < 1e-9
    assert abs(closed_form_split(4, (1, 1, -1), robot_for(4, "paper")) - PAPER_SPLITS[4][1]) < 1e-12
    assert find_splits(4, 1, (1, 1, 1)) == [] and closed_form_split(4, (1, 1, 1), Robot()) is None
    # the same configuration seen from mode 1 (x = 0) is singular at the same z
    sp1 = find_splits(1, 4, (1, 1, -1))
    assert len(sp1) == 1 and abs(sp1[0].value - z_corr) < 1e-9


def test_split_is_a_zero_of_det_a() -> None:
    r = Robot()
    z = find_splits(4, 1, (1, 1, -1))[0].value
    pose = np.array([0.0, z, 0.0])
    rho = r.ik(4, pose, (1, 1, -1))
    assert abs(r.det_a(4, pose, rho)) < 1e-12
    assert abs(r.det_a(4, pose + [0, 1e-3, 0], r.ik(4, pose + [0, 1e-3, 0], (1, 1, -1)))) > 1e-5


def test_mode3_no_split_on_alpha0_for_equal_sigma12() -> None:
    assert find_splits(3, 1, (1, 1, 1)) == []
    sp = find_splits(3, 1, (1, -1, 1))
    assert len(sp) == 1 and abs(sp[0].value) < 1e-12  # the home pose itself


# -- reachability ---------------------------------------------------------------------------------
def test_reachable_aspects_from_home() -> None:
    r = reachable_aspects((1, 1, 1), resolution=200)
    assert [len(r["reachable"][m]) for m in (1, 2, 3, 4)] == [1, 2, 1, 1]
    r = reachable_aspects((1, 1, -1), resolution=200)
    assert len(r["on_manifold"][4]) == 2 and len(r["reachable"][4]) == 1
    assert len(r["reachable"][2]) == 2 and len(r["reachable"][3]) == 1


# -- aspect_of ------------------------------------------------------------------------------------
def test_aspect_of_labels() -> None:
    a = aspect_of(2, [-0.3, 0.0, 0.0], (1, 1, 1))
    assert isinstance(a, Aspect) and hash(a) == hash(aspect_of(2, [-0.3, 7.0, 0.0], (1, 1, 1)))
    assert a == aspect_of(2, [-0.5, 0.0, 0.1], (1, 1, 1))
    left = aspect_of(2, [-9 / 40 - 1e-7, 0.0, 0.0], (1, 1, 1))
    right = aspect_of(2, [-9 / 40 + 1e-7, 0.0, 0.0], (1, 1, 1))
    assert left.component > 0 and right.component > 0 and left != right
    assert left.signs != right.signs
    # across the alpha seam: one aspect (mode 4, sigma2 != sigma3, z = 0.1)
    assert aspect_of(4, [0, 0.1, math.pi - 1e-3], (1, 1, -1)) == aspect_of(4, [0, 0.1, -math.pi + 1e-3], (1, 1, -1))
    # alpha is periodic in the query too
    assert aspect_of(4, [0, 0.1, 0.2], (1, 1, -1)) == aspect_of(4, [0, 0.1, 0.2 + 2 * math.pi], (1, 1, -1))
    with pytest.raises(ValueError, match="pose"):
        aspect_of(2, [2.0, 0.0, 0.0], (1, 1, 1))
    with pytest.raises(ValueError, match="working_mode"):
        aspect_of(2, [0.0, 0.0, 0.0], (1, 2, 1))


def test_aspect_components_agrees_with_map() -> None:
    rng = np.random.default_rng(1)
    poses = rng.uniform([-0.7, -1, -math.pi], [0.7, 1, math.pi], (3000, 3))
    comp, signs = aspect_components(2, poses, (1, 1, 1), resolution=200)
    amap = aspect_map(2, (1, 1, 1), 200)
    ok = comp > 0
    assert ok.sum() > 1500 and (comp == -1).any()
    # every resolved label has the pose's exact sign pattern
    pattern = np.array(amap.aspect_signs)[comp[ok] - 1]
    assert (pattern == signs[ok]).all()


# -- variants -------------------------------------------------------------------------------------
def test_paper_variants_reproduce_printed_equations() -> None:
    rng = np.random.default_rng(2)
    y, z, a = rng.uniform(-0.5, 0.5, (3, 50))
    pose = np.stack([y, z, a], -1)
    disc = robot_for(4, "paper").model(4).numpy["ik_discriminant"](pose)[0]
    # printed mode-4 IK: rho_i = ... +- sqrt(D_i)/k_i, so disc_i (of (rho - .)^2 with a = 1) = 4 D_i / k_i^2
    printed = np.stack([(np.sin(a) ** 2 - 100 * z**2 + 10 * np.cos(a) + 74) / 100,
                        (99 - 100 * z**2) / 100, (-400 * z**2 + 640 * z + 119) / 400], -1)
    assert np.allclose(disc, 4 * printed, atol=1e-12)
    p1 = np.stack([y, z, a], -1)  # (x, y, z) in mode 1
    rho = rng.uniform(-1, 1, (50, 3))
    F = robot_for(1, "paper").constraints(1, p1, rho)
    x = p1[:, 0]
    printed3 = x**2 + (p1[:, 1] - rho[:, 2]) ** 2 + (p1[:, 2] - 0.7) ** 2 - 1
    assert np.allclose(F[:, 2], printed3, atol=1e-12)
    assert robot_for(2, "paper") == Robot() and robot_for(3, "paper") == Robot()
    with pytest.raises(ValueError, match="model"):
        robot_for(2, "printed")
