"""Robot description files: malformed input is refused with a precise RobotFileError.

Every file in ``tests/bad_robots/`` holds one defect, described by its first-line
comment. The table ``BAD_FILES`` says which field the error must name and a key
word of the reason; one parametrized test checks each file, another the same
content given as an in-memory mapping.
"""

from __future__ import annotations

import builtins
import json
import math
import os
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
import sympy
import yaml

import spacedyn
from spacedyn import RobotFileError, RobotFileWarning, load_robot
from spacedyn.core.errors import human_field

REPO = Path(__file__).resolve().parents[2]
BAD_DIR = Path(__file__).resolve().parent.parent / "bad_robots"

# (file in tests/bad_robots, expected err.field, key word(s) of the reason; a tuple means any of them)
BAD_FILES = [
    # whole-file problems
    ("yaml_syntax_error.yaml", "", "YAML syntax error"),
    ("duplicate_key.yaml", "", "duplicate key"),
    ("top_level_list.yaml", "", "mapping"),
    ("empty_document.yaml", "", "mapping"),
    ("unhashable_key.yaml", "", "key"),
    ("huge_integer_literal.yaml", "", "integer"),
    # top-level fields
    ("unknown_top_field.yaml", "gravty", "did you mean 'gravity'"),
    ("missing_name.yaml", "name", "missing"),
    ("missing_joints.yaml", "joints", "missing"),
    ("missing_gravity.yaml", "gravity", "missing"),
    ("empty_joints.yaml", "joints", "non-empty"),
    ("joints_not_a_list.yaml", "joints", "list"),
    ("name_not_text.yaml", "name", "string"),
    # joint fields
    ("unknown_joint_field.yaml", "joints[1].frictoin", "did you mean 'friction'"),
    ("missing_joint_mass.yaml", "joints[0].mass", "missing"),
    ("missing_joint_type.yaml", "joints[0].type", "missing"),
    ("unknown_joint_type.yaml", "joints[0].type", "did you mean 'revolute'"),
    ("joint_not_a_mapping.yaml", "joints[0]", "mapping"),
    ("com_two_components.yaml", "joints[0].com", "list of 3"),
    ("dh_value_is_list.yaml", "joints[0].a", "number or an expression"),
    ("mass_is_boolean.yaml", "joints[0].mass", "boolean"),
    # expressions
    ("unknown_parameter_name.yaml", "joints[1].a", "unknown name 'L3'"),
    ("expr_dunder_import.yaml", "joints[0].a", "functions"),
    ("expr_attribute.yaml", "joints[0].a", "not allowed"),
    ("expr_open_call.yaml", "joints[0].d", "functions"),
    ("expr_subscript.yaml", "joints[0].a", "not allowed"),
    ("expr_lambda.yaml", "joints[0].theta", "not allowed"),
    ("limit_in_degrees.yaml", "joints[0].limits.lower", "170*pi/180"),
    ("expr_string_literal.yaml", "joints[0].alpha", "not a number"),
    ("expr_huge_power.yaml", "joints[0].a", "exponent"),
    ("expr_nested_power.yaml", "joints[0].a", ("exponent", "large", "finite")),
    ("division_by_zero.yaml", "joints[0].d", "division by zero"),
    ("sqrt_of_negative.yaml", "joints[0].a", "real"),
    # non-finite numbers
    ("nan_value.yaml", "joints[0].theta", "finite"),
    ("inf_value.yaml", "joints[0].mass", "finite"),
    ("overflow_value.yaml", "joints[0].d", "finite"),
    # physics
    ("negative_mass.yaml", "joints[0].mass", ">= 0"),
    ("negative_mass_expression.yaml", "joints[1].mass", ">= 0"),
    ("negative_viscous_friction.yaml", "joints[0].friction.viscous", ">= 0"),
    ("negative_coulomb_friction.yaml", "joints[1].friction.coulomb", ">= 0"),
    ("unknown_friction_key.yaml", "joints[0].friction.viscus", "did you mean 'viscous'"),
    ("inertia_not_psd.yaml", "joints[0].inertia", "positive semi-definite"),
    ("inertia_negative_moment.yaml", "joints[0].inertia.xx", "positive semi-definite"),
    ("inertia_not_symmetric.yaml", "joints[0].inertia[0][1]", "symmetric"),
    ("inertia_unknown_key.yaml", "joints[0].inertia.ixy", "unknown field"),
    ("inertia_missing_moment.yaml", "joints[0].inertia.zz", "missing"),
    # gravity
    ("gravity_unknown_preset.yaml", "gravity.preset", "unknown gravity preset 'jupiter'"),
    ("gravity_unknown_preset_word.yaml", "gravity", "unknown gravity preset 'jupiter'"),
    ("gravity_zero_direction.yaml", "gravity.direction", "zero"),
    ("gravity_two_components.yaml", "gravity", "list of 3"),
    # parameters
    ("parameter_reserved_q1.yaml", "parameters.q1", "reserved"),
    ("parameter_reserved_pi.yaml", "parameters.pi", "reserved"),
    ("parameter_keyword.yaml", "parameters.lambda", "identifier"),
    ("parameter_of_parameter.yaml", "parameters.L2", ("other parameter", "must be a number")),
    ("parameter_text_value.yaml", "parameters.L1", "unknown name"),
    ("parameter_not_finite.yaml", "parameters.L1", "finite"),
    ("parameter_not_real.yaml", "parameters.L1", "real"),
    ("parameters_not_mapping.yaml", "parameters", "mapping"),
    # tool
    ("tool_unknown_field.yaml", "tool.alpah", "did you mean 'alpha'"),
    ("tool_bad_expression.yaml", "tool.a", "functions"),
    # hostile or careless input: bounded time, memory and message length
    ("alias_bomb_joint_type.yaml", "joints[0].type", "not a name"),
    ("alias_bomb_gravity_preset.yaml", "gravity.preset", "not a name"),
    ("alias_bomb_base_type.yaml", "base.type", "not a name"),
    ("alias_bomb_name.yaml", "name", "string"),
    ("long_unknown_key.yaml", "joints[0]." + "k" * 57 + "...", "unknown field"),
    ("too_many_joints.yaml", "joints", "at most 100"),
    ("name_with_newline.yaml", "name", "U+000A"),
    ("name_with_bidi_override.yaml", "name", "U+202E"),
    ("name_too_long.yaml", "name", "at most 100"),
    ("mass_1e300.yaml", "joints[0].mass", "beyond the accepted range"),
    ("com_1e300_parameter.yaml", "parameters.c", "beyond the accepted range"),
    ("com_huge_expression.yaml", "joints[0].com[1]", ("beyond the accepted range", "too large")),
    ("parameter_nfkc_collision.yaml", "parameters.\uff4d1", "same name"),
    ("division_by_roundoff_zero.yaml", "joints[0].a", "division by zero"),
]

# YAML-level errors must carry the line of the problem.
LINES = {"yaml_syntax_error.yaml": 4, "duplicate_key.yaml": 12}

# Files that may take unbounded time if the library is wrong: loaded in a child process with a timeout.
HANG_RISK = {"expr_nested_power.yaml", "alias_bomb_joint_type.yaml", "alias_bomb_gravity_preset.yaml",
             "alias_bomb_base_type.yaml", "alias_bomb_name.yaml", "too_many_joints.yaml"}
TIMEOUT_S = 20

_CHILD = """
import json, sys
import spacedyn
try:
    spacedyn.load_robot(sys.argv[1])
except Exception as err:
    print(json.dumps({"type": type(err).__name__, "rfe": isinstance(err, spacedyn.RobotFileError),
                      "source": getattr(err, "source", None), "field": getattr(err, "field", None),
                      "reason": getattr(err, "reason", None), "message": str(err)}))
else:
    print(json.dumps({"type": None}))
"""


def _keywords(keyword):
    return keyword if isinstance(keyword, tuple) else (keyword,)


def _raised(load, *args):
    """The exception ``load(*args)`` raises (fails the test if it returns)."""
    try:
        robot = load(*args)
    except Exception as exc:  # noqa: BLE001  (the type is what the tests check)
        return exc
    pytest.fail(f"accepted, gave {robot.name!r} with parameters {dict(robot.parameters)}")


def _check_error(err, source, field, keyword, line=None):
    assert isinstance(err, RobotFileError), f"expected RobotFileError, got {type(err).__name__}: {err}"
    assert not isinstance(err, (KeyError, TypeError)), type(err).__mro__
    assert err.source == source, str(err)
    assert err.field == field, str(err)
    assert any(k in err.reason for k in _keywords(keyword)), f"no {keyword!r} in reason {err.reason!r}"
    where = source if err.line is None else f"{source}, line {err.line}"
    human = human_field(field)  # joints[1] (joint 2).mass: the joint counted as people count it
    assert str(err) == (f"{where}: {human}: {err.reason}" if field else f"{where}: {err.reason}")
    assert "(joint " in str(err) or not field.startswith("joints[")
    if line is not None:
        assert err.line == line, str(err)
    # A message names what is wrong; it never echoes a huge value whole (a field may hold an alias bomb).
    assert len(err.reason) <= 300 and "\n" not in str(err), str(err)[:1000]


def _load_in_child(path: Path) -> dict:
    env = dict(os.environ, PYTHONPATH=str(REPO))
    try:
        done = subprocess.run([sys.executable, "-c", _CHILD, str(path)], capture_output=True, text=True,
                              timeout=TIMEOUT_S, cwd=REPO, env=env)
    except subprocess.TimeoutExpired:
        pytest.fail(f"load_robot({path.name}) did not return within {TIMEOUT_S} s")
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def _minimal(**joint):
    """A valid one-joint description as a mapping; keyword arguments override joint fields."""
    base = {"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0, "mass": 1.0, "com": [0, 0, 0]}
    base.update(joint)
    return {"name": "minimal", "gravity": [0, 0, -9.81], "joints": [base]}


# ---------------------------------------------------------------------------------------- bad files

def test_every_bad_file_is_in_the_table_and_says_what_is_wrong():
    on_disk = sorted(p.name for p in BAD_DIR.glob("*.yaml"))
    listed = [name for name, _, _ in BAD_FILES]
    assert len(listed) == len(set(listed))
    assert sorted(listed) == on_disk
    assert len(on_disk) >= 25
    for name in on_disk:
        first = (BAD_DIR / name).read_text(encoding="utf-8").splitlines()[0]
        assert first.startswith("# ") and len(first) > 10, name


@pytest.mark.parametrize("name, field, keyword", BAD_FILES, ids=[c[0] for c in BAD_FILES])
def test_bad_file_is_refused_naming_the_field(name, field, keyword):
    path = BAD_DIR / name
    if name in HANG_RISK:
        got = _load_in_child(path)
        assert got["rfe"] and got["type"] == "RobotFileError", got
        assert got["source"] == str(path) and got["field"] == field, got
        assert any(k in got["reason"] for k in _keywords(keyword)), got
        assert len(got["reason"]) <= 300, got["reason"][:1000]
        return
    err = _raised(load_robot, str(path))
    _check_error(err, str(path), field, keyword, LINES.get(name))


def test_minimal_template_is_valid():
    """The bad files are this description with one defect each; the template itself loads."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robot = load_robot(_minimal())
    assert robot.dof == 1 and robot.name == "minimal"


# --------------------------------------------------------------------------------- in-memory mappings

MAPPING_CASES = [c for c in BAD_FILES if c[1] and c[0] not in HANG_RISK]


@pytest.mark.parametrize("name, field, keyword", MAPPING_CASES, ids=[c[0] for c in MAPPING_CASES])
def test_bad_mapping_is_refused_naming_the_field(name, field, keyword):
    data = yaml.safe_load((BAD_DIR / name).read_text(encoding="utf-8"))
    err = _raised(load_robot, data)
    _check_error(err, "<mapping>", field, keyword)


@pytest.mark.parametrize("data, field, keyword", [
    (_minimal(mass=float("nan")), "joints[0].mass", "finite"),
    (_minimal(com=(0.0, math.inf, 0.0)), "joints[0].com[1]", "finite"),
    (_minimal(a="open('x')"), "joints[0].a", "functions"),
    (_minimal(inertia=[[1, 0, 0], [0, 1, 0], [0.2, 0, 1]]), "joints[0].inertia[0][2]", "symmetric"),
    ({**_minimal(), "gravity": {"preset": "earth", "direction": [0, 0, 0]}}, "gravity.direction", "zero"),
    ({**_minimal(), "tool": {"a": 0.1, "length": 1}}, "tool.length", "unknown field"),
], ids=["nan-mass", "inf-com", "open-call", "asymmetric-inertia", "zero-direction", "tool-field"])
def test_python_only_mapping_values_are_refused(data, field, keyword):
    err = _raised(load_robot, data)
    _check_error(err, "<mapping>", field, keyword)


def test_mapping_is_not_modified():
    data = _minimal(mass=-1)
    before = repr(data)
    _raised(load_robot, data)
    assert repr(data) == before


# ------------------------------------------------------------------------------ missing files, names

def test_missing_file_names_it(tmp_path):
    path = tmp_path / "no_such_robot.yaml"
    err = _raised(load_robot, str(path))
    assert isinstance(err, RobotFileError)
    assert err.source == str(path) and err.field == ""
    assert "no_such_robot.yaml" in str(err) and "cannot read" in err.reason


def test_unknown_shipped_name_names_it(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    err = _raised(load_robot, "puma5600")
    assert isinstance(err, RobotFileError)
    assert err.source == "puma5600" and err.field == ""
    assert "puma5600" in str(err) and "shipped" in err.reason
    assert "puma560" in err.reason  # the list of shipped robots helps the user


def test_shipped_name_resolves_from_any_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert load_robot("planar_2r").dof == 2


# ------------------------------------------------------------------------------------------- warnings

def test_triangle_inequality_inertia_warns_and_loads():
    data = _minimal(inertia={"xx": 0.1, "yy": 0.1, "zz": 1.0})
    with pytest.warns(RobotFileWarning, match="triangle") as record:
        robot = load_robot(data)
    assert any("joints[0] (joint 1).inertia" in str(w.message) for w in record)
    assert robot.dof == 1
    assert float(robot.links[0].inertia[2, 2]) == 1.0


def test_puma_link_1_with_only_izz_warns():
    with pytest.warns(RobotFileWarning, match=r"joints\[0\] \(joint 1\).inertia"):
        robot = load_robot("puma560")
    assert robot.dof == 6


@pytest.mark.parametrize("inertia", [None, {"xx": 0, "yy": 0, "zz": 0}], ids=["no-inertia", "zero-inertia"])
def test_mass_zero_loads_without_warning(tmp_path, inertia):
    data = _minimal(mass=0)
    if inertia is not None:
        data["joints"][0]["inertia"] = inertia
    path = tmp_path / "massless.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for source in (data, str(path)):
            robot = load_robot(source)
            assert float(robot.links[0].mass) == 0.0


# ------------------------------------------------------------------------------------ shipped robots

SHIPPED = spacedyn.shipped_robots()


def test_shipped_robots_are_listed():
    assert {"planar_2r", "puma560"} <= set(SHIPPED)
    assert SHIPPED == sorted(p.stem for p in spacedyn.ROBOTS_DIR.glob("*.yaml"))


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_robot_loads_with_its_dof_and_shows_every_joint(name):
    path = spacedyn.ROBOTS_DIR / f"{name}.yaml"
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RobotFileWarning)  # e.g. PUMA link 1 (only Izz)
        robot = load_robot(name)
    assert robot.name == data["name"]
    assert robot.dof == len(data["joints"])
    assert robot.joint_types == tuple(j["type"] for j in data["joints"])

    text = repr(robot)
    rows = [line.split() for line in text.splitlines()]
    for i, kind in enumerate(robot.joint_types, start=1):
        assert sum(1 for r in rows if r[:2] == [str(i), kind]) == 1, (i, kind, text)
    html = robot._repr_html_()
    for i, kind in enumerate(robot.joint_types, start=1):
        assert f"<tr><td>{i}</td><td>{kind}</td>" in html, (i, kind)
    n_rows = robot.dof + (robot.tool is not None) + (robot.base is not None)
    assert html.count("<tr><td>") == n_rows
    if robot.tool is not None:
        assert any(r[:2] == ["T", "fixed"] for r in rows)
    if robot.base is not None:
        assert any(r[:2] == ["B", "free_floating"] for r in rows)


# ---------------------------------------------------------------------------------------- parameters

@pytest.fixture
def planar():
    return load_robot("planar_2r")


def _tool_position(robot):
    return np.asarray(spacedyn.forward_kinematics(robot, [0.0, 0.0]), dtype=float)[:3, 3]


def test_with_parameters_changes_results(planar):
    np.testing.assert_allclose(_tool_position(planar), [0.98, 0, 0], atol=1e-12)
    longer = planar.with_parameters(L1=1.0)
    np.testing.assert_allclose(_tool_position(longer), [1.48, 0, 0], atol=1e-12)
    assert longer.parameters["L1"] == 1.0
    np.testing.assert_allclose(_tool_position(planar), [0.98, 0, 0], atol=1e-12)


@pytest.mark.parametrize("values, fields, keyword", [
    ({"L9": 1.0}, {"parameters.L9"}, "unknown"),
    ({"l1": 1.0}, {"parameters.l1"}, "L1"),
    ({"L1": "1.0"}, {"parameters.L1"}, "number"),
    ({"L1": True}, {"parameters.L1"}, "number"),
    ({"L1": float("nan")}, {"parameters.L1"}, "finite"),
    ({"g": math.inf}, {"parameters.g"}, "finite"),
    ({"L1": 10 ** 400}, {"parameters.L1"}, "finite"),
    ({"m1": -1}, {"parameters.m1", "joints[0].mass"}, ">= 0"),
    ({"m2": -0.5}, {"parameters.m2", "joints[1].mass"}, ">= 0"),
], ids=["unknown", "case-typo", "string", "bool", "nan", "inf", "huge-int", "m1-negative", "m2-negative"])
def test_with_parameters_refuses_bad_values(planar, values, fields, keyword):
    before = dict(planar.parameters)
    err = _raised(lambda: planar.with_parameters(**values))
    assert isinstance(err, RobotFileError), f"{type(err).__name__}: {err}"
    assert not isinstance(err, (KeyError, TypeError))
    assert err.source == planar.origin
    assert err.field in fields, str(err)
    assert keyword in err.reason, str(err)
    assert dict(planar.parameters) == before
    np.testing.assert_allclose(_tool_position(planar), [0.98, 0, 0], atol=1e-12)


def test_with_parameters_leaves_original_unchanged(planar):
    before = dict(planar.parameters)
    _tool_position(planar)  # fill the cached chain first
    heavier = planar.with_parameters(m1=3.0, L2=0.2)
    assert dict(planar.parameters) == before
    assert heavier.parameters == {**before, "m1": 3.0, "L2": 0.2}
    np.testing.assert_allclose(_tool_position(planar), [0.98, 0, 0], atol=1e-12)
    np.testing.assert_allclose(_tool_position(heavier), [0.7, 0, 0], atol=1e-12)


# --------------------------------------------------------------------------------------------- no eval

def test_expressions_are_never_evaluated_with_eval(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError(f"eval/exec called with {args[:1]!r}")

    real_sympify = sympy.sympify

    def sympify_no_text(value, *args, **kwargs):
        if isinstance(value, str):
            raise AssertionError(f"sympify called on text {value!r}")
        return real_sympify(value, *args, **kwargs)

    monkeypatch.setattr(builtins, "eval", refuse)
    monkeypatch.setattr(builtins, "exec", refuse)
    monkeypatch.setattr(sympy, "sympify", sympify_no_text)
    robot = load_robot(str(REPO / "robots" / "planar_2r.yaml"))
    assert robot.dof == 2 and robot.parameters["L1"] == 0.5
    assert str(robot.links[0].com[0]) == "L1/2"
    err = _raised(load_robot, str(BAD_DIR / "expr_dunder_import.yaml"))
    assert isinstance(err, RobotFileError)


# ------------------------------------------------------------------------------------ nothing written

def test_loading_bad_files_writes_nothing(tmp_path, monkeypatch):
    copies = tmp_path / "bad_robots"
    shutil.copytree(BAD_DIR, copies)
    workdir = tmp_path / "cwd"
    workdir.mkdir()
    monkeypatch.chdir(workdir)

    def listing(folder):
        return sorted((p.relative_to(folder).as_posix(), p.stat().st_size, p.stat().st_mtime_ns)
                      for p in folder.rglob("*"))

    originals, before = listing(BAD_DIR), listing(copies)
    for name, _, _ in BAD_FILES:
        if name in HANG_RISK:
            continue
        try:
            load_robot(str(copies / name))
        except Exception:  # noqa: BLE001  (only side effects matter here)
            pass
    assert listing(copies) == before
    assert listing(BAD_DIR) == originals
    assert list(workdir.iterdir()) == []


# -------------------------------------------------------------------------------------- gravity edges

def test_huge_gravity_direction_is_not_a_crash():
    """A direction vector is normalised; a large one must load or be refused cleanly, never overflow."""
    data = {**_minimal(), "gravity": {"preset": "earth", "direction": [1e308, 1e308, 0]}}
    try:
        robot = load_robot(data)
    except RobotFileError as err:
        assert err.field == "gravity.direction"
    else:
        g = [float(c) for c in robot.gravity]
        np.testing.assert_allclose(g, [9.80665 / math.sqrt(2)] * 2 + [0], rtol=1e-12)


def test_gravity_stays_the_files_expressions_and_gravity_vector_is_its_value_in_m_per_s2():
    import sympy as sp

    arm = load_robot(str(REPO / "robots" / "planar_2r.yaml"))
    g = arm.symbols["g"]
    assert tuple(arm.gravity) == (0, -g, 0)                      # the field: expressions in the parameters
    for robot, expected in ((arm, [0, -9.81, 0]), (arm.symbolic(), [0, -9.81, 0]),
                            (arm.with_gravity("moon"), [0, -1.62, 0]), (arm.with_parameters(g=3.7), [0, -3.7, 0])):
        vector = robot.gravity_vector
        assert isinstance(vector, np.ndarray) and vector.dtype == float and vector.shape == (3,)
        np.testing.assert_allclose(vector, expected, rtol=1e-15)
        assert all(isinstance(x, sp.Basic) for x in robot.gravity)
    assert arm.gravity_vector is not arm.gravity_vector          # a new array: editing it changes nothing


def _corke_standard_dh_puma(q):
    """Poses of frames 1..6 of the toolbox's standard-DH PUMA 560 (mdl_puma560.m: d, a, alpha per joint)."""
    rows = [(0, 0, np.pi / 2), (0, 0.4318, 0), (0.15005, 0.0203, -np.pi / 2), (0.4318, 0, np.pi / 2),
            (0, 0, -np.pi / 2), (0, 0, 0)]
    T, out = np.eye(4), []
    for (d, a, alpha), theta in zip(rows, q):
        ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
        T = T @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d],
                          [0, 0, 0, 1]])
        out.append(T)
    return out


def test_the_puma_joint_ranges_are_the_toolboxs_converted_to_this_files_joint_zeros():
    """robots/puma560.yaml: Corke's qlim (standard DH) shifted by the offsets that put both models' joint
    axes and wrist centre in the same place; the file's own poses lie inside the ranges."""
    from support.robots import load_quietly

    puma = load_quietly("puma560")
    degrees = [tuple(round(math.degrees(float(puma.evaluate(getattr(lim, key)))), 9) for key in ("lower", "upper"))
               for lim in puma.limits]
    assert degrees == [(-160, 160), (-225, 45), (-45, 225), (-110, 170), (-100, 100), (-266, 266)]
    assert all(lim.effort is None and lim.velocity is None for lim in puma.limits)    # no source for them
    offset = np.radians([180, 180, 180, 0, 0, 0])
    for q in np.random.default_rng(3).uniform(-np.pi, np.pi, (10, 6)):
        ours = spacedyn.frame_poses(puma, q)               # {0}, {1}, ..., {6}, {T}
        theirs = [np.eye(4)] + _corke_standard_dh_puma(q + offset)
        for i in range(1, 7):                          # axis i: z of {i} here, z of frame i-1 there
            np.testing.assert_allclose(theirs[i - 1][:3, 2], np.asarray(ours[i])[:3, 2], atol=1e-12)
            gap = theirs[i - 1][:3, 3] - np.asarray(ours[i])[:3, 3]
            axis = np.asarray(ours[i])[:3, 2]
            assert np.linalg.norm(gap - gap.dot(axis) * axis) < 1.4e-3          # the same line (d4: 1.3 mm)
    lower, upper = (np.radians([d[k] for d in degrees]) for k in (0, 1))
    for pose in ([0, 0, 0, 0, 0, 0], [0, -90, 90, 0, 0, 0], [0, 0, 90, 0, 0, 0]):   # zero, arm up, stretched
        assert ((lower <= np.radians(pose)) & (np.radians(pose) <= upper)).all(), pose
