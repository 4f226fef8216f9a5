"""PNG of a reach atlas: duration as colour, unreachable causes hatched, aspects drawn.

The aspect boundaries (det A factor zero sets) and the workspace boundary (serial
singularities) come from a fine `AspectMap` of the same slice, so they are sharp even on a
coarse atlas grid.
"""

from __future__ import annotations

import io

import numpy as np

from .plotting import AXIS_LABEL, plt, singularity_curves
from .workspace import PLANE

HATCH = {"outside": ("#f2f2f2", ""), "margin": ("#ffe0b3", "xxx"),
         "aspect": ("#d6e6f5", "///"), "solver": ("#f5b7b1", "..."), "internal": ("#ff00ff", "++")}
"""Face colour and hatch of each unreachable cause."""


def _edges(c: np.ndarray) -> np.ndarray:
    """Cell edges (n+1,) of uniform samples c (n,)."""
    h = c[1] - c[0]
    return np.concatenate([c - h / 2, [c[-1] + h / 2]])


def atlas_png_bytes(atlas, amap=None, dpi: int = 110) -> bytes:
    """The atlas map as PNG bytes; amap: an `AspectMap` of the same slice and working mode
    for the singularity curves (None: not drawn)."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    from .atlas import CAUSES

    spec = atlas.spec
    u, v = spec.samples()
    U, V = np.meshgrid(_edges(u), _edges(v), indexing="ij")
    cause = atlas.grid("cause")
    fig, ax = plt.subplots(figsize=(8.0, 5.8))
    dur = np.ma.masked_where(cause != "ok", atlas.grid("duration"))
    handles = []
    if (cause == "ok").any():
        mesh = ax.pcolormesh(U, V, dur, cmap="viridis", shading="flat")
        fig.colorbar(mesh, ax=ax, pad=0.01, label="motion duration (s)")
    counts = atlas.counts()
    for c, (face, hatch) in HATCH.items():
        if counts[c] == 0:
            continue
        mask = np.ma.masked_where(cause != c, np.ones(cause.shape))
        coll = ax.pcolor(U, V, mask, cmap=_single(face), shading="flat", edgecolors="none")
        coll.set_hatch(hatch)
        handles.append(Patch(facecolor=face, edgecolor="0.3", hatch=hatch,
                             label=f"{CAUSES[c]}: {counts[c]}"))
    if amap is not None:
        handles += singularity_curves(ax, amap, width=1.1, boundary="0.35", drawn_only=True)
    if spec.start.mode == spec.mode:
        iu, iv = PLANE[spec.mode][1]
        ax.plot([spec.start.pose[iu]], [spec.start.pose[iv]], "k*", ms=13, mfc="yellow")
        handles.append(Line2D([], [], ls="", marker="*", ms=11, mfc="yellow", mec="k", label="start"))
    ax.set_xlim(U.min(), U.max())
    ax.set_ylim(V.min(), V.max())
    ax.set_xlabel(AXIS_LABEL.get(spec.axes[0], spec.axes[0]))
    ax.set_ylabel(AXIS_LABEL.get(spec.axes[1], spec.axes[1]))
    wm = ",".join(f"{s:+d}" for s in spec.working_mode)
    ax.set_title(f"Reach atlas, mode {int(spec.mode)} (y = {spec.y:g}) from {spec.start_text()}, working mode "
                 f"({wm}), {spec.policy} policy: {counts['ok']} of {spec.n} poses reached", fontsize=9)
    ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.18, 1.0))
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def _single(colour: str):
    from matplotlib.colors import ListedColormap

    return ListedColormap([colour])
