"""The 3D view of one arm: :class:`ArmView` (drawn once, then only moved; see the package
docstring of :mod:`spacedyn.applications.view` for what is drawn and how the camera is aimed)."""

from __future__ import annotations

import contextlib
import html as _html
import itertools
from pathlib import Path

import numpy as np

from spacedyn.algorithms.kinematics import frame_poses, link_transforms
from spacedyn.applications.view.scene import (
    ASPECT,
    COLORS,
    FLOOR_GRAVITY,
    FOV,
    HEIGHT,
    LOOP,
    MARGIN,
    MIN_HEIGHT,
    MIN_WIDTH,
    PAD,
    SPACECRAFT,
    Y_TO_Z,
    floor_grid,
    planar_axis,
    poses_in_base,
    rotation_to_down,
    scale_of,
    segment_transform,
    spacecraft_box,
    translation,
)
from spacedyn.applications.view.server import RecordingWindow, meshcat_server
from spacedyn.core.safeio import write_atomic
from spacedyn.model.chain import world_gravity

_keys = itertools.count(1)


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

        self._window = RecordingWindow(meshcat_server() if server else None)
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
        material = lambda name, **kw: g.MeshLambertMaterial(color=COLORS[name], **kw)  # noqa: E731
        if floating:
            body = root[SPACECRAFT]
            body["box"].set_object(g.Box([float(e) for e in box]),
                                   material("spacecraft", opacity=0.8, transparent=True))
            body["box"].set_transform(box_pose)
            body["triad"].set_object(g.triad(0.12 * s))
            radius = 0.045 * s * np.cbrt(float(base.mass) / self._mass_ref)
            radius = min(max(radius, 0.006 * s), 0.3 * float(box.min()))
            body["com"].set_object(g.Sphere(radius), material("com"))
            body["com"].set_transform(translation(*[float(c) for c in base.com]))
            self._frame0 = np.eye(4)  # T(B,0), fixed
            self._frame0[:3, :3] = np.array(base.rotation, dtype=float)
            self._frame0[:3, 3] = np.array(base.mount, dtype=float)
            self._box = (box, box_pose)
        else:
            self.box_source = self._box = None
            mount = frame_poses(robot, np.zeros(n))[0]  # T(W,0): identity unless the fixed base is mounted
            # frame {0} in the scene: the world turned so that gravity points down the screen
            self._frame0 = rotation_to_down(world_gravity(chain)) @ mount
        # The one place frame {0} is placed in its parent node (the spacecraft, or the view's root).
        root[self._paths[0]].set_transform(self._frame0)
        base = root[self._paths[0]]
        base["base"].set_object(g.Cylinder(0.02 * s, 0.08 * s), material("base"))
        base["base"].set_transform(translation(0, 0, -0.01 * s) @ Y_TO_Z)
        base["triad"].set_object(g.triad(0.15 * s))
        for k in range(n + 1):
            root[self._paths[k]]["body"].set_object(g.Cylinder(1.0, 0.018 * s),
                                                     material("body", opacity=0.9, transparent=True))
        for i, link in enumerate(chain.links, start=1):
            frame = root[self._paths[i]]
            if link.revolute:
                frame["joint"].set_object(g.Cylinder(0.09 * s, 0.032 * s), material("revolute"))
                frame["joint"].set_transform(Y_TO_Z)
            else:
                frame["joint"].set_object(g.Box([0.045 * s, 0.045 * s, 0.12 * s]), material("prismatic"))
            if link.mass > 0:
                radius = 0.045 * s * np.cbrt(float(link.mass) / self._mass_ref)
                frame["com"].set_object(g.Sphere(max(radius, 0.006 * s)), material("com"))
                frame["com"].set_transform(translation(*[float(c) for c in link.com]))
            if self.frames:
                frame["triad"].set_object(g.triad(0.1 * s))
        tool = root[self._paths[-1]]
        tool["triad"].set_object(g.triad(0.12 * s))
        tool["payload"].set_object(g.Sphere(1.0), material("payload"))
        self._draw_payload()
        self._axis = planar_axis(poses_in_base(robot, np.zeros(n)), chain.links)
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

            self.root["floor"].set_object(g.LineSegments(g.PointsGeometry(floor_grid(self.scale)),
                                                         g.LineBasicMaterial(color=COLORS["floor"])))

    # --- the camera -----------------------------------------------------------------------------
    def _scene_points(self, q, pose=None) -> np.ndarray:
        """(k, 3) points [m] that bound the drawn arm at joint values ``q`` (and spacecraft ``pose``), in
        the scene before centring: frame origins, the payload's centre, the spacecraft box's corners."""
        poses = poses_in_base(self.robot, q)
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
        self.root.set_transform(translation(*(-centre)))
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
            self.root["floor"].set_transform(translation(*foot))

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
            out[self._paths[k - 1] + "/body"] = segment_transform(np.zeros(3), transform[:3, 3])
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
                root[key].set_transform(segment_transform(np.zeros(3), origin))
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
                        scale = scale_of(matrix)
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
