"""The arm designer: the model, the controls, the outputs and the closed form put together as one widget.

Every control edits the :class:`~spacedyn.applications.designer.model.ArmModel`; a slider only
re-evaluates the compiled functions of the current arm and redraws the outputs
(numbers first, then the charts and the 3D view); an edit of the arm rebuilds it
through the robot-file reader. The closed form is derived in a worker process
(:class:`~spacedyn.applications.designer.closed_form.BackgroundDeriver`) and shown when it
arrives ("deriving ..." meanwhile); the next edit cancels it.
"""

from __future__ import annotations

import html
import traceback

import numpy as np

from spacedyn.applications.designer import controls as ctl
from spacedyn.applications.designer.closed_form import BackgroundDeriver
from spacedyn.applications.designer.model import ArmModel
from spacedyn.applications.designer.outputs import SweepChart, TorqueBars, pose_html, torque_html
from spacedyn.model.gravity import GRAVITY_PRESETS
from spacedyn.model.load import shipped_robots
from spacedyn.model.save import robot_to_mapping

__all__ = ["ArmDesigner", "SYMBOLIC_MAX_DOF"]

#: the closed form is derived for arms of at most this many joints (beyond, it is pages long)
SYMBOLIC_MAX_DOF = 3
#: while a slider moves, its charts wait until it rests this long [s]: each chart is a new image the browser
#: decodes and lays out, which in a long JupyterLab notebook delayed the next step's torque text
#: (benchmarks/bench_designer_browser.py)
CHART_DELAY = 0.25


def _running_loop():
    """The asyncio event loop running this code (Jupyter's, Voila's), or None (a script, a test)."""
    import asyncio

    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None
#: sliders are made for this many joints at the start (the shipped arms have up to 7): loading such an
#: arm later shows hidden sliders instead of making the browser build new ones
RESERVED_JOINTS = 7
_GRAVITY_OPTIONS = [(f"{name} ({value:g} m/s^2)" if value else name, name) for name, value in GRAVITY_PRESETS.items()]
_GRAVITY_OPTIONS += [("vector [m/s^2]", "vector")]
_STYLE = """<style>
.spacedyn-designer .widget-html-content { white-space: normal; }
.spacedyn-torque-table, .spacedyn-rotation { font-family: monospace; font-size: 13px; border-collapse: collapse; }
.spacedyn-torque-table td, .spacedyn-torque-table th { padding: 1px 8px; text-align: right; }
.spacedyn-closed-form { max-height: 520px; overflow: auto; content-visibility: auto; contain-intrinsic-size: auto 520px; }
</style>"""
# content-visibility: the closed form of a 3-joint arm is some 9000 elements of MathJax, most of the page in
# JupyterLab; while it is out of sight the browser skips its layout and painting, which it otherwise redid on
# every frame a slider step makes (benchmarks/bench_designer_browser.py)


class ArmDesigner:
    """Widgets to design an arm and see at once what every joint must deliver; display it as a cell's
    last line (or ``designer.widget``).

    ``robot``: a :class:`~spacedyn.Robot`, a shipped robot's name, a robot file or a mapping (default: the
    2R validation arm); its payload and joint limits come with it. ``view``: draw the arm in meshcat
    (``server=False``: recorded only, no live server); ``symbolic``: open the closed-form panel (arms of
    at most :data:`SYMBOLIC_MAX_DOF` joints, derived in the background). ``payload`` [kg]: a point mass
    at the tool origin replacing the file's payload; ``limits``: effort limits per joint [N m or N].

    Results: ``tau``, ``gravity_part`` (n,) [N m or N], ``tool_pose`` (4x4), ``sweep_tau``; ``arm`` (the
    robot every number uses; ``robot`` is the same), ``model`` (the :class:`ArmModel`), ``error`` (the
    message of the last refused edit, or None), ``task_report`` and ``payload_limit`` (the task's verdict).
    Every control is a widget that code can set: ``sliders["q"][0].value``, ``fields["joints[1].mass"]``,
    ``gravity.value = "moon"``, ``payload_input.value``.
    """

    def __init__(self, robot=None, *, view: bool = True, symbolic: bool = False, payload: float | None = None,
                 limits=None, sweep_points: int = 91, server: bool = True):
        import ipywidgets as widgets

        self._w = widgets
        self.model = ArmModel(robot)
        if payload is not None or limits is not None:
            arm = self.model.arm
            if payload is not None:
                arm = arm.with_payload(float(payload)) if payload > 0 else arm.without_payload()
            if limits is not None:
                arm = arm.with_limits(effort=[v if v else None for v in limits])
            self.model.load(robot_to_mapping(arm))
        self.tau = self.gravity_part = self.tool_pose = None
        self._task = None  # (report, payload limit) of the current arm and waypoints; None: not yet checked
        self.view_error = None
        self._symbolic_job = None
        self._closed_form_cache = {}
        self._charts_pending = None
        self.deriver = BackgroundDeriver(self._closed_form_arrived)

        self.status = widgets.HTML(layout=widgets.Layout(width="100%"))
        self.status.add_class("spacedyn-status")
        self.pose_html = widgets.HTML()
        self.pose_html.add_class("spacedyn-pose")
        self.torque_html = widgets.HTML()
        self.torque_html.add_class("spacedyn-torques")
        self.bars = TorqueBars(widgets)
        self.bar_chart = self.bars.chart
        self.normalise = widgets.ToggleButtons(options=[("torques [N m, N]", False), ("% of each limit", True)],
                                               style={"button_width": "150px"})
        self.normalise.observe(self._guard(self._normalise_changed), "value")
        self.sweep = SweepChart(widgets, points=sweep_points)
        self.sweep_chart = self.sweep.chart
        self.sweep_joint = widgets.Dropdown(description="sweep", style={"description_width": "50px"},
                                            layout=widgets.Layout(width="170px"))
        self.sweep_joint.observe(self._guard(lambda _: self._redraw(structure=True)), "value")
        self.sliders_grid = ctl.SliderGrid(widgets, self._guard(self._slider_moved))
        self.sliders_grid.reserve(max(RESERVED_JOINTS, self.model.dof))

        self.view = None
        self.view_html = widgets.HTML(layout=widgets.Layout(width="100%"))
        if view:
            try:
                from spacedyn.applications.view import ArmView

                self.view = ArmView(self.model.arm, self.model.q, server=server, frames=True)
                self.view_html = self.view.widget(480)
            except Exception as exc:  # noqa: BLE001 - a missing viewer must not stop the designer
                self.view_html.value = f"<i>3D view unavailable: {html.escape(str(exc))}</i>"

        self._build_editors()
        self.closed_form = widgets.HTMLMath()
        self.closed_form.add_class("spacedyn-closed-form")
        self.closed_form_box = widgets.Accordion(children=[widgets.Box([self.closed_form],
                                                                       layout=widgets.Layout(overflow="auto"))])
        self.closed_form_box.set_title(0, "closed form M(q), V(q, qd), G(q) (arms of up to 3 joints)")
        self.closed_form_box.selected_index = 0 if symbolic else None
        self.closed_form_box.observe(self._guard(lambda _: self._request_closed_form()), "selected_index")

        # What a trainer watches comes first and large: the arm and what its joints must deliver; the
        # sliders right under them, then the editors, the sweep and the closed form.
        view_box = widgets.VBox([self.view_html], layout=widgets.Layout(flex="1 1 600px", min_width="600px"))
        torques = widgets.VBox([self.torque_html, self.normalise, self.bars.box],
                               layout=widgets.Layout(flex="1 1 520px", min_width="480px"))
        more = widgets.HBox([widgets.VBox([self.sweep_joint, self.sweep.box]), self.pose_html],
                            layout=widgets.Layout(flex_flow="row wrap", grid_gap="12px"))
        self.widget = widgets.VBox([widgets.HTML(_STYLE), self.status,
                                    widgets.HBox([view_box, torques], layout=widgets.Layout(flex_flow="row wrap",
                                                                                            width="100%")),
                                    self.sliders_grid.grid, self.tabs, more, self.closed_form_box],
                                   layout=widgets.Layout(width="100%"))
        self.widget.add_class("spacedyn-designer")
        self._arm_changed(rebuild=True, reset_sweep=True)

    # --- properties kept for scripts --------------------------------------------------------------------
    @property
    def arm(self):
        return self.model.arm

    robot = arm

    @property
    def error(self) -> str | None:
        return None if self.model.error is None else self.model.error.message

    @property
    def q(self):
        return self.model.q

    @property
    def qd(self):
        return self.model.qd

    @property
    def qdd(self):
        return self.model.qdd

    @property
    def sliders(self) -> dict:
        return self.sliders_grid.sliders

    @property
    def sweep_tau(self):
        return self.sweep.tau

    @property
    def payload(self) -> float:
        """The payload's mass [kg] (0 without one)."""
        p = self.arm.payload
        return 0.0 if p is None else float(self.arm.evaluate(p.mass))

    # --- building the editors ------------------------------------------------------------------------------
    def _build_editors(self):
        w = self._w
        edit = self._guard(self._field_edited)
        self.tables = {
            "dh": ctl.FieldTable(w, ctl.DH_COLUMNS, edit),
            "tool": ctl.FieldTable(w, ctl.TOOL_COLUMNS, edit),
            "mass": ctl.FieldTable(w, ctl.MASS_COLUMNS, edit),
            "drive": ctl.FieldTable(w, ctl.DRIVE_COLUMNS, edit),
            "payload": ctl.FieldTable(w, ctl.PAYLOAD_COLUMNS, edit),
            "parameters": ctl.FieldTable(w, [("parameter", "110px"), ("value (SI units)", "140px")], edit),
        }
        self.tables["tool"].set_rows(ctl.TOOL_ROWS)
        self.tables["payload"].set_rows(ctl.PAYLOAD_ROWS)
        self.tool_toggle = w.Checkbox(description="tool frame {T} after joint n", indent=False,
                                      layout=w.Layout(width="auto"))
        self.tool_toggle.observe(self._guard(self._tool_toggled), "value")
        self.name_input = w.Text(description="name", continuous_update=False, style={"description_width": "50px"},
                                 layout=w.Layout(width="420px"))
        self.name_input.observe(self._guard(lambda c: self._field_edited("name", c["new"])), "value")
        add = w.Button(description="add a joint (copy of the last)", layout=w.Layout(width="auto"))
        remove = w.Button(description="remove the last joint", layout=w.Layout(width="auto"))
        add.on_click(self._guard(lambda _: self.add_joint()))
        remove.on_click(self._guard(lambda _: self.remove_joint()))
        self.joint_message = self._message()

        self.helper_joint = w.Dropdown(description="link", style={"description_width": "40px"},
                                       layout=w.Layout(width="140px"))
        self.helper_shape = w.ToggleButtons(options=[("uniform rod to the next frame", "rod"), ("box", "box")],
                                            style={"button_width": "auto"})
        self.helper_mass = w.BoundedFloatText(value=1.0, min=0.0, max=1e6, description="mass [kg]",
                                              style={"description_width": "initial"}, layout=w.Layout(width="170px"))
        self.helper_length = w.BoundedFloatText(value=0.0, min=0.0, max=1e4, description="length [m]",
                                                style={"description_width": "initial"},
                                                layout=w.Layout(width="170px"))
        self.helper_size = w.Text(value="0.1, 0.05, 0.05", description="box edges [m]",
                                  style={"description_width": "initial"}, layout=w.Layout(width="240px"))
        fill = w.Button(description="fill mass, centre of mass and inertia", layout=w.Layout(width="auto"))
        fill.on_click(self._guard(lambda _: self.fill_link()))
        self.helper_joint.observe(self._guard(lambda _: self._helper_defaults()), "value")
        self.helper_note = w.HTML()

        self.gravity = w.Dropdown(options=_GRAVITY_OPTIONS, description="gravity",
                                  style={"description_width": "60px"}, layout=w.Layout(width="260px"))
        self.gravity.observe(self._guard(self._gravity_chosen), "value")
        self.gravity_text = w.Text(description="g in {0} [m/s^2]", continuous_update=False,
                                   style={"description_width": "initial"}, layout=w.Layout(width="360px"))
        self.gravity_text.observe(self._guard(lambda c: self._gravity_vector(c["new"])), "value")
        self.gravity_message = self._message()
        self.payload_input = self.tables["payload"].fields["payload.mass"]

        self.waypoints_text = w.Textarea(description="waypoints", rows=4, continuous_update=False,
                                         style={"description_width": "80px"}, layout=w.Layout(width="520px"))
        self.waypoints_text.observe(self._guard(lambda c: self._waypoints_edited(c["new"])), "value")
        add_pose = w.Button(description="add the current pose", layout=w.Layout(width="auto"))
        add_pose.on_click(self._guard(lambda _: self.add_waypoint()))
        self.task_html = w.HTML()
        self.task_html.add_class("spacedyn-task")

        self.file_path = w.Text(value="my_arm.yaml", description="file", style={"description_width": "40px"},
                                layout=w.Layout(width="360px"))
        save = w.Button(description="save", layout=w.Layout(width="80px"))
        load = w.Button(description="load", layout=w.Layout(width="80px"))
        save.on_click(self._guard(lambda _: self.save()))
        load.on_click(self._guard(lambda _: self.load()))
        self.start_from = w.Dropdown(options=shipped_robots(), description="shipped robot",
                                     style={"description_width": "initial"}, layout=w.Layout(width="360px"))
        start = w.Button(description="start from it", layout=w.Layout(width="auto"))
        start.on_click(self._guard(lambda _: self.load(self.start_from.value)))
        self.file_message = self._message()

        note = lambda text: w.HTML(f"<small>{text}</small>")  # noqa: E731
        pages = {
            "DH table": w.VBox([self.name_input, note("Modified DH (Craig): numbers or expressions of the "
                                                      "parameters (<code>L1/2</code>, <code>-pi/2</code>)"),
                                self.tables["dh"].box, self.tool_toggle, self.tables["tool"].box,
                                w.HBox([add, remove]), self.joint_message]),
            "mass & inertia": w.VBox([note("Centre of mass in the link's frame {i}; inertia about the centre "
                                           "of mass, axes of {i}, at the parameters' values"),
                                      self.tables["mass"].box,
                                      w.HTML("<b>Fill a link from a shape</b>"),
                                      w.HBox([self.helper_joint, self.helper_shape]),
                                      w.HBox([self.helper_mass, self.helper_length, self.helper_size]),
                                      w.HBox([fill]), self.helper_note]),
            "drives & limits": w.VBox([note("Friction tau_f = viscous qd + Coulomb sign(qd); limits of the "
                                            "drives and the stops (empty: none)"), self.tables["drive"].box]),
            "payload & gravity": w.VBox([note("The payload is a rigid body fixed to the tool frame {T}: mass, "
                                              "centre of mass in {T}, inertia about it (empty mass: none)"),
                                         self.tables["payload"].box,
                                         w.HBox([self.gravity, self.gravity_text]), self.gravity_message,
                                         w.HTML("<b>Parameters</b> (the named quantities the fields use)"),
                                         self.tables["parameters"].box]),
            "task": w.VBox([note("Rest-to-rest moves through the waypoints (one pose per line, q1, q2, ... "
                                 "in rad or m), each as fast as the velocity and acceleration limits allow "
                                 "(2 s per move without them)"),
                            w.HBox([self.waypoints_text, add_pose]), self.task_html]),
            "file": w.VBox([w.HBox([self.file_path, save, load]), w.HBox([self.start_from, start]),
                            self.file_message]),
        }
        self.tabs = w.Tab(children=list(pages.values()), layout=w.Layout(width="100%"))
        for k, title in enumerate(pages):
            self.tabs.set_title(k, title)
        self._task_tab = list(pages).index("task")
        self.tabs.observe(self._guard(lambda _: self._tab_opened()), "selected_index")

    def _message(self):
        label = self._w.HTML()
        label.add_class("spacedyn-error")
        return label

    @property
    def fields(self) -> dict:
        """Robot-file path -> the widget that edits it (every table built, for code that sets them)."""
        self._build_tables(list(self._stale))
        out = {"name": self.name_input, "gravity": self.gravity_text}
        for table in self.tables.values():
            out.update(table.fields)
        out.update({f"joints[{i}].type": kind for i, kind in enumerate(self._types)})
        return out

    #: the tables each tab shows (built when first shown: a browser renders a new row's fields slowly)
    _TAB_TABLES = {"DH table": ("dh",), "mass & inertia": ("mass",), "drives & limits": ("drive",),
                   "payload & gravity": ("parameters",)}

    def _rebuild_rows(self):
        """The per-joint rows for the current number of joints: now for the open tab, when shown for the others."""
        w = self._w
        n = self.model.dof
        pool = self.__dict__.setdefault("_type_pool", [])
        while len(pool) < n:
            kind = w.Dropdown(options=["revolute", "prismatic"], layout=w.Layout(width="100%"))
            kind.observe(self._guard(lambda c, i=len(pool): self._field_edited(f"joints[{i}].type", c["new"])),
                         "value")
            pool.append(kind)
        self._types = pool[:n]
        params = list(self.model.mapping.get("parameters", {}))
        self._rows = {"dh": ctl.dh_rows(n, self._types), "mass": ctl.mass_rows(n), "drive": ctl.drive_rows(n),
                      "parameters": [(p, [f"parameters.{p}"]) for p in params]}
        self._stale = set(self._rows)
        self._build_tables(self._open_tables())
        self.helper_joint.options = [(f"link {i + 1}", i) for i in range(n)]
        self.helper_joint.value = min(self.helper_joint.value or 0, n - 1)
        self.sweep_joint.options = [(f"joint {i + 1}", i) for i in range(n)]

    def _open_tables(self) -> tuple:
        index = self.tabs.selected_index
        return self._TAB_TABLES.get(self.tabs.get_title(index), ()) if index is not None else ()

    def _build_tables(self, names) -> None:
        names = [name for name in names if name in self._stale]
        if not names:
            return
        for name in names:
            self.tables[name].set_rows(self._rows[name])
            self._stale.discard(name)
        self._show_fields(names)

    def _tab_opened(self):
        self._build_tables(self._open_tables())
        self._show_task()

    def _show_fields(self, names=None):
        """The fields' texts from the model (quietly), of the tables ``names`` (default: every built one)."""
        model = self.model
        names = [n for n in (self.tables if names is None else names) if n not in self._stale]
        for name in names:
            table = self.tables[name]
            texts, tips = {}, {}
            for path in table.fields:
                value = model.value(path)
                if path.startswith("joints") and (".inertia." in path or ".friction." in path) and (
                        value is None or not isinstance(value, (int, float))):
                    texts[path] = ctl.field_text(model.number(path))  # absent: 0, as the file means
                    if value is not None:
                        tips[path] = f"in the file: {value}"
                else:
                    texts[path] = ctl.field_text(value)
            table.show(texts, tips)
        self._quietly(lambda: self._set_static_widgets())

    def _set_static_widgets(self):
        model = self.model
        self.name_input.value = model.mapping["name"]
        for i, kind in enumerate(self._types):
            kind.value = model.mapping["joints"][i]["type"]
        self.tool_toggle.value = "tool" in model.mapping
        self.tables["tool"].box.layout.display = None if self.tool_toggle.value else "none"
        g = model.mapping["gravity"]
        self.gravity_text.value = "[" + ", ".join(ctl.field_text(c) for c in g) + "]"
        preset = self._preset()
        self.gravity.value = preset or "vector"
        self.waypoints_text.value = "\n".join(", ".join(f"{v:.4g}" for v in row) for row in model.waypoints)

    def _preset(self) -> str | None:
        """The preset the gravity is (the same magnitude), or None."""
        norm = float(np.linalg.norm(self.model.gravity_vector()))
        for name, value in GRAVITY_PRESETS.items():
            if abs(norm - value) <= 1e-9 * max(value, 1.0):
                return name
        return None

    _quiet = False

    def _quietly(self, action):
        self._quiet, quiet = True, self._quiet
        try:
            action()
        finally:
            self._quiet = quiet

    # --- callbacks ---------------------------------------------------------------------------------------
    def _guard(self, function):
        """Wrap a callback: never raise into the notebook; an unexpected error goes to the status line."""

        def call(*args):
            if self._quiet:
                return
            try:
                function(*args)
            except Exception as exc:  # noqa: BLE001
                self.status.value = ("<span style='color:#d62728'>internal error (the last valid arm is kept): "
                                     f"{html.escape(type(exc).__name__)}: {html.escape(str(exc))}</span>"
                                     f"<!-- {html.escape(traceback.format_exc())} -->")

        return call

    def _slider_moved(self, kind, i, value):
        getattr(self.model, kind)[i] = value
        self._update(charts_later=True)

    def _field_edited(self, path, text):
        if path.startswith("parameters."):
            try:
                text = float(text)
            except ValueError:
                pass
        self._applied(self.model.edit({path: text}))

    def _tool_toggled(self, change):
        if change["new"]:
            changes = {f"tool.{k}": 0 for k in ("a", "alpha", "d", "theta")}
        else:
            changes = {"tool": None}
        self._applied(self.model.edit(changes))

    def _gravity_chosen(self, change):
        if change["new"] != "vector":
            self._applied(self.model.set_gravity(change["new"]))

    def _gravity_vector(self, text):
        items = [item.strip() for item in text.strip().strip("[]").split(",") if item.strip()]
        self._applied(self.model.set_gravity(items))

    def _normalise_changed(self, change):
        self.bars.normalised = bool(change["new"])
        self._redraw(structure=True)

    def _waypoints_edited(self, text):
        rows = [line for line in text.splitlines() if line.strip()]
        try:
            points = np.array([[float(v) for v in line.replace(";", ",").split(",")] for line in rows])
            if points.ndim != 2 or points.shape[1] != self.model.dof or len(points) < 2:
                raise ValueError(f"give at least 2 lines of {self.model.dof} numbers (one value per joint)")
            if not np.all(np.isfinite(points)):
                raise ValueError("every value must be a finite number")
        except ValueError as exc:
            self.task_html.value = f"<span style='color:#d62728'>&#9888; waypoints: {html.escape(str(exc))}</span>"
            return
        self.model.waypoints = points
        self._check_task()

    def add_waypoint(self) -> None:
        """Append the current pose (the q sliders) to the task's waypoints."""
        self.model.waypoints = np.vstack([self.model.waypoints, self.model.q])
        self._quietly(self._set_static_widgets)
        self._check_task()

    # --- edits of the arm ------------------------------------------------------------------------------------
    def _applied(self, ok: bool) -> bool:
        if ok:
            self._arm_changed(rebuild=self.model.dof != len(self._types) or self._params_changed(),
                              reset_sweep=False)
        else:
            self._show_error()
        return ok

    def _params_changed(self) -> bool:
        return [name for name, _ in self._rows["parameters"]] != list(self.model.mapping.get("parameters", {}))

    def _show_error(self):
        error = self.model.error
        for table in self.tables.values():
            table.flag(None, None)
        for label in (self.joint_message, self.gravity_message, self.file_message):
            label.value = ""
        section = error.section
        message = html.escape(error.message)
        if section in self.tables:
            self._build_tables([section])
            self.tables[section].flag(error.field, message)
        elif section == "gravity":
            self.gravity_message.value = f"<span style='color:#d62728'>&#9888; {message}</span>"
        elif section == "file":
            self.file_message.value = f"<span style='color:#d62728'>&#9888; {message}</span>"
        else:
            self.joint_message.value = f"<span style='color:#d62728'>&#9888; {message}</span>"
        self.status.value = (f"<span style='color:#d62728'>Not applied: {message}</span> "
                             "<i>(the arm shown is the last valid one)</i>")

    def _arm_changed(self, rebuild: bool, reset_sweep: bool):
        """The model's arm changed: refresh the fields, the status, the outputs, the 3D view, the task,
        then ask for the closed form (in the background)."""
        self._status()  # first: what the user just chose is confirmed at once
        if rebuild or not hasattr(self, "_types"):
            self._quietly(self._rebuild_rows)
        for table in self.tables.values():
            table.flag(None, None)
        for label in (self.joint_message, self.gravity_message):
            label.value = ""
        self._show_fields()
        lo, hi = self.model.ranges()
        self.sliders_grid.build([link.is_revolute for link in self.arm.links], lo, hi,
                                {"q": self.model.q, "qd": self.model.qd, "qdd": self.model.qdd})
        values = self.sliders_grid.values()
        self.model.q, self.model.qd, self.model.qdd = values["q"], values["qd"], values["qdd"]
        if reset_sweep:
            self._quietly(lambda: setattr(self.sweep_joint, "value", self.model.joint_against_gravity()))
        self._status()
        self._redraw(structure=True)
        if self.view is not None:
            try:
                self.view.set_robot(self.arm, self.model.q)
                self.view_error = None
            except Exception as exc:  # noqa: BLE001 - the numbers go on without the 3D view
                self.view_error = f"3D view: {exc}"
                self._status()
        self._check_task()
        self._request_closed_form()

    def _status(self):
        arm = self.arm
        g = self.model.gravity_vector()
        preset = self._preset()
        notes = "".join(f"<br><small>note: {html.escape(n)}</small>"
                        for n in self.model.notes + ([self.view_error] if self.view_error else []))
        payload = f"payload {self.payload:g} kg" if arm.payload is not None else "no payload"
        self.status.value = (f"<b>{html.escape(arm.name)}</b>: {arm.dof} joints, gravity "
                             f"{preset + ' ' if preset else ''}[{', '.join(f'{v:.4g}' for v in g)}] m/s^2, "
                             f"{payload}{notes}")

    def _helper_defaults(self):
        i = self.helper_joint.value
        if i is not None:
            self.helper_length.value = round(float(np.linalg.norm(self.model.next_origin(i))), 12)

    def _check_task(self):
        """The arm or the waypoints changed: check the task now if its tab is open, else when it opens
        (a check builds the arm with trial payloads: too slow to run on every edit unseen)."""
        self._task = None
        if self.tabs.selected_index == self._task_tab:
            self._show_task()
        else:
            self.task_html.value = "<i>checked when this tab is open</i>"

    def _show_task(self):
        if self.tabs.selected_index != self._task_tab and self._task is None:
            return
        report, limit = self.task
        if report is None:
            return
        colour = "#2ca02c" if report.feasible else "#d62728"
        self.task_html.value = (f"<p style='color:{colour}'><b>{html.escape(report.verdict)}</b></p>"
                                f"<p>Heaviest payload for this task: {html.escape(str(limit))}</p>")

    @property
    def task(self):
        """(:class:`~spacedyn.TaskReport`, :class:`~spacedyn.applications.task.PayloadLimit`) of the task tab's
        waypoints for the current arm, checked when first asked for; (None, None) if they cannot be."""
        if self._task is None:
            try:
                self._task = self.model.check()
            except ValueError as exc:
                self.task_html.value = f"<span style='color:#d62728'>&#9888; {html.escape(str(exc))}</span>"
                return None, None
        return self._task

    @property
    def task_report(self):
        return self.task[0]

    @property
    def payload_limit(self):
        return self.task[1]

    # --- outputs ------------------------------------------------------------------------------------------
    def _update(self, charts_later: bool = False):
        """Every output for the current state, numbers first (the arm is not rebuilt). ``charts_later``
        (a slider step): the two charts are drawn once the slider rests for ``CHART_DELAY`` s, when an event
        loop runs (Jupyter, Voila); the numbers and the 3D view follow every step at once."""
        snapshot = self.model.snapshot()
        self.tau, self.gravity_part, self.tool_pose = snapshot.tau, snapshot.gravity, snapshot.pose
        revolute = [link.is_revolute for link in self.arm.links]
        self.torque_html.value = torque_html(snapshot, revolute)
        self.pose_html.value = pose_html(snapshot.pose)
        if self.view is not None and self.view.robot is self.arm:  # else it is redrawn right after
            try:
                self.view.show(self.model.q)
            except Exception as exc:  # noqa: BLE001
                self.view_error = f"3D view: {exc}"
        if self._charts_pending is not None:
            self._charts_pending.cancel()
            self._charts_pending = None
        loop = _running_loop() if charts_later else None
        if loop is None:
            self._draw_charts(snapshot)
        else:
            self._charts_pending = loop.call_later(CHART_DELAY, self._guard(lambda: self._draw_charts(snapshot)))

    def _draw_charts(self, snapshot):
        self._charts_pending = None
        self.bars.draw(snapshot)
        self.sweep.draw(self.model, self.sweep_joint.value or 0)

    def _redraw(self, structure: bool = False):
        if structure:
            revolute = [link.is_revolute for link in self.arm.links]
            self.bars.layout(revolute, self.model.effort_limits())
            j = self.sweep_joint.value or 0
            lo, hi = self.model.ranges()
            self.sweep.layout(revolute, j, lo[j], hi[j])
        self._update()

    # --- the closed form ------------------------------------------------------------------------------------
    def _request_closed_form(self):
        if self.closed_form_box.selected_index is None:
            self.deriver.cancel()
            return
        if self.arm.dof > SYMBOLIC_MAX_DOF:
            self.deriver.cancel()
            self.closed_form.value = (f"<i>The closed form is shown for arms of at most {SYMBOLIC_MAX_DOF} joints; "
                                      f"this one has {self.arm.dof}. <code>spacedyn.derive(designer.arm)</code> "
                                      "gives it in code.</i>")
            return
        mapping = robot_to_mapping(self.arm)
        key = repr(mapping)
        if key in self._closed_form_cache:
            self.deriver.cancel()
            self.closed_form.value = self._closed_form_cache[key]
            return
        self.closed_form.value = "<i>deriving ...</i>"
        self._symbolic_job = (self.deriver.submit(mapping), key)

    def _closed_form_arrived(self, job, status, text):
        if self._symbolic_job is None or job != self._symbolic_job[0]:
            return
        if status == "ok":
            self._closed_form_cache[self._symbolic_job[1]] = text
            self.closed_form.value = text
        else:
            self.closed_form.value = f"<span style='color:#d62728'>closed form not derived: {html.escape(text)}</span>"

    def wait_closed_form(self, timeout: float = 60.0) -> bool:
        """Block until the closed form in progress has arrived (for scripts and tests)."""
        return self.deriver.wait(timeout)

    # --- actions for code -------------------------------------------------------------------------------------
    def set_state(self, q=None, qd=None, qdd=None) -> None:
        """Set the sliders (joint values [rad or m], rates, accelerations) with one update of the outputs."""
        self.sliders_grid.set({"q": q, "qd": qd, "qdd": qdd})
        values = self.sliders_grid.values()
        self.model.q, self.model.qd, self.model.qdd = values["q"], values["qd"], values["qdd"]
        self._update()

    def apply(self, changes: dict) -> bool:
        """Edit robot-file fields (path -> text or number) at once; False (and the message shown) if refused."""
        return self._applied(self.model.edit(changes))

    def add_joint(self) -> bool:
        """Append a joint, a copy of the last one."""
        return self._applied(self.model.add_joint())

    def remove_joint(self) -> bool:
        """Remove the last joint (an arm keeps at least one)."""
        return self._applied(self.model.remove_joint())

    def fill_link(self, joint: int | None = None, shape: str | None = None, mass: float | None = None,
                  length: float | None = None, size=None) -> bool:
        """Fill link ``joint`` (0-based; default: the helper's) from a uniform rod or box (see
        :meth:`ArmModel.fill_link`), with the helper's values where not given."""
        i = self.helper_joint.value if joint is None else joint
        shape = self.helper_shape.value if shape is None else shape
        mass = self.helper_mass.value if mass is None else float(mass)
        if shape == "rod" and length is None:
            length = self.helper_length.value
        if shape == "box" and size is None:
            try:
                size = [float(v) for v in self.helper_size.value.strip("[] ").split(",")]
            except ValueError:
                size = []
            if len(size) != 3 or min(size) < 0:
                self.helper_note.value = "<span style='color:#d62728'>&#9888; box edges: give three lengths " \
                                         "&gt;= 0 m, e.g. 0.1, 0.05, 0.05</span>"
                return False
        ok = self._applied(self.model.fill_link(i, shape, mass, length=length, size=size))
        if ok:
            what = f"uniform rod, {length:g} m" if shape == "rod" else f"box {size} m"
            self.helper_note.value = f"link {i + 1}: {html.escape(what)}, {mass:g} kg"
        return ok

    def save(self, path=None):
        """Write the arm (payload and limits included) to a robot file; the path, or None if not written
        (the message is shown)."""
        path = self.file_path.value if path is None else str(path)
        try:
            written = self.model.save(path)
        except (OSError, ValueError) as exc:
            self.file_message.value = f"<span style='color:#d62728'>&#9888; not saved: {html.escape(str(exc))}</span>"
            return None
        self.file_message.value = f"saved {html.escape(str(path))}"
        return written

    def load(self, path=None) -> bool:
        """Load an arm from a robot file (or a shipped robot's name): sliders at its home pose, the sweep on
        the joint that moves most against gravity. On error the current arm stays."""
        path = self.file_path.value if path is None else path
        if not self.model.load(path):
            self._show_error()
            return False
        self.file_message.value = f"loaded {html.escape(str(path))}"
        self._arm_changed(rebuild=True, reset_sweep=True)
        return True

    # --- display ------------------------------------------------------------------------------------------------
    def _repr_mimebundle_(self, **kwargs):
        bundle = self.widget._repr_mimebundle_(**kwargs)
        if isinstance(bundle, tuple):
            bundle = bundle[0]
        bundle = dict(bundle)
        bundle["text/plain"] = repr(self)
        return bundle

    def __repr__(self) -> str:
        return f"ArmDesigner({self.arm.name}, {self.arm.dof} joints)"

    def close(self) -> None:
        """Close the widgets, the derivation worker and the 3D view's connection."""
        self.deriver.close()
        if self.view is not None:
            self.view.close()

        def close(widget):
            for child in getattr(widget, "children", ()):
                close(child)
            widget.close()

        close(self.widget)
