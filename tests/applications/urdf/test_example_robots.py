"""sd.urdf.example_robot_urdf: the URDF of an example-robot-data robot by name, with clear errors."""

from __future__ import annotations

import importlib.metadata

import pytest

import spacedyn as sd
from spacedyn.applications.urdf import examples


def test_the_ur5_and_the_panda_are_found_and_read():
    ur5 = sd.urdf.example_robot_urdf("ur5")
    assert ur5.name == "ur5_robot.urdf" and ur5.parent.parent.name == "ur_description"
    assert sd.urdf.example_robot_urdf("ur5_robot") == ur5
    assert sd.urdf.example_robot_urdf("ur_description/urdf/ur5_robot.urdf") == ur5.resolve()
    with pytest.warns(sd.RobotFileWarning) as said:
        assert sd.from_urdf(ur5, tip_link="tool0").dof == 6
    assert sorted(str(w.message).split(": ", 1)[1].split(" elements")[0] for w in said) == \
        ["6 top-level <transmission>", "8 top-level <gazebo>"]
    panda = sd.urdf.example_robot_urdf("panda")
    assert panda.name == "panda.urdf" and panda.is_file()


def test_a_file_named_like_the_short_name_wins():
    # ur3.urdf and ur3_robot.urdf both exist: "ur3" is the file of that name, not ur3_robot
    assert sd.urdf.example_robot_urdf("ur3").name == "ur3.urdf"
    names = sd.urdf.example_robot_names()
    assert {"ur3", "ur3_robot", "ur5", "ur5_robot", "panda", "z1"} <= set(names) and names == sorted(names)


def test_an_unknown_name_lists_the_known_ones():
    with pytest.raises(ValueError, match="no robot 'pumaa'; known robots: .*panda.*ur5"):
        sd.urdf.example_robot_urdf("pumaa")


def test_an_ambiguous_name_lists_the_files_it_may_mean():
    with pytest.raises(ValueError, match="2 of example-robot-data's files are named 'anymal'.*"
                                         "anymal_b_simple_description/robots/anymal.urdf"):
        sd.urdf.example_robot_urdf("anymal")


@pytest.mark.parametrize("name", ["../../../../../etc/passwd.urdf", "panda_description/urdf/nope.urdf"])
def test_a_path_outside_the_robots_folder_or_missing_is_refused(name):
    with pytest.raises(ValueError, match="has no file"):
        sd.urdf.example_robot_urdf(name)


@pytest.mark.parametrize("name", ["", "  ", None, 5])
def test_a_name_that_is_not_text_is_refused(name):
    with pytest.raises(ValueError, match="give a robot's name as text"):
        sd.urdf.example_robot_urdf(name)


def test_without_example_robot_data_the_error_says_how_to_install_it(monkeypatch):
    def missing(name):
        raise importlib.metadata.PackageNotFoundError(name)

    monkeypatch.setattr(examples.importlib.metadata, "distribution", missing)
    with pytest.raises(ModuleNotFoundError, match=r"example-robot-data is not installed.*pip install 'spacedyn\[notebooks\]'"):
        sd.urdf.example_robot_urdf("panda")
    with pytest.raises(ModuleNotFoundError, match="not installed"):
        sd.urdf.example_robot_names()
