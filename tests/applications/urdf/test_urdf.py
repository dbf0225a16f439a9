"""From URDF: real arms and random chains give the dynamics Pinocchio gives for the same URDF; the fixed
base's mount; hostile URDFs get a clear error."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import yaml
from support.urdf import (
    ROBOTS,
    assert_same,
    pinocchio_chain,
    pinocchio_quantities,
    random_urdf_chain,
    spacedyn_quantities,
    states,
)

import spacedyn as sd
from spacedyn import RobotFileError, RobotFileWarning
from spacedyn.applications.urdf.frames import rot_z
from spacedyn.cli import main
from spacedyn.model.save import robot_to_yaml, same_robot, written
from spacedyn.reference import pinocchio_reference

# the URDFs' own suspicious inertias and a random chain's vertical axes are warned about, as in robot files
pytestmark = pytest.mark.filterwarnings("ignore::spacedyn.RobotFileWarning")

ARMS = [  # (URDF, tip link or None for the default, joints)
    ("ur_description/urdf/ur5_robot.urdf", None, 6),
    ("ur_description/urdf/ur5_robot.urdf", "tool0", 6),
    ("panda_description/urdf/panda.urdf", "panda_hand_tcp", 7),
    ("kinova_description/robots/kinova.urdf", "j2s6s200_end_effector", 6),
]


@pytest.mark.parametrize("path, tip, dof", ARMS, ids=[f"{p.split('/')[-1]}-{t}" for p, t, _ in ARMS])
def test_real_arm_matches_pinocchio(path, tip, dof):
    text = (ROBOTS / path).read_text()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RobotFileWarning)  # the Panda's fingers are frozen, and said so
        robot = sd.from_urdf(str(ROBOTS / path), tip_link=tip)
    assert robot.dof == dof
    tip_name = robot.source.split("tip_link ")[1].split(" ")[0]
    model, frame = pinocchio_chain(text, robot, tip_name)
    rng = np.random.default_rng(dof)
    for q, qd, qdd in states(robot, rng):
        assert_same(spacedyn_quantities(robot, q, qd, qdd), pinocchio_quantities(model, frame, q, qd, qdd),
                    what=path)


def test_panda_fingers_are_frozen_and_said_so():
    with pytest.warns(RobotFileWarning, match="panda_finger_joint1"):
        sd.from_urdf(str(ROBOTS / "panda_description/urdf/panda.urdf"), tip_link="panda_link8")


def test_ur5_keeps_names_limits_and_cites_the_urdf(tmp_path):
    path = ROBOTS / "ur_description/urdf/ur5_robot.urdf"
    robot = sd.from_urdf(str(path), tip_link="tool0")
    assert [link.joint_name for link in robot.links][:2] == ["shoulder_pan_joint", "shoulder_lift_joint"]
    assert robot.links[0].link_name == "shoulder_link"
    limits = robot.links[0].limits
    assert float(limits.effort) == 150.0 and float(limits.velocity) == 3.15
    assert float(limits.lower) == pytest.approx(-6.28318530718) and float(limits.upper) == pytest.approx(6.28318530718)
    assert str(path) in robot.source and "tool0" in robot.source
    assert robot.mount is not None and float(robot.evaluate(robot.mount.xyz[2])) == pytest.approx(0.089159)
    saved = sd.save_robot(robot, tmp_path / "ur5.yaml")
    back = sd.load_robot(saved)
    assert same_robot(written(robot), back)
    assert back.links[5].joint_name == "wrist_3_joint"


def test_import_urdf_command_writes_the_robot_file(tmp_path, capsys):
    path = ROBOTS / "ur_description/urdf/ur5_robot.urdf"
    out = tmp_path / "ur5.yaml"
    assert main(["import-urdf", str(path), "--tip-link", "tool0", "-o", str(out)]) == 0
    data = yaml.safe_load(out.read_text())
    assert str(path) in data["source"] and data["base"]["type"] == "fixed"
    assert data["joints"][2]["name"] == "elbow_joint"
    assert main(["import-urdf", str(ROBOTS / "panda_description/urdf/panda.urdf"), "-o", str(tmp_path / "p.yaml")]) == 1
    err = capsys.readouterr().err
    assert "tip_link" in err and "panda_hand_tcp" in err and not (tmp_path / "p.yaml").exists()


CASES = ["parallel", "opposite", "same", "intersect", "minus_z", "skew"] + ["mixed"] * 6


@pytest.mark.parametrize("k, case", list(enumerate(CASES)), ids=[f"{c}{k}" for k, c in enumerate(CASES)])
def test_random_urdf_chain_matches_pinocchio(k, case):
    rng = np.random.default_rng(100 + k)
    text = random_urdf_chain(rng, int(rng.integers(1, 7)) if case == "mixed" else 4, case)
    robot = sd.from_urdf(text, tip_link="tip")
    model, frame = pinocchio_chain(text, robot, "tip")
    for q, qd, qdd in states(robot, rng, 2):
        assert_same(spacedyn_quantities(robot, q, qd, qdd), pinocchio_quantities(model, frame, q, qd, qdd), what=case)
    # and the robot file holds it exactly
    back = sd.load_robot(yaml.safe_load(robot_to_yaml(robot)))
    assert same_robot(written(robot), back)


def test_axis_along_minus_z_keeps_the_joint_sign():
    """A joint turning about -z of its child: the DH frame is flipped, q keeps the URDF's sign."""
    text = """<robot name="flip"><link name="b"/><link name="l1"><inertial><origin xyz="0.3 0 0"/><mass value="1"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
      <joint name="j1" type="revolute"><parent link="b"/><child link="l1"/><axis xyz="0 0 -1"/>
      <limit effort="5" velocity="1" lower="-1" upper="1"/></joint></robot>"""
    robot = sd.from_urdf(text, gravity=[0, -9.81, 0])
    assert robot.mount is not None  # {0} is flipped about x in the world
    tip = sd.forward_kinematics(robot, [0.5])
    assert np.allclose(tip[:3, :3], rot_z(-0.5))  # the tip link turned by -q about z
    # the com at (0.3 cos q, -0.3 sin q): gravity -y pulls with torque m g x about the -z axis
    assert sd.gravity_torques(robot, [0.5])[0] == pytest.approx(-1 * 9.81 * 0.3 * np.cos(0.5))


# --- the fixed base's mount ----------------------------------------------------------------------

def _mounted(mount, gravity=(0.4, -1.0, -9.81)):
    data = sd.robot_to_mapping(sd.load_robot("stanford_arm"))
    data["base"] = {"type": "fixed", "mount": mount}
    data["gravity"] = list(gravity)
    return data


def test_mount_matches_pinocchio_and_round_trips(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RobotFileWarning)
        robot = sd.load_robot(_mounted({"xyz": [0.3, -0.2, 0.5], "rpy": ["pi/2", -0.7, 1.1]}))
    ref = pinocchio_reference(robot)
    rng = np.random.default_rng(3)
    for q, qd, qdd in states(robot, rng):
        w = rng.normal(size=6)
        assert np.allclose(sd.inverse_dynamics(robot, q, qd, qdd, w), ref.inverse_dynamics(q, qd, qdd, w), atol=1e-9)
        assert np.allclose(sd.gravity_torques(robot, q), ref.gravity_torques(q), atol=1e-9)
        assert np.allclose(sd.forward_kinematics(robot, q), ref.forward_kinematics(q), atol=1e-12)
        assert np.allclose(sd.jacobian(robot, q), ref.jacobian(q), atol=1e-12)
    assert np.allclose(sd.frame_poses(robot, np.zeros(robot.dof))[0][:3, 3], [0.3, -0.2, 0.5])
    path = sd.save_robot(robot, tmp_path / "mounted.yaml")
    assert "type: fixed" in path.read_text()
    assert same_robot(written(robot), sd.load_robot(path))


def test_mount_reaches_generated_code(tmp_path):
    import importlib.util

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RobotFileWarning)
        robot = sd.load_robot(_mounted({"xyz": [1, 2, 3], "rpy": [0.3, 0.2, 0.1]}))
    files = sd.generate(robot, "python").write(tmp_path)
    spec = importlib.util.spec_from_file_location("mounted_dynamics", files[0])
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    q = np.array([0.1, -0.4, 0.3, 0.2, 0.5, -0.6])
    assert np.allclose(module.pose(q), sd.forward_kinematics(robot, q), atol=1e-12)
    assert np.allclose(module.G(q), sd.gravity_torques(robot, q), atol=1e-12)
    assert "world frame" in files[0].read_text()


def test_no_mount_is_the_old_robot():
    plain = sd.load_robot("puma560")
    data = sd.robot_to_mapping(plain)
    data["base"] = {"type": "fixed"}
    same = sd.load_robot(data)
    assert same.mount is None and same_robot(written(plain), written(same))


@pytest.mark.parametrize("base, field, words", [
    ({"type": "fixed", "mount": {"xyz": [0, 0]}}, "base.mount.xyz", "3 numbers"),
    ({"type": "fixed", "mount": {"xzy": [0, 0, 0]}}, "base.mount.xzy", "did you mean"),
    ({"type": "fixed", "mount": {"rpy": [0, 0, "nope"]}}, "base.mount.rpy[2]", "unknown name"),
    ({"type": "fixed", "mass": 3}, "base.type", "only `mount"),
])
def test_bad_mount_names_the_field(base, field, words):
    data = sd.robot_to_mapping(sd.load_robot("planar_2r"))
    data["base"] = base
    with pytest.raises(RobotFileError) as info:
        sd.load_robot(data)
    assert info.value.field == field and words in info.value.reason


# --- bad and hostile URDFs ---------------------------------------------------------------------------

GOOD = """<robot name="r"><link name="b"/><link name="l1"/>
<joint name="j1" type="revolute"><parent link="b"/><child link="l1"/><axis xyz="0 0 1"/></joint></robot>"""

BAD = [
    ("billion-laughs", '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaa"><!ENTITY b "&a;&a;&a;">]>'
                       '<robot name="&b;"/>', "", "DOCTYPE"),
    ("external-entity", '<!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]><robot name="&x;"/>', "", "DOCTYPE"),
    ("not-xml", "<robot><link name='a'></robot>", "", "malformed XML"),
    ("not-robot", "<sdf/>", "sdf", "<robot>"),
    ("no-link-name", "<robot><link/></robot>", "link.name", "missing"),
    ("bad-number", GOOD.replace('xyz="0 0 1"', 'xyz="0 0 one"'), "joint[name=j1].axis.xyz", "numbers"),
    ("nan", GOOD.replace('xyz="0 0 1"', 'xyz="0 0 nan"'), "joint[name=j1].axis.xyz", "finite"),
    ("two-numbers", GOOD.replace('xyz="0 0 1"', 'xyz="0 1"'), "joint[name=j1].axis.xyz", "3 numbers"),
    ("zero-axis", GOOD.replace('xyz="0 0 1"', 'xyz="0 0 0"'), "joint[name=j1].axis.xyz", "zero vector"),
    ("unknown-type", GOOD.replace('type="revolute"', 'type="hinge"'), "joint[name=j1].type", "unknown joint type"),
    ("unknown-link", GOOD.replace('child link="l1"', 'child link="l9"'), "joint[name=j1].child.link", "no link"),
    ("two-parents", GOOD.replace("</robot>", '<joint name="j2" type="fixed"><parent link="b"/><child link="l1"/>'
                                             "</joint></robot>"), "joint[name=j2].child.link", "tree"),
    ("loop", "<robot><link name='a'/><link name='b'/><joint name='j' type='fixed'><parent link='a'/><child link='b'/>"
             "</joint><joint name='k' type='fixed'><parent link='b'/><child link='a'/></joint></robot>", "robot", "loop"),
    ("negative-mass", GOOD.replace('<link name="l1"/>', '<link name="l1"><inertial><mass value="-1"/></inertial></link>'),
     "link[name=l1].inertial.mass.value", ">= 0"),
    ("no-mass", GOOD.replace('<link name="l1"/>', '<link name="l1"><inertial/></link>'),
     "link[name=l1].inertial.mass", "missing"),
    ("not-psd", GOOD.replace('<link name="l1"/>', '<link name="l1"><inertial><mass value="1"/><inertia ixx="1" '
                                                  'iyy="1" izz="-1"/></inertial></link>'),
     "link[name=l1].inertial.inertia", "positive semi-definite"),
    ("floating-on-chain", GOOD.replace('type="revolute"', 'type="floating"'), "joint[name=j1].type", "serial arm",
     "l1"),
    ("mimic", GOOD.replace("</joint>", '<mimic joint="j0"/></joint>'), "joint[name=j1].mimic", "independent"),
    ("bad-tip", GOOD, "tip_link", "no link named", "nowhere"),
    ("bad-base", GOOD, "base_link", "no link named", None, "nowhere"),
    ("tip-not-below-base", GOOD, "tip_link", "not below", "b", "l1"),
    ("no-moving-joint", "<robot><link name='a'/></robot>", "robot", "no moving joint"),
]


@pytest.mark.parametrize("text, field, words, tip, base", [(c + (None, None))[1:6] for c in BAD],
                         ids=[c[0] for c in BAD])
def test_bad_urdf_names_the_element(text, field, words, tip, base):
    with pytest.raises(RobotFileError) as info:
        sd.from_urdf(text, base_link=base, tip_link=tip)
    err = info.value
    assert err.field == field, str(err)
    assert words in err.reason, str(err)


def test_urdf_file_errors_name_the_file(tmp_path):
    path = tmp_path / "arm.urdf"
    path.write_text(GOOD.replace('type="revolute"', 'type="hinge"'))
    with pytest.raises(RobotFileError, match=str(path)):
        sd.from_urdf(path)
    with pytest.raises(RobotFileError, match="no such file|not found|No such"):
        sd.from_urdf(tmp_path / "missing.urdf")
    big = tmp_path / "big.urdf"
    big.write_text("<robot>" + " " * (sd.urdf.MAX_URDF_BYTES + 1) + "</robot>")
    with pytest.raises(RobotFileError, match="at most"):
        sd.from_urdf(big)


def test_the_3d_view_stands_the_arm_on_its_mount():
    from spacedyn.applications import view as view_module
    from spacedyn.applications.view.scene import rotation_to_down

    robot = sd.load_robot(_mounted({"xyz": [0.2, 0.1, 0.4], "rpy": [0.3, 0, 0.5]}, gravity=(0, 0, -9.81)))
    view = view_module.ArmView(robot, server=False)
    frame0 = view._window.tree["meshcat"]["spacedyn"][view.key]["frame0"]
    expected = rotation_to_down([0, 0, -9.81]) @ sd.frame_poses(robot, np.zeros(robot.dof))[0]
    import umsgpack  # meshcat's own encoding of the scene

    matrix = np.array(umsgpack.unpackb(frame0.transform)["matrix"], dtype=float).reshape(4, 4, order="F")
    assert np.allclose(matrix, expected)
    assert np.allclose(expected[:3, 3], [0.2, 0.1, 0.4])


def test_a_long_urdf_is_read_in_bounded_work():
    """Thousands of links behind fixed joints merge in linear time; too many links are refused at once."""
    def chain(count, kind):
        links = "".join(f'<link name="l{k}"><inertial><mass value="0.001"/><inertia ixx="1e-6" iyy="1e-6" '
                        f'izz="1e-6"/></inertial></link>' for k in range(count + 1))
        joints = "".join(f'<joint name="j{k}" type="{kind(k)}"><parent link="l{k}"/><child link="l{k + 1}"/>'
                         f'<origin xyz="0 0 0.001"/><axis xyz="0 1 0"/></joint>' for k in range(count))
        return f"<robot name='long'>{links}{joints}</robot>"

    robot = sd.from_urdf(chain(5000, lambda k: "revolute" if k in (10, 2000, 4000) else "fixed"))
    assert robot.dof == 3 and float(robot.total_mass) == pytest.approx(0.001 * (5000 - 10), rel=1e-9)
    with pytest.raises(RobotFileError, match="at most 10000"):
        sd.from_urdf(chain(10_001, lambda k: "fixed"))
    with pytest.raises(RobotFileError, match="at most 100"):
        sd.from_urdf(chain(150, lambda k: "revolute"))


def test_import_urdf_refuses_to_overwrite_its_input_and_says_what_it_froze(tmp_path, capsys):
    path = tmp_path / "arm.urdf"
    path.write_text(GOOD)
    assert main(["import-urdf", str(path), "-o", str(path)]) == 1
    assert path.read_text() == GOOD and "-o" in capsys.readouterr().err
    panda = ROBOTS / "panda_description/urdf/panda.urdf"
    assert main(["import-urdf", str(panda), "--tip-link", "panda_link8", "-o", str(tmp_path / "p.yaml")]) == 0
    assert "warning" in capsys.readouterr().err
    assert sd.load_robot(tmp_path / "p.yaml").dof == 7


@pytest.mark.parametrize("angle, exact", [(1e-7, False), (1e-4, True)])
def test_nearly_parallel_axes_are_taken_as_parallel_and_said_so(angle, exact):
    """Rounded angles leave two parallel axes 1e-7 rad apart: modified DH would need their common normal
    millions of metres away, so they are taken as parallel, with a warning giving the change; an angle
    above the tolerance is kept exactly (however long the normal)."""
    path = ROBOTS / "ur_description/urdf/ur5_robot.urdf"
    text = path.read_text()
    elbow = '<origin rpy="0.0 0.0 0.0" xyz="0.0 -0.1197 0.425"/>'
    assert elbow in text
    text = text.replace(elbow, elbow.replace('rpy="0.0 0.0 0.0"', f'rpy="{angle!r} 0.0 0.0"'))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = sd.from_urdf(text, tip_link="tool0")
    said = [str(w.message) for w in caught if "from parallel" in str(w.message)]
    assert bool(said) == (not exact), said
    assert all("shoulder_lift_joint" in s and "elbow_joint" in s for s in said)
    model, frame = pinocchio_chain(text, robot, "tool0")
    # Kept exactly, the normal is 0.425 m / 1e-4 = 4 km long: M's entries are then differences of terms
    # m r^2 ~ 1e8 kg m^2, of which double precision keeps about 1e-16 * 1e8 / |M| ~ 1e-8 (relative).
    for q, qd, qdd in states(robot, np.random.default_rng(1), 2):
        assert_same(spacedyn_quantities(robot, q, qd, qdd), pinocchio_quantities(model, frame, q, qd, qdd),
                    rtol=1e-6 if exact else 10 * angle)
