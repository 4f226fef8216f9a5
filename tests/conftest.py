"""Shared test setup. With MMPR_ACCEPT_EVERYTHING=1 the verifier is replaced by one that accepts
every motion (test_verification.py runs the `bites` tests that way and expects them to fail)."""

from __future__ import annotations

import os


def pytest_configure(config):
    config.addinivalue_line("markers", "bites: fails when the verifier accepts everything")
    if os.environ.get("MMPR_ACCEPT_EVERYTHING") != "1":
        return
    from planner import pipeline, verification

    def accept_segment(ctx, seg, s, t0, start_pose, sign_f=None, certify=False):
        return [], verification.SegmentVerdict(int(seg.mode)), None

    def accept_motion(robot, request, motion, certify=False, signs=None, known=None):
        return verification.Verification([], [verification.SegmentVerdict(int(s.mode)) for s in motion.segments],
                                         certify)

    def accept_trajectory(robot, request, traj, certify=False):
        return verification.Verification([], [], certify)

    for mod in (verification, pipeline):
        for name, fn in (("verify_segment", accept_segment), ("verify_motion", accept_motion),
                         ("verify_trajectory", accept_trajectory)):
            if hasattr(mod, name):
                setattr(mod, name, fn)
