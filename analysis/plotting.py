"""PNG maps (matplotlib, Agg backend): one colour per region/aspect, singularity curves drawn."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from ._words import plural  # noqa: E402

PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#bcbd22", "#17becf", "#7f7f7f", "#aec7e8", "#ffbb78", "#98df8a", "#ff9896"]
AXIS_LABEL = {"x": "x (length unit)", "z": "z (length unit)", "alpha": "alpha (rad)",
              "rho2": "rho2 - rho1 (length unit)", "rho3": "rho3 - rho1 (length unit)"}
FACTOR_STYLES = ["-", "--", ":"]
PATH_COLOURS = ["#000000", "#e6007e", "#00a0a0", "#a05000"]


def _cmap(n: int) -> ListedColormap:
    """Colour 0 = white (background), then one palette colour per label."""
    colours = ["#ffffff"] + [PALETTE[k % len(PALETTE)] for k in range(max(n, 1))]
    return ListedColormap(colours)


def _extent(u: np.ndarray, v: np.ndarray) -> list[float]:
    du, dv = u[1] - u[0], v[1] - v[0]
    return [u[0] - du / 2, u[-1] + du / 2, v[0] - dv / 2, v[-1] + dv / 2]


def singularity_curves(ax, amap, width: float = 1.2, boundary: str = "0.4",
                       drawn_only: bool = False, boundary_width: float = 1.0) -> list:
    """Draw the zero curves of every det A factor and the workspace boundary (serial
    singularity) of an aspect map on `ax`; returns their legend handles (`drawn_only`: only
    for the factors whose zero curve crosses the map)."""
    U, V = np.meshgrid(amap.u, amap.v, indexing="ij")
    handles = []
    for k in range(amap.factors.shape[-1]):
        f = amap.factors[..., k]
        crosses = np.nanmin(f) < 0 < np.nanmax(f)
        if crosses:
            ax.contour(U, V, f, levels=[0.0], colors="k", linewidths=width,
                       linestyles=FACTOR_STYLES[k % 3])
        if crosses or not drawn_only:
            handles.append(Line2D([], [], color="k", ls=FACTOR_STYLES[k % 3],
                                  label=f"parallel sing. (det A factor {k + 1} = 0)"))
    ax.contour(U, V, amap.reachable.astype(float), levels=[0.5], colors=boundary,
               linewidths=boundary_width, linestyles="-")
    handles.append(Line2D([], [], color=boundary, label="serial sing. (workspace boundary)"))
    return handles


def save_aspect_map(amap, path: str | Path, title: str | None = None,
                    mark: list[tuple[float, float, str]] | None = None,
                    lines: list[tuple[str, float, str]] | None = None,
                    paths: list[tuple[np.ndarray, np.ndarray, str]] | None = None) -> Path:
    """PNG of an `AspectMap`: aspects coloured, det A factor zero sets in black (one line
    style per factor), workspace boundary (serial singularities) in grey.

    mark: points (u, v, text) to annotate; lines: ("u"|"v", value, text) straight lines
    (e.g. a transition manifold) drawn in magenta; paths: polylines (u (k,), v (k,), text),
    e.g. planned segments, drawn with a start dot and an end arrow head."""
    path = Path(path)
    fig, ax = plt.subplots(figsize=(7.5, 5.6))
    n = amap.n_aspects
    ax.imshow(amap.labels.T, origin="lower", extent=_extent(amap.u, amap.v), aspect="auto",
              cmap=_cmap(n), vmin=0, vmax=max(n, 1), interpolation="nearest")
    handles = singularity_curves(ax, amap)
    for lab in range(1, n + 1):
        s = "".join("+" if x > 0 else "-" for x in amap.aspect_signs[lab - 1])
        handles.append(Patch(color=PALETTE[(lab - 1) % len(PALETTE)],
                             label=f"aspect {lab} (signs {s}, area {amap.areas[lab - 1]:.3f})"))
    for kind, value, text in lines or []:
        if kind == "u":
            ax.axvline(value, color="m", lw=1.5)
        else:
            ax.axhline(value, color="m", lw=1.5)
        handles.append(Line2D([], [], color="m", label=text))
    for k, (pu, pv, text) in enumerate(paths or []):
        colour = PATH_COLOURS[k % len(PATH_COLOURS)]
        ax.plot(pu, pv, color="white", lw=3.6, solid_capstyle="round")
        ax.plot(pu, pv, color=colour, lw=2.0, solid_capstyle="round")
        ok = np.flatnonzero(np.isfinite(pu) & np.isfinite(pv))
        ax.plot([pu[ok[0]]], [pv[ok[0]]], "o", color=colour, ms=6, mec="white")
        ax.plot([pu[ok[-1]]], [pv[ok[-1]]], ">", color=colour, ms=7, mec="white")
        handles.append(Line2D([], [], color=colour, lw=2.0, marker="o", label=text))
    for u0, v0, text in mark or []:
        ax.plot([u0], [v0], "k*", ms=12, mfc="yellow")
        ax.annotate(text, (u0, v0), textcoords="offset points", xytext=(6, 6), fontsize=8)
    ax.set_xlabel(AXIS_LABEL.get(amap.axes[0], amap.axes[0]))
    ax.set_ylabel(AXIS_LABEL.get(amap.axes[1], amap.axes[1]))
    wm = ",".join(f"{s:+d}" for s in amap.working_mode)
    ax.set_title(title or f"Mode {int(amap.mode)} workspace (y = 0), working mode ({wm}), "
                 f"{amap.model} model: {plural(n, 'aspect')}", fontsize=10)
    ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def save_joint_space_map(jmap, path: str | Path, title: str | None = None) -> Path:
    """PNG of a `JointSpaceMap`: cells coloured by (region, number of DK solutions); the
    boundaries where the number of solutions changes are drawn in black."""
    path = Path(path)
    fig, ax = plt.subplots(figsize=(7.5, 5.6))
    n = jmap.n_regions
    # colour = region; 4-solution cells darker (alpha blend via a second layer)
    ax.imshow(jmap.regions.T, origin="lower", extent=_extent(jmap.rho2, jmap.rho3), aspect="equal",
              cmap=_cmap(n), vmin=0, vmax=max(n, 1), interpolation="nearest")
    four = np.ma.masked_where(jmap.counts != 4, np.ones_like(jmap.counts, dtype=float))
    ax.imshow(four.T, origin="lower", extent=_extent(jmap.rho2, jmap.rho3), aspect="equal",
              cmap=ListedColormap(["k"]), alpha=0.35, interpolation="nearest")
    holes = np.ma.masked_where(jmap.holes == 0, np.ones_like(jmap.counts, dtype=float))
    ax.imshow(holes.T, origin="lower", extent=_extent(jmap.rho2, jmap.rho3), aspect="equal",
              cmap=ListedColormap(["#dddddd"]), interpolation="nearest")
    R2, R3 = np.meshgrid(jmap.rho2, jmap.rho3, indexing="ij")
    ax.contour(R2, R3, jmap.counts.astype(float), levels=[1.0, 3.0], colors="k", linewidths=0.8)
    handles = [Patch(color=PALETTE[(k - 1) % len(PALETTE)],
                     label=f"region {k}: {plural(jmap.region_holes[k], 'hole')}, "
                           f"{'/'.join(str(c) for c in jmap.region_counts[k])} DK solutions")
               for k in range(1, n + 1)]
    handles += [Patch(color="k", alpha=0.35, label="darker: 4 DK solutions"),
                Patch(color="#dddddd", label="hole (no solution, enclosed)"),
                Line2D([], [], color="k", lw=0.8, label="parallel sing. (solution count changes)")]
    ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_xlabel(AXIS_LABEL["rho2"])
    ax.set_ylabel(AXIS_LABEL["rho3"])
    ax.set_title(title or f"Mode {int(jmap.mode)} joint space, slice rho1 = 0 ({jmap.model} "
                 f"model): {plural(n, 'region')}, {plural(sum(jmap.region_holes.values()), 'hole')}",
                 fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def save_transition_figure(maps: dict, reach: dict, splits: dict, path: str | Path,
                           title: str) -> Path:
    """2 x 2 panels (modes 1-4) of `AspectMap`s: aspects coloured, aspects that cannot be
    reached from the home pose without crossing a parallel singularity hatched, transition
    lines in magenta, the home pose as a star and the splits on the lines as red crosses.

    maps {mode: AspectMap}; reach: `reachable_aspects` result; splits {mode: [(u, v, legend text)]}."""
    path = Path(path)
    fig, axes = plt.subplots(2, 2, figsize=(12, 9))
    line_of = {1: [("v", 0.0, "z = 0: to modes 2, 3"), ("u", 0.0, "x = 0: to mode 4")],
               2: [("v", 0.0, "alpha = 0: to mode 1")], 3: [("v", 0.0, "alpha = 0: to mode 1")],
               4: [("v", 0.0, "alpha = 0: to mode 1")]}
    for m, ax in zip((1, 2, 3, 4), axes.ravel()):
        amap = maps[m]
        n = amap.n_aspects
        ext = _extent(amap.u, amap.v)
        ax.imshow(amap.labels.T, origin="lower", extent=ext, aspect="auto", cmap=_cmap(n),
                  vmin=0, vmax=max(n, 1), interpolation="nearest")
        U, V = np.meshgrid(amap.u, amap.v, indexing="ij")
        unreachable = [k for k in range(1, n + 1) if k not in reach["reachable"][m]]
        if unreachable:
            hatch = np.isin(amap.labels, unreachable).astype(float)
            ax.contourf(U, V, hatch, levels=[0.5, 1.5], colors="none", hatches=["///"])
        for k in range(amap.factors.shape[-1]):
            f = amap.factors[..., k]
            if np.nanmin(f) < 0 < np.nanmax(f):
                ax.contour(U, V, f, levels=[0.0], colors="k", linewidths=1.0,
                           linestyles=FACTOR_STYLES[k % 3])
        ax.contour(U, V, amap.reachable.astype(float), levels=[0.5], colors="0.4", linewidths=0.8)
        for kind, value, text in line_of[m]:
            (ax.axvline if kind == "u" else ax.axhline)(value, color="m", lw=1.6, label=text)
        ax.plot([0.0], [0.0], "k*", ms=13, mfc="yellow", label="home pose")
        for u0, v0, text in splits.get(m, []):
            ax.plot([u0], [v0], "rX", ms=10, label=text)
        handles, labels = ax.get_legend_handles_labels()
        handles += [Patch(facecolor="white", edgecolor="k", hatch="///",
                          label="not reachable from home")]
        for lab in range(1, n + 1):
            s = "".join("+" if x > 0 else "-" for x in amap.aspect_signs[lab - 1])
            handles.append(Patch(color=PALETTE[(lab - 1) % len(PALETTE)], label=f"aspect {lab} ({s})"))
        ax.legend(handles=handles, fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0))
        ax.set_xlabel(AXIS_LABEL.get(amap.axes[0], amap.axes[0]))
        ax.set_ylabel(AXIS_LABEL.get(amap.axes[1], amap.axes[1]))
        ax.set_title(f"Mode {m}: {plural(n, 'aspect')}, reachable {reach['reachable'][m]}", fontsize=9)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)
    return path
