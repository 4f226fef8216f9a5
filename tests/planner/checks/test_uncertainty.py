"""The certificate under uncertainty (kinematics.Uncertainty; planner.checks.certify): a box of
the robot's lengths and a tracking band around the planned rho(t).

- Monte Carlo against the certificate: random robots in the box of lengths (its vertices
  too) following the plan's rho(t) with random errors within the band, each one's DK followed
  at 1 ms samples on its own lengths: sign_a det A, |det B|, every det A factor (times its
  sign) and every sigma_i B_ii never fall below the certified bounds (seeded; a failure prints
  the robot, the time and the error);
- a plan certified for the nominal robot is refused under an uncertainty it cannot hold
  (geometry, tracking), naming the uncertainty; the bounds under uncertainty lie below the
  nominal ones; Krawczyk's enclosure over a box of lengths holds every robot's pose;
- the type's and the scenario's rules (exit 2 naming the field), and the planner's verdict on
  a scenario whose uncertainty no route can hold (exit 3 naming `uncertainty` and the segment).

The refusals are marked `bites_certificate` (tests/house/test_meta.py).
"""

from __future__ import annotations

from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from cli_helpers import SCENARIOS
from kinematics import Mode, Robot, Uncertainty
from kinematics.geometry import LENGTHS
from kinematics.krawczyk import enclose_pose, newton
from kinematics.numpy_eval import point_function
from kinematics.symbolic import parametric_model
from planner.checks.certify import certify_result
from planner.checks.verification import Context
from planner.edge.scenario import Scenario, ScenarioError
from planner.pipeline import plan

refusal = pytest.mark.bites_certificate  # fails when the certificate proves everything
E = 1e-4  # the scenario's geometry and tracking half-widths


def _planned(name: str, uncertainty: Uncertainty | None = None):
    robot, req = Scenario.from_yaml(SCENARIOS / f"{name}.yaml").to_request()
    if uncertainty is not None:
        req = replace(req, uncertainty=uncertainty)
    return robot, req, plan(robot, req)


def _certificates(robot, req, motion, uncertainty):
    """Per segment of `motion`: (segment, sign_f, certificate under `uncertainty`)."""
    ctx = Context.of(robot, req)
    out = []
    for seg in motion.segments:
        sign_f = np.sign(robot.det_a_factors(seg.mode, seg.X[0], seg.rho[0]))
        out.append((seg, sign_f, certify_result(robot, seg, sigma=ctx.sigma, sign_f=sign_f, eps_a=ctx.eps_a[seg.mode],
                                                eps_b=ctx.eps_b[seg.mode], uncertainty=uncertainty)))
    return out


@pytest.fixture(scope="module")
def uncertain_plan():
    robot, req, p = _planned("mode2-uncertain")
    assert req.uncertainty == Uncertainty.of(E, E)
    return robot, req, p


# -- the plan of the shipped scenario ----------------------------------------------------------------
def test_the_uncertain_scenario_plans_and_is_certified_under_its_uncertainty(uncertain_plan):
    robot, req, p = uncertain_plan
    assert p.verification.certified
    for s in p.verification.segments:
        assert s.certificate.uncertainty == req.uncertainty
        assert s.certificate.min_det_a >= req.margins.det_a[Mode(s.mode)]
    # what is written is certified under it too (its own pieces on the output grid)
    for _, _, cert in _certificates(robot, req, p.output(), req.uncertainty):
        assert cert.certified, cert.reason


def _samples(fun, x, rho, g):
    """A parametric Function's first output at points (n, 3), (n, 3), (n, 5): (n, k)."""
    return point_function(fun)(x, rho, g)[0]


def _follow(mode: Mode, x0: np.ndarray, rho: np.ndarray, g: np.ndarray) -> np.ndarray:
    """The DK of robots g (R, 5) along rho (m, R, 3), continued by Newton's method from x0 (R, 3)
    sample by sample (each robot's own branch through its pose nearest the nominal start)."""
    F, jac = point_function(parametric_model(mode)["F"]), point_function(parametric_model(mode)["jacobians"])
    out = np.empty_like(rho)
    x = x0.copy()
    for k in range(rho.shape[0]):
        for _ in range(6):
            A = jac(x, rho[k], g)[0].reshape(-1, 3, 3).swapaxes(-1, -2)
            x = x - np.linalg.solve(A, F(x, rho[k], g)[0][..., None])[..., 0]
        out[k] = x
    assert np.abs(F(x, rho[-1], g)[0]).max() < 1e-11
    return out


def _robots(rng, geometry, n: int) -> np.ndarray:
    """n robots' lengths (n, 5) in the box: a quarter at its vertices, the rest uniform."""
    g = np.asarray(geometry.lengths())
    d = np.asarray(Uncertainty.of(E).geometry)
    signs = rng.choice([-1.0, 1.0], (n, 5))
    uniform = rng.uniform(-1.0, 1.0, (n, 5))
    pick = np.where((np.arange(n) % 4 == 0)[:, None], signs, uniform)
    return g + pick * d


def _tracking(rng, t: np.ndarray, n: int) -> np.ndarray:
    """n tracking errors (m, n, 3) within +-E at the times t: constant at the band's edge,
    white noise over the band, or sinusoids of random frequency and phase."""
    m = t.size
    kind = np.arange(n) % 3
    edge = rng.choice([-1.0, 1.0], (1, n, 3)) * np.ones((m, 1, 1))
    noise = rng.uniform(-1.0, 1.0, (m, n, 3))
    f, ph = rng.uniform(1.0, 40.0, (1, n, 3)), rng.uniform(0, 2 * np.pi, (1, n, 3))
    wave = np.sin(2 * np.pi * f * t[:, None, None] + ph)
    out = np.where(kind[None, :, None] == 0, edge, np.where(kind[None, :, None] == 1, noise, wave))
    return E * np.clip(out, -1.0, 1.0)


def _monte_carlo(robot, req, p, certified_under: Uncertainty, seed: int, n: int = 24) -> list[str]:
    """Robots in the box of `req.uncertainty` following p's written motion within its tracking
    band, sampled at 1 ms, against the certificates under `certified_under`: the samples below
    a certified bound (each with the robot, the time and the error), [] if none."""
    from planner.model import jerk_profile

    rng = np.random.default_rng(seed)
    g = _robots(rng, robot.geometry, n)
    models = parametric_model(Mode(2))
    bad = []
    for s, (seg, sign_f, cert) in enumerate(_certificates(robot, req, p.output(), certified_under)):
        assert cert.certified, cert.reason
        mode = seg.mode
        t = np.arange(0.0, seg.T + 1e-12, 1e-3)
        rho_plan = jerk_profile.evaluate(seg.t, seg.rho, seg.v, seg.a, seg.j, t)[0]
        delta = _tracking(rng, t, n)
        rho = rho_plan[:, None, :] + delta  # (m, n, 3)
        x0 = newton(robot, mode, np.repeat(seg.X[:1], n, axis=0), rho[0], 4)  # nominal start: a guess
        x = _follow(mode, x0, rho, g)
        assert np.abs(x - seg.X[0]).max() < 0.2  # on the nominal robot's branch, not another
        assert np.abs(np.diff(x, axis=0)).max() < 0.02  # one continuous branch, no jump
        flat = lambda a: a.reshape(-1, a.shape[-1])  # noqa: E731
        X, R, G = flat(x), flat(rho), flat(np.broadcast_to(g, (t.size, n, 5)))
        det_a = np.prod(sign_f) * _samples(models["det_a"], X, R, G)[:, 0]
        det_b = np.abs(_samples(models["det_b"], X, R, G)[:, 0])
        fac = sign_f * _samples(models["det_a_factors"], X, R, G)
        bii = np.asarray(req.working_mode) * _samples(models["det_b_factors"], X, R, G)

        def where(what: str, value: float, bound: float, k: int) -> str:
            i, r = divmod(int(k), n)
            return (f"seed {seed}, segment {s}: {what} = {value:.9g} < certified {bound:.9g} for robot {r} "
                    f"{dict(zip(LENGTHS, g[r].tolist()))} at t = {t[i]:.4f} s, tracking error {delta[i, r].tolist()}")

        checks = [("sign_a det A", det_a, cert.min_det_a), ("|det B|", det_b, cert.min_det_b),
                  *((f"det A factor {q + 1}", fac[:, q], cert.min_factor[q]) for q in range(fac.shape[1])),
                  *((f"sigma_{q + 1} B_{q + 1}{q + 1}", bii[:, q], 0.0) for q in range(3))]
        for what, values, bound in checks:
            k = int(np.argmin(values))
            if not values[k] >= bound or (bound == 0.0 and not values[k] > 0):
                bad.append(where(what, values[k], bound, k))
        # the bounds are not vacuous: near what the sampled robots reach
        assert cert.min_det_a > 0.5 * det_a.min() and cert.min_det_b > 0.9 * det_b.min()
    return bad


@refusal
@pytest.mark.parametrize("seed", [0, 1])
def test_monte_carlo_robots_in_the_box_never_fall_below_the_certified_bounds(uncertain_plan, seed):
    robot, req, p = uncertain_plan
    bad = _monte_carlo(robot, req, p, req.uncertainty, seed)
    assert not bad, "\n".join(bad)


def test_monte_carlo_finds_robots_below_the_bounds_of_a_smaller_box(uncertain_plan):
    """The sampling bites: the same robots and errors fall below the bounds certified for a box
    100 times smaller (and for the nominal robot)."""
    robot, req, p = uncertain_plan
    for smaller in (Uncertainty.of(E / 100, E / 100), Uncertainty()):
        bad = _monte_carlo(robot, req, p, smaller, seed=0)
        assert any("sign_a det A" in b for b in bad), bad


@refusal
def test_the_bounds_under_uncertainty_lie_below_the_nominal_ones(uncertain_plan):
    robot, req, p = uncertain_plan
    nominal = _certificates(robot, req, p.output(), None)
    uncertain = _certificates(robot, req, p.output(), req.uncertainty)
    for (_, _, a), (_, _, b) in zip(nominal, uncertain):
        assert a.certified and b.certified and a.uncertainty is None
        assert b.min_det_a < a.min_det_a and b.min_det_b < a.min_det_b
        assert np.all(b.min_factor < a.min_factor)


def test_the_largest_tracking_error_is_certified_and_the_next_one_up_is_not(uncertain_plan):
    from planner.checks.tolerance import largest_tracking

    robot, req, p = uncertain_plan
    tol = p.tracking_tolerance()
    assert tol is not None and tol == largest_tracking(robot, req, p.output())
    assert tol.tracking >= req.uncertainty.tracking  # the plan is certified at the request's own
    for s, (lo, hi) in enumerate(zip(tol.segments, tol.upper)):
        assert hi - lo <= tol.precision * lo
        at = {e: _certificates(robot, replace(req, uncertainty=Uncertainty(req.uncertainty.geometry, e)),
                               SimpleNamespace(segments=(p.output().segments[s],)),
                               Uncertainty(req.uncertainty.geometry, e))[0][2] for e in (lo, hi)}
        assert at[lo].certified and not at[hi].certified
    report = p.report()
    assert report["uncertainty"]["largest_tracking"] == tol.tracking
    assert report["uncertainty"]["geometry"] == dict(zip(LENGTHS, req.uncertainty.geometry))
    assert report["uncertainty"]["uncertainty_inflation"] == 1.0
    assert report["segments"][0]["largest_tracking"] == tol.segments[0]
    assert Uncertainty.from_dict(req.uncertainty.as_dict()) == req.uncertainty


def test_a_nominal_plan_reports_no_uncertainty(nominal_plan):
    _, _, p = nominal_plan
    assert p.tracking_tolerance() is None and p.report()["uncertainty"] is None


# -- refused ----------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def nominal_plan():
    robot, req, p = _planned("mode2-move")
    assert p.verification.certified and req.uncertainty is None
    return robot, req, p


@refusal
@pytest.mark.parametrize("uncertainty", [Uncertainty.of(E, E), Uncertainty.of(3 * E, 0.0), Uncertainty.of(0.0, 5e-3)],
                         ids=["both", "geometry", "tracking"])
def test_a_plan_certified_only_nominally_is_refused_under_uncertainty(nominal_plan, uncertainty):
    robot, req, p = nominal_plan
    for _, _, cert in _certificates(robot, req, p.output(), None):
        assert cert.certified
    refused = [c for _, _, c in _certificates(robot, req, p.output(), uncertainty)]
    assert not all(c.certified for c in refused)
    bad = next(c for c in refused if not c.certified)
    assert bad.failed_piece is not None and bad.failed_time is not None
    assert bad.uncertainty == uncertainty
    assert "not proved under the uncertainty" in bad.reason, bad.reason  # bisection cannot narrow the box


@refusal
def test_the_pipeline_refuses_a_stop_the_uncertainty_breaks_before_any_solve(nominal_plan):
    from planner.errors import VerificationError
    from planner.model.properties import Check

    robot, req, _ = nominal_plan
    with pytest.raises(VerificationError) as info:
        plan(robot, replace(req, uncertainty=Uncertainty.of(E, E)))
    assert info.value.check is Check.CERTIFICATE
    assert "goal (the last segment): not certified under the uncertainty" in str(info.value)  # |det A| 0.040
    with pytest.raises(VerificationError, match=r"^segment 0, start: not certified under the uncertainty"):
        plan(robot, replace(req, start=req.goal, goal=req.start, uncertainty=Uncertainty.of(E, E)))


# A mode-2 motion of another robot with an alpha bound it passes close to (the hard problem
# benchmarks/problems_hard/hard-22.yaml): under +-1e-5 the nominal plan is not certified (its
# pose boxes, which hold every robot's pose, leave the bound), and the planner's next attempt,
# with wider margins and its inner knots further inside the bounds, is.
BENT = """
robot: {d1: 0.45, d2: 0.95, d3: 0.1, d4: 0.12, l: 0.95}
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
start: {mode: 2, pose: {x: 0.2874968787111034, y: -0.06935051385944296, alpha: 0.4291365381886445}}
goal: {mode: 2, pose: {x: -0.16376361931866157, y: 0.11477979746769601, alpha: -0.1794904823912571}}
pose_bounds: {alpha: [-0.19949048239125708, 0.4491365381886445]}
"""


@refusal
def test_where_the_nominal_plan_is_not_certified_it_plans_with_wider_margins_and_says_by_how_much():
    robot, req = Scenario.from_text(BENT).to_request()
    u = Uncertainty.of(1e-5, 1e-5)
    from planner.checks.verification import verify_motion

    nominal = plan(robot, req)
    assert nominal.verification.certified
    under = verify_motion(robot, replace(req, uncertainty=u), nominal.motion, certify=True)
    assert under.ok and not under.certified  # the nominal plan, under the uncertainty
    p = plan(robot, replace(req, uncertainty=u))
    assert p.verification.certified and p.stats.uncertainty_inflation >= 2.0
    assert p.stats.margin_inflation >= nominal.stats.margin_inflation * p.stats.uncertainty_inflation
    assert any("not proved under the uncertainty" in f for f in p.stats.failures)  # the first attempt's
    assert p.report()["uncertainty"]["uncertainty_inflation"] == p.stats.uncertainty_inflation


def test_krawczyk_over_a_box_of_lengths_encloses_every_robot_in_it():
    robot = Robot()
    rng = np.random.default_rng(3)
    x = np.array([[0.05, 0.0, 0.1]])
    rho = robot.ik(2, x, np.ones(3))
    u = Uncertainty.of(E)
    proved, lo, hi = enclose_pose(robot, 2, rho, rho, x, np.array([[0.01, 0.001, 0.03]]), lengths=u.lengths(robot.geometry))
    assert proved[0]
    g = _robots(rng, robot.geometry, 64)
    xs = _follow(Mode(2), np.repeat(x, 64, axis=0), np.repeat(rho[None], 1, axis=0).repeat(64, axis=1), g)[0]
    assert np.all((xs >= lo) & (xs <= hi))
    nominal = enclose_pose(robot, 2, rho, rho, x, np.array([[0.01, 0.001, 0.03]]))
    assert np.all(hi - lo > 10 * (nominal[2] - nominal[1]))  # the box holds the other robots' poses


# -- the rules --------------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs, field", [
    ({"geometry": (-1e-4, 0, 0, 0, 0)}, "geometry.d1"), ({"geometry": (0, 0, 0, 0, np.nan)}, "geometry.l"),
    ({"geometry": (0, 0, np.inf, 0, 0)}, "geometry.d3"), ({"geometry": (0, 0, 0)}, "geometry"),
    ({"tracking": -1.0}, "tracking"), ({"tracking": True}, "tracking"), ({"geometry": "1e-4"}, "geometry"),
])
def test_the_uncertainty_type_refuses_bad_values_naming_the_field(kwargs, field):
    with pytest.raises(ValueError, match=rf"^{field}: "):
        Uncertainty(**kwargs)


def test_the_uncertainty_must_make_sense_for_the_robot():
    robot = Robot()
    with pytest.raises(ValueError, match=r"^geometry\.d3: .*below the length"):
        Uncertainty.of(0.1).check(robot.geometry)
    with pytest.raises(ValueError, match=r"^tracking: "):
        Uncertainty.of(0.0, 1.0).check(robot.geometry)
    with pytest.raises(ValueError, match=r"^geometry: unknown length 'd5'"):
        Uncertainty.of({"d5": 1e-3})
    u = Uncertainty.of({"d4": 1e-3, "l": 2e-3}, 1e-4).check(robot.geometry)
    lo, hi = u.lengths(robot.geometry)
    assert lo[3] < 0.099 and hi[3] > 0.101 and lo[0] == hi[0] == 0.5 and lo[4] < 0.998
    with pytest.raises(ValueError, match=r"^uncertainty\.geometry\.d3: "):
        _, req, _ = _planned_request_only()
        plan(robot, replace(req, uncertainty=Uncertainty.of(0.2)))


def _planned_request_only():
    robot, req = Scenario.from_yaml(SCENARIOS / "mode2-move.yaml").to_request()
    return robot, req, None


BASE = ("limits: {max_velocity: 1, max_acceleration: 5, max_jerk: 50}\n"
        "start: {mode: 2, pose: {x: 0, y: 0, alpha: 0}}\ngoal: {mode: 2, pose: {x: 0, y: 0.2, alpha: 0}}\n")


@pytest.mark.parametrize("text, field", [
    ("{geometry: -1e-4}", "uncertainty.geometry"), ("{geometry: .nan}", "uncertainty.geometry"),
    ("{geometry: {d5: 1e-4}}", "uncertainty.geometry.d5"), ("{geometry: {l: -1}}", "uncertainty.geometry.l"),
    ("{geometry: 0.2}", "uncertainty.geometry.d3"), ("{tracking: 2}", "uncertainty.tracking"),
    ("{tracking: -1e-3}", "uncertainty.tracking"), ("{tracking: .inf}", "uncertainty.tracking"),
    ("{foo: 1}", "uncertainty.foo"), ("{geometry: [1, 2]}", "uncertainty.geometry"),
    ("{tracking: true}", "uncertainty.tracking"), ("1e-4", "uncertainty"),
])
def test_the_scenario_refuses_bad_uncertainty_naming_the_field(text, field):
    with pytest.raises(ScenarioError) as info:
        Scenario.from_text(BASE + "uncertainty: " + text)
    assert any(f == field for f, _ in info.value.issues), info.value.issues


def test_the_scenario_reads_the_uncertainty():
    assert Scenario.from_text(BASE).to_request()[1].uncertainty is None
    req = Scenario.from_text(BASE + "uncertainty: {geometry: {d1: 1e-4, l: 2e-4}, tracking: 3e-5}").to_request()[1]
    assert req.uncertainty == Uncertainty((1e-4, 0.0, 0.0, 0.0, 2e-4), 3e-5)
    zero = Scenario.from_text(BASE + "uncertainty: {geometry: 0, tracking: 0}").to_request()[1]
    assert zero.uncertainty is None  # nothing uncertain: the nominal certificate


# -- the command --------------------------------------------------------------------------------------
@refusal
def test_mmpr_plan_exits_3_naming_the_uncertainty_and_the_segment(tmp_path, capsys):
    from mmpr import plan as cli

    out = tmp_path / "out.csv"
    code = cli.main([str(SCENARIOS / "infeasible" / "uncertain-tight.yaml"), "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 3, err
    assert "uncertainty" in err and "segment 0" in err, err
    assert not out.exists()


def test_mmpr_plan_exits_2_on_a_bad_uncertainty(tmp_path, capsys):
    from mmpr import plan as cli

    bad = tmp_path / "bad.yaml"
    bad.write_text(BASE + "uncertainty: {geometry: {d4: 0.5}}\n")
    code = cli.main([str(bad), "-o", str(tmp_path / "out.csv")])
    err = capsys.readouterr().err
    assert code == 2 and "uncertainty.geometry.d4" in err, err
    assert not (tmp_path / "out.csv").exists()


@refusal
def test_mmpr_verify_certifies_a_csv_under_the_scenarios_uncertainty(tmp_path, capsys):
    """The CSV of the uncertain scenario is certified under its uncertainty; the nominal
    mode2-move CSV is certified for its own scenario and refused under the same uncertainty."""
    from mmpr import plan as cli
    from mmpr import verify

    for name in ("mode2-uncertain", "mode2-move"):
        assert cli.main([str(SCENARIOS / f"{name}.yaml"), "-q", "-o", str(tmp_path / f"{name}.csv")]) == 0
    capsys.readouterr()
    assert verify.main([str(SCENARIOS / "mode2-uncertain.yaml"), str(tmp_path / "mode2-uncertain.csv"), "--certify"]) == 0
    assert "following the rows within +-0.0001" in capsys.readouterr().out
    assert verify.main([str(SCENARIOS / "mode2-move.yaml"), str(tmp_path / "mode2-move.csv"), "--certify"]) == 0
    capsys.readouterr()
    uncertain = tmp_path / "mode2-move-uncertain.yaml"
    uncertain.write_text((SCENARIOS / "mode2-move.yaml").read_text() + "uncertainty: {geometry: 1e-4, tracking: 1e-4}\n")
    assert verify.main([str(uncertain), str(tmp_path / "mode2-move.csv"), "--certify"]) == 1
    out = capsys.readouterr().out
    assert "certificate" in out and "not proved under the uncertainty" in out, out
