"""README's main job, `make demo`: it runs and shows the validation and the task verdict."""

from spacedyn.cli import demo


def test_the_demo_shows_the_validation_the_closed_form_and_the_verdict(capsys):
    demo.main()
    out = capsys.readouterr().out
    assert "q = (0°, 0°)     -> [0.9800, 0.0000, 0.0000]" in out
    assert "G[2] = L2*g*m2*cos(q1 + q2)/2" in out
    assert "FEASIBLE under moon" in out and "heaviest payload on earth:" in out
