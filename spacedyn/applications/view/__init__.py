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

The modules: :mod:`~spacedyn.applications.view.server` (the meshcat server and the recording window),
:mod:`~spacedyn.applications.view.scene` (colours, sizes and the geometry of the drawing) and
:mod:`~spacedyn.applications.view.arm_view` (:class:`ArmView`).
"""

from spacedyn.applications.view.arm_view import ArmView
from spacedyn.applications.view.scene import SPACECRAFT, spacecraft_box
from spacedyn.applications.view.server import MeshcatServer, meshcat_server, shutdown_server

__all__ = ["SPACECRAFT", "ArmView", "MeshcatServer", "meshcat_server", "shutdown_server", "spacecraft_box"]
