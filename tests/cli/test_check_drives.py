"""``spacedyn check`` shows each joint's friction and drive limits, with units, and says when there are none."""

from spacedyn.cli import main

ARM = """name: two_drives
gravity: earth
joints:
  - {type: revolute, a: 0, alpha: 0, d: 0, theta: 0, mass: 1, com: [0.1, 0, 0], inertia: {xx: 0.01, yy: 0.01, zz: 0.01},
     friction: {viscous: 0.05, coulomb: 0.1}, limits: {effort: 20, velocity: 2, lower: -3, upper: 3}}
  - {type: prismatic, a: 0.3, alpha: pi/2, d: 0, theta: 0, mass: 1, com: [0, 0, 0], limits: {acceleration: 4}}
"""


def test_friction_and_limits_are_printed_with_their_units(tmp_path, capsys, monkeypatch):
    (tmp_path / "arm.yaml").write_text(ARM)
    monkeypatch.chdir(tmp_path)
    assert main(["check", "arm.yaml", "--states", "10"]) == 0
    lines = capsys.readouterr().out.splitlines()
    start = lines.index("friction and drive limits ('-': not given; check-task reports such a joint without judging it)")
    header, _, first, second = lines[start + 1:start + 5]
    assert header.split() == ["joint", "viscous", "Coulomb", "effort", "velocity", "acceleration", "range"]
    assert first.split() == ["1", "0.05", "N", "m", "s/rad", "0.1", "N", "m", "20", "N", "m", "2", "rad/s", "-",
                             "[-3,", "3]", "rad"]
    assert second.split() == ["2", "0", "N", "s/m", "0", "N", "-", "-", "4", "m/s^2", "-"]


def test_a_file_without_friction_or_limits_says_so(capsys):
    assert main(["check", "planar_2r_point_masses", "--states", "10"]) == 0
    assert ("friction and drive limits: none in the file (no friction; check-task cannot judge the drives)"
            in capsys.readouterr().out)
