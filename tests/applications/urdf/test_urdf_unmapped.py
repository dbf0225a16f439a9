"""from_urdf says what it cannot map (one RobotFileWarning line each) and refuses impossible limits; a
comment or CDATA that mentions <!DOCTYPE is fine, a real declaration is not."""

from __future__ import annotations

import warnings

import pytest

import spacedyn as sd
from spacedyn import RobotFileError, RobotFileWarning

LINK = '<link name="{}"><inertial><mass value="1"/><origin xyz="0.2 0 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link>'


def _urdf(joint1="", top="", kind="revolute", limit='<limit effort="5" velocity="1" lower="-1" upper="1"/>'):
    return (f'<robot name="r"><link name="b"/>{LINK.format("l1")}{LINK.format("l2")}'
            f'<joint name="j1" type="{kind}"><parent link="b"/><child link="l1"/><axis xyz="0 0 1"/>{limit}{joint1}</joint>'
            '<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.3 0 0"/>'
            '<axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>'
            f'{top}</robot>')


def _warnings(text, **kw) -> list:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sd.from_urdf(text, **kw)
    return [str(w.message) for w in caught if issubclass(w.category, RobotFileWarning)]


def test_a_plain_chain_reads_without_a_word():
    assert _warnings(_urdf()) == []


@pytest.mark.parametrize("extra, top, kind, limit, words", [
    ('<safety_controller soft_lower_limit="-0.9" soft_upper_limit="0.9" k_velocity="1"/>', "", "revolute", None,
     "<safety_controller> of joints 'j1' not read"),
    ('<calibration rising="0.1"/>', "", "revolute", None, "<calibration> of joints 'j1' not read"),
    ("", "", "continuous", '<limit effort="5" velocity="1" lower="-1" upper="1"/>', "continuous joints 'j1'"),
    ("", "", "continuous", "", "joints 'j1' give no effort or velocity limit"),
    ("", "", "revolute", '<limit effort="0" velocity="1" lower="-1" upper="1"/>', "joints 'j1' give no effort"),
    ("", "", "revolute", '<limit effort="5" velocity="1" lower="0.5" upper="0.5"/>', "lower = upper"),
    ("", '<transmission name="t"><type>x</type></transmission><transmission name="t2"/>', "revolute", None,
     "2 top-level <transmission> elements not read"),
    ("", '<gazebo reference="l1"/>', "revolute", None, "1 top-level <gazebo> element not read"),
])
def test_what_cannot_be_mapped_is_said_once_in_one_line(extra, top, kind, limit, words):
    kw = {} if limit is None else {"limit": limit}
    lines = _warnings(_urdf(extra, top, kind, **kw))
    assert len(lines) == 1 and words in lines[0] and "\n" not in lines[0], lines
    assert lines[0].startswith("<urdf text>: ")


def test_joints_off_the_chain_and_links_above_the_base_are_said():
    text = _urdf(top=f'{LINK.format("side")}<joint name="fl" type="floating"><parent link="b"/><child link="side"/>'
                 '</joint>')
    lines = _warnings(text, tip_link="l2")
    assert len(lines) == 1 and "'fl'" in lines[0] and "frozen" in lines[0]
    lines = _warnings(_urdf(), base_link="l1")
    assert any("'b'" in line and "not below base_link" in line for line in lines)


@pytest.mark.parametrize("limit, field, words", [
    ('<limit effort="-5" velocity="1" lower="-1" upper="1"/>', "joint[name=j1].limit.effort", "must be >= 0"),
    ('<limit effort="5" velocity="-1" lower="-1" upper="1"/>', "joint[name=j1].limit.velocity", "must be >= 0"),
    ('<limit effort="5" velocity="1" lower="1" upper="-1"/>', "joint[name=j1].limit.lower", "is above upper"),
])
def test_impossible_limits_are_refused_naming_file_joint_and_field(tmp_path, limit, field, words):
    path = tmp_path / "bad.urdf"
    path.write_text(_urdf(limit=limit))
    with pytest.raises(RobotFileError) as info:
        sd.from_urdf(path)
    message = str(info.value)
    assert str(path) in message and field in message and words in message


@pytest.mark.parametrize("where", ["<!-- written without a <!DOCTYPE html> or <!ENTITY x 'y'> -->",
                                   "<![CDATA[ <!DOCTYPE r> ]]>"])
def test_a_comment_or_cdata_mentioning_doctype_is_fine(where):
    text = _urdf().replace('<link name="b"/>', f'<link name="b"/>{where}')
    assert sd.from_urdf(text).dof == 2


@pytest.mark.parametrize("text", [
    '<!-- a comment --><!DOCTYPE r [<!ENTITY a "aaaa">]><robot name="&a;"/>',
    '<?xml version="1.0"?><!-- <!-- --><!doctype robot><robot name="r"/>',
])
def test_a_real_doctype_after_a_comment_is_still_refused(text):
    with pytest.raises(RobotFileError, match="DOCTYPE"):
        sd.from_urdf(text)
