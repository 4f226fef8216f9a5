"""One self-contained HTML page of the robot moving along a trajectory (plotly).

Left: the robot in 3D (guides along y, sliders at rho_i, legs B_i C_i, the platform triangle
in magenta, the path of P in grey). Right: |det A| and |det B| against their margins, with
the modes shaded, dwells in dark grey and a cursor at the frame's time. Play/pause buttons
and a time slider drive the frames; the page title names the frame's time, segment and mode.
plotly.js is embedded, so the file needs no network. The URL fragment `#t=1.25` (s) opens
the frame nearest to that time, on load and on every change of the fragment.
"""

from __future__ import annotations

import json

import numpy as np

from planner.model.palette import ACTUATOR_COLORS, MODE_COLORS
from planner.model.problem import Margins

from .scene import Scene, frame_rows, nearest_rows

GUIDE_COLORS = ("#7a0000", "#00306a", "#005000")
"""Guide i is a darker shade of its leg's colour; no other trace uses these (the browser test
locates the guides by them)."""
PLATFORM_COLOR = "#ff00ff"
"""Unlit, so its pixels are exactly this colour: the browser test finds the platform by it."""
CURSOR_COLOR = "#17becf"
MODE_NAMES = {1: "x, y, z", 2: "x, y, α about z", 3: "x, y, α about −x", 4: "y, z, α about z"}

# Trace order: frames update the moving ones by index.
_GUIDES = (0, 1, 2)
_PATH = 3
_SLIDERS = 4
_LEGS = (5, 6, 7)
_PLATFORM = 8
_OUTLINE = 9
_CURSOR_A = 14
_CURSOR_B = 15
SCENE_DOMAIN = ((0.13, 0.6), (0.12, 1.0))
"""Where the 3D scene sits in the figure (fractions of width, height); the legend is left of it."""
STATIC_POINTS = 1500
"""Most points of the static curves (path of P, |det A|, |det B|): they only keep the file small."""
ZOOM = 1.45
"""Scale of the 3D box in the scene (plotly fits an aspect ratio of 1 to the domain)."""
MOVING = (_SLIDERS, *_LEGS, _PLATFORM, _OUTLINE, _CURSOR_A, _CURSOR_B)

_JS = """
(function () {
  var gd = document.getElementById('{plot_id}');
  var meta = __META__;
  function nearest(t) {
    var best = 0;
    for (var k = 1; k < meta.t.length; k++) {
      if (Math.abs(meta.t[k] - t) < Math.abs(meta.t[best] - t)) best = k;
    }
    return best;
  }
  function label(k) {
    document.title = meta.name + ' t=' + meta.t[k].toFixed(6) + ' frame=' + k +
      ' segment=' + meta.segment[k] + ' mode=' + meta.mode[k] + (meta.dwell[k] ? ' dwell' : '');
    document.body.setAttribute('data-frame', String(k));
  }
  function show(k) {
    return Plotly.animate(gd, [String(k)], {mode: 'immediate', frame: {duration: 0, redraw: true},
                                           transition: {duration: 0}}).then(function () { label(k); });
  }
  function fromHash() {
    var m = /(?:^#|[#&])t=([^&]*)/.exec(window.location.hash);
    if (!m) return;
    var t = parseFloat(decodeURIComponent(m[1]));
    if (isFinite(t)) show(nearest(t));
  }
  gd.on('plotly_animatingframe', function (ev) {
    var k = parseInt(ev.name, 10);
    if (!isNaN(k)) label(k);
  });
  window.addEventListener('hashchange', fromHash);
  label(0);
  fromHash();
})();
"""


def _leg_xyz(scene: Scene, row: int, i: int) -> dict:
    b, c = scene.B[row, i], scene.C[row, i]
    return dict(x=[b[0], c[0]], y=[b[1], c[1]], z=[b[2], c[2]])


def _moving(scene: Scene, row: int, ya: tuple[float, float], yb: tuple[float, float]) -> list[dict]:
    """Data of the moving traces (order of MOVING) at one row."""
    B, C = scene.B[row], scene.C[row]
    t = float(scene.t[row])
    loop = [0, 1, 2, 0]
    return [dict(x=B[:, 0], y=B[:, 1], z=B[:, 2]),
            *(_leg_xyz(scene, row, i) for i in range(3)),
            dict(x=C[:, 0], y=C[:, 1], z=C[:, 2]),
            dict(x=C[loop, 0], y=C[loop, 1], z=C[loop, 2]),
            dict(x=[t, t], y=list(ya)), dict(x=[t, t], y=list(yb))]


def _title(scene: Scene, row: int) -> str:
    m = int(scene.mode[row])
    t = float(scene.t[row])
    dwell = any(t0 <= t <= t1 for t0, t1 in scene.dwells)
    return (f"t = {t:.3f} s · segment {int(scene.segment[row])} · mode {m} ({MODE_NAMES[m]})"
            + (" · dwell (at rest)" if dwell else ""))


def _mode_runs(scene: Scene) -> list[tuple[int, float, float]]:
    change = np.flatnonzero(np.diff(scene.mode)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [len(scene) - 1]])
    return [(int(scene.mode[s]), float(scene.t[s]), float(scene.t[e])) for s, e in zip(starts, ends)]


def _margin_steps(runs, table: dict) -> tuple[list, list]:
    x: list = []
    y: list = []
    for m, t0, t1 in runs:
        v = float(table[m])
        x += [t0, t1, None]
        y += [v, v, None]
    return x, y


def _thin(n: int, max_points: int = STATIC_POINTS) -> np.ndarray:
    """Row indices (first and last included) of the static curves: every k-th row."""
    step = max(1, int(np.ceil(n / max_points)))
    return np.unique(np.append(np.arange(0, n, step), n - 1))


def _det_axis(values: np.ndarray, margin_values: list[float]) -> tuple[str, tuple[float, float]]:
    """Axis type and the cursor's y extent for |det| values and their margins."""
    pos = np.concatenate([np.abs(values), np.asarray(margin_values, float)])
    pos = pos[pos > 0]
    if pos.size == 0:
        return "linear", (0.0, 1.0)
    lo, hi = float(pos.min()), float(pos.max())
    if hi / lo > 20:
        return "log", (lo / 1.5, hi * 1.5)
    return "linear", (0.0, hi * 1.1)


def build_figure(scene: Scene, margins: Margins | None = None, title: str | None = None,
                 max_frames: int = 300):
    """The plotly Figure with frames; returns (figure, frame rows (k,) int)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    margins = margins or Margins()
    rows = frame_rows(scene.t, max_frames)
    runs = _mode_runs(scene)
    fig = make_subplots(rows=2, cols=2, column_widths=[0.6, 0.4], horizontal_spacing=0.1,
                        vertical_spacing=0.12,
                        specs=[[{"type": "scene", "rowspan": 2}, {"type": "xy"}], [None, {"type": "xy"}]])
    y0, y1 = scene.guide_y
    for i in _GUIDES:
        fig.add_trace(go.Scatter3d(x=[scene.guide_x[i]] * 2, y=[y0, y1], z=[scene.guide_z[i]] * 2,
                                   mode="lines", line=dict(color=GUIDE_COLORS[i], width=7),
                                   name=f"guide {i + 1}", hoverinfo="name"), row=1, col=1)
    thin = _thin(len(scene))
    P = scene.C[thin, 1]
    fig.add_trace(go.Scatter3d(x=P[:, 0], y=P[:, 1], z=P[:, 2], mode="lines",
                               line=dict(color="#888888", width=2), name="path of P",
                               hoverinfo="skip"), row=1, col=1)
    first = int(rows[0])
    am = [float(margins.det_a[m]) for m, _, _ in runs]
    bm = [float(margins.det_b[m]) for m, _, _ in runs]
    a_type, ya = _det_axis(scene.det_a, am)
    b_type, yb = _det_axis(scene.det_b, bm)
    mov = _moving(scene, first, ya, yb)
    fig.add_trace(go.Scatter3d(**mov[0], mode="markers", name="sliders B_i",
                               marker=dict(size=7, symbol="square", color=list(ACTUATOR_COLORS))),
                  row=1, col=1)
    for i in range(3):
        fig.add_trace(go.Scatter3d(**mov[1 + i], mode="lines", name=f"leg {i + 1}",
                                   line=dict(color=ACTUATOR_COLORS[i], width=5)), row=1, col=1)
    fig.add_trace(go.Mesh3d(**mov[4], i=[0], j=[1], k=[2], color=PLATFORM_COLOR, opacity=1.0,
                            flatshading=True, name="platform C1 C2 C3", showlegend=True,
                            lighting=dict(ambient=1.0, diffuse=0.0, specular=0.0, fresnel=0.0,
                                          roughness=1.0), hoverinfo="name"), row=1, col=1)
    fig.add_trace(go.Scatter3d(**mov[5], mode="lines", line=dict(color="#5a005a", width=1),
                               showlegend=False, hoverinfo="skip"), row=1, col=1)
    ax, ay = _margin_steps(runs, margins.det_a)
    bx, by = _margin_steps(runs, margins.det_b)
    for r, values, mx, my, name in ((1, scene.det_a, ax, ay, "A"), (2, scene.det_b, bx, by, "B")):
        fig.add_trace(go.Scatter(x=scene.t[thin], y=np.abs(values[thin]), mode="lines",
                                 line=dict(color="black", width=1.5),
                                 name=f"|det {name}|"), row=r, col=2)
        fig.add_trace(go.Scatter(x=mx, y=my, mode="lines", line=dict(color="red", dash="dash", width=1.2),
                                 name=f"det {name} margin"), row=r, col=2)
    for r, m in ((1, mov[6]), (2, mov[7])):
        fig.add_trace(go.Scatter(**m, mode="lines", line=dict(color=CURSOR_COLOR, width=2),
                                 showlegend=False, hoverinfo="skip"), row=r, col=2)
    assert len(fig.data) == _CURSOR_B + 1
    for k, pts in enumerate(scene.paths):  # after the moving traces, whose indices the frames name
        fig.add_trace(go.Scatter3d(x=pts[:, 0], y=pts[:, 1], z=pts[:, 2], mode="lines",
                                   line=dict(color="#ff7f0e", width=8), opacity=0.45, name="task-space path",
                                   showlegend=k == 0, hoverinfo="name"), row=1, col=1)
    if scene.passes:  # after the moving traces, whose indices the frames name
        at = nearest_rows(scene.t, scene.passes)
        P = scene.platform_centre(at)
        fig.add_trace(go.Scatter3d(x=P[:, 0], y=P[:, 1], z=P[:, 2], mode="markers",
                                   marker=dict(size=5, symbol="diamond", color="#ff7f0e"),
                                   name="pass-through waypoint", hoverinfo="name"), row=1, col=1)
        for r in (1, 2):
            for tp in scene.passes:
                fig.add_vline(x=tp, line=dict(color="#ff7f0e", dash="dash", width=1), row=r, col=2)
    for r in (1, 2):
        for m, t0, t1 in runs:
            fig.add_vrect(x0=t0, x1=t1, fillcolor=MODE_COLORS[m], opacity=0.12, line_width=0, row=r, col=2)
        for t0, t1 in scene.dwells:
            label = dict(annotation_text="dwell", annotation_position="top left",
                         annotation_font_size=9) if r == 1 else {}
            fig.add_vrect(x0=t0, x1=t1, fillcolor="#555555", opacity=0.3, line_width=0, row=r, col=2,
                          **label)
    for m, t0, t1 in runs:
        fig.add_annotation(x=(t0 + t1) / 2, y=1.0, xref="x", yref="y domain", yanchor="bottom",
                           text=f"mode {m}", showarrow=False, font=dict(size=9, color=MODE_COLORS[m]))
    fig.update_yaxes(type=a_type, title_text="|det A| (parallel sing. at 0)", row=1, col=2)
    fig.update_yaxes(type=b_type, title_text="|det B| (serial sing. at 0)", row=2, col=2)
    fig.update_xaxes(title_text="t (s)", row=2, col=2)
    box = scene.bounds()
    span = box[:, 1] - box[:, 0]
    ratio = ZOOM * span / span.max()
    fig.update_scenes(
        xaxis=dict(range=box[0].tolist(), title="x"), yaxis=dict(range=box[1].tolist(), title="y (actuators)"),
        zaxis=dict(range=box[2].tolist(), title="z"), aspectmode="manual",
        domain=dict(x=list(SCENE_DOMAIN[0]), y=list(SCENE_DOMAIN[1])),
        aspectratio=dict(x=ratio[0], y=ratio[1], z=ratio[2]),
        camera=dict(projection=dict(type="orthographic"), up=dict(x=0, y=1, z=0),
                    eye=dict(x=0.95, y=0.85, z=1.25), center=dict(x=0, y=0, z=0)))
    frame_ms = 1000.0 * float(np.median(np.diff(scene.t[rows]))) if len(rows) > 1 else 100.0
    kinds = (go.Scatter3d,) * 4 + (go.Mesh3d, go.Scatter3d, go.Scatter, go.Scatter)
    frames = [go.Frame(name=str(k), traces=list(MOVING), data=[
        kind(**d) for kind, d in zip(kinds, _moving(scene, int(r), ya, yb))],
        layout=dict(title=dict(text=_title(scene, int(r)))))
        for k, r in enumerate(rows)]
    fig.frames = frames
    steps = [dict(method="animate", label=f"{scene.t[r]:.2f}",
                  args=[[str(k)], dict(mode="immediate", frame=dict(duration=0, redraw=True),
                                       transition=dict(duration=0))]) for k, r in enumerate(rows)]
    fig.update_layout(
        title=dict(text=_title(scene, first), x=0.01, y=0.985, font=dict(size=14)),
        height=680, autosize=True, margin=dict(l=10, r=10, t=70, b=10), uirevision="keep",
        legend=dict(x=0.0, y=0.93, xanchor="left", yanchor="top", font=dict(size=10),
                    bgcolor="rgba(255,255,255,0.6)"),
        updatemenus=[dict(type="buttons", direction="left", x=0.0, y=0.0, xanchor="left",
                          yanchor="top", showactive=False, pad=dict(r=4, t=0), buttons=[
            dict(label="▶ play", method="animate",
                 args=[None, dict(mode="immediate", fromcurrent=True, transition=dict(duration=0),
                                  frame=dict(duration=frame_ms, redraw=True))]),
            dict(label="❚❚ pause", method="animate",
                 args=[[None], dict(mode="immediate", transition=dict(duration=0),
                                    frame=dict(duration=0, redraw=False))])])],
        sliders=[dict(active=0, x=0.12, len=0.45, y=0.0, yanchor="top", pad=dict(t=10),
                      currentvalue=dict(prefix="t (s) = ", font=dict(size=12)), steps=steps)])
    if title:
        fig.update_layout(meta=dict(scenario=title))
    return fig, rows


def playback_html_bytes(scene: Scene, margins: Margins | None = None, title: str | None = None,
                        max_frames: int = 300) -> bytes:
    """The whole HTML page (plotly.js embedded) as UTF-8 bytes."""
    fig, rows = build_figure(scene, margins, title, max_frames)
    t = scene.t[rows]
    meta = dict(name=title or "mmpr-view", t=[float(v) for v in t], segment=scene.segment[rows].tolist(),
                mode=scene.mode[rows].tolist(),
                dwell=[any(t0 <= v <= t1 for t0, t1 in scene.dwells) for v in t])
    script = _JS.replace("__META__", script_json(meta))
    html = fig.to_html(include_plotlyjs=True, full_html=True, auto_play=False,
                       post_script=script, div_id="mmpr-robot",
                       config=dict(displaylogo=False, responsive=True))
    if title:
        html = html.replace("<head>", f"<head><title>{_escape(title)} - mmpr-view</title>", 1)
    return html.encode("utf-8")


def script_json(value) -> str:
    """`value` as JSON to embed in a script element: a scenario name is user text, and inside a
    script "</script" would end the element and "<!--" with "<script" would keep it from
    ending (the HTML parser's script data escape states), so no "<", ">" or "&" is left in
    the text (JSON's \\u003c for them, as plotly does; the JavaScript value is the same);
    non-ASCII characters, U+2028 and U+2029 included, are \\u escapes too; and "{plot_id}",
    which plotly's to_html replaces in a post_script, is written \\u007bplot_id}."""
    text = json.dumps(value, ensure_ascii=True, allow_nan=False)
    for char, escaped in (("<", "\\u003c"), (">", "\\u003e"), ("&", "\\u0026"), ("{plot_id}", "\\u007bplot_id}")):
        text = text.replace(char, escaped)
    return text


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
