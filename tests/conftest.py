"""Shared test setup, and two swaps under which tests/house/test_meta.py runs parts of the suite:

MMPR_ACCEPT_EVERYTHING=1: the verifier's decision is replaced by one that accepts every motion:
`verify_segment`, `verify_motion` and `verify_trajectory` run as usual (their samples, DK poses and
minima are what the planner and the CLI build on), then report no violation and, when asked for
a certificate, one that proves everything. Every test marked `bites` must then fail, on its own
assertion.

MMPR_CERTIFY_EVERYTHING=1: the certificate's proofs are replaced by ones that prove everything:
`planner.checks.certify._bounds` (the interval bounds of the det A factors, det A, the B_ii, det B) gives
+inf lower bounds, `enclose_pose` (Krawczyk's test) proves a unique pose in a tight box around
its guess, and `_junctions` (the junctions of consecutive boxes, the knot poses on the branch, the
continuity of the data) proves every junction, and `_inside_bounds` puts every pose box inside
the pose bounds. `certify_segment` still validates its input,
builds and bisects its boxes. Every test marked `bites_certificate` must then fail, on its own
assertion.

MMPR_RECHECK_EVERYTHING=1: the certificate file's re-check (`planner.checks.certificate_file.recheck`,
behind `mmpr-verify --certificate`) accepts every file it is given (a file that cannot be read is
still refused). Every test marked `bites_recheck` must then fail, on its own assertion.
"""

from __future__ import annotations

import os
import sys

import numpy as np

ACCEPT = "MMPR_ACCEPT_EVERYTHING"
CERTIFY = "MMPR_CERTIFY_EVERYTHING"
RECHECK = "MMPR_RECHECK_EVERYTHING"

# The suite's kinematic model cache (kinematics.model_cache) is its own, empty at the start and
# removed at the end: no test reads what an earlier run or the user's own plans left in
# ~/.cache/mmpr, and the suite leaves nothing there (the commands it runs inherit this).
if "MMPR_CACHE_DIR" not in os.environ:
    import atexit
    import shutil
    import tempfile

    os.environ["MMPR_CACHE_DIR"] = _CACHE = tempfile.mkdtemp(prefix="mmpr-test-cache-")
    atexit.register(shutil.rmtree, _CACHE, ignore_errors=True)


def pytest_configure(config):  # the markers `bites` and `bites_certificate`: pyproject.toml
    if os.environ.get(ACCEPT) == "1":
        _accept_everything()
    if os.environ.get(CERTIFY) == "1":
        _certify_everything()
    if os.environ.get(RECHECK) == "1":
        _recheck_everything()


def _rebind(module, swaps: dict) -> None:
    """Set module.<name> = new for each name: (old, new), and rebind every already imported
    module's reference to old (`from .verification import verify_segment` made a copy);
    modules imported later copy the new one."""
    for name, (old, new) in swaps.items():
        setattr(module, name, new)
        for mod in list(sys.modules.values()):
            try:
                attrs = vars(mod)
            except TypeError:
                continue
            for attr, value in list(attrs.items()):
                if value is old:
                    setattr(mod, attr, new)


def _accept_everything() -> None:
    import dataclasses
    import inspect

    from planner.checks import verification
    from planner.checks.certify import Certificate

    why = f"certified: everything is ({ACCEPT}=1)"

    def proved(robot, verdict):
        """A certificate that proves everything, with the sampled minima as its bounds."""
        k = robot.model(verdict.mode).n_det_a_factors
        return Certificate(True, verdict.min_det_a, verdict.min_det_b, np.full(k, np.inf), None, None, why, 0)

    def accepting(real):
        """`real` run as usual but without its certificate, then no violation, and a certificate
        that proves everything when one was asked for (whatever else `real` takes: bound by name)."""
        sig = inspect.signature(real)

        def accept(*args, **kwargs):
            bound = sig.bind(*args, **kwargs)
            bound.apply_defaults()
            certify = bool(bound.arguments["certify"])
            bound.arguments["certify"] = False
            found = real(*bound.args, **bound.kwargs)
            if isinstance(found, verification.SegmentFindings):  # verify_segment
                robot, seg = bound.arguments["ctx"].robot, bound.arguments["seg"]
                verdict, ref = found.verdict, found.dense
                if ref is None:  # it stopped early (non-finite values, no DK branch): the knots
                    ref = verification.DensePoses(np.asarray(seg.t, float) - seg.t[0], np.asarray(seg.X, float))
                if certify:
                    verdict.certificate = proved(robot, verdict)
                return verification.SegmentFindings([], verdict, ref)
            robot = bound.arguments["robot"]
            if certify:
                for verdict in found.segments:
                    verdict.certificate = proved(robot, verdict)
            return dataclasses.replace(found, violations=[], certify=certify)

        accept.__wrapped__ = real
        return accept

    # verify_motion and verify_trajectory reach verify_segment and verify_motion through the
    # module's globals: swapped too
    _rebind(verification, {name: (getattr(verification, name), accepting(getattr(verification, name)))
                           for name in ("verify_segment", "verify_motion", "verify_trajectory")})


def _certify_everything() -> None:
    from planner.checks import certify

    missing = [n for n in ("_bounds", "enclose_pose", "_junctions", "_inside_bounds") if not hasattr(certify, n)]
    if missing:
        raise RuntimeError(f"{CERTIFY}: planner.checks.certify has no {', '.join(missing)}: update the swap in "
                           "tests/conftest.py")

    def bounds(robot, mode, Xl, Xh, Rl, Rh, sigma, sign_f, lengths=None):
        from planner.model.properties import KINEMATIC_BOUNDS, Sign

        n = np.shape(Xl)[0]
        factors = {Sign.ASPECT: robot.model(mode).n_det_a_factors, Sign.WORKING_MODE: 3}
        return {row.check: np.full((n, factors[row.sign]) if row.per_factor else n, np.inf)
                for row in KINEMATIC_BOUNDS}

    def enclose_pose(robot, mode, rho_lo, rho_hi, x_guess, radius, iterations=3, *, out_radius=None,
                     **kw):
        x = np.asarray(x_guess, float)
        if out_radius is not None:
            out_radius[...] = np.broadcast_to(radius, out_radius.shape)
        return np.ones(x.shape[0], dtype=bool), x.copy(), x.copy()

    def junctions(*args, **kw):  # as certify._junctions: (reason, where, boxes, boxes to halve)
        return "", None, 0, None

    def inside_bounds(Xl, Xh, pose_bounds, ai):
        return np.ones(np.shape(Xl)[0], dtype=bool)

    # only the certificate's references: Krawczyk's test itself (kinematics.krawczyk) is kept
    certify._bounds, certify.enclose_pose, certify._junctions = bounds, enclose_pose, junctions
    certify._inside_bounds = inside_bounds


def _recheck_everything() -> None:
    from planner.checks import certificate_file

    def recheck(robot, request, traj, cert, *, csv_sha256):  # as certificate_file.recheck: no failure
        return None

    _rebind(certificate_file, {"recheck": (certificate_file.recheck, recheck)})
