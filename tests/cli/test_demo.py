"""README's main job, `make demo`: it runs and shows the validation, the task it checks and the verdict."""

from spacedyn.cli import demo


def test_the_demo_shows_the_validation_the_closed_form_and_the_verdict(capsys):
    demo.main()
    out = capsys.readouterr().out
    assert "q = (0°, 0°)     -> [0.9800, 0.0000, 0.0000]" in out
    assert "G[2] = L2*g*m2*cos(q1 + q2)/2" in out
    assert "FEASIBLE under moon" in out and "heaviest payload" in out and "on earth: 2.216 kg" in out


def test_the_demo_states_the_task_before_its_verdict_and_each_heading_once(capsys):
    demo.main()
    out = capsys.readouterr().out
    task, verdict = out.index("The task:"), out.index("The verdict:")
    statement = out[task:verdict]
    # what the verdict is about, in the user's units: the motion, the payload, both gravities, every limit
    for text in ("from q = (0°, 0°) to (90°, 28.65°)", "the fastest within 1.5 rad/s and 3 rad/s^2", "1 kg",
                 "5 cm beyond the tool", "earth [0, -9.80665, 0] m/s^2", "moon [0, -1.62, 0] m/s^2",
                 "joint 1: 40 N m, 3 rad/s, 20 rad/s^2, -180° to 180°",
                 "joint 2: 20 N m, 3 rad/s, 20 rad/s^2, -180° to 180°"):
        assert text in statement, text
    assert "FEASIBLE" not in out[:verdict]
    # every heading (a line that is not indented and is not a table row) once; the motion's name once
    headings = [line for line in out.splitlines() if line and not line.startswith(" ") and line.endswith(":")]
    assert len(headings) == len(set(headings)), headings
    assert out.count("rest-to-rest quintic") == 1
