"""A 3D view of an arm in meshcat: link bodies, joint axes, centres of mass, tool frame and payload.

:class:`ArmView` draws a :class:`~spacedyn.Robot` once and then only moves it:
:meth:`ArmView.show` sets the transforms of the link frames and link bodies
(no object is re-sent), :meth:`ArmView.animate` plays a trajectory with
meshcat's animation, :meth:`ArmView.to_html` writes a self-contained page
(the meshcat viewer and the scene in one file, viewable without any server).

The live view uses one meshcat server per Python process (so one per Jupyter
kernel), started on first use, bound to 127.0.0.1 only (both its ZeroMQ socket
and its web server), stopped at exit and when the process that started it goes
away. Nothing here waits for a browser: no ``wait()``, no image capture, and
every request to the server has a timeout. With ``server=False`` the scene is
only recorded in this process (for :meth:`ArmView.to_html`, tests, or machines
where no server can run).

The view: a plain light background; a floor grid at the foot of the base only under gravity (none in
orbit, at zero g or for a free-floating robot); the camera aimed at the centre of the arm's bounding
box from the distance at which the arm fits meshcat's 75-degree field of view, a planar arm seen
face-on along its joint axes (:meth:`ArmView.fit`, also for a whole motion). In a notebook,
:meth:`ArmView.jupyter_cell` and :meth:`ArmView.widget` show the view the full width of the cell, at
least 600 x 450 px, resizable; the live page (``spacedyn.html`` on the meshcat server) can open
meshcat's controls panel, with an animation's play, pause, reset and time slider.

Drawing (lengths in m, in the base frame {0} of the robot; the scene is turned
so that the robot's gravity points down the screen, and left as it is under
zero gravity):

* a link body (grey cylinder) between successive frame origins {0}, {1}, ..., {n}, {T};
* each joint axis z(i) at the origin of {i}: an orange cylinder (revolute) or a green box (prismatic);
* each link's centre of mass: a dark sphere whose volume is proportional to the link's mass;
* the tool frame {T} as a triad (x red, y green, z blue), optional triads on every frame;
* the payload: a gold sphere at its centre of mass in the tool frame (volume proportional to its mass;
  hidden at 0 kg).

A robot with a free-floating base (``robot.base`` not None, see :mod:`spacedyn.floating`) is drawn
on its spacecraft, in the inertial frame {I} (no turn: the gravity of such a robot is zero):

* the spacecraft body {B}: a translucent blue box, with a triad on {B}. Its size: if the robot has
  the parameters ``Lx``, ``Ly``, ``Lz`` [m] (as ``canadarm2_on_spacecraft``), a box of those edges
  centred on the origin of {B}, edges along its axes; otherwise the **equivalent uniform box** of the
  base: the box of the base mass m whose inertia about its centre is the base inertia, centred on the
  base centre of mass, edges along the principal axes (edge a_k = sqrt(6 (I_j + I_l - I_k) / m));
* the base centre of mass: a dark sphere;
* the arm, mounted at ``mount``: frame {0} hangs under the spacecraft node with the fixed transform
  T(B,0), so the whole arm moves with the spacecraft and a new spacecraft pose is one transform.

:meth:`ArmView.show` and :meth:`ArmView.animate` then also take the spacecraft ``pose`` (7,) =
[x, y, z, qx, qy, qz, qw] of :mod:`spacedyn.floating`: the position of the base centre of mass in
{I} [m] and the unit quaternion of {B} in {I}, scalar last (normalised on input).
"""

from __future__ import annotations

import atexit
import contextlib
import html as _html
import itertools
import os
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np

from spacedyn.algorithms.kinematics import frame_poses, link_transforms
from spacedyn.core.safeio import write_atomic
from spacedyn.model.chain import world_gravity

__all__ = ["SPACECRAFT", "ArmView", "MeshcatServer", "meshcat_server", "shutdown_server", "spacecraft_box"]

HOST = "127.0.0.1"
TIMEOUT_MS = 5000  # one request to the meshcat server; it answers in well under a millisecond

# The server process: meshcat's own ZMQ/websocket bridge, with its web server bound to 127.0.0.1 (meshcat
# 0.3.2's ``app.listen(port)`` listens on every interface) and its ZeroMQ socket on 127.0.0.1, ports found
# from 6000/7000 upwards as meshcat does. It stops when its parent process goes away (a killed kernel).
_SERVER_SCRIPT = r"""
import os, sys
import tornado.ioloop, tornado.web
from meshcat.servers import zmqserver

PAGE = sys.argv[2]

class Page(tornado.web.RequestHandler):
    def get(self):
        self.set_header("Content-Type", "text/html; charset=utf-8")
        self.set_header("Cache-Control", "no-store")
        self.write(PAGE.replace("CONTROLS", "true" if self.get_argument("controls", "") == "open" else "false"))

class LocalBridge(zmqserver.ZMQWebSocketBridge):
    def make_app(self):
        app = tornado.web.Application([
            (r"/static/spacedyn\.html", Page),  # meshcat's viewer page, with its controls panel open on request
            (r"/static/(.*)", zmqserver.StaticFileHandlerNoCache,
             {"path": zmqserver.VIEWER_ROOT, "default_filename": zmqserver.VIEWER_HTML}),
            (r"/", zmqserver.WebSocketHandler, {"bridge": self})])
        listen = app.listen
        app.listen = lambda port, **kw: listen(port, address="127.0.0.1", **kw)
        return app

parent = int(sys.argv[1])
bridge = LocalBridge(host="127.0.0.1")
print("zmq_url=" + bridge.zmq_url, flush=True)
print("web_url=" + bridge.web_url, flush=True)
sys.stdout = open(os.devnull, "w")
def watch():
    if os.getppid() != parent:
        bridge.ioloop.stop()
tornado.ioloop.PeriodicCallback(watch, 500).start()
bridge.run()
"""


def _page(script: str, connect: str, controls: str, commands: str = "") -> str:
    """The viewer page: meshcat's viewer filling the window, its controls panel (with the animation's
    play, pause, reset and time) open when the JavaScript expression ``controls`` is true."""
    return ("<!DOCTYPE html>\n<html>\n<head><meta charset=\"utf-8\"><title>spacedyn arm</title>\n"
            "<style>body {margin: 0;} #meshcat-pane {width: 100vw; height: 100vh; overflow: hidden;}</style>\n"
            "</head>\n<body>\n<div id=\"meshcat-pane\"></div>\n"
            f"{script}\n"
            "<script>\nvar viewer = new MeshCat.Viewer(document.getElementById(\"meshcat-pane\"));\n"
            # the orbit centre: meshcat 0.3.2 has no command for it; ArmView.fit sends it as a property
            "var handle = viewer.handle_command.bind(viewer);\n"
            "viewer.handle_command = function (cmd) {\n"
            "  if (cmd.type === \"set_property\" && cmd.property === \"target\" && cmd.path === \"/Cameras/default\") {\n"
            "    viewer.controls.target.set(cmd.value[0], cmd.value[1], cmd.value[2]); viewer.set_dirty();\n"
            "  } else { handle(cmd); }\n};\n"
            f"if ({controls}) {{\n  viewer.gui.open();\n"
            "  if (viewer.gui.__folders.Scene) viewer.gui.__folders.Scene.close();\n}\n"
            f"try {{ {connect} }} catch (e) {{ console.info(\"not connected to the meshcat server\", e); }}\n"
            f"{commands}\n</script>\n</body>\n</html>\n")


class MeshcatServer:
    """A running meshcat server: ``zmq_url`` (tcp://127.0.0.1:PORT), ``web_url`` (http://127.0.0.1:PORT/static/)."""

    def __init__(self, timeout: float = 20.0):
        self.process = subprocess.Popen(
            [sys.executable, "-u", "-c", _SERVER_SCRIPT, str(os.getpid()),
             _page('<script src="/static/main.min.js"></script>', "viewer.connect();", "CONTROLS")],
            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
            start_new_session=True)  # an interrupted notebook cell must not take the server down
        lines = []
        timer = threading.Timer(timeout, self.process.kill)
        timer.start()
        try:
            while len(lines) < 2:
                line = self.process.stdout.readline().decode("utf-8", "replace").strip()
                if not line:
                    if self.process.poll() is not None:
                        break
                    continue
                lines.append(line)
        finally:
            timer.cancel()
        urls = dict(line.split("=", 1) for line in lines if "=" in line)
        if "zmq_url" not in urls or "web_url" not in urls:
            self.close()
            raise RuntimeError("the meshcat server did not start (exit code "
                               f"{self.process.poll()}); is meshcat installed? `pip install meshcat`")
        self.zmq_url, self.web_url = urls["zmq_url"], urls["web_url"]
        if not (self.zmq_url.startswith(f"tcp://{HOST}:") and self.web_url.startswith(f"http://{HOST}:")):
            self.close()
            raise RuntimeError(f"the meshcat server did not bind to {HOST}: {self.zmq_url}, {self.web_url}")

    @property
    def running(self) -> bool:
        return self.process.poll() is None

    def close(self) -> None:
        """Stop the server process (terminate, then kill after 5 s)."""
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        if self.process.stdout is not None:
            self.process.stdout.close()

    def __repr__(self) -> str:
        state = "running" if self.running else "stopped"
        return f"MeshcatServer({self.web_url}, {state}, pid {self.process.pid})"


_server: MeshcatServer | None = None
_server_lock = threading.Lock()


def meshcat_server() -> MeshcatServer:
    """The process's meshcat server, started on first use (at most one per process/kernel)."""
    global _server
    with _server_lock:
        if _server is None or not _server.running:
            _server = MeshcatServer()
        return _server


def shutdown_server() -> None:
    """Stop the process's meshcat server if one runs (also done at exit)."""
    global _server
    with _server_lock:
        if _server is not None:
            _server.close()
            _server = None


atexit.register(shutdown_server)


class _Window:
    """What meshcat's Visualizer sends commands to: a local copy of the scene tree (always kept, for
    :meth:`ArmView.to_html`) and, with a server, a ZeroMQ REQ socket with timeouts."""

    def __init__(self, server: MeshcatServer | None):
        import umsgpack
        from meshcat.servers.tree import SceneTree

        self._pack = umsgpack.packb
        self.tree = SceneTree()
        self.server = server
        self.socket = None
        self.web_url = None if server is None else server.web_url
        if server is not None:
            self._connect()

    def _connect(self):
        import zmq

        if self.socket is not None:
            self.socket.close(linger=0)
        self.socket = zmq.Context.instance().socket(zmq.REQ)
        self.socket.setsockopt(zmq.LINGER, 0)
        self.socket.setsockopt(zmq.RCVTIMEO, TIMEOUT_MS)
        self.socket.setsockopt(zmq.SNDTIMEO, TIMEOUT_MS)
        self.socket.connect(self.server.zmq_url)

    def send(self, command):
        from meshcat.commands import SetTransform

        if isinstance(command, SetTransform):  # the hot path: plain floats pack several times faster
            data = {"type": "set_transform", "path": command.path.lower(),
                    "matrix": np.asarray(command.matrix, dtype=float).T.ravel().tolist()}
        else:
            data = command.lower()
        packed = self._pack(data)
        self._record(data["type"], data["path"], packed, data.get("property"))
        if self.socket is not None:
            import zmq

            try:
                self.socket.send_multipart([data["type"].encode(), data["path"].encode(), packed])
                self.socket.recv()
            except zmq.ZMQError as exc:
                self._connect()  # a REQ socket that timed out cannot be reused
                raise RuntimeError(f"the meshcat server at {self.server.zmq_url} did not answer ({exc}); "
                                   "the scene is still recorded for to_html()") from None

    def _record(self, kind, path, packed, key=None):
        import umsgpack
        from meshcat.servers.tree import SceneTree, find_node

        parts = [p for p in path.split("/") if p]
        if kind == "delete":
            if parts:
                parent = find_node(self.tree, parts[:-1])
                parent.pop(parts[-1], None)
            else:
                self.tree = SceneTree()
            return
        node = find_node(self.tree, parts)
        if kind == "set_transform":
            node.transform = packed
        elif kind == "set_object":
            node.object = packed
            node.properties = []
        elif kind == "set_property":  # the last value of each property (a camera re-aimed often stays one entry)
            node.properties = [p for p in node.properties if umsgpack.unpackb(p).get("property") != key]
            node.properties.append(packed)
        elif kind == "set_animation":
            node.animation = packed

    def static_html(self) -> str:
        """The scene as one self-contained HTML page (meshcat's viewer script inlined), as meshcat's
        server builds it for ``static_html()``, from this view's own record of the scene."""
        import base64

        import meshcat
        from meshcat.servers.tree import walk

        commands = []
        for node in walk(self.tree):
            for blob in ([node.object] + list(node.properties) + [node.transform, node.animation]):
                if blob is not None:
                    commands.append('fetch("data:application/octet-binary;base64,'
                                    f'{base64.b64encode(blob).decode()}")'
                                    ".then(r => r.arrayBuffer())"
                                    ".then(b => viewer.handle_command_bytearray(new Uint8Array(b)));")
        script = Path(meshcat.__file__).parent.joinpath("viewer", "dist", "main.min.js").read_text(encoding="utf-8")
        controls = "true" if self.tree.animation is not None else "false"
        return _page(f"<script>\n{script}\n</script>", "", controls, "\n".join(commands))

    def close(self):
        if self.socket is not None:
            self.socket.close(linger=0)
            self.socket = None


_COLORS = {"body": 0x9aa3ad, "revolute": 0xf28e2b, "prismatic": 0x59a14f, "com": 0x333333,
           "payload": 0xd4a017, "base": 0x555b66, "spacecraft": 0x3b5b92,
           "floor": 0x8a929c}
HEIGHT, MIN_HEIGHT, MIN_WIDTH = 480, 450, 600  # the view's box in a notebook [px]
FOV = 75.0  # meshcat's vertical field of view [deg]
ASPECT = 4 / 3  # the narrowest view fit() plans for (width / height)
MARGIN = 1.08  # room around the arm in the view
PAD = 0.07  # the joints' size around the frame origins, in units of the arm's size (ArmView.scale)
LOOP = 1_000_000  # repetitions of a looping animation (meshcat 0.3.2 has no endless option)
FLOOR_GRAVITY = 0.01  # [m/s^2] below this (zero g, orbit) no floor is drawn
SPACECRAFT = "spacecraft"  # the node of the spacecraft body {B} (its transform is T(I,B)), below a view's root
_keys = itertools.count(1)


def _rotation_to_down(gravity) -> np.ndarray:
    """4x4 rotation R with R @ g_hat = -z (the shortest rotation); identity under zero gravity."""
    g = np.asarray(gravity, dtype=float)
    out = np.eye(4)
    norm = np.linalg.norm(g)
    if norm < 1e-12:
        return out
    a, b = g / norm, np.array([0.0, 0.0, -1.0])
    v, c = np.cross(a, b), float(a @ b)
    if c < -1 + 1e-12:  # gravity along +z: turn half a revolution about x
        out[:3, :3] = np.diag([1.0, -1.0, -1.0])
        return out
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    out[:3, :3] = np.eye(3) + vx + vx @ vx / (1 + c)
    return out


def _segment(p0, p1, tiny=1e-9) -> np.ndarray:
    """Transform that maps a unit-height cylinder along y (meshcat's) onto the segment p0 -> p1."""
    p0, p1 = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
    delta = p1 - p0
    length = float(np.linalg.norm(delta))
    out = np.eye(4)
    out[:3, 3] = (p0 + p1) / 2
    if length < tiny:
        out[:3, :3] *= tiny  # coincident origins: nothing to draw (a zero scale would not decompose)
        return out
    y = delta / length
    helper = np.array([1.0, 0, 0]) if abs(y[0]) < 0.9 else np.array([0, 0, 1.0])
    x = np.cross(y, helper)
    x /= np.linalg.norm(x)
    z = np.cross(x, y)
    out[:3, 0], out[:3, 1], out[:3, 2] = x, y * length, z
    return out


_Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])  # meshcat's y axis onto z


def spacecraft_box(robot):
    """The box drawn for the spacecraft body of a free-floating ``robot``: (edges (3,) [m], 4x4 pose of
    the box centre in {B}), and where the size comes from (``"parameters Lx, Ly, Lz"`` or
    ``"equivalent uniform box"``). See the module docstring."""
    from spacedyn.algorithms.floating_base import base_data

    base = base_data(robot)
    names = ("Lx", "Ly", "Lz")
    if all(name in robot.parameters for name in names):
        edges = np.array([float(robot.parameters[name]) for name in names])
        if np.all(np.isfinite(edges)) and np.all(edges > 0):
            return edges, np.eye(4), "parameters Lx, Ly, Lz"
    mass = float(base.mass)
    inertia = np.array(base.inertia, dtype=float)
    pose = _translate(*[float(c) for c in base.com])
    off = inertia - np.diag(np.diag(inertia))
    if np.abs(off).max() <= 1e-12 * max(np.trace(inertia), 1e-300):
        moments, axes = np.diag(inertia).copy(), np.eye(3)
    else:
        moments, axes = np.linalg.eigh(inertia)
        order = np.argmax(np.abs(axes), axis=0)  # keep the box's edges near the axes of {B} they follow
        if sorted(order) == [0, 1, 2]:
            moments, axes = moments[np.argsort(order)], axes[:, np.argsort(order)]
        axes = axes * np.where(np.diag(axes) < 0, -1.0, 1.0)
        if np.linalg.det(axes) < 0:
            axes[:, 2] = -axes[:, 2]
    pose[:3, :3] = axes
    squares = 6.0 * (moments.sum() - 2 * moments) / mass if mass > 0 else np.zeros(3)
    edges = np.sqrt(np.clip(squares, 0.0, None))
    floor = 0.05 * max(float(edges.max()), 1e-3)  # a flat or degenerate inertia still gets a visible slab
    return np.maximum(edges, floor), pose, "equivalent uniform box"


class ArmView:
    """The arm of ``robot`` drawn in meshcat; :meth:`show` moves it to joint values q [rad or m].

    ``server=True`` (default) draws into the process's meshcat server (started on first use, on
    127.0.0.1); ``server=False`` only records the scene for :meth:`to_html`. ``frames=True`` adds a
    triad on every link frame; ``payload`` is a mass [kg] drawn at the tool origin. ``q`` is the
    initial pose (zeros by default). Several views share the one server: building a view (or
    :meth:`set_robot`) clears the others from the live scene; each keeps its own record for to_html.

    A robot with a free-floating base is drawn on its spacecraft (a box sized from the parameters
    ``Lx, Ly, Lz`` if the robot has them, else the equivalent uniform box of the base mass and
    inertia; see the module docstring), with the base centre of mass; ``pose`` (7,) is the initial
    spacecraft pose [x, y, z, qx, qy, qz, qw] in the inertial frame (:data:`spacedyn.floating.IDENTITY_POSE`
    by default), and :meth:`show` and :meth:`animate` move the spacecraft too.

    The camera: :meth:`fit` (run by :meth:`set_robot` and :meth:`animate`) aims it at the arm; after it,
    ``target`` is the aimed-at point [m] in the scene (frame {0} turned gravity-down, or the inertial frame
    of a free-floating robot), which the view's root is shifted onto the viewer's orbit centre, and
    ``camera_distance`` [m] the camera's distance from it. ``floor`` is True when a floor is drawn
    (under gravity of at least :data:`FLOOR_GRAVITY` m/s^2, fixed base). In a notebook,
    :meth:`jupyter_cell` (a cell's output) and :meth:`widget` (for a widget layout) show the view.
    """

    def __init__(self, robot, q=None, *, server: bool = True, frames: bool = False, payload: float = 0.0,
                 pose=None):
        import meshcat

        self._window = _Window(meshcat_server() if server else None)
        self.vis = meshcat.Visualizer(window=self._window)
        self.key = f"arm{next(_keys)}"
        self.frames = frames
        self._payload = float(payload)
        self.robot = None
        self.set_robot(robot, q, pose)

    # --- building -------------------------------------------------------------------------------
    @property
    def root(self):
        return self.vis["spacedyn"][self.key]

    @property
    def floating(self) -> bool:
        """True when the robot has a free-floating base (drawn on its spacecraft)."""
        return getattr(self.robot, "base", None) is not None

    def set_robot(self, robot, q=None, pose=None) -> None:
        """Draw another robot (rebuilds the scene: use after a change of the arm, not of q). ``pose``: the
        spacecraft pose (7,) of a free-floating robot (identity by default; not allowed for a fixed base)."""
        import meshcat.geometry as g

        self.robot = robot
        n = robot.dof
        self._sent = {}
        floating = self.floating
        if floating:
            from spacedyn.algorithms.floating_base import IDENTITY_POSE, base_data

            base = base_data(robot)  # checks the base (zero gravity, numeric robot) before drawing
            self.pose = self._check_pose(IDENTITY_POSE if pose is None else pose)
        else:
            if pose is not None:
                raise ValueError(f"{robot.name} has a fixed base: it takes no spacecraft pose")
            self.pose = None
        # Frame {i} is a child of {i-1} with transform T(i-1,i): moving joint i re-sends one transform.
        # A free-floating arm hangs under the spacecraft node: moving the spacecraft re-sends one transform.
        self._paths = [f"{SPACECRAFT}/frame0" if floating else "frame0"]
        for i in range(1, n + 1):
            self._paths.append(f"{self._paths[-1]}/frame{i}")
        self._paths.append(f"{self._paths[-1]}/tool")
        q0 = np.zeros(n) if q is None else self._check(q)
        poses = frame_poses(robot, np.zeros(n))
        origins = np.array([p[:3, 3] for p in poses])
        reach = float(np.sum(np.linalg.norm(np.diff(origins, axis=0), axis=1)))
        if floating:
            box, box_pose, self.box_source = spacecraft_box(robot)
            reach = max(reach, float(np.linalg.norm(box)))
        self.scale = s = max(reach, 0.05)
        chain = robot.chain()
        masses = np.array([float(link.mass) for link in chain.links])
        self._mass_ref = float(masses.max()) if masses.max() > 0 else 1.0

        self.vis["spacedyn"].delete()  # the live scene shows one arm: this one
        self._window.tree.animation = None  # an animation of the arm drawn before does not apply
        root = self.root
        material = lambda name, **kw: g.MeshLambertMaterial(color=_COLORS[name], **kw)  # noqa: E731
        if floating:
            body = root[SPACECRAFT]
            body["box"].set_object(g.Box([float(e) for e in box]),
                                   material("spacecraft", opacity=0.8, transparent=True))
            body["box"].set_transform(box_pose)
            body["triad"].set_object(g.triad(0.12 * s))
            radius = 0.045 * s * np.cbrt(float(base.mass) / self._mass_ref)
            radius = min(max(radius, 0.006 * s), 0.3 * float(box.min()))
            body["com"].set_object(g.Sphere(radius), material("com"))
            body["com"].set_transform(_translate(*[float(c) for c in base.com]))
            self._frame0 = np.eye(4)  # T(B,0), fixed
            self._frame0[:3, :3] = np.array(base.rotation, dtype=float)
            self._frame0[:3, 3] = np.array(base.mount, dtype=float)
            self._box = (box, box_pose)
        else:
            self.box_source = self._box = None
            mount = frame_poses(robot, np.zeros(n))[0]  # T(W,0): identity unless the fixed base is mounted
            # frame {0} in the scene: the world turned so that gravity points down the screen
            self._frame0 = _rotation_to_down(world_gravity(chain)) @ mount
        # The one place frame {0} is placed in its parent node (the spacecraft, or the view's root).
        root[self._paths[0]].set_transform(self._frame0)
        base = root[self._paths[0]]
        base["base"].set_object(g.Cylinder(0.02 * s, 0.08 * s), material("base"))
        base["base"].set_transform(_translate(0, 0, -0.01 * s) @ _Y_TO_Z)
        base["triad"].set_object(g.triad(0.15 * s))
        for k in range(n + 1):
            root[self._paths[k]]["body"].set_object(g.Cylinder(1.0, 0.018 * s),
                                                     material("body", opacity=0.9, transparent=True))
        for i, link in enumerate(chain.links, start=1):
            frame = root[self._paths[i]]
            if link.revolute:
                frame["joint"].set_object(g.Cylinder(0.09 * s, 0.032 * s), material("revolute"))
                frame["joint"].set_transform(_Y_TO_Z)
            else:
                frame["joint"].set_object(g.Box([0.045 * s, 0.045 * s, 0.12 * s]), material("prismatic"))
            if link.mass > 0:
                radius = 0.045 * s * np.cbrt(float(link.mass) / self._mass_ref)
                frame["com"].set_object(g.Sphere(max(radius, 0.006 * s)), material("com"))
                frame["com"].set_transform(_translate(*[float(c) for c in link.com]))
            if self.frames:
                frame["triad"].set_object(g.triad(0.1 * s))
        tool = root[self._paths[-1]]
        tool["triad"].set_object(g.triad(0.12 * s))
        tool["payload"].set_object(g.Sphere(1.0), material("payload"))
        self._draw_payload()
        self._axis = _planar_axis(_poses_in_base(robot, np.zeros(n)), chain.links)
        self._stage(robot)
        self.show(q0, self.pose)
        self.fit()

    def _stage(self, robot) -> None:
        """Background, floor and lights: a plain light background, meshcat's own axes hidden (the base
        triad marks {0}), the floor grid only under gravity (hidden in orbit, at zero g and for a
        free-floating robot), at the foot of the base, with cells of about a quarter of the arm's size."""
        self.vis["/Background"].set_property("top_color", [0.97, 0.97, 0.98])
        self.vis["/Background"].set_property("bottom_color", [0.82, 0.85, 0.89])
        self.vis["/Axes"].set_property("visible", False)
        self.vis["/Grid"].set_property("visible", False)  # 20 m wide, and long lines through the camera plane
        gravity = float(np.linalg.norm(np.asarray(robot.chain().gravity, dtype=float)))
        self.floor = not self.floating and gravity >= FLOOR_GRAVITY
        if self.floor:
            import meshcat.geometry as g

            self.root["floor"].set_object(g.LineSegments(g.PointsGeometry(_floor_grid(self.scale)),
                                                         g.LineBasicMaterial(color=_COLORS["floor"])))

    # --- the camera -----------------------------------------------------------------------------
    def _scene_points(self, q, pose=None) -> np.ndarray:
        """(k, 3) points [m] that bound the drawn arm at joint values ``q`` (and spacecraft ``pose``), in
        the scene before centring: frame origins, the payload's centre, the spacecraft box's corners."""
        poses = _poses_in_base(self.robot, q)
        if self.floating:
            placement = self._spacecraft_transform(self.pose if pose is None else pose)
            edges, box_pose = self._box
            corners = np.array(list(itertools.product(*[(-e / 2, e / 2) for e in edges])))
            box = (placement @ box_pose)[:3, :3] @ corners.T + (placement @ box_pose)[:3, 3:4]
            placement = placement @ self._frame0
        else:
            placement, box = self._frame0, np.zeros((3, 0))
        points = np.array([(placement @ T)[:3, 3] for T in poses])
        tool = placement @ poses[-1]
        payload = tool[:3, :3] @ self._payload_centre() + tool[:3, 3]
        return np.vstack([points, payload, box.T])

    def fit(self, qs=None, poses=None) -> None:
        """Aim the camera at the arm and come as close as the whole arm allows: at the current pose, or
        over all joint values ``qs`` (N, n) [rad or m] (and spacecraft poses ``poses`` (N, 7)), e.g. a
        trajectory. A planar arm (revolute axes parallel, prismatic ones at right angles to them) is
        seen face-on, along the common axis; any other from the front right, above. The camera looks at
        the centre of the arm's bounding box (the view's root is shifted so that this centre is the
        viewer's orbit centre) from the distance at which the box fits meshcat's 75-degree field of view
        in a view at least 4:3 wide, plus a margin. Called by :meth:`set_robot`; the user's own camera
        moves (mouse) are overridden, a pan too in this module's pages (the live view of
        :meth:`jupyter_cell` and :meth:`widget`, and :meth:`to_html`; meshcat's own page at :attr:`url`
        keeps a panned orbit centre). The floor follows the base."""
        if qs is None:
            qs = [self.q]
            poses = None if self.pose is None else [self.pose]
        qs = np.atleast_2d(np.asarray(qs, dtype=float))
        if poses is not None:
            poses = np.atleast_2d(np.asarray(poses, dtype=float))
            if len(poses) != len(qs):
                raise ValueError(f"poses must be ({len(qs)}, 7), one per row of qs; got {poses.shape}")
        points = np.vstack([self._scene_points(self._check(q), None if poses is None else poses[k])
                            for k, q in enumerate(qs)])
        toward = self._view_direction()  # unit vector from the arm to the camera, scene axes
        up_hint = np.array([0.0, 0.0, 1.0]) if abs(toward[2]) < 0.999 else np.array([0.0, 1.0, 0.0])
        right = np.cross(-toward, up_hint)
        right /= np.linalg.norm(right)
        up = np.cross(right, -toward)
        basis = np.array([right, up, -toward])  # rows: screen right, screen up, depth (away from the camera)
        local = points @ basis.T
        pad = PAD * self.scale  # the joints' and bodies' thickness around the frame origins
        low, high = local.min(axis=0) - pad, local.max(axis=0) + pad
        middle = (low + high) / 2
        centre = basis.T @ middle
        tan_v = np.tan(np.radians(FOV / 2))
        tan_h = tan_v * ASPECT
        # a point (x, y) off the centre, z farther than it, is in view when |y| <= tan_v (d + z), ...
        offsets = np.abs(local[:, :2] - middle[:2]) + pad
        depth = local[:, 2] - middle[2] - pad
        need = np.maximum(MARGIN * offsets[:, 0] / tan_h, MARGIN * offsets[:, 1] / tan_v) - depth
        distance = max(float(need.max()), 0.3 * self.scale)
        half = (high - low) / 2
        self.root.set_transform(_translate(*(-centre)))
        # the orbit centre back at the origin (after a pan): a property only this module's pages read
        self.vis["/Cameras/default"].set_property("target", [0.0, 0.0, 0.0])
        camera = self.vis["/Cameras/default/rotated/<object>"]
        offset = distance * toward  # scene axes (z up); meshcat's camera frame has y up: (x, z, -y)
        camera.set_property("position", [float(offset[0]), float(offset[2]), float(-offset[1])])
        camera.set_property("near", float(max(1e-3, 0.01 * distance)))
        camera.set_property("far", float(max(100.0, 20 * (distance + 2 * half.max()))))
        self.target, self.camera_distance = centre, float(distance)
        if self.floor:
            # the lowest point of the base cylinder (radius 0.02 s, from -0.05 s to 0.03 s along z0)
            axis_z = abs(float(self._frame0[2, 2]))
            foot = self._frame0[:3, :3] @ [0.0, 0.0, -0.01 * self.scale] + self._frame0[:3, 3]
            foot[2] -= self.scale * (0.04 * axis_z + 0.02 * np.sqrt(max(0.0, 1 - axis_z ** 2)))
            self.root["floor"].set_transform(_translate(*foot))

    def _view_direction(self) -> np.ndarray:
        """Unit vector from the arm towards the camera, in the scene: along the common axis of a planar
        arm (as drawn, gravity down), else from the front right and above."""
        if self._axis is None:
            direction = np.array([1.6, -1.2, 0.9])
        else:
            placement = self._frame0
            if self.floating:
                placement = self._spacecraft_transform(self.pose) @ placement
            direction = placement[:3, :3] @ self._axis
            if abs(direction[2]) > 0.999:  # looking straight down (or up): keep +y up the screen
                direction = direction + np.array([0.0, -2e-3, 0.0])
        return direction / np.linalg.norm(direction)

    def _draw_payload(self):
        """The robot's own payload at its centre of mass in {T}, plus an extra ``payload`` mass at the
        tool origin (the designer's), as one sphere at their common centre of mass."""
        mass, centre = self._payload_mass(), self._payload_centre()
        radius = 0.05 * self.scale * np.cbrt(mass / self._mass_ref) if mass > 0 else 0.0
        radius = min(max(radius, 0.012 * self.scale), 0.12 * self.scale) if mass > 0 else 1e-9
        transform = np.diag([radius, radius, radius, 1.0])
        transform[:3, 3] = centre
        self.root[self._paths[-1]]["payload"].set_transform(transform)

    def _payload_mass(self) -> float:
        carried = self.robot.payload
        return (0.0 if carried is None else float(self.robot.evaluate(carried.mass))) + self._payload

    def _payload_centre(self) -> np.ndarray:
        """The centre of mass [m] of the robot's own payload and the extra one, in {T} (0 without any)."""
        carried, mass = self.robot.payload, self._payload_mass()
        if carried is None or mass <= 0:
            return np.zeros(3)
        own = float(self.robot.evaluate(carried.mass))
        return own / mass * np.array([float(self.robot.evaluate(c)) for c in carried.com])

    @property
    def payload(self) -> float:
        """Extra payload mass [kg] drawn at the tool origin, besides the robot's own payload (0: none)."""
        return self._payload

    @payload.setter
    def payload(self, mass: float) -> None:
        mass = float(mass)
        if not mass >= 0:
            raise ValueError(f"payload mass must be >= 0 kg, got {mass}")
        if mass != self._payload:
            self._payload = mass
            self._draw_payload()

    # --- moving ---------------------------------------------------------------------------------
    def transforms(self, q, pose=None) -> dict:
        """Scene path (below this view's root) -> 4x4 transform, of every part that moves with the joints:
        frame {i} relative to {i-1} (T(i-1,i)), the tool relative to {n}, and each link body (a
        cylinder from the origin of {k} to the origin of {k+1}, in {k}). For a free-floating robot also
        the spacecraft, T(I,B), at ``pose`` (7,) (the current spacecraft pose if None)."""
        q = self._check(q)
        relative = link_transforms(self.robot, q)
        out = {}
        if self.floating:
            out[SPACECRAFT] = self._spacecraft_transform(self.pose if pose is None else pose)
        elif pose is not None:
            raise ValueError(f"{self.robot.name} has a fixed base: it takes no spacecraft pose")
        for k, transform in enumerate(relative, start=1):
            out[self._paths[k]] = transform
            out[self._paths[k - 1] + "/body"] = _segment(np.zeros(3), transform[:3, 3])
        return out

    def _check(self, q):
        q = np.asarray(q, dtype=float)
        if q.shape != (self.robot.dof,):
            raise ValueError(f"q has shape {q.shape}; this {self.robot.dof}-DoF arm needs ({self.robot.dof},)")
        return q

    def _check_pose(self, pose):
        pose = np.asarray(pose, dtype=float)
        if pose.shape != (7,) or not np.all(np.isfinite(pose)) or not np.linalg.norm(pose[3:]) > 0:
            raise ValueError(f"pose must be 7 finite numbers [x, y, z, qx, qy, qz, qw] with a non-zero "
                             f"quaternion; got {pose.tolist() if pose.size <= 14 else pose.shape}")
        return pose

    def _spacecraft_transform(self, pose):
        from spacedyn.numeric.floating import spacecraft_pose

        return spacecraft_pose(self.robot, self._check_pose(pose))

    def show(self, q, pose=None) -> None:
        """Move the arm to joint values ``q`` (n,) [rad or m] and, for a free-floating robot, the
        spacecraft to ``pose`` (7,) [x, y, z, qx, qy, qz, qw] (base centre of mass in {I}, quaternion of
        {B}, scalar last; None keeps the spacecraft where it is). Sets transforms only, and only those
        that changed: moving one revolute joint sends one transform to the viewer, and so does moving
        the spacecraft (the arm hangs under it)."""
        q = self._check(q)
        if self.floating:
            pose = self.pose if pose is None else self._check_pose(pose)
        elif pose is not None:
            raise ValueError(f"{self.robot.name} has a fixed base: it takes no spacecraft pose")
        relative = link_transforms(self.robot, q)
        root = self.root
        if pose is not None:
            self._set(root, SPACECRAFT, self._spacecraft_transform(pose))
            self.pose = pose
        for k, transform in enumerate(relative, start=1):
            self._set(root, self._paths[k], transform)
            origin = transform[:3, 3]
            key = self._paths[k - 1] + "/body"
            last = self._sent.get(key)
            if last is None or not np.array_equal(last, origin):
                root[key].set_transform(_segment(np.zeros(3), origin))
                self._sent[key] = origin
        self.q = q

    def _set(self, root, path, matrix):
        last = self._sent.get(path)
        if last is None or not np.array_equal(last, matrix):
            root[path].set_transform(matrix)
            self._sent[path] = matrix

    def animate(self, times, qs, poses=None, play: bool = True, repetitions: int = 1, fps: int = 30, *,
                loop: bool = False, fit: bool = True) -> None:
        """Play the trajectory ``qs`` (N, n) at ``times`` (N,) [s] with meshcat's animation (in the live
        view and in the page of :meth:`to_html`), ``repetitions`` times, or over and over with
        ``loop=True``. The viewer's controls panel holds play, pause, reset and a time slider (open in
        the page of :meth:`to_html` and in ``jupyter_cell(controls=True)``). The arm ends where the
        trajectory ends. ``fit=True`` first aims the camera at the whole motion (:meth:`fit`).

        For a free-floating robot, ``poses`` (N, 7) are the spacecraft poses at those times (as
        ``traj.pose`` of :func:`spacedyn.floating.simulate_floating`: ``view.animate(traj.t, traj.q,
        traj.pose)``); None keeps the spacecraft at its current pose all along. A fixed-base robot takes none.
        ``play`` given as the third positional argument (the signature before ``poses``) still works."""
        from meshcat.animation import Animation

        if isinstance(poses, bool):  # the old positional signature animate(times, qs, play, ...)
            poses, play = None, poses
        times = np.asarray(times, dtype=float)
        qs = np.asarray(qs, dtype=float)
        if qs.ndim != 2 or qs.shape[1] != self.robot.dof or times.shape != (len(qs),):
            raise ValueError(f"qs must be (N, {self.robot.dof}) with one time per row; got {qs.shape} "
                             f"and {times.shape}")
        if poses is not None:
            if not self.floating:
                raise ValueError(f"{self.robot.name} has a fixed base: it takes no spacecraft poses")
            poses = np.asarray(poses, dtype=float)
            if poses.shape != (len(qs), 7):
                raise ValueError(f"poses must be ({len(qs)}, 7), one per row of qs; got {poses.shape}")
            poses = np.array([self._check_pose(p) for p in poses])
        if fit:
            self.fit(qs, poses)
        animation = Animation(default_framerate=fps)
        root = self.root
        for k, (t, q) in enumerate(zip(times - times[0], qs)):
            with animation.at_frame(root, int(round(t * fps))) as frame:
                pose = None if poses is None else poses[k]
                for path, matrix in self.transforms(q, pose).items():
                    if path.endswith("/body"):  # a scaled cylinder: rotation and scale as separate tracks
                        scale = _scale_of(matrix)
                        matrix = matrix.copy()
                        matrix[:3, :3] /= scale
                        frame[path].set_property("scale", "vector3", scale)
                    frame[path].set_transform(matrix)
        self.vis.set_animation(animation, play=play, repetitions=LOOP if loop else int(repetitions))
        self._sent = {}
        self.q = qs[-1]
        if poses is not None:
            self.pose = poses[-1]

    # --- sharing --------------------------------------------------------------------------------
    @property
    def url(self) -> str | None:
        """The live viewer's address (http://127.0.0.1:PORT/static/), or None without a server."""
        return self._window.web_url

    def static_html(self) -> str:
        """This view's scene (with its animation, if any) as one self-contained HTML page."""
        return self._window.static_html()

    def to_html(self, path) -> Path:
        """Write :meth:`static_html` to ``path`` (atomically) and return the path. The page shows the arm
        without any server: open it in a browser, or share it."""
        path = Path(path)
        write_atomic(path, self.static_html())
        return path

    def jupyter_cell(self, height: int = HEIGHT, controls: bool = False):
        """The view for a notebook cell: the live viewer in an iframe (or the static page, without a
        server), the full width of the cell, ``height`` px high [px], resizable by its lower right
        corner. ``controls=True`` opens the viewer's controls panel (an animation's play, pause, reset
        and time slider). Make it the last expression of the cell."""
        from IPython.display import HTML

        return HTML(self._iframe(height, controls))

    def widget(self, height: int = HEIGHT, controls: bool = False):
        """The view as an ``ipywidgets.HTML`` to place in a widget layout: the iframe of
        :meth:`jupyter_cell`, the full width of its box but at least 600 px wide, ``height`` px high
        (at least 450), resizable by its lower right corner."""
        import ipywidgets

        return ipywidgets.HTML(self._iframe(height, controls), layout=ipywidgets.Layout(width="100%"))

    def _iframe(self, height: int = HEIGHT, controls: bool = False) -> str:
        """The iframe of the view in a box ``height`` px high (at least 450), the full width of its
        parent and at least 600 px wide, resizable (CSS ``resize: both``)."""
        height = max(int(height), MIN_HEIGHT)
        if self.url is not None:
            page = self.url + "spacedyn.html" + ("?controls=open" if controls else "")
            source = f'src="{_html.escape(page)}"'
        else:
            source = f'srcdoc="{_html.escape(self.static_html())}"'
        return (f'<div class="spacedyn-view" style="height: {height}px; width: 100%; min-width: {MIN_WIDTH}px; '
                f'min-height: {MIN_HEIGHT}px; overflow: hidden; resize: both; box-sizing: border-box">'
                f'<iframe {source} style="width: 100%; height: 100%; border: none; display: block"></iframe></div>')

    def _repr_html_(self) -> str:
        return self._iframe()

    def __repr__(self) -> str:
        where = self.url or "no server"
        floating = ", free-floating" if self.floating else ""
        return f"ArmView({self.robot.name}, {self.robot.dof} joints{floating}, {where})"

    def close(self) -> None:
        """Remove this arm from the live scene and close the connection (the server keeps running)."""
        if self._window.socket is not None:
            with contextlib.suppress(RuntimeError):
                self.root.delete()
        self._window.close()


def _planar_axis(poses, links, tol=1e-6):
    """The common joint axis (unit 3-vector in {0}) of a planar arm: every revolute axis parallel to it and
    every prismatic axis at right angles to it, from the frame poses at q = 0 ({0}, ..., {n}, {T}). None
    for any other arm (or one without a revolute joint)."""
    axes = [np.asarray(T[:3, 2], dtype=float) for T in poses[1:len(links) + 1]]
    revolute = [a for a, link in zip(axes, links) if link.revolute]
    if not revolute:
        return None
    common = revolute[0] / np.linalg.norm(revolute[0])
    for a, link in zip(axes, links):
        if (link.revolute and np.linalg.norm(np.cross(a, common)) > tol) or \
                (not link.revolute and abs(float(a @ common)) > tol):
            return None
    return common


def _floor_grid(size, cells=12, pieces=12) -> np.ndarray:
    """(3, k) end points of the floor's line segments [m]: a square grid 3 ``size`` wide in the x-y plane,
    centred on the origin, ``cells`` cells a side; each line cut into ``pieces`` segments (a long line
    crossing the camera's plane is dropped by some renderers)."""
    ticks = np.linspace(-1.5 * size, 1.5 * size, cells + 1)
    cuts = np.linspace(-1.5 * size, 1.5 * size, pieces + 1)
    segments = []
    for t in ticks:
        for a, b in zip(cuts[:-1], cuts[1:]):
            segments += [(a, t, 0.0), (b, t, 0.0), (t, a, 0.0), (t, b, 0.0)]
    return np.array(segments, dtype=np.float32).T


def _poses_in_base(robot, q) -> list:
    """T(0,i) of frames {0}, ..., {n}, {T} in the base frame {0} (frame_poses gives a mounted arm's in the
    world; the scene places {0} itself, with ``_frame0``)."""
    poses = frame_poses(robot, q)
    base = np.linalg.inv(poses[0])
    return [base @ T for T in poses]


def _translate(x, y, z) -> np.ndarray:
    out = np.eye(4)
    out[:3, 3] = (x, y, z)
    return out


def _scale_of(matrix) -> list:
    return [float(np.linalg.norm(matrix[:3, k])) for k in range(3)]
