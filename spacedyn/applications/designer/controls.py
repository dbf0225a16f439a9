"""The designer's controls: tables of text fields for the robot file, sliders for the joint state.

Each field is a ``Text`` widget keyed by its robot-file path (``joints[0].mass``,
``payload.com[2]``, ``joints[1].limits.effort``), laid out in aligned grids with
units in the headers. Inertia entries are shown as numbers [kg m^2] at the
parameters' values (the file's expression, when there is one, is the field's
tooltip, and stays in the file until the field is edited). The error of a refused
edit appears in a line right under the table that holds the field, which gets a
red border.
"""

from __future__ import annotations

import numpy as np

from spacedyn.applications.designer.model import DH_KEYS, INERTIA_KEYS, LIMIT_KEYS

__all__ = ["FieldTable", "SliderGrid", "field_text"]

DH_HEADERS = {"a": "a(i-1) [m]", "alpha": "alpha(i-1) [rad]", "d": "d(i) [m]", "theta": "theta(i) [rad]"}
NUMBER_FORMAT = "{:.6g}"


def field_text(value) -> str:
    """A robot-file value as a field shows it: numbers plainly (0.5, not 0.500000), expressions as written."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, float):
        return NUMBER_FORMAT.format(value) if value != int(value) or abs(value) >= 1e15 else str(int(value))
    return str(value)


class FieldTable:
    """An aligned grid of fields: a header row, then one row per item, and an error line under it.

    ``columns``: [(header, width)], the first column a label; ``rows``: [(label, [path or widget, ...])].
    ``on_edit(path, text)`` is called when a field's text is committed (Enter or leaving the field).
    """

    def __init__(self, widgets, columns, on_edit):
        self._w = widgets
        self.columns = columns
        self.on_edit = on_edit
        self.fields = {}
        self.error = widgets.HTML(layout=widgets.Layout(display="none"))
        self.error.add_class("spacedyn-error")
        self.grid = widgets.GridBox(layout=widgets.Layout(
            grid_template_columns=" ".join(width for _, width in columns), grid_gap="2px 6px",
            align_items="center", width="max-content", overflow="visible", padding="2px"))
        self.box = widgets.VBox([self.grid, self.error])
        self._quiet = False
        self._headers = [widgets.HTML(f"<b>{header}</b>", layout=widgets.Layout(width="auto")) for header, _ in columns]
        self._pool = {}  # path or label -> its widget, kept across rebuilds: a browser renders only new rows

    def set_rows(self, rows) -> None:
        w = self._w
        cells = list(self._headers)
        self.fields = {}
        for label, items in rows:
            if ("label", label) not in self._pool:
                self._pool[("label", label)] = w.HTML(label)
            cells.append(self._pool[("label", label)])
            for item in items:
                if isinstance(item, str):
                    field = self._pool.get(item)
                    if field is None:
                        field = self._pool[item] = w.Text(continuous_update=False, layout=w.Layout(width="100%"))
                        field.observe(self._committed(item), "value")
                    self.fields[item] = field
                    cells.append(field)
                else:
                    cells.append(item)
        if tuple(cells) != tuple(self.grid.children):
            self.grid.children = cells

    def _committed(self, path):
        def changed(change):
            if not self._quiet:
                self.on_edit(path, change["new"])

        return changed

    def show(self, texts: dict, tooltips: dict | None = None) -> None:
        """Put ``texts`` (path -> text) into the fields without calling ``on_edit``."""
        self._quiet = True
        try:
            for path, field in self.fields.items():
                field.value = texts.get(path, "")
                field.tooltip = (tooltips or {}).get(path) or None
        finally:
            self._quiet = False

    def flag(self, path: str | None, message: str | None) -> None:
        """Show ``message`` under the table and a red border on the field ``path`` (None: clear)."""
        for field in self.fields.values():
            field.layout.border = None
        if message:
            if path in self.fields:
                self.fields[path].layout.border = "2px solid #d62728"
            self.error.value = f"<span style='color:#d62728'>&#9888; {message}</span>"
            self.error.layout.display = None
        else:
            self.error.value = ""
            self.error.layout.display = "none"


def dh_rows(n: int, type_widgets) -> list:
    """The rows of the DH table for ``n`` joints: (label, [type widget, field paths of a, alpha, d, theta])."""
    return [(f"joint {i + 1}", [type_widgets[i]] + [f"joints[{i}].{k}" for k in DH_KEYS]) for i in range(n)]


def mass_rows(n: int) -> list:
    """The rows of the mass table: (label, field paths of the mass, com and inertia of each link)."""
    return [(f"link {i + 1}", [f"joints[{i}].mass"] + [f"joints[{i}].com[{k}]" for k in range(3)]
             + [f"joints[{i}].inertia.{k}" for k in INERTIA_KEYS]) for i in range(n)]


def drive_rows(n: int) -> list:
    """The rows of the drive table: (label, field paths of each joint's friction and limits)."""
    return [(f"joint {i + 1}", [f"joints[{i}].friction.viscous", f"joints[{i}].friction.coulomb"]
             + [f"joints[{i}].limits.{k}" for k in LIMIT_KEYS]) for i in range(n)]


def _head(name: str, unit: str = "") -> str:
    return f"{name}<br><small>[{unit}]</small>" if unit else name


MASS_COLUMNS = [("link", "60px"), (_head("mass", "kg"), "90px")] + [(_head(f"com {c}", "m"), "90px") for c in "xyz"] + \
    [(_head(f"I{k}", "kg m^2"), "104px") for k in INERTIA_KEYS]
DH_COLUMNS = [("joint", "60px"), ("type", "120px")] + [(_head(*DH_HEADERS[k][:-1].split(" [")), "120px")
                                                       for k in DH_KEYS]
DRIVE_COLUMNS = [("joint", "60px"), (_head("viscous friction", "N m s/rad | N s/m"), "150px"),
                 (_head("Coulomb friction", "N m | N"), "130px"), (_head("effort limit", "N m | N"), "120px"),
                 (_head("velocity limit", "rad/s | m/s"), "120px"),
                 (_head("acceleration limit", "rad/s^2 | m/s^2"), "140px"), (_head("lower", "rad | m"), "110px"),
                 (_head("upper", "rad | m"), "110px")]
PAYLOAD_COLUMNS = [("", "60px"), (_head("mass", "kg"), "90px")] + \
    [(_head(f"com {c} in {{T}}", "m"), "100px") for c in "xyz"] + [(_head(f"I{k}", "kg m^2"), "104px")
                                                                  for k in INERTIA_KEYS]
PAYLOAD_ROWS = [("payload", ["payload.mass"] + [f"payload.com[{k}]" for k in range(3)]
                 + [f"payload.inertia.{k}" for k in INERTIA_KEYS])]
TOOL_COLUMNS = [("", "60px")] + [(_head(*DH_HEADERS[k].replace("(i-1)", "(n)").replace("(i)", "(T)")[:-1]
                                        .split(" [")), "120px") for k in DH_KEYS]
TOOL_ROWS = [("tool {T}", [f"tool.{k}" for k in DH_KEYS])]


def _grid(lo: float, hi: float, steps: int = 1000):
    """(min, max, step) of a slider over [lo, hi]: a round step of about (hi - lo) / steps, and ends on
    its multiples inside [lo, hi], so that zero (a home pose) is a value the slider can show exactly."""
    span = float(hi) - float(lo)
    raw = span / steps
    exponent = np.floor(np.log10(raw))
    step = min(m * 10.0 ** exponent for m in (1.0, 2.0, 5.0, 10.0) if m * 10.0 ** exponent >= raw)
    a, b = np.ceil(lo / step - 1e-9) * step, np.floor(hi / step + 1e-9) * step
    return float(round(a, 12)), float(round(b, 12)), float(step)


class SliderGrid:
    """Sliders for q, qd, qdd of every joint, one row per joint, tracks at least 200 px long.

    ``on_change(kind, i, value)`` is called as a slider moves (``kind`` 'q', 'qd' or 'qdd', ``i`` 0-based).
    """

    KINDS = ("q", "qd", "qdd")

    def __init__(self, widgets, on_change):
        self._w = widgets
        self.on_change = on_change
        self.sliders = {k: [] for k in self.KINDS}
        self.grid = widgets.GridBox(layout=widgets.Layout(grid_template_columns="repeat(3, minmax(300px, 1fr))",
                                                          grid_gap="0px 12px", width="100%"))
        self._quiet = False
        self._headers = []
        self._pool = {}
        self._joints = 0  # the joints the pool has sliders for

    def reserve(self, n: int) -> None:
        """Create the sliders of ``n`` joints now (hidden until used), while the designer is being built, so
        that a robot of up to ``n`` joints loaded later only shows them."""
        span = np.full(n, np.pi)
        self.build([True] * n, -span, span, {k: np.zeros(n) for k in self.KINDS})

    def build(self, revolute, lo, hi, values) -> None:
        """Set up for joints of the given types, ranges (lo, hi) of q, and values {kind: (n,)}. Sliders
        that exist already are reused (new range and value), so a new gravity or a loaded arm sends the
        browser only what changed."""
        w = self._w
        self._quiet = True
        try:
            if not self._headers:
                self._headers = [w.HTML("<b>q</b> [rad | m]"), w.HTML("<b>qd</b> [rad/s | m/s]"),
                                 w.HTML("<b>qdd</b> [rad/s^2 | m/s^2]")]
            cells = list(self._headers)
            self.sliders = {k: [] for k in self.KINDS}
            for i, rev in enumerate(revolute):
                spans = {"q": (lo[i], hi[i]), "qd": (-np.pi, np.pi) if rev else (-1.0, 1.0),
                         "qdd": (-10.0, 10.0) if rev else (-2.0, 2.0)}
                units = {"q": "rad" if rev else "m", "qd": "rad/s" if rev else "m/s",
                         "qdd": "rad/s^2" if rev else "m/s^2"}
                for kind in self.KINDS:
                    a, b, step = _grid(*spans[kind])
                    value = float(np.clip(values[kind][i], a, b))
                    slider = self._pool.get((kind, i))
                    if slider is None:
                        slider = self._pool[(kind, i)] = w.FloatSlider(
                            value=value, min=a, max=b, step=step, description=f"{kind}{i + 1}",
                            readout_format=".3f", continuous_update=True, style={"description_width": "40px"},
                            layout=w.Layout(width="100%", min_width="300px"))
                        slider.add_class(f"spacedyn-{kind}{i + 1}")
                        slider.observe(self._moved(kind, i), "value")
                    else:
                        with slider.hold_sync():
                            slider.min, slider.max = min(slider.min, a), max(slider.max, b)  # never min > max
                            slider.value = value
                            slider.min, slider.max, slider.step = a, b, step
                    slider.tooltip = f"{kind}{i + 1} [{units[kind]}]"
                    self.sliders[kind].append(slider)
                    cells.append(slider)
            # Sliders of joints beyond n stay in the grid, hidden: an arm with more joints later (a loaded
            # robot) shows them again instead of making the browser build new ones.
            n = len(revolute)
            spare = [self._pool[(kind, i)] for i in range(n, self._joints) for kind in self.KINDS]
            for slider in cells[len(self._headers):]:
                slider.layout.display = None
            for slider in spare:
                slider.layout.display = "none"
            self._joints = max(self._joints, n)
            cells += spare
            if tuple(cells) != tuple(self.grid.children):
                self.grid.children = cells
        finally:
            self._quiet = False

    def _moved(self, kind, i):
        def changed(change):
            if not self._quiet:
                self.on_change(kind, i, change["new"])

        return changed

    def values(self) -> dict:
        return {k: np.array([s.value for s in self.sliders[k]]) for k in self.KINDS}

    def set(self, values: dict) -> None:
        """Set sliders quietly (no ``on_change``)."""
        self._quiet = True
        try:
            for kind, vals in values.items():
                if vals is not None:
                    for slider, v in zip(self.sliders[kind], np.asarray(vals, dtype=float)):
                        slider.value = float(np.clip(v, slider.min, slider.max))
        finally:
            self._quiet = False
