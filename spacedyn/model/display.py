"""Showing a robot as its DH and inertia table, as text and as HTML."""

from __future__ import annotations

import html

import sympy as sp

from spacedyn.core.expressions import as_expr


def _fmt(expr) -> str:
    expr = as_expr(expr)
    if expr.is_Float:
        return f"{float(expr):.6g}"
    return sp.sstr(expr, full_prec=False)


def _rows(robot):
    header = ["i", "joint", "a(i-1) [m]", "alpha(i-1) [rad]", "d(i) [m]", "theta(i) [rad]", "mass [kg]", "com [m]",
              "Ixx Iyy Izz about com [kg m^2]", "Ixy Ixz Iyz [kg m^2]"]
    rows = []
    for i, link in enumerate(robot.links, start=1):
        inertia = link.inertia
        rows.append([str(i), link.joint, _fmt(link.a), _fmt(link.alpha), _fmt(link.d), _fmt(link.theta),
                     _fmt(link.mass), "[" + ", ".join(_fmt(c) for c in link.com) + "]",
                     " ".join(_fmt(inertia[k, k]) for k in range(3)),
                     " ".join(_fmt(inertia[r, c]) for r, c in ((0, 1), (0, 2), (1, 2)))])
    if robot.tool is not None:
        tool = robot.tool
        rows.append(["T", "fixed", _fmt(tool.a), _fmt(tool.alpha), _fmt(tool.d), _fmt(tool.theta),
                     "", "", "", ""])
    if robot.payload is not None:
        p = robot.payload
        rows.append(["P", "payload", "in {T}", "", "", "", _fmt(p.mass), "[" + ", ".join(_fmt(c) for c in p.com) + "]",
                     " ".join(_fmt(p.inertia[k, k]) for k in range(3)),
                     " ".join(_fmt(p.inertia[r, c]) for r, c in ((0, 1), (0, 2), (1, 2)))])
    if getattr(robot, "mount", None) is not None:
        rows.append(["W", "mount", "xyz [" + ", ".join(_fmt(c) for c in robot.mount.xyz) + "]",
                     "rpy [" + ", ".join(_fmt(c) for c in robot.mount.rpy) + "]", "", "", "", "", "", ""])
    if robot.base is not None:
        base = robot.base
        mount = "mount xyz [" + ", ".join(_fmt(c) for c in base.mount_xyz) + "]"
        rpy = "rpy [" + ", ".join(_fmt(c) for c in base.mount_rpy) + "]"
        rows.append(["B", base.type, mount, rpy, "", "", _fmt(base.mass),
                     "[" + ", ".join(_fmt(c) for c in base.com) + "]",
                     " ".join(_fmt(base.inertia[k, k]) for k in range(3)),
                     " ".join(_fmt(base.inertia[r, c]) for r, c in ((0, 1), (0, 2), (1, 2)))])
    return header, rows


def _summary(robot) -> str:
    gravity = "[" + ", ".join(_fmt(g) for g in robot.gravity) + "] m/s^2"
    params = ", ".join(f"{k} = {v:g}" for k, v in robot.parameters.items()) or "none"
    kind = "symbolic" if robot.is_symbolic else "numeric"
    return f"{robot.name}: {robot.dof}-DoF, {kind}; gravity {gravity}; parameters: {params}"


def text_table(header, rows) -> str:
    """Rows of strings as aligned plain-text columns under ``header``."""
    widths = [max(len(r[k]) for r in [header] + rows) for k in range(len(header))]
    line = lambda cells: "  ".join(c.ljust(w) for c, w in zip(cells, widths)).rstrip()  # noqa: E731
    return "\n".join([line(header)] + [line(r) for r in rows])


def html_table(header, rows) -> str:
    """Rows of strings as an HTML table (every cell escaped)."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def robot_table_text(robot) -> str:
    """The robot as a plain-text table (modified DH, SI units)."""
    return _summary(robot) + "\n" + text_table(*_rows(robot))


def robot_table_html(robot) -> str:
    """The robot as an HTML table, for Jupyter."""
    return (f"<p><b>{html.escape(robot.name)}</b>: {html.escape(_summary(robot).split(': ', 1)[1])}</p>"
            + html_table(*_rows(robot)))
