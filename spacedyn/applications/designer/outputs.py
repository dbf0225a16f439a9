"""The designer's outputs: the torque table, the tool pose, the torque bars against the limits and the
sweep chart, drawn fast enough to follow a slider.

Charts are small matplotlib figures rendered with Agg into ``ipywidgets.Image`` (a cached
background, only the data artists redrawn per update). Bars are coloured by the margin to
the joint's effort limit: green under 70 %, orange up to 100 %, red beyond; a normalised
view shows |tau| as a percentage of each limit, so that small lunar torques stay visible.
"""

from __future__ import annotations

import io
import math

import numpy as np
from matplotlib.ticker import MaxNLocator

__all__ = ["Chart", "TorqueBars", "SweepChart", "margin_colour", "pose_html", "torque_html"]

#: bar colours by the share of the effort limit used: under 70 %, up to 100 %, over; no limit
MARGIN_COLOURS = {"ok": "#2ca02c", "tight": "#ff7f0e", "over": "#d62728", "none": "#1f77b4"}
TIGHT = 0.7


def margin_colour(share: float) -> str:
    """The bar colour for |tau| / effort = ``share`` (nan: the joint has no effort limit)."""
    if not np.isfinite(share):
        return MARGIN_COLOURS["none"]
    return MARGIN_COLOURS["over" if share > 1 else "tight" if share >= TIGHT else "ok"]


class Chart:
    """A small matplotlib figure rendered with Agg into an ``ipywidgets.Image``, redrawn fast.

    The background (axes box, x ticks and labels) is drawn once per layout; the y
    axis (grid lines, tick labels, zero line), which this class draws itself, is
    added to it once per y range and cached; an update restores that and draws only
    the data artists (bars, lines) over it, then encodes the PNG (64-colour palette). Title, axis names and legend are HTML
    text in ``caption``. The y range is sticky: it changes only when the data leave
    it or shrink to under a fifth of it; its ends are "nice" numbers.
    """

    def __init__(self, widgets, width, height, dpi=80):
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        self.fig = Figure(figsize=(width, height), dpi=dpi)
        self.canvas = FigureCanvasAgg(self.fig)
        self.ax = self.fig.add_subplot()
        self.image = widgets.Image(format="png", layout=widgets.Layout(width=f"{int(width * dpi)}px"))
        self.caption = widgets.HTML()
        self.box = widgets.VBox([self.caption, self.image])
        self.structure = None
        self.data = []
        self.background = None  # None: draw the background again (the layout changed)
        self.backgrounds = {}  # y range -> the background with that y axis drawn
        self.ylim = None
        self.full_draws = 0
        self.locator = MaxNLocator(5)

    def reset(self):
        """Clear the axes for a new layout; call :meth:`add` for the data artists afterwards."""
        ax = self.ax
        ax.clear()
        ax.tick_params(axis="y", left=False, labelleft=False)
        ax.tick_params(labelsize="small")
        ax.set_ylim(-1, 1)
        transform = ax.get_yaxis_transform()  # x in axes fractions, y in data
        self.zero = ax.axhline(0, color="0.5", lw=0.8)
        self.grid = [ax.plot([0, 1], [0, 0], color="0.85", lw=0.8, transform=transform)[0] for _ in range(8)]
        self.labels = [ax.text(-0.015, 0, "", transform=transform, ha="right", va="center", fontsize="small")
                       for _ in range(8)]
        self.data = []
        self.ylim = None
        self.background = None

    def add(self, *artists):
        self.data.extend(artists)

    def fit(self, lo, hi) -> bool:
        """Make sure [lo, hi] (and 0) is inside the y range; True if the range changed."""
        lo, hi = min(float(lo), 0.0), max(float(hi), 0.0)
        span = hi - lo
        if self.ylim is not None:
            a, b = self.ylim
            if a <= lo and hi <= b and (span == 0 or span >= 0.2 * (b - a)):
                return False
        if span == 0:
            new = (-1.0, 1.0)
        else:
            floor = 0.05 * span  # the side with no data still gets a little room
            new = (-_nice(max(-lo, floor) * 1.2), _nice(max(hi, floor) * 1.2))
        changed = new != self.ylim
        self.ylim = new
        return changed

    def draw(self):
        """Restore the background of the current y range (drawing it first if new), draw the data, encode."""
        ax = self.ax
        axis = self.grid + self.labels + [self.zero]
        if self.background is None:
            for artist in axis + self.data:
                artist.set_animated(True)
            self.canvas.draw()
            self.background = self.canvas.copy_from_bbox(self.fig.bbox)
            self.backgrounds = {}
            self.full_draws += 1
        lo, hi = self.ylim or (-1.0, 1.0)
        ax.set_ylim(lo, hi)
        cached = self.backgrounds.get((lo, hi))
        if cached is None:  # the y axis for this range: grid lines, tick labels, zero line over the base
            self.canvas.restore_region(self.background)
            ticks = [t for t in self.locator.tick_values(lo, hi) if lo - 1e-9 * (hi - lo) <= t <= hi + 1e-9 * (hi - lo)]
            for k, (line, label) in enumerate(zip(self.grid, self.labels)):
                visible = k < len(ticks)
                line.set_visible(visible)
                label.set_visible(visible)
                if visible:
                    value = 0.0 if abs(ticks[k]) < 1e-12 * (hi - lo) else float(ticks[k])
                    line.set_ydata([value, value])
                    label.set_y(value)
                    label.set_text(f"{value:g}")
            for artist in axis:
                ax.draw_artist(artist)
            cached = self.backgrounds[(lo, hi)] = self.canvas.copy_from_bbox(self.fig.bbox)
        else:
            self.canvas.restore_region(cached)
        for artist in self.data:
            ax.draw_artist(artist)
        self.image.value = self.png()

    def png(self) -> bytes:
        from PIL import Image

        width, height = (int(v) for v in self.canvas.get_width_height())
        image = Image.frombuffer("RGBA", (width, height), self.canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
        # A chart has few colours: a 64-colour palette keeps it sharp and encodes several times faster.
        image = image.convert("RGB").quantize(64, method=Image.Quantize.FASTOCTREE)
        out = io.BytesIO()
        image.save(out, format="png", compress_level=1)
        return out.getvalue()


def _nice(x: float) -> float:
    """The smallest of 1, 1.5, 2, 3, 5, 7 (times a power of ten) that is >= x > 0."""
    exponent = math.floor(math.log10(x))
    for step in (1.0, 1.5, 2.0, 3.0, 5.0, 7.0, 10.0):
        value = step * 10.0**exponent
        if value >= x * (1 - 1e-12):
            return value
    return 10.0 ** (exponent + 1)


def matplotlib_color(k: int) -> str:
    """Hex colour of matplotlib's default cycle entry C{k}."""
    from matplotlib import colors

    return colors.to_hex(f"C{k % 10}")



def _unit(revolute: bool) -> str:
    return "N m" if revolute else "N"


def pose_html(pose) -> str:
    """The tool pose T(0,T) as HTML: position [m] and rotation matrix (base axes)."""
    p = pose[:3, 3]
    rows = "".join("<tr>" + "".join(f"<td>{v:+.4f}</td>" for v in pose[r, :3]) + "</tr>" for r in range(3))
    return ("<b>tool pose</b> T(0,T): position "
            f"<span class='spacedyn-position'>[{p[0]:+.4f}, {p[1]:+.4f}, {p[2]:+.4f}]</span> m, rotation"
            f"<table class='spacedyn-rotation'>{rows}</table>")


def torque_html(snapshot, revolute) -> str:
    """The torque table: per joint tau, its gravity part, the effort limit and the share of it used."""
    rows = []
    for i, (t, g, limit, share) in enumerate(zip(snapshot.tau, snapshot.gravity, snapshot.effort, snapshot.share)):
        unit = _unit(revolute[i])
        if limit:
            colour = margin_colour(share)
            used = f"<span style='color:{colour}'><b>{100 * share:.0f} %</b>{' over' if share > 1 else ''}</span>"
            limit_text = f"{limit:g} {unit}"
        else:
            used, limit_text = "-", "none"
        rows.append(f"<tr><td>{i + 1}</td><td class='spacedyn-tau' data-joint='{i + 1}'>{t:+.4f}</td>"
                    f"<td>{g:+.4f}</td><td>{unit}</td><td>{limit_text}</td><td>{used}</td></tr>")
    return ("<table class='spacedyn-torque-table'><tr><th>joint</th><th>tau</th><th>gravity part</th><th>unit</th>"
            "<th>effort limit</th><th>used</th></tr>" + "".join(rows) + "</table>")


class TorqueBars:
    """Each joint's torque as a bar against its effort limit, coloured by margin; the gravity part as a
    black tick. ``normalised``: bars are |tau| / effort [%] (joints without a limit are left out)."""

    def __init__(self, widgets, width=5.2, height=2.9):
        self.chart = Chart(widgets, width, height)
        self.normalised = False

    @property
    def box(self):
        return self.chart.box

    def layout(self, revolute, effort) -> None:
        """Set up the artists (again only when the joints, their limits or the view changed)."""
        chart = self.chart
        structure = (tuple(revolute), tuple(effort), self.normalised)
        if structure == chart.structure:
            return
        chart.structure = structure
        ax = chart.ax
        chart.reset()
        n = len(revolute)
        x = np.arange(1, n + 1)
        self.bars = ax.bar(x, np.zeros(n), color=MARGIN_COLOURS["none"], width=0.6)
        self.gravity_marks, = ax.plot(x, np.full(n, np.nan), "_", color="k", ms=16, mew=2.5)
        chart.add(*self.bars, self.gravity_marks)
        limits = np.array([e if e else np.nan for e in effort], dtype=float)
        if self.normalised:
            chart.add(ax.axhline(100, color=MARGIN_COLOURS["over"], lw=1.2, ls="--"),
                      ax.axhline(100 * TIGHT, color=MARGIN_COLOURS["tight"], lw=0.8, ls=":"))
        elif np.isfinite(limits).any():
            chart.add(ax.plot(x, limits, "_", color=MARGIN_COLOURS["over"], ms=24, mew=2)[0],
                      ax.plot(x, -limits, "_", color=MARGIN_COLOURS["over"], ms=24, mew=2)[0])
        ax.set_xticks(x, [f"{k}" for k in x])
        ax.set_xlim(0.4, n + 0.6)
        chart.fig.subplots_adjust(left=0.16, right=0.98, bottom=0.12, top=0.97)
        legend = (f"<span style='color:{MARGIN_COLOURS['ok']}'>&#9632;</span> under 70 % of the limit, "
                  f"<span style='color:{MARGIN_COLOURS['tight']}'>&#9632;</span> 70-100 %, "
                  f"<span style='color:{MARGIN_COLOURS['over']}'>&#9632;</span> over, "
                  f"<span style='color:{MARGIN_COLOURS['none']}'>&#9632;</span> no limit")
        if self.normalised:
            chart.caption.value = ("<b>|tau| / effort limit</b> [%] against joint number (dashed: 100 %, "
                                   "tick: gravity part); " + legend)
        else:
            units = " or ".join(sorted({_unit(r) for r in revolute}))
            chart.caption.value = (f"<b>joint torques</b> [{units}] against joint number; tick: gravity part "
                                   f"G(q); red dashes: &#177; effort limit; " + legend)

    def draw(self, snapshot) -> None:
        chart = self.chart
        if self.normalised:
            values = 100 * snapshot.share
            gravity = np.array([100 * abs(g) / e if e else np.nan for g, e in zip(snapshot.gravity, snapshot.effort)])
            shown = np.nan_to_num(values)
            chart.fit(0.0, max(110.0, float(np.nanmax(np.concatenate([shown, np.nan_to_num(gravity)])))))
        else:
            values, gravity = snapshot.tau, snapshot.gravity
            limits = np.array([e or 0.0 for e in snapshot.effort])
            top = limits.max() if len(limits) else 0.0
            chart.fit(min(values.min(), gravity.min(), -top), max(values.max(), gravity.max(), top))
        for bar, value, share in zip(self.bars, values, snapshot.share):
            bar.set_height(0.0 if not np.isfinite(value) else value)
            bar.set_color(margin_colour(share))
        self.gravity_marks.set_ydata(gravity)
        chart.draw()


class SweepChart:
    """Every joint's torque with one joint swept over its range, the others held; dotted: now."""

    def __init__(self, widgets, width=5.2, height=2.9, points=91):
        self.chart = Chart(widgets, width, height)
        self.points = int(points)
        self.key = None
        self.tau = None

    @property
    def box(self):
        return self.chart.box

    def layout(self, revolute, joint: int, lo: float, hi: float) -> None:
        chart = self.chart
        structure = (tuple(revolute), joint, lo, hi, self.points)
        if structure == chart.structure:
            return
        chart.structure = structure
        self.key = None
        ax = chart.ax
        chart.reset()
        n = len(revolute)
        self.x = np.linspace(lo, hi, self.points)
        self.lines = [ax.plot(self.x, np.zeros_like(self.x), lw=1.5, color=f"C{k % 10}")[0] for k in range(n)]
        self.marker = ax.axvline(0.0, color="k", lw=1, ls=":")
        chart.add(*self.lines, self.marker)
        ax.set_xlim(lo, hi)
        ax.xaxis.set_major_locator(MaxNLocator(7))
        chart.fig.subplots_adjust(left=0.14, right=0.98, bottom=0.12, top=0.97)
        legend = " ".join(f"<span style='color:{matplotlib_color(k)}'><b>&#8212;</b> tau{k + 1}</span>"
                          for k in range(n))
        units = " or ".join(sorted({_unit(r) for r in revolute}))
        chart.caption.value = (f"<b>joint {joint + 1} swept</b> over q{joint + 1} "
                               f"[{'rad' if revolute[joint] else 'm'}], the others held (dotted: now); "
                               f"torques [{units}]: " + legend)

    def draw(self, model, joint: int) -> None:
        key = (id(model.arm), joint, tuple(np.delete(model.q, joint)), tuple(model.qd), tuple(model.qdd))
        if key != self.key:
            self.tau = model.sweep(joint, self.x)
            self.key = key
            for k, line in enumerate(self.lines):
                line.set_ydata(self.tau[:, k])
            self.chart.fit(self.tau.min(), self.tau.max())
        self.marker.set_xdata([model.q[joint], model.q[joint]])
        self.chart.draw()
