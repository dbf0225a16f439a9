"""The ``base:`` field of robot files (a free-floating spacecraft): parsing, defaults and refusals.

Each bad case is a small robot file with one defect in (or about) its ``base:`` field. It is
written to a temporary file and loaded from there (the error must name that file) and given
as an in-memory mapping (the error must name ``<mapping>``); both must raise
:class:`spacedyn.RobotFileError` with the field path and a key word of the reason.
"""

from __future__ import annotations

import textwrap
import warnings

import pytest
import sympy as sp
import yaml

import spacedyn as sd
from spacedyn import RobotFileError, RobotFileWarning, load_robot

TEMPLATE = """\
name: floating_minimal
gravity: zero
joints:
  - {type: revolute, a: 0, alpha: 0, d: 0.2, theta: 0, mass: 2.0, com: [0.1, 0, 0],
     inertia: {xx: 0.01, yy: 0.02, zz: 0.02}}
base:
  type: free_floating
  mass: 100
  com: [0, 0, 0.05]
  inertia: {xx: 10, yy: 12, zz: 8, xy: 0.5}
  mount: {xyz: [0.5, 0, 0.5], rpy: [0, pi/2, 0]}
  momentum: {linear: [1, 0, 0], angular: [0, 0, 2]}
"""


def variant(old: str, new: str, text: str = TEMPLATE) -> str:
    """The template with one line (or fragment) replaced; fails loudly if ``old`` is not there."""
    assert text.count(old) == 1, old
    return text.replace(old, new)


# (id, file text, expected err.field, key word(s) of the reason)
BAD = [
    ("base-not-a-mapping", variant(TEMPLATE[TEMPLATE.index("base:"):], "base: free_floating\n"),
     "base", "mapping"),
    ("base-null", variant(TEMPLATE[TEMPLATE.index("base:"):], "base:\n"), "base", "mapping"),
    ("unknown-type", variant("type: free_floating", "type: free_flying"), "base.type", "did you mean 'free_floating'"),
    ("type-fixed", variant("type: free_floating", "type: fixed"), "base.type", "leave out"),
    ("missing-type", variant("  type: free_floating\n", ""), "base.type", "missing"),
    ("missing-mass", variant("  mass: 100\n", ""), "base.mass", "missing"),
    ("missing-com", variant("  com: [0, 0, 0.05]\n", ""), "base.com", "missing"),
    ("missing-inertia", variant("  inertia: {xx: 10, yy: 12, zz: 8, xy: 0.5}\n", ""), "base.inertia", "missing"),
    ("null-inertia", variant("inertia: {xx: 10, yy: 12, zz: 8, xy: 0.5}", "inertia:"), "base.inertia",
     "missing value"),
    ("unknown-field", variant("  momentum:", "  momentm:"), "base.momentm", "did you mean 'momentum'"),
    ("negative-mass", variant("mass: 100", "mass: -100"), "base.mass", "> 0"),
    ("zero-mass", variant("mass: 100", "mass: 0"), "base.mass", "> 0"),
    ("boolean-mass", variant("mass: 100", "mass: true"), "base.mass", "boolean"),
    ("infinite-mass", variant("mass: 100", "mass: .inf"), "base.mass", "finite"),
    ("com-two-components", variant("com: [0, 0, 0.05]", "com: [0, 0]"), "base.com", "list of 3"),
    ("com-unknown-name", variant("com: [0, 0, 0.05]", "com: [0, cy, 0.05]"), "base.com[1]", "unknown name 'cy'"),
    ("inertia-unknown-name", variant("xy: 0.5", "xy: Ixy"), "base.inertia.xy", "unknown name 'Ixy'"),
    ("inertia-unknown-key", variant("xy: 0.5", "ixy: 0.5"), "base.inertia.ixy", "unknown field"),
    ("inertia-missing-moment", variant("zz: 8, ", ""), "base.inertia.zz", "missing"),
    ("inertia-negative-moment", variant("yy: 12", "yy: -12"), "base.inertia.yy", "positive semi-definite"),
    ("inertia-not-psd", variant("xy: 0.5", "xy: 50"), "base.inertia", "positive semi-definite"),
    ("inertia-not-symmetric", variant("inertia: {xx: 10, yy: 12, zz: 8, xy: 0.5}",
                                      "inertia: [[10, 0.5, 0], [0, 12, 0], [0, 0, 8]]"),
     "base.inertia[0][1]", "symmetric"),
    ("mount-not-a-mapping", variant("mount: {xyz: [0.5, 0, 0.5], rpy: [0, pi/2, 0]}", "mount: [0.5, 0, 0.5]"),
     "base.mount", "mapping"),
    ("mount-unknown-key", variant("rpy: [0, pi/2, 0]", "ryp: [0, pi/2, 0]"), "base.mount.ryp",
     "did you mean 'rpy'"),
    ("mount-xyz-two", variant("xyz: [0.5, 0, 0.5]", "xyz: [0.5, 0]"), "base.mount.xyz", "list of 3"),
    ("mount-rpy-nan", variant("rpy: [0, pi/2, 0]", "rpy: [0, .nan, 0]"), "base.mount.rpy[1]", "finite"),
    ("mount-rpy-call", variant("rpy: [0, pi/2, 0]", "rpy: [0, \"open('x')\", 0]"), "base.mount.rpy[1]",
     "functions"),
    ("momentum-not-a-mapping", variant("momentum: {linear: [1, 0, 0], angular: [0, 0, 2]}", "momentum: 0"),
     "base.momentum", "mapping"),
    ("momentum-unknown-key", variant("angular: [0, 0, 2]", "angualr: [0, 0, 2]"), "base.momentum.angualr",
     "did you mean 'angular'"),
    ("momentum-text", variant("linear: [1, 0, 0]", "linear: [1, 0, zero]"), "base.momentum.linear[2]",
     "unknown name 'zero'"),
    ("momentum-division-by-zero", variant("angular: [0, 0, 2]", "angular: [0, 0, 2/0]"),
     "base.momentum.angular[2]", "division by zero"),
    ("gravity-not-zero", variant("gravity: zero", "gravity: earth"), "gravity", "free fall"),
    ("gravity-vector", variant("gravity: zero", "gravity: [0, 0, -1.62]"), "gravity", "free fall"),
]


@pytest.mark.parametrize("text, field, keyword", [c[1:] for c in BAD], ids=[c[0] for c in BAD])
def test_bad_base_file_is_refused_naming_the_field(tmp_path, text, field, keyword):
    path = tmp_path / "robot.yaml"
    path.write_text(text, encoding="utf-8")
    for source, label in ((str(path), str(path)), (yaml.safe_load(text), "<mapping>")):
        with pytest.raises(RobotFileError) as info:
            load_robot(source)
        err = info.value
        assert not isinstance(err, (KeyError, TypeError))
        assert err.source == label, str(err)
        assert err.field == field, str(err)
        keywords = keyword if isinstance(keyword, tuple) else (keyword,)
        assert any(k in err.reason for k in keywords), f"no {keyword!r} in {err.reason!r}"
        assert str(err) == f"{label}: {field}: {err.reason}"


def test_template_is_valid_and_read_exactly():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robot = load_robot(yaml.safe_load(TEMPLATE))
    base = robot.base
    assert isinstance(base, sd.Base) and base.type == "free_floating"
    assert float(base.mass) == 100 and tuple(float(c) for c in base.com) == (0, 0, 0.05)
    assert base.inertia == sp.ImmutableMatrix([[10, 0.5, 0], [0.5, 12, 0], [0, 0, 8]])
    assert base.mount_xyz == (0.5, 0, 0.5) and base.mount_rpy == (0, sp.pi / 2, 0)
    assert base.linear_momentum == (1, 0, 0) and base.angular_momentum == (0, 0, 2)


def test_mount_and_momentum_default_to_zero():
    text = variant("  mount: {xyz: [0.5, 0, 0.5], rpy: [0, pi/2, 0]}\n"
                   "  momentum: {linear: [1, 0, 0], angular: [0, 0, 2]}\n", "")
    robot = load_robot(yaml.safe_load(text))
    assert robot.base.mount_xyz == robot.base.mount_rpy == (0, 0, 0)
    assert robot.base.linear_momentum == robot.base.angular_momentum == (0, 0, 0)
    empty = load_robot(yaml.safe_load(variant("momentum: {linear: [1, 0, 0], angular: [0, 0, 2]}", "momentum: {}")))
    assert empty.base.linear_momentum == (0, 0, 0)


def test_fixed_base_robots_have_no_base():
    for name in sd.shipped_robots():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RobotFileWarning)
            robot = load_robot(name)
        assert (robot.base is not None) == name.endswith("_on_spacecraft"), name
    text = TEMPLATE[:TEMPLATE.index("base:")]
    assert load_robot(yaml.safe_load(text)).base is None


def test_base_fields_take_parameters_and_with_parameters_checks_them():
    text = textwrap.dedent("""\
        name: parametric
        parameters: {mb: 50, r: 0.5, g: 0}
        gravity: [0, 0, -g]
        joints:
          - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, mass: 1, com: [0, 0, 0]}
        base:
          type: free_floating
          mass: mb
          com: [0, 0, 0]
          inertia: {xx: 2*mb*r**2/5, yy: 2*mb*r**2/5, zz: 2*mb*r**2/5}
        """)
    robot = load_robot(yaml.safe_load(text))
    heavier = robot.with_parameters(mb=500)
    assert float(heavier.base.mass.xreplace(heavier.values)) == 500
    with pytest.raises(RobotFileError) as info:
        robot.with_parameters(mb=-1)
    assert info.value.field == "base.mass"
    with pytest.raises(RobotFileError) as info:
        robot.with_parameters(g=9.81)
    assert info.value.field == "gravity" and "free fall" in info.value.reason


def test_base_inertia_breaking_the_triangle_inequality_warns():
    text = variant("inertia: {xx: 10, yy: 12, zz: 8, xy: 0.5}", "inertia: {xx: 1, yy: 1, zz: 5}")
    with pytest.warns(RobotFileWarning, match="base.inertia"):
        robot = load_robot(yaml.safe_load(text))
    assert robot.base is not None


def test_shipped_spacecraft_file_loads():
    robot = load_robot("canadarm2_on_spacecraft")
    assert robot.dof == 7 and robot.base.type == "free_floating"
    assert robot.with_gravity("zero").base == robot.base
