"""Matplotlib figures: the arm drawn through its frame origins, and torque curves."""

from __future__ import annotations

import numpy as np

from spacedyn.algorithms.kinematics import frame_poses

_AXES = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}


def draw_arm(robot, q, ax=None, plane: str | None = None, frames: bool = True, label: str | None = None,
             color: str = "C0", names: bool | None = None):
    """Draw the arm at joint values ``q`` [rad or m] through the origins of {0} ... {n}, {T}.

    ``plane`` is ``"xy"``, ``"xz"`` or ``"yz"`` of the base frame (a projection) or
    ``"3d"``; by default ``"xy"`` when the arm stays in that plane, else ``"3d"``.
    Joints are circles, the tool a square, centres of mass dots; with ``frames``
    the x (red) and y (green) axes of the base, of each link frame and of the tool are
    drawn above the links, and ``names`` (default: with ``frames``) labels them {0}, {1},
    ..., {T}. Frames at the same origin are labelled once ({4,5,6}). Lengths in m.
    Returns the matplotlib Axes.
    """
    import matplotlib.pyplot as plt

    poses = frame_poses(robot, q)
    origins = np.array([pose[:3, 3] for pose in poses])
    if plane is None:
        plane = "xy" if np.allclose(origins[:, 2], 0, atol=1e-12) else "3d"
    three_d = plane == "3d"
    if ax is None:
        fig = plt.figure(figsize=(4, 4))
        ax = fig.add_subplot(projection="3d") if three_d else fig.add_subplot()
    pick = (lambda p: (p[0], p[1], p[2])) if three_d else (lambda p: (p[_AXES[plane][0]], p[_AXES[plane][1]]))
    ax.plot(*zip(*map(pick, origins)), "-", color=color, lw=3, label=label)
    ax.plot(*zip(*map(pick, origins[1:-1])), "o", color="k", ms=6, mfc="white")
    ax.plot(*pick(origins[-1]), "s", color=color, ms=7)
    chain = robot.chain()
    coms = [pose[:3, :3] @ np.array(link.com, dtype=float) + pose[:3, 3]
            for link, pose in zip(chain.links, poses[1:])]
    ax.plot(*zip(*map(pick, coms)), ".", color="k", ms=8)
    if frames:
        reach = max(np.abs(origins).max(), 1e-3)
        for pose in poses:
            for axis, axis_color in ((0, "r"), (1, "g")):
                tip = pose[:3, 3] + 0.12 * reach * pose[:3, axis]
                ax.plot(*zip(pick(pose[:3, 3]), pick(tip)), "-", color=axis_color, lw=1.2, zorder=5)
    if frames if names is None else names:
        _name_frames(ax, [pick(p) for p in origins], robot.tool is not None, three_d, 0.05 * max(np.abs(origins).max(), 1e-3))
    names = "xyz" if three_d else plane
    ax.set_xlabel(f"{names[0]}$_0$ [m]")
    ax.set_ylabel(f"{names[1]}$_0$ [m]")
    if three_d:
        ax.set_zlabel("z$_0$ [m]")
    else:
        ax.set_aspect("equal")
        ax.grid(True, alpha=0.3)
    return ax


def _name_frames(ax, points, has_tool: bool, three_d: bool, offset: float):
    """Label frame origins {0} ... {n}, {T}; frames at the same point share one label ({4,5,6})."""
    names = [str(k) for k in range(len(points) - 1)] + ["T"]
    if not has_tool:  # {T} is {n}
        names[-2] += ",T"
        points, names = points[:-1], names[:-1]
    groups: list = []
    for point, name in zip(points, names):
        for group in groups:
            if np.allclose(group[0], point, atol=1e-9):
                group[1].append(name)
                break
        else:
            groups.append((np.asarray(point, dtype=float), [name]))
    for point, group in groups:
        text = "{" + ",".join(group) + "}"
        where = point + (0 if three_d else np.array([-offset, offset]))
        ax.text(*where, text, fontsize=9, ha="right", va="bottom", zorder=6,
                bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.7})


def plot_torques(x, tau, xlabel: str, ax=None, joints=None, unit: str = "N m", title: str | None = None):
    """Plot torque curves tau (len(x), n) against ``x``; ``joints`` selects columns (0-based).
    Returns the matplotlib Axes."""
    import matplotlib.pyplot as plt

    tau = np.asarray(tau, dtype=float)
    if ax is None:
        _, ax = plt.subplots(figsize=(5, 3))
    for j in range(tau.shape[1]) if joints is None else joints:
        ax.plot(x, tau[:, j], label=rf"$\tau_{{{j + 1}}}$")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(f"torque [{unit}]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    if title:
        ax.set_title(title)
    return ax


def _task_outcome(report) -> str:
    """"feasible", or which limits fail: "NOT feasible: joint 2 effort limit, joint 1 velocity and
    position limits" (at most three joints named)."""
    if report.feasible:
        return "feasible"
    def listed(kinds):
        return kinds[0] if len(kinds) == 1 else f"{', '.join(kinds[:-1])} and {kinds[-1]}"

    failing = [f"joint {j.joint} {listed(j.limits_failed)} limit{'s' if len(j.limits_failed) > 1 else ''}"
               for j in report.joints if not j.ok]
    if len(failing) > 3:
        failing = failing[:2] + [f"{len(failing) - 2} more joints"]
    return "NOT feasible: " + ", ".join(failing)


def _slowing(report) -> str:
    """"; slowed uniformly: 3.2 s or more" for an infeasible timed motion that slowing can fix, else ""."""
    duration = getattr(report, "uniform_duration", None)
    if report.feasible or duration is None:
        return ""
    return f"\nslowed uniformly: {duration:.4g} s or more"


def plot_task(report, ax=None, normalised: bool = False):
    """tau of every joint along a task against its +-effort band (a :class:`spacedyn.TaskReport`).

    Against t [s] (or the pose number for static poses). ``normalised``: tau / effort [%], with the
    band at +-100 %, so that small torques stay visible beside big ones; joints without an effort
    limit are then left out. Returns the matplotlib Axes.
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4))
    x = report.t if report.t is not None else np.arange(1, len(report.tau) + 1)
    units = sorted({j.unit for j in report.joints})
    for j in report.joints:
        column = report.tau[:, j.joint - 1]
        colour = f"C{(j.joint - 1) % 10}"
        if normalised:
            if j.effort is None:
                continue
            ax.plot(x, 100 * column / j.effort, color=colour, label=rf"$\tau_{{{j.joint}}}$ / limit")
        else:
            ax.plot(x, column, color=colour, label=rf"$\tau_{{{j.joint}}}$")
            if j.effort is not None:
                ax.axhline(j.effort, color=colour, ls="--", lw=0.8)
                ax.axhline(-j.effort, color=colour, ls="--", lw=0.8)
    if normalised:
        ax.axhspan(-100, 100, color="0.9", zorder=0)
        ax.set_ylabel("torque / effort limit [%]")
    else:
        ax.set_ylabel(f"torque [{' or '.join(units)}] (dashed: effort limits)")
    ax.set_xlabel("t [s]" if report.t is not None else "pose")
    ax.set_title(f"{report.robot_name}, gravity {report.gravity_label}: {_task_outcome(report)}{_slowing(report)}")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", ncol=2)
    return ax
