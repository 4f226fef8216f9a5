"""The playback HTML in a real browser (headless Chromium): the robot is drawn, it moves, the
URL fragment selects the frame, and the platform is where the CSV says.

The page's 3D camera is orthographic, so the screen position is an affine function of the
world position. The fixed guides (each in its own colour) give six known points from which
the test fits that map; the platform (drawn in its own unlit colour) must then appear where
the map sends the CSV's platform points.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

from kinematics import Robot
from planner.edge.writers import csv_bytes
from synthetic_trajectory import synthetic_trajectory
from mmpr import view as cli
from viewer.html import GUIDE_COLORS, PLATFORM_COLOR, SCENE_DOMAIN
from viewer.scene import Scene, frame_rows, nearest_rows

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = [pytest.mark.browser, pytest.mark.subprocess, pytest.mark.slow, pytest.mark.skipif(
    CHROMIUM is None, reason="headless Chromium is not installed (Debian: apt-get install chromium; "
                             ".ci/run installs it)")]
WIDTH, HEIGHT = 2000, 1125
TIMES = (0.25, 1.45)  # mode 1 moving; mode 2 moving


def _run(args: list[str]) -> subprocess.CompletedProcess:
    with tempfile.TemporaryDirectory() as profile:
        cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
               "--no-first-run", "--disable-background-networking", "--disable-component-update",
               "--disable-sync", f"--user-data-dir={profile}", "--virtual-time-budget=8000",
               f"--window-size={WIDTH},{HEIGHT}", *args]
        return subprocess.run(cmd, capture_output=True, text=True, timeout=180, check=True)


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    d = tmp_path_factory.mktemp("view")
    traj = synthetic_trajectory()
    (d / "traj.csv").write_bytes(csv_bytes(traj))
    assert cli.main([str(d / "traj.csv"), "-o", str(d / "robot.html")]) == 0
    return d / "robot.html", traj


def _screenshot(html: Path, t: float) -> np.ndarray:
    from PIL import Image

    out = html.parent / f"shot_{t}.png"
    _run([f"--screenshot={out}", f"{html.as_uri()}#t={t}"])
    return np.asarray(Image.open(out).convert("RGB")).astype(int)


def _title(html: Path, t: float) -> str:
    dom = _run(["--dump-dom", f"{html.as_uri()}#t={t}"]).stdout
    m = re.search(r"<title>(.*?)</title>", dom, re.S)
    assert m, "no <title> in the page"
    return m.group(1)


def _mask(img: np.ndarray, colour: str, tol: int = 10) -> np.ndarray:
    rgb = np.array([int(colour[k:k + 2], 16) for k in (1, 3, 5)])
    return (np.abs(img - rgb) <= tol).all(axis=-1)


def _scene_crop(img: np.ndarray) -> tuple[np.ndarray, int]:
    """The part of the screenshot where the 3D scene is (no legend, no det panels)."""
    c0, c1 = int((SCENE_DOMAIN[0][0] - 0.02) * img.shape[1]), int((SCENE_DOMAIN[0][1] + 0.04) * img.shape[1])
    return img[:, c0:c1], c0


def _ends(mask: np.ndarray, c0: int) -> tuple[np.ndarray, np.ndarray]:
    """(column, row) pixel positions of the top and bottom ends of a drawn guide."""
    rows = np.flatnonzero(mask.any(axis=1))
    assert rows.size > 50, "guide not drawn"
    out = []
    for r in (rows[0], rows[-1]):
        band = mask[max(r - 1, 0): r + 2]
        cols = np.nonzero(band)[1]
        out.append(np.array([cols.mean() + c0, float(r)]))
    return out[0], out[1]


def _fit_projection(img: np.ndarray, scene: Scene) -> tuple[np.ndarray, float]:
    """Affine world -> pixel map (4, 2) from the six guide ends; and the fit's worst residual."""
    crop, c0 = _scene_crop(img)
    world, pix = [], []
    for i, colour in enumerate(GUIDE_COLORS):
        top, bottom = _ends(_mask(crop, colour), c0)
        for p, y in ((top, scene.guide_y[1]), (bottom, scene.guide_y[0])):
            world.append([scene.guide_x[i], y, scene.guide_z[i], 1.0])
            pix.append(p)
    W, Pp = np.array(world), np.array(pix)
    M, *_ = np.linalg.lstsq(W, Pp, rcond=None)
    return M, float(np.abs(W @ M - Pp).max())


def test_fragment_selects_the_nearest_frame(page):
    html, traj = page
    rows = frame_rows(traj.t)
    for t in (*TIMES, 99.0, -1.0):
        k = int(nearest_rows(traj.t[rows], t)[0])
        row = int(rows[k])
        title = _title(html, t)
        m = re.search(r"t=(\S+) frame=(\d+) segment=(\d+) mode=(\d+)", title)
        assert m, title
        assert int(m.group(2)) == k
        assert float(m.group(1)) == pytest.approx(traj.t[row], abs=1e-6)
        assert (int(m.group(3)), int(m.group(4))) == (traj.segment[row], traj.mode[row])
        assert abs(traj.t[row] - np.clip(t, traj.t[0], traj.t[-1])) <= np.diff(traj.t[rows]).max() / 2 + 1e-9


def test_a_change_of_the_fragment_moves_to_its_frame(page):
    html, traj = page
    # the page itself, plus a script that changes the fragment once the page has loaded
    probe = html.with_name("probe.html")
    probe.write_text(html.read_text().replace(
        "</body>", "<script>window.addEventListener('load', function () {"
                   "setTimeout(function () { location.hash = '#t=1.45'; }, 200); });</script></body>"))
    rows = frame_rows(traj.t)
    k = int(nearest_rows(traj.t[rows], 1.45)[0])
    title = _title(probe, 0.25)
    assert f" frame={k} " in title, title


def test_robot_drawn_moves_and_platform_is_where_the_csv_says(page):
    html, traj = page
    robot = Robot()
    scene = Scene.from_trajectory(traj, robot)
    rows = frame_rows(traj.t)
    shots = {t: _screenshot(html, t) for t in TIMES}
    crops = {t: _scene_crop(img)[0] for t, img in shots.items()}
    a, b = crops[TIMES[0]], crops[TIMES[1]]
    changed = (np.abs(a - b).sum(axis=-1) > 30).mean()
    assert changed > 1e-3, f"only {changed:.2%} of the scene's pixels differ between the frames"
    centres = {}
    for t, img in shots.items():
        M, residual = _fit_projection(img, scene)
        px_per_l = np.linalg.norm(M[:3], axis=1).max() * robot.geometry.l
        assert residual < 4.0, f"guides do not fit an affine camera (residual {residual:.1f} px)"
        crop, c0 = _scene_crop(img)
        plat = _mask(crop, PLATFORM_COLOR, tol=12)
        assert plat.sum() > 30, f"t={t}: platform not drawn ({plat.sum()} pixels)"
        r, c = np.nonzero(plat)
        seen = np.array([c.mean() + c0, r.mean()])
        row = int(rows[nearest_rows(traj.t[rows], t)[0]])
        expected = np.append(scene.platform_centre(row), 1.0) @ M
        err = np.linalg.norm(seen - expected)
        assert err < max(3.0, 0.01 * px_per_l), (
            f"t={t}: platform drawn at {seen.round(1)}, the CSV puts it at {expected.round(1)} px")
        centres[t] = seen
    moved = np.linalg.norm(centres[TIMES[1]] - centres[TIMES[0]])
    assert moved > 5.0, f"the platform moved only {moved:.1f} px between t = {TIMES}"
