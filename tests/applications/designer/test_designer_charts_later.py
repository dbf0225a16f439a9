"""While a slider moves under an event loop (Jupyter, Voila), the designer shows the torques and the pose at
every step and draws its two charts once the slider rests (the charts are the browser's costly part); a
slider step from code without a loop, or any other change, draws everything at once."""

from __future__ import annotations

import asyncio

from spacedyn.applications.designer.arm_designer import CHART_DELAY, ArmDesigner


def _images(d):
    return bytes(d.bar_chart.image.value), bytes(d.sweep_chart.image.value)


def test_slider_steps_under_an_event_loop_draw_the_charts_once_the_slider_rests():
    d = ArmDesigner("planar_2r", view=False, limits=[15.0, 6.0])
    before, text = _images(d), d.torque_html.value
    drawn = []
    original = d.bars.draw
    d.bars.draw = lambda snapshot: (drawn.append(snapshot), original(snapshot))

    async def drag():
        for value in (0.3, 0.5, 0.7):  # three steps faster than CHART_DELAY
            d.sliders["q"][1].value = value
            await asyncio.sleep(CHART_DELAY / 10)
        during = (d.torque_html.value, _images(d), len(drawn))
        await asyncio.sleep(2 * CHART_DELAY)
        return during

    torques, images, draws = asyncio.run(drag())
    assert torques != text and images == before and draws == 0  # the numbers moved, the charts waited
    assert len(drawn) == 1 and _images(d) != before  # then one drawing, of the last state
    assert list(drawn[0].tau) == list(d.model.snapshot().tau) and d.model.q[1] == 0.7
    d.close()


def test_without_an_event_loop_a_slider_step_draws_the_charts_at_once():
    d = ArmDesigner("planar_2r", view=False, limits=[15.0, 6.0])
    before = _images(d)
    d.sliders["q"][1].value = 0.7
    after = _images(d)
    assert after[0] != before[0] and after[1] != before[1]
    d.close()
