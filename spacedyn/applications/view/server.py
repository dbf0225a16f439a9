"""The meshcat server of a process and what a view sends its commands to.

:class:`MeshcatServer` runs meshcat's ZeroMQ/websocket bridge in a child process bound to 127.0.0.1
only, stopped at exit and when its parent goes away; :func:`meshcat_server` gives the process's one
server (started on first use), :func:`shutdown_server` stops it. :class:`RecordingWindow` keeps a
local record of the scene tree (for a self-contained page) and sends each command to the server, if
any, with a timeout of :data:`TIMEOUT_MS` [ms], so that nothing waits for a browser.
"""

from __future__ import annotations

import atexit
import os
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np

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


class RecordingWindow:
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
