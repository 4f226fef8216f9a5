"""The playback as an animated GIF (matplotlib renders each frame, Pillow assembles them).

Same content as the HTML page: the robot in 3D (guides, sliders, legs, platform, path of P)
with the frame's time, segment and mode in the title, and |det A| / |det B| against their
margins with a cursor; frames are played in real time.
"""

from __future__ import annotations

import io

import numpy as np

from planner.model.problem import Margins

from .html import (ACTUATOR_COLORS, CURSOR_COLOR, GUIDE_COLORS, MODE_COLORS, PLATFORM_COLOR, _mode_runs,
                   _title)
from .scene import Scene, frame_rows

GIF_MAX_FRAMES = 120
GIF_FPS = 15.0


KEY_COLOURS = (PLATFORM_COLOR, "#5a005a", CURSOR_COLOR, *ACTUATOR_COLORS, *GUIDE_COLORS)


def _swatches(width: int) -> np.ndarray:
    """(60, width, 3) blocks of the colours that must survive quantisation exactly (small
    objects such as the platform would otherwise lose theirs to the palette)."""
    out = np.full((60, width, 3), 255, dtype=np.uint8)
    w = width // len(KEY_COLOURS)
    for k, c in enumerate(KEY_COLOURS):
        out[:, k * w:(k + 1) * w] = [int(c[i:i + 2], 16) for i in (1, 3, 5)]
    return out


def playback_gif_bytes(scene: Scene, margins: Margins | None = None, title: str | None = None,
                       max_frames: int = GIF_MAX_FRAMES, fps: float = GIF_FPS,
                       size: tuple[float, float] = (10.0, 5.2), dpi: int = 80) -> bytes:
    """GIF bytes of the playback: at most `max_frames` frames, at most `fps` per second of
    motion, each shown for its real duration (ms, as GIF frame delays allow)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    from PIL import Image

    margins = margins or Margins()
    rows = frame_rows(scene.t, max_frames, fps)
    fig = Figure(figsize=size, dpi=dpi)
    canvas = FigureCanvasAgg(fig)
    ax3 = fig.add_axes((0.0, 0.03, 0.52, 0.9), projection="3d")
    axa = fig.add_axes((0.62, 0.56, 0.36, 0.34))
    axb = fig.add_axes((0.62, 0.12, 0.36, 0.34), sharex=axa)
    box = scene.bounds()
    # matplotlib's z is drawn upwards; the actuators' y is the robot's vertical: plot (x, z, y)
    ax3.set_xlim(*box[0])
    ax3.set_ylim(*box[2])
    ax3.set_zlim(*box[1])
    ax3.set_box_aspect(tuple(box[[0, 2, 1], 1] - box[[0, 2, 1], 0]))
    ax3.set_xlabel("x")
    ax3.set_ylabel("z")
    ax3.set_zlabel("y")
    ax3.view_init(elev=28, azim=-55)
    for axis in (ax3.xaxis, ax3.yaxis, ax3.zaxis):
        axis.set_major_locator(MaxNLocator(4))
    ax3.tick_params(labelsize=7)
    y0, y1 = scene.guide_y
    for i in range(3):
        ax3.plot([scene.guide_x[i]] * 2, [scene.guide_z[i]] * 2, [y0, y1], color=GUIDE_COLORS[i], lw=3)
    P = scene.C[:, 1]
    ax3.plot(P[:, 0], P[:, 2], P[:, 1], color="0.55", lw=0.8)
    legs = [ax3.plot([], [], [], color=ACTUATOR_COLORS[i], lw=2)[0] for i in range(3)]
    sliders = [ax3.plot([], [], [], "s", color=ACTUATOR_COLORS[i], ms=6)[0] for i in range(3)]
    platform = Poly3DCollection([np.zeros((3, 3))], facecolor=PLATFORM_COLOR, edgecolor="#5a005a", lw=1.0)
    ax3.add_collection3d(platform)
    runs = _mode_runs(scene)
    cursors = []
    for ax, values, table, name in ((axa, scene.det_a, margins.det_a, "A"),
                                    (axb, scene.det_b, margins.det_b, "B")):
        ax.plot(scene.t, np.abs(values), color="k", lw=1.0)
        for k, (m, t0, t1) in enumerate(runs):
            ax.hlines(float(table[m]), t0, t1, colors="r", linestyles="--", lw=0.9,
                      label="margin" if k == 0 else None)
            ax.axvspan(t0, t1, color=MODE_COLORS[m], alpha=0.12, lw=0)
        for t0, t1 in scene.dwells:
            ax.axvspan(t0, t1, color="0.35", alpha=0.3, lw=0)
        pos = np.abs(values)[np.abs(values) > 0]
        if pos.size and pos.max() / pos.min() > 20:
            ax.set_yscale("log")
        ax.set_ylabel(f"|det {name}|", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.legend(loc="upper right", fontsize=7)
        cursors.append(ax.axvline(float(scene.t[rows[0]]), color="#17becf", lw=1.5))
    axb.set_xlabel("t (s)", fontsize=8)
    for m, t0, t1 in runs:
        axa.text((t0 + t1) / 2, 1.02, f"mode {m}", transform=axa.get_xaxis_transform(),
                 ha="center", va="bottom", fontsize=7, color=MODE_COLORS[m])
    axa.text(0.0, 1.12, "grey: dwell at rest", transform=axa.transAxes, fontsize=7, color="0.3")
    head = fig.text(0.01, 0.96, "", fontsize=10, parse_math=False)  # the title is user text ("$$")
    images: list = []
    for r in rows:
        B, C = scene.B[r], scene.C[r]
        for i in range(3):
            legs[i].set_data_3d([B[i, 0], C[i, 0]], [B[i, 2], C[i, 2]], [B[i, 1], C[i, 1]])
            sliders[i].set_data_3d([B[i, 0]], [B[i, 2]], [B[i, 1]])
        platform.set_verts([C[:, [0, 2, 1]]])
        for c in cursors:
            c.set_xdata([float(scene.t[r])] * 2)
        head.set_text((f"{title} · " if title else "") + _title(scene, int(r)))
        canvas.draw()
        rgba = np.asarray(canvas.buffer_rgba())
        images.append(rgba[..., :3].copy())
    # one palette for all frames (from a few of them) lets Pillow store only what changed
    sample = np.concatenate([images[k] for k in np.linspace(0, len(images) - 1, 4).astype(int)]
                            + [_swatches(images[0].shape[1])])
    palette = Image.fromarray(sample).quantize(colors=96, method=Image.Quantize.MEDIANCUT)
    images = [Image.fromarray(im).quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
    times = scene.t[rows]
    delays = np.diff(times, append=times[-1] + (times[-1] - times[-2] if len(times) > 1 else 0.1))
    delays_ms = [max(20, int(round(1000 * d / 10.0)) * 10) for d in delays]  # GIF delays are in 10 ms
    buf = io.BytesIO()
    images[0].save(buf, format="GIF", save_all=True, append_images=images[1:], duration=delays_ms,
                   loop=0, optimize=False, disposal=1)
    return buf.getvalue()
