"""The meshcat 3D view, against a real meshcat server on 127.0.0.1."""

import os
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest
import zmq

import spacedyn as sd
from spacedyn.applications.view import scene as view_module
from spacedyn.applications.view import server as server_module
from spacedyn.view import ArmView, meshcat_server

pytest.importorskip("meshcat")


def _listening_addresses(port):
    """Local addresses listening on TCP ``port`` (from /proc/net/tcp, IPv4, and tcp6)."""
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        if not os.path.exists(table):
            continue
        for line in Path(table).read_text().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            address, hex_port = local.rsplit(":", 1)
            if state == "0A" and int(hex_port, 16) == port:  # 0A = LISTEN
                found.append(address)
    return found


def _server_scene(server):
    """The scene as the server holds it (its static page), asked on a fresh socket."""
    socket = zmq.Context.instance().socket(zmq.REQ)
    socket.setsockopt(zmq.LINGER, 0)
    socket.setsockopt(zmq.RCVTIMEO, 5000)
    socket.connect(server.zmq_url)
    try:
        socket.send(b"get_scene")
        return socket.recv().decode()
    finally:
        socket.close()


@pytest.fixture(scope="module")
def server():
    return meshcat_server()


def _record_commands(view):
    sent = []
    original = view._window.send

    def send(command):
        sent.append(command.lower()["type"])
        return original(command)

    view._window.send = send
    return sent


def test_one_server_per_process_bound_to_localhost(server):
    assert meshcat_server() is server
    assert server.zmq_url.startswith("tcp://127.0.0.1:") and server.web_url.startswith("http://127.0.0.1:")
    web_port = int(server.web_url.split(":")[2].split("/")[0])
    zmq_port = int(server.zmq_url.rsplit(":", 1)[1])
    for port in (web_port, zmq_port):
        addresses = _listening_addresses(port)
        if addresses:  # /proc is there: every listening socket of the server is on 127.0.0.1
            assert set(addresses) == {"0100007F"}, (port, addresses)
    page = urllib.request.urlopen(server.web_url, timeout=5).read().decode()
    assert "main.min.js" in page
    two = ArmView(sd.load_robot("planar_2r")), ArmView(sd.load_robot("planar_2r"))
    assert two[0].url == two[1].url == server.web_url


def test_show_sets_transforms_only_and_the_server_scene_changes(server):
    robot = sd.load_robot("panda")
    view = ArmView(robot)
    before = _server_scene(server)
    sent = _record_commands(view)
    q = np.zeros(7)
    q[3] = -1.2
    view.show(q)
    assert sent == ["set_transform"]  # one revolute joint moved: one transform, no object re-sent
    view.show(np.full(7, 0.3))
    assert set(sent) == {"set_transform"}
    after = _server_scene(server)
    assert after != before
    # the local record of the scene holds T(3,4) for frame 4
    node = view._window.tree["meshcat"]["spacedyn"][view.key]
    for part in view._paths[4].split("/"):
        node = node[part]
    assert node.transform is not None and node.object is None


def test_the_drawn_parts(server):
    robot = sd.load_robot("stanford_arm")  # joint 3 prismatic
    view = ArmView(robot, frames=True, payload=2.0)
    node = view._window.tree["meshcat"]["spacedyn"][view.key]["frame0"]
    assert node["body"].object is not None and node["base"].object is not None
    joints = []
    for i in range(1, robot.dof + 1):
        node = node[f"frame{i}"]
        joints.append(node["joint"].object)
        assert node["body"].object is not None and node["triad"].object is not None
        assert (node["com"].object is not None) == (float(robot.links[i - 1].mass) > 0)
    tool = node["tool"]
    assert tool["triad"].object is not None and tool["payload"].object is not None
    assert all(j is not None for j in joints)
    assert joints[2] != joints[0]  # a box for the prismatic joint, a cylinder for the revolute ones
    # a prismatic joint moves the body that ends at its frame
    sent = _record_commands(view)
    q = np.zeros(robot.dof)
    q[2] = 0.4
    view.show(q)
    assert sent == ["set_transform", "set_transform"]
    old = tool["payload"].transform
    view.payload = 8.0
    assert tool["payload"].transform != old


def test_gravity_points_down_the_screen():
    turn = view_module.rotation_to_down([0, -9.81, 0])
    assert np.allclose(turn[:3, :3] @ [0, -1, 0], [0, 0, -1])
    assert np.allclose(turn[:3, :3] @ turn[:3, :3].T, np.eye(3))
    assert np.allclose(view_module.rotation_to_down([0, 0, 9.81])[:3, :3] @ [0, 0, 1], [0, 0, -1])
    assert np.allclose(view_module.rotation_to_down([0, 0, 0]), np.eye(4))


def test_animate_and_a_self_contained_page(server, tmp_path):
    robot = sd.load_robot("planar_2r")
    view = ArmView(robot)
    times = np.linspace(0, 1, 31)
    view.animate(times, np.linspace([0, 0], [1.0, -0.5], 31))
    assert view._window.tree.animation is not None  # meshcat keeps the animation at the scene root
    page = view.to_html(tmp_path / "arm.html")
    text = page.read_text()
    assert "MeshCat.Viewer" in text and "http" not in text.split("<script>")[0]
    assert text.count("handle_command_bytearray") > 20
    assert not list(tmp_path.glob(".*.tmp"))
    with pytest.raises(ValueError):
        view.animate(times, np.zeros((31, 3)))
    with pytest.raises(ValueError):
        view.show([0.0])


def test_without_a_server_the_scene_is_still_recorded(tmp_path):
    view = ArmView(sd.load_robot("planar_2r"), [0.3, 0.4], server=False)
    assert view.url is None
    view.show([0.5, -0.2])
    assert "srcdoc=" in view._repr_html_()
    assert view.to_html(tmp_path / "a.html").stat().st_size > 100_000


def test_a_dead_server_gives_an_error_not_a_hang(monkeypatch):
    monkeypatch.setattr(server_module, "TIMEOUT_MS", 300)
    server = server_module.MeshcatServer()
    try:
        view = ArmView.__new__(ArmView)
        import meshcat

        view._window = server_module.RecordingWindow(server)
        view.vis = meshcat.Visualizer(window=view._window)
        view.key, view.frames, view._payload, view.robot = "dead", False, 0.0, None
        view.set_robot(sd.load_robot("planar_2r"))
        server.close()
        start = time.monotonic()
        with pytest.raises(RuntimeError, match="did not answer"):
            view.show([0.4, 0.1])
        assert time.monotonic() - start < 3
    finally:
        server.close()


def _child(code):
    return subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie (exited, not yet reaped) counts as gone
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except OSError:
        return True


def _wait_gone(pid, seconds=10):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and _alive(pid):
        time.sleep(0.1)
    return not _alive(pid)


@pytest.mark.parametrize("ending", ["exit", "kill"])
def test_the_server_goes_away_with_its_process(ending):
    child = _child("import sys, time\nfrom spacedyn.view import meshcat_server\n"
                   "print(meshcat_server().process.pid, flush=True)\n"
                   + ("" if ending == "exit" else "time.sleep(60)\n"))
    pid = int(child.stdout.readline())
    try:
        if ending == "kill":
            assert _alive(pid)
            child.send_signal(signal.SIGKILL)  # a killed kernel: the server notices its parent is gone
        child.wait(30)
        assert _wait_gone(pid), "the meshcat server outlived its process"
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
        if _alive(pid):
            os.kill(pid, signal.SIGKILL)


# --- a free-floating robot: the spacecraft body and its motion ----------------------------------

from spacedyn import floating as fl  # noqa: E402
from spacedyn.applications.view import SPACECRAFT, spacecraft_box  # noqa: E402


def _scene_root(view):
    return view._window.tree["meshcat"]["spacedyn"][view.key]


def _node(view, path):
    node = _scene_root(view)
    for part in path.split("/"):
        node = node[part]
    return node


def _recorded_matrix(node):
    import umsgpack

    return np.array(umsgpack.unpackb(node.transform)["matrix"], dtype=float).reshape(4, 4).T


def _floating_2r(inertia, com=(0.1, 0.0, 0.0), mass=120.0):
    """planar_2r on a free-floating base with no Lx, Ly, Lz parameters (inertia: xx, yy, zz, xy, xz, yz)."""
    from spacedyn.model.save import robot_to_mapping

    mapping = robot_to_mapping(sd.load_robot("planar_2r"))
    mapping["name"] = "planar_2r_floating"
    mapping["gravity"] = "zero"
    mapping.get("parameters", {}).pop("g", None)
    mapping["base"] = {"type": "free_floating", "mass": mass, "com": list(com),
                       "inertia": dict(zip(("xx", "yy", "zz", "xy", "xz", "yz"), inertia)),
                       "mount": {"xyz": [0.5, 0.0, 0.25], "rpy": [0.0, 0.3, 0.0]}}
    return sd.load_robot(mapping)


def _box_inertia(mass, edges):
    a, b, c = edges
    return [mass * (b * b + c * c) / 12, mass * (a * a + c * c) / 12, mass * (a * a + b * b) / 12, 0, 0, 0]


def test_a_floating_robot_has_its_spacecraft_a_fixed_one_has_none():
    robot = sd.load_robot("canadarm2_on_spacecraft")
    view = ArmView(robot, server=False)
    assert view.floating and "free-floating" in repr(view)
    body = _node(view, SPACECRAFT)
    assert body.transform is not None and body.object is None  # a frame: the pose T(I,B)
    for part in ("box", "com", "triad"):
        assert body[part].object is not None
    assert view.box_source == "parameters Lx, Ly, Lz"
    edges, box_pose, _ = spacecraft_box(robot)
    assert np.allclose(edges, [3.0, 2.5, 2.5]) and np.allclose(box_pose, np.eye(4))
    # the arm hangs under the spacecraft at the mount: frame {0} in {B}
    frame0 = body["frame0"]
    assert frame0["base"].object is not None and frame0["frame1"]["joint"].object is not None
    assert view._paths[0] == f"{SPACECRAFT}/frame0"
    # at the identity pose the base centre of mass is at the origin of {I}
    assert np.allclose(view.transforms(np.zeros(7))[SPACECRAFT], fl.spacecraft_pose(robot, fl.IDENTITY_POSE))
    # a fixed-base robot: no spacecraft node, frame0 at the root as before, and no pose accepted
    fixed = ArmView(sd.load_robot("canadarm2"), server=False)
    assert not fixed.floating and SPACECRAFT not in _scene_root(fixed)
    assert _scene_root(fixed)["frame0"]["base"].object is not None
    assert SPACECRAFT not in fixed.transforms(np.zeros(7))
    with pytest.raises(ValueError, match="fixed base"):
        fixed.show(np.zeros(7), fl.IDENTITY_POSE)
    with pytest.raises(ValueError, match="fixed base"):
        fixed.animate([0, 1], np.zeros((2, 7)), np.tile(fl.IDENTITY_POSE, (2, 1)))


def test_the_equivalent_uniform_box_of_the_base():
    edges = np.array([2.0, 1.0, 0.5])
    robot = _floating_2r(_box_inertia(120.0, edges))
    found, pose, source = spacecraft_box(robot)
    assert source == "equivalent uniform box"
    assert np.allclose(found, edges) and np.allclose(pose[:3, 3], [0.1, 0, 0]) and np.allclose(pose[:3, :3], np.eye(3))
    # a box turned in {B}: the same edges, along the turned axes
    R = fl.quaternion_matrix([0.0, np.sin(0.2), 0.0, np.cos(0.2)])  # 0.4 rad about y
    inertia = R @ np.diag(_box_inertia(120.0, edges)[:3]) @ R.T
    robot = _floating_2r([inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]])
    found, pose, _ = spacecraft_box(robot)
    assert np.allclose(found, edges)
    assert np.allclose(pose[:3, :3], R) and np.isclose(np.linalg.det(pose[:3, :3]), 1.0)
    view = ArmView(robot, server=False)
    assert view.box_source == "equivalent uniform box"
    assert _node(view, f"{SPACECRAFT}/box").transform is not None


def test_show_with_a_pose_sends_the_spacecraft_transform_only(server):
    robot = sd.load_robot("canadarm2_on_spacecraft")
    view = ArmView(robot)
    before = _server_scene(server)
    objects = {path: _node(view, path).object for path in (f"{SPACECRAFT}/box", f"{SPACECRAFT}/com",
                                                             f"{SPACECRAFT}/frame0/frame1/joint")}
    sent = _record_commands(view)
    pose = np.array([0.5, -0.2, 0.1, *np.sin(0.15) * np.array([0, 0, 1.0]), np.cos(0.15)])
    view.show(np.zeros(7), pose)
    assert sent == ["set_transform"]  # the arm hangs under the spacecraft: one message moves it all
    assert np.allclose(view.pose, pose)
    expected = fl.spacecraft_pose(robot, pose)
    assert np.allclose(view.transforms(np.zeros(7))[SPACECRAFT], expected)
    # the scene's chain T(I,B) T(B,0) T(0,1) ... gives the floating module's frame poses
    poses = fl.floating_frame_poses(robot, pose, np.zeros(7))
    assert np.allclose(_recorded_matrix(_node(view, SPACECRAFT)), poses[0])
    chain = poses[0] @ _recorded_matrix(_node(view, view._paths[0]))  # the fixed mount T(B,0)
    assert np.allclose(chain, poses[1])
    for k in range(1, robot.dof + 1):
        chain = chain @ view.transforms(np.zeros(7))[view._paths[k]]
        assert np.allclose(chain, poses[k + 1])
    assert _server_scene(server) != before
    assert {path: _node(view, path).object for path in objects} == objects  # no geometry re-sent
    view.show(np.zeros(7), pose)
    view.show(np.zeros(7))  # no pose: the spacecraft stays where it is
    assert sent == ["set_transform"]
    q = np.zeros(7)
    q[3] = 0.4
    view.show(q, fl.IDENTITY_POSE)
    assert sent == ["set_transform"] * 3  # one joint and the spacecraft
    with pytest.raises(ValueError, match="pose"):
        view.show(q, [0, 0, 0, 0, 0, 0, 0])
    with pytest.raises(ValueError, match="pose"):
        view.show(q, [0, 0, 0, 1])


def test_animate_a_floating_trajectory_and_its_page(tmp_path):
    robot = sd.load_robot("canadarm2_on_spacecraft")
    view = ArmView(robot, server=False)
    times = np.linspace(0.0, 4.0, 9)
    q_end = np.radians([60, 0, -75, 60, 15, 0, 0])

    def joints(t):
        s = np.clip(t / 4.0, 0, 1)
        shape, rate, accel = 3 * s**2 - 2 * s**3, (6 * s - 6 * s**2) / 4.0, (6 - 12 * s) / 16.0
        return shape * q_end, rate * q_end, accel * q_end

    traj = fl.simulate_floating(robot, (0.0, 4.0), joints=joints, t_eval=times)
    assert traj.pose.shape == (9, 7) and traj.q.shape == (9, 7)
    assert np.abs(traj.pose[-1, 3:6]).max() > 1e-3  # the spacecraft turned
    view.animate(traj.t, traj.q, traj.pose, play=False)
    animation = view._window.tree.animation
    assert animation is not None
    import umsgpack

    clips = {entry["path"]: entry["clip"] for entry in umsgpack.unpackb(animation)["animations"]}
    body_path = next(path for path in clips if path.endswith(f"/{view.key}/{SPACECRAFT}"))
    tracks = {track["name"]: track["keys"] for track in clips[body_path]["tracks"]}
    assert set(tracks) == {".position", ".quaternion"} and len(tracks[".position"]) == 9
    expected = fl.spacecraft_pose(robot, traj.pose[-1])[:3, 3]
    assert np.allclose(tracks[".position"][-1]["value"], expected)
    assert np.allclose(view.pose, traj.pose[-1]) and np.allclose(view.q, traj.q[-1])
    with pytest.raises(ValueError, match="poses"):
        view.animate(traj.t, traj.q, traj.pose[:3])
    # without poses the spacecraft stays at its current pose (where the last animation left it)
    view.animate(traj.t, traj.q)
    clips = {entry["path"]: entry["clip"] for entry in umsgpack.unpackb(view._window.tree.animation)["animations"]}
    tracks = {track["name"]: track["keys"] for track in clips[body_path]["tracks"]}
    assert all(np.allclose(key["value"], expected) for key in tracks[".position"])
    # the old positional `play` still works
    view.animate(traj.t, traj.q, False)
    # the page holds the spacecraft: its box is in the scene the page replays
    view.animate(traj.t, traj.q, traj.pose)
    page = view.to_html(tmp_path / "floating.html").read_text()
    assert "MeshCat.Viewer" in page
    import base64
    import re

    def blobs(text):
        return [base64.b64decode(b) for b in re.findall(r"base64,([A-Za-z0-9+/=]+)", text)]

    for part in ("box", "com"):  # the page replays the recorded objects of the spacecraft and its centre of mass
        assert _node(view, f"{SPACECRAFT}/{part}").object in blobs(page)
    assert any(f"{view.key}/{SPACECRAFT}/box".encode() in blob for blob in blobs(page))
    fixed = ArmView(sd.load_robot("canadarm2"), server=False)
    assert not any(f"/{SPACECRAFT}".encode() in blob for blob in blobs(fixed.static_html()))


def test_the_robot_file_payload_is_drawn_at_its_centre_of_mass():
    robot = sd.load_robot("planar_2r").with_payload(3.0, com=[0.1, 0.02, 0.0])
    view = ArmView(robot, [0.0, 0.0], server=False)
    matrix = _recorded_matrix(_node(view, view._paths[-1] + "/payload"))
    assert np.allclose(matrix[:3, 3], [0.1, 0.02, 0.0]) and matrix[0, 0] > 1e-3  # visible, at its com in {T}
    view.payload = 3.0  # the designer's extra point mass at the tool origin: one sphere at the common centre
    matrix = _recorded_matrix(_node(view, view._paths[-1] + "/payload"))
    assert np.allclose(matrix[:3, 3], [0.05, 0.01, 0.0])
    bare = ArmView(robot.without_payload(), [0.0, 0.0], server=False)
    assert _recorded_matrix(_node(bare, bare._paths[-1] + "/payload"))[0, 0] < 1e-6  # hidden


# --- the camera, the floor and the notebook box ---------------------------------------------------

def _properties(view, path):
    """{property: value} last set on a scene node (path below the scene's root, e.g. "Cameras/default")."""
    import umsgpack

    node = view._window.tree
    for part in path.split("/"):
        node = node[part]
    return {d["property"]: d["value"] for d in map(umsgpack.unpackb, node.properties)}


def _camera(view):
    """The camera's position in the scene (z up), relative to the orbit centre (the scene's origin)."""
    x, y, z = _properties(view, "Cameras/default/rotated/<object>")["position"]
    return np.array([x, -z, y])


def _projected(view, points):
    """Screen coordinates (x right, y up, as tan of the angle off the view axis) of scene points [m]."""
    camera = _camera(view)
    forward = -camera / np.linalg.norm(camera)
    right = np.cross(forward, [0, 0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    rel = points - camera
    depth = rel @ forward
    assert np.all(depth > 0), "a part of the arm is behind the camera"
    return np.stack([rel @ right / depth, rel @ up / depth], axis=1)


def _shown_points(view, q):
    """The frame origins of the arm at q, where the scene draws them (after the view's centring)."""
    return view._scene_points(np.asarray(q, dtype=float)) - view.target


@pytest.mark.parametrize("name, q", [("planar_2r", [0.5, 0.8]), ("panda", [0.3, -0.5, 0.2, -1.8, 0.1, 1.5, 0.6]),
                                     ("stanford_arm", [0.2, 0.3, 0.1, 0.0, 0.4, 0.0])])
def test_the_camera_fits_the_arm_and_aims_at_its_centre(name, q):
    view = ArmView(sd.load_robot(name), q, server=False)
    root = _recorded_matrix(_scene_root(view))
    assert np.allclose(root[:3, 3], -view.target)  # the arm's centre is the viewer's orbit centre
    screen = _projected(view, _shown_points(view, q))
    tan_v = np.tan(np.radians(view_module.FOV / 2))
    assert np.all(np.abs(screen[:, 1]) < tan_v) and np.all(np.abs(screen[:, 0]) < tan_v * view_module.ASPECT)
    # large: the arm spans most of the view's height or width
    spans = [np.ptp(screen[:, 0]) / (2 * tan_v * view_module.ASPECT), np.ptp(screen[:, 1]) / (2 * tan_v)]
    assert max(spans) > 0.5, spans  # frame origins only: the joints and bodies stick out further
    assert abs(np.linalg.norm(_camera(view)) - view.camera_distance) < 1e-9


def test_a_planar_arm_is_seen_face_on_and_fit_re_aims():
    robot = sd.load_robot("planar_2r")  # gravity -y in {0}: the arm's plane is vertical on screen
    view = ArmView(robot, [0.5, 0.8], server=False)
    axis = view_module.rotation_to_down(robot.chain().gravity)[:3, :3] @ [0, 0, 1.0]
    camera = _camera(view)
    assert np.linalg.norm(np.cross(camera / np.linalg.norm(camera), axis)) < 1e-9  # along the joint axes
    assert view_module.planar_axis(view_module.frame_poses(sd.load_robot("panda"), np.zeros(7)),
                                   sd.load_robot("panda").chain().links) is None
    # fit() for another pose, and over a trajectory: every pose in view
    target = view.target.copy()
    view.show([2.5, -0.3])
    view.fit()
    assert not np.allclose(view.target, target)
    qs = np.linspace([0.0, 0.0], [3.0, 1.5], 7)
    view.fit(qs)
    tan_v = np.tan(np.radians(view_module.FOV / 2))
    for q in qs:
        assert np.all(np.abs(_projected(view, _shown_points(view, q))[:, 1]) < tan_v)
    with pytest.raises(ValueError):
        view.fit(np.zeros((3, 3)))


def test_the_floor_only_under_gravity():
    panda = ArmView(sd.load_robot("panda"), server=False)
    assert panda.floor and _node(panda, "floor").object is not None
    assert _properties(panda, "Grid")["visible"] is False  # meshcat's own 20 m grid is never shown
    floor = _recorded_matrix(_node(panda, "floor"))[:3, 3]
    assert np.isclose(floor[2], -0.05 * panda.scale)  # at the foot of the base, not far below
    for robot in (sd.load_robot("canadarm2"), sd.load_robot("panda").with_gravity("orbit"),
                  sd.load_robot("canadarm2_on_spacecraft")):
        view = ArmView(robot, server=False)
        assert not view.floor and "floor" not in _scene_root(view), robot.name
    moon = ArmView(sd.load_robot("planar_2r").with_gravity("moon"), server=False)
    assert moon.floor
    craft = ArmView(sd.load_robot("canadarm2_on_spacecraft"), server=False)
    top, bottom = (np.array(c) for c in (_properties(craft, "Background")["top_color"],
                                          _properties(craft, "Background")["bottom_color"]))
    colour = np.array([(view_module.COLORS["spacecraft"] >> k) & 255 for k in (16, 8, 0)]) / 255
    assert np.abs(colour - top).sum() > 1.0 and np.abs(colour - bottom).sum() > 1.0  # it shows


def test_the_notebook_box_is_large_and_resizable(server):
    import re

    import ipywidgets

    view = ArmView(sd.load_robot("planar_2r"))
    widget = view.widget()
    assert isinstance(widget, ipywidgets.HTML) and widget.layout.width == "100%"
    for html in (widget.value, view._iframe(360), view.jupyter_cell().data, view._repr_html_()):
        height = int(re.search(r"height: (\d+)px", html).group(1))
        assert height >= 450 and "min-width: 600px" in html and "resize: both" in html and "width: 100%" in html
        assert view.url in html
    assert "controls=open" in view.jupyter_cell(controls=True).data and "controls" not in view._iframe()
    page = urllib.request.urlopen(view.url + "spacedyn.html?controls=open", timeout=5).read().decode()
    assert "viewer.connect()" in page and "if (true)" in page and "main.min.js" in page
    view.animate([0.0, 1.0], [[0.0, 0.0], [1.0, 0.5]], loop=True)
    import umsgpack

    options = umsgpack.unpackb(view._window.tree.animation)["options"]
    assert options["repetitions"] >= 1000


def test_re_aiming_keeps_one_record_per_camera_property():
    view = ArmView(sd.load_robot("planar_2r"), server=False)
    node = view._window.tree["Cameras"]["default"]["rotated"]["<object>"]
    count = len(node.properties)
    for q in ([0.3, 0.2], [1.0, -1.0], [2.0, 0.5]):
        view.show(q)
        view.fit()
    assert len(node.properties) == count == 3  # position, near, far


def test_a_mounted_arm_is_placed_once_in_the_scene():
    from spacedyn.applications.view.scene import rotation_to_down as _rotation_to_down
    from spacedyn.model.chain import world_gravity
    from spacedyn.model.save import robot_to_mapping

    mapping = robot_to_mapping(sd.load_robot("planar_2r"))
    mapping["base"] = {"type": "fixed", "mount": {"xyz": [0.5, -1.0, 2.0], "rpy": [0.3, -0.2, 1.1]}}
    robot = sd.load_robot(mapping)
    q = np.array([0.4, -0.7])
    view = ArmView(robot, q, server=False)
    down = _rotation_to_down(world_gravity(robot.chain()))
    expected = np.array([(down @ T)[:3, 3] for T in sd.frame_poses(robot, q)])
    assert np.allclose(view._scene_points(q)[:len(expected)], expected)
