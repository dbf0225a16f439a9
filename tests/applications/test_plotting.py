"""The teaching figures: frames named as the notebooks name them, triads above the links."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from support.robots import load_quietly  # noqa: E402

import spacedyn as sd  # noqa: E402
from spacedyn.plotting import draw_arm  # noqa: E402


def _labels(ax):
    return [t.get_text() for t in ax.texts]


def test_the_2r_frames_are_named_and_coincident_ones_share_a_label():
    ax = draw_arm(sd.load_robot("planar_2r"), [np.pi / 6, np.pi / 3])
    assert _labels(ax) == ["{0,1}", "{2}", "{T}"]
    triads = [line for line in ax.lines if line.get_color() in ("r", "g")]
    assert len(triads) == 2 * 4 and all(line.get_zorder() > ax.lines[0].get_zorder() for line in triads)
    plt.close("all")


def test_a_robot_without_a_tool_frame_names_its_last_frame_as_the_tool_too():
    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    draw_arm(load_quietly("puma560"), [0.3, -0.5, 0.4, 0, 0.3, 0], ax=ax)
    assert _labels(ax) == ["{0,1}", "{2}", "{3}", "{4,5,6,T}"]
    assert len(draw_arm(sd.load_robot("planar_2r"), [0, 0], frames=False).texts) == 0
    plt.close("all")
