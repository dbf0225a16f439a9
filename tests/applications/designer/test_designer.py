"""The arm designer, driven through its widgets as a user (or a notebook) would."""

import sys

import numpy as np
import pytest

import spacedyn as sd
from spacedyn.analysis import joint_sweep
from spacedyn.applications.designer import ArmDesigner, arm_designer, closed_form
from spacedyn.applications.designer.closed_form import closed_form_html, entry_lines
from spacedyn.applications.designer.outputs import MARGIN_COLOURS
from spacedyn.model.save import same_robot

pytest.importorskip("ipywidgets")


@pytest.fixture
def d():
    designer = ArmDesigner("planar_2r", view=False, limits=[15.0, 6.0])
    yield designer
    designer.close()


def test_a_slider_re_evaluates_without_rebuilding_the_robot(d):
    arm = d.arm
    bars, curve, table = d.bar_chart.image.value, d.sweep_chart.image.value, d.torque_html.value
    d.sliders["q"][1].value = 0.7
    d.sliders["qd"][0].value = 1.5
    d.sliders["qdd"][1].value = -3.0
    assert d.arm is arm
    q, qd, qdd = [0, 0.7], [1.5, 0], [0, -3.0]
    assert np.allclose(d.tau, sd.inverse_dynamics(arm, q, qd, qdd))
    assert np.allclose(d.gravity_part, sd.gravity_torques(arm, q))
    assert np.allclose(d.tool_pose, sd.forward_kinematics(arm, q))
    assert d.bar_chart.image.value != bars and d.sweep_chart.image.value != curve
    assert d.torque_html.value != table and f"{d.tau[0]:+.4f}" in d.torque_html.value
    assert bytes(d.bar_chart.image.value).startswith(b"\x89PNG")


def test_sliders_span_the_joint_limits_with_long_tracks():
    d = ArmDesigner("panda", view=False)
    lo, hi = d.model.ranges()
    for slider, a, b in zip(d.sliders["q"], lo, hi):  # inside the joint's range, within one (round) step
        assert a - 1e-12 <= slider.min < a + slider.step and b - slider.step < slider.max <= b + 1e-12
    assert [s.value for s in d.sliders["q"]] == list(d.model.home())  # the home pose, exactly
    assert np.array_equal(d.q, d.model.home())
    assert all(s.layout.min_width == "300px" and s.style.description_width == "40px" for s in d.sliders["q"])
    d.close()


def test_the_sweep_holds_the_other_joints(d):
    d.set_state(q=[0.2, -0.5], qd=[0.3, 0.1], qdd=[0.5, 0.0])
    d.sweep_joint.value = 1
    x = np.linspace(-np.pi, np.pi, d.sweep.points)
    assert np.allclose(d.sweep_tau, joint_sweep(d.arm, 1, x, [0.2, -0.5], [0.3, 0.1], [0.5, 0.0]))
    before = d.sweep_tau
    d.sliders["q"][1].value = 0.9  # the swept joint itself: the curves stay, the marker moves
    assert d.sweep_tau is before
    d.sliders["q"][0].value = 1.0
    assert d.sweep_tau is not before


def test_an_edit_rebuilds_the_arm_and_a_type_change_the_sliders(d):
    d.set_state(q=[0.3, 0.2])
    old = d.tau.copy()
    d.fields["joints[1].a"].value = "L1*1.2"
    assert d.error is None and d.arm.links[1].a == 1.2 * d.arm.symbols["L1"]
    assert np.allclose(d.tau, sd.inverse_dynamics(d.arm, [0.3, 0.2], [0, 0], [0, 0]))
    assert not np.allclose(d.tau, old)
    d.fields["parameters.m2"].value = "3"
    assert d.arm.parameters["m2"] == 3.0
    d.fields["joints[0].type"].value = "prismatic"
    assert d.arm.joint_types == ("prismatic", "revolute")
    assert "m" in d.sliders["q"][0].tooltip and "N" in d.torque_html.value


def test_the_error_is_shown_next_to_the_field_in_the_users_terms(d):
    arm = d.arm
    d.fields["joints[0].mass"].value = "-2"  # must not raise
    assert d.arm is arm
    assert d.error == "link 1: mass must be >= 0 kg (got -2)"
    table = d.tables["mass"]
    assert "link 1: mass must be &gt;= 0 kg (got -2)" in table.error.value and table.error.layout.display is None
    assert d.fields["joints[0].mass"].layout.border and "Not applied" in d.status.value
    assert not any(t.error.value for name, t in d.tables.items() if name != "mass")
    d.fields["joints[0].mass"].value = "m1"
    assert d.error is None and not d.fields["joints[0].mass"].layout.border and table.error.layout.display == "none"
    assert same_robot(d.arm, sd.load_robot("planar_2r").with_limits(effort=[15.0, 6.0]))


def test_inertia_is_shown_as_numbers_and_the_file_keeps_its_expression(d):
    field = d.fields["joints[0].inertia.zz"]
    assert field.value == f"{0.5 ** 2 / 12:.6g}" and "L1**2*m1/12" in field.tooltip
    d.fields["parameters.L1"].value = "0.6"
    assert d.fields["joints[0].inertia.zz"].value == f"{0.6 ** 2 / 12:.6g}"
    assert d.model.mapping["joints"][0]["inertia"]["zz"] == "L1**2*m1/12"


def test_switching_gravity_updates_the_status_line_at_once(d):
    d.set_state(q=[0.4, 0.3])
    earth = d.gravity_part.copy()
    d.gravity.value = "moon"
    assert "[0, -1.62, 0] m/s^2" in d.status.value and "moon" in d.status.value
    assert np.allclose(d.gravity_part, earth * 1.62 / 9.81)
    d.gravity.value = "orbit"
    assert "orbit" in d.status.value
    d.gravity_text.value = "[1, 2]"
    assert "gravity" in d.error and "gravity" in d.gravity_message.value


def test_bars_are_coloured_by_margin_and_normalised_to_the_limits(d):
    d.set_state(q=[0.0, 0.0])
    snap = d.model.snapshot()
    colours = [tuple(round(c, 3) for c in bar.get_facecolor()[:3]) for bar in d.bars.bars]
    from matplotlib.colors import to_rgb

    expected = [MARGIN_COLOURS["over" if s > 1 else "tight" if s >= 0.7 else "ok"] for s in snap.share]
    assert colours == [tuple(round(c, 3) for c in to_rgb(e)) for e in expected]
    d.normalise.value = True
    assert [bar.get_height() for bar in d.bars.bars] == pytest.approx(100 * snap.share)
    assert "% of" in d.bar_chart.caption.value or "[%]" in d.bar_chart.caption.value
    d.fields["joints[0].limits.effort"].value = "1"
    assert "over" in d.torque_html.value


def test_payload_and_limits_survive_save_and_load(d, tmp_path):
    d.payload_input.value = "1.5"
    d.fields["joints[1].limits.effort"].value = "7.5"
    path = d.save(tmp_path / "arm.yaml")
    text = path.read_text()
    assert "payload:" in text and "effort: 7.5" in text
    other = ArmDesigner("puma560", view=False)
    assert other.load(path)
    assert same_robot(other.arm, d.arm) and other.payload == 1.5
    assert other.fields["joints[1].limits.effort"].value == "7.5"
    other.close()


def test_loading_a_robot_resets_the_sliders_and_picks_the_sweep_joint(d):
    d.set_state(q=[1.0, -1.0], qd=[0.5, 0.5])
    assert d.load("panda")
    assert np.array_equal(d.q, d.model.home()) and not d.qd.any()
    assert [s.value for s in d.sliders["q"]] == pytest.approx(d.model.home(), abs=1e-3)
    assert d.sweep_joint.value == 1 and "joint 2 swept" in d.sweep_chart.caption.value
    assert d.helper_joint.value == 0  # the link helper is preselected


def test_the_task_tab_gives_the_verdict_and_the_heaviest_payload(d):
    d.waypoints_text.value = "0, 0\n0.5, -0.4"
    assert "when this tab is open" in d.task_html.value  # not checked while nobody looks
    d.tabs.selected_index = [d.tabs.get_title(k) for k in range(len(d.tabs.children))].index("task")
    assert d.task_report is not None and "FEASIBLE" in d.task_html.value
    d.fields["joints[0].limits.effort"].value = "0.5"  # with the tab open, an edit is checked at once
    assert "NOT FEASIBLE" in d.task_html.value and not d.task_report.feasible
    assert "Heaviest payload" in d.task_html.value
    d.waypoints_text.value = "0, 0"
    assert "at least 2 lines" in d.task_html.value
    d.set_state(q=[0.3, 0.3])
    d.add_waypoint()
    assert len(d.model.waypoints) == 3


def test_the_closed_form_is_derived_in_the_background_and_a_slider_is_not_delayed(monkeypatch):
    # A worker that takes 3 s before its first derivation: whatever the machine's speed, the slider's
    # update below happens while that derivation runs.
    monkeypatch.setattr(closed_form, "WORKER", (sys.executable, "-c", "import time; time.sleep(3); "
                                                "from spacedyn.applications.designer.closed_form import main; main()"))
    d = ArmDesigner("planar_2r", view=False, symbolic=True)
    d.gravity.value = "moon"  # exact coefficients and the symbol g away from Earth, too
    assert "deriving" in d.closed_form.value and d.deriver.busy
    assert "moon" in d.status.value  # the status and the numbers are there already
    d.sliders["q"][0].value = 0.4
    assert d.deriver.busy  # the slider's update did not wait for the derivation
    assert np.allclose(d.tau, sd.inverse_dynamics(d.arm, d.q, d.qd, d.qdd))
    assert d.wait_closed_form(60)
    text = d.closed_form.value
    assert "g = 1.62" in text and r"\frac{L_{1} g m_{1} \cos{\left(q_{1} \right)}}{2}" in text
    assert r"\frac{L_{1}^{2} m_{1}}{3}" in text
    assert "0.333" not in text and "1.62" not in text.split("</p>", 1)[1]
    d.close()


def test_a_new_edit_cancels_the_derivation_in_progress():
    d = ArmDesigner("planar_2r", view=False, symbolic=True)
    d.fields["joints[1].a"].value = "0.6"
    d.fields["joints[1].a"].value = "0.7"  # cancels the one for 0.6
    assert d.wait_closed_form(60)
    assert "0.7" not in d.closed_form.value  # exact: 7/10
    assert r"\frac{7" in d.closed_form.value
    d.close()


def test_long_entries_are_broken_into_lines():
    model = sd.derive(sd.load_robot("planar_2r").with_gravity([0, 0, 0]))
    earth = sd.derive(sd.load_robot("planar_2r"))
    lines = entry_lines(earth, earth.M[0, 0], width=40)
    assert len(lines) > 1 and all(len(line) < 120 for line in lines)
    page = closed_form_html(model)
    assert page.count("$$") == 2 * (3 + 2 + 2)  # M11, M21, M22, V1, V2, G1, G2


def test_a_big_arm_says_why_there_is_no_closed_form():
    d = ArmDesigner("panda", view=False, symbolic=True)
    assert "at most 3" in d.closed_form.value and not d.deriver.busy
    d.close()


def test_callbacks_never_raise_into_the_notebook(d, monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("boom")

    monkeypatch.setattr(arm_designer, "torque_html", broken)
    d.sliders["q"][0].value = 0.5  # must not raise
    assert "internal error" in d.status.value and "boom" in d.status.value


def test_it_displays_as_a_widget(d):
    bundle = d._repr_mimebundle_()
    assert bundle["text/plain"] == "ArmDesigner(planar_2r, 2 joints)"
    assert "application/vnd.jupyter.widget-view+json" in bundle


def test_the_3d_view_follows_the_sliders():
    d = ArmDesigner("panda")
    view = d.view
    assert view is not None and view.url.startswith("http://127.0.0.1:")
    assert view.url in d.view_html.value
    node = view._window.tree["meshcat"]["spacedyn"][view.key]
    for part in view._paths[2].split("/"):
        node = node[part]
    before = node.transform
    d.sliders["q"][1].value = 0.8
    assert node.transform != before
    d.fields["joints[3].a"].value = "0.1"  # a DH edit redraws the arm
    assert view.robot is d.arm
    d.payload_input.value = "3"
    assert view.robot.payload is not None and view.robot is d.arm
    d.close()


def test_the_tables_of_a_closed_tab_are_built_when_it_opens():
    d = ArmDesigner("planar_2r", view=False)
    d.load("panda")
    assert {"mass", "drive"} <= d._stale  # the DH tab is open: only its rows were built
    titles = [d.tabs.get_title(k) for k in range(len(d.tabs.children))]
    d.tabs.selected_index = titles.index("mass & inertia")
    assert "mass" not in d._stale and len(d.tables["mass"].fields) == 7 * 10
    assert float(d.tables["mass"].fields["joints[6].mass"].value) == pytest.approx(float(d.arm.links[6].mass))
    d.close()


def test_a_loaded_arm_of_up_to_seven_joints_reuses_the_sliders_made_at_the_start():
    d = ArmDesigner("planar_2r", view=False)
    grid = d.sliders_grid
    made = set(map(id, grid._pool.values()))
    assert len(made) == 7 * 3
    assert [s.layout.display for s in grid.grid.children[3:3 + 6]] == [None] * 6  # joints 1 and 2 shown
    assert all(s.layout.display == "none" for s in grid.grid.children[3 + 6:])
    d.load("panda")
    assert set(map(id, grid._pool.values())) == made  # no new slider for the browser to build
    assert len(d.sliders["q"]) == 7 and all(s.layout.display is None for s in d.sliders["q"])
    d.close()
