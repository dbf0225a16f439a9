"""``spacedyn check``: validate a robot file, print its joints, masses and reach, and check its physics.

    spacedyn check robots/panda.yaml
    spacedyn check puma560 --states 5000

Exit code 0 when every check passes (warnings allowed), 1 when one fails.
"""

from __future__ import annotations

import math
import sys

import numpy as np

from spacedyn.cli.options import FORMATTER, ROBOT_HELP, check_seed, load, revolute_mask
from spacedyn.cli.output import PROG, Progress, UserError, clip, fmt, text_table

#: most random states of ``check --states`` (1,000,000 take a few seconds for a 7-joint arm)
MAX_STATES = 1_000_000
#: the M(q) check runs in batches of about this many bytes of mass matrices
CHECK_CHUNK_BYTES = 32 * 1024 * 1024


def _value(robot, expr) -> float:
    return float(robot.evaluate(expr))


def _random_states(rng, revolute, count: int):
    """q uniform in [-pi, pi] (revolute) or [-0.5, 0.5] m (prismatic), (count, n)."""
    n = len(revolute)
    return np.where(revolute, rng.uniform(-np.pi, np.pi, (count, n)), rng.uniform(-0.5, 0.5, (count, n)))


def _base_origin(robot) -> np.ndarray:
    """The origin of frame {0} [m] where poses are given: the mount's position, or zero."""
    from spacedyn.algorithms.kinematics import frame_poses

    return np.asarray(frame_poses(robot, np.zeros(robot.dof))[0][:3, 3], dtype=float)


def _body_columns(robot, body, label: str, warns: list) -> tuple:
    """A link's or the payload's mass [kg], its table columns (mass, com [m], principal moments
    [kg m^2], triangle) and whether its moments satisfy the triangle inequality (a warning if not)."""
    mass = _value(robot, body.mass)
    com = [_value(robot, c) for c in body.com]
    tensor = np.array([[_value(robot, body.inertia[r, c]) for c in range(3)] for r in range(3)])
    a, b, c = moments = np.linalg.eigvalsh(tensor)
    ok = bool(c <= a + b + 1e-9 * max(1.0, float(np.abs(tensor).max())))
    if not ok:
        warns.append(f"{label}: principal moments {a:.4g}, {b:.4g}, {c:.4g} kg m^2 break the triangle "
                     "inequality (no real body has them; accepted as given)")
    return mass, [fmt(mass), "[" + ", ".join(fmt(x) for x in com) + "]", ", ".join(fmt(m) for m in moments),
                  "ok" if ok else "BREAKS"], ok


def _check_chunk(n: int) -> int:
    """States per batch of the M(q) check: about CHECK_CHUNK_BYTES of mass matrices at a time."""
    return int(max(1, min(10_000, CHECK_CHUNK_BYTES // (8 * max(1, n) ** 2))))


def _print_links(robot, warns: list) -> tuple:
    """Print the robot's summary and its table of links (and tool, payload); (link mass, payload mass,
    whether every body satisfies the triangle inequality)."""
    n = robot.dof
    print(f"{robot.origin}: {robot.name}" + (f" - {robot.description}" if robot.description else ""))
    with Progress(f"evaluating the {n} links of {robot.name}"):
        gravity = ", ".join(fmt(_value(robot, g)) for g in robot.gravity)
        revolute = sum(t == "revolute" for t in robot.joint_types)
        params = ", ".join(f"{k} = {v:g}" for k, v in robot.parameters.items()) or "none"
        rows = []
        total = 0.0
        triangle_ok = True
        for i, link in enumerate(robot.links, start=1):
            mass, body, ok = _body_columns(robot, link, f"link {i}", warns)
            total += mass
            triangle_ok &= ok
            rows.append([str(i), link.joint, fmt(_value(robot, link.a)), fmt(_value(robot, link.alpha)),
                         fmt(_value(robot, link.d)), fmt(_value(robot, link.theta)), *body])
        if robot.tool is not None:
            t = robot.tool
            rows.append(["tool", "fixed", fmt(_value(robot, t.a)), fmt(_value(robot, t.alpha)),
                         fmt(_value(robot, t.d)), fmt(_value(robot, t.theta)), "", "", "", ""])
        payload_mass = 0.0
        if robot.payload is not None:
            payload_mass, body, ok = _body_columns(robot, robot.payload, "payload", warns)
            triangle_ok &= ok
            rows.append(["payload", "in {T}", "", "", "", "", *body])
    print(f"{n} joints ({revolute} revolute, {n - revolute} prismatic); gravity [{gravity}] m/s^2; "
          f"parameters: {params}\n")
    print(text_table(["joint", "type", "a(i-1) [m]", "alpha(i-1) [rad]", "d(i) [m]", "theta(i) [rad]", "mass [kg]",
                 "com [m]", "principal moments [kg m^2]", "triangle"], rows))
    return total, payload_mass, triangle_ok


def _mass_matrix_check(robot, states: int, seed: int) -> dict:
    """M(q) and the tool's reach at ``states`` random states, in batches: the largest reach [m] and
    asymmetry, the smallest eigenvalue and its q, the largest |eigenvalue| and condition number."""
    from spacedyn.algorithms.kinematics import forward_kinematics
    from spacedyn.numeric.fixed import mass_matrix

    n = robot.dof
    is_revolute = revolute_mask(robot)
    rng = np.random.default_rng(seed)
    chunk = _check_chunk(n)
    reached, asym, smallest, largest, cond, worst_q = 0.0, 0.0, math.inf, 0.0, 0.0, None
    origin = _base_origin(robot)
    with Progress(f"checking M(q) at {states:,} random states"), np.errstate(all="ignore"):
        done = 0
        while done < states:  # in batches: memory grows with the batch, not with --states
            count = min(chunk, states - done)
            q = _random_states(rng, is_revolute, count)
            at_rest = np.where(is_revolute, q, 0.0)  # prismatic joints at 0
            tool = forward_kinematics(robot, at_rest)[:, :3, 3] - origin  # from {0}'s origin, mounted or not
            reached = max(reached, float(np.linalg.norm(tool, axis=1).max()))
            M = mass_matrix(robot, q)
            asym = max(asym, float(np.abs(M - np.swapaxes(M, 1, 2)).max()))
            eig = np.linalg.eigvalsh(M)
            del M
            low = eig[:, 0]
            k = int(np.argmin(low))
            if worst_q is None or low[k] < smallest:
                smallest, worst_q = float(low[k]), q[k].copy()
            largest = max(largest, float(np.abs(eig).max()))
            if cond < math.inf:
                cond = max(cond, float((eig[:, -1] / low).max())) if low.min() > 0 else math.inf
            done += count
    return {"reached": reached, "asym": asym, "smallest": smallest, "largest": largest, "cond": cond,
            "worst_q": worst_q}


def _print_base_and_reach(robot, found: dict, states: int, total: float, payload_mass: float) -> None:
    """The total mass, the base (free-floating or mounted) and the reach."""
    carried = f" and {fmt(payload_mass)} kg of payload" if robot.payload is not None else ""
    print(f"\ntotal mass: {fmt(total + payload_mass)} kg ({fmt(total)} kg of links{carried})")
    base = getattr(robot, "base", None)
    if base is not None:
        print(f"base: free-floating spacecraft of {fmt(_value(robot, base.mass))} kg (the checks below are of the "
              "arm on a base held at rest; see spacedyn.floating for the free-floating system)")
    mount = getattr(robot, "mount", None)
    if mount is not None:
        print(f"base: fixed, frame {{0}} mounted at xyz [{', '.join(fmt(_value(robot, v)) for v in mount.xyz)}] m, "
              f"rpy [{', '.join(fmt(_value(robot, v)) for v in mount.rpy)}] rad in the world frame (poses, the "
              "Jacobian and gravity in world axes)")
    bound = sum(math.hypot(_value(robot, link.a), _value(robot, link.d)) for link in robot.links)
    if robot.tool is not None:
        bound += math.hypot(_value(robot, robot.tool.a), _value(robot, robot.tool.d))
    revolute = sum(t == "revolute" for t in robot.joint_types)
    prismatic = ", prismatic joints at q = 0" if revolute < robot.dof else ""
    print(f"reach: at most {fmt(bound)} m from the base origin (the sum of the DH offsets |(a, d)|); "
          f"{fmt(found['reached'])} m the farthest tool position over {states} random states{prismatic}")


def _print_drives(robot) -> None:
    """Each joint's friction and the limits of its drive and stops, in the joint's units (nothing when the
    file gives none of them: then the table would only say so)."""
    from spacedyn.model.parts import limit_value

    rows, any_given = [], False
    for i, link in enumerate(robot.links):
        rot = link.is_revolute
        viscous, coulomb = _value(robot, link.viscous), _value(robot, link.coulomb)
        limits = {key: limit_value(robot, i, key) for key in ("effort", "velocity", "acceleration", "lower", "upper")}
        any_given = any_given or viscous != 0 or coulomb != 0 or any(v is not None for v in limits.values())
        shown = {key: "-" if value is None else fmt(value) for key, value in limits.items()}
        span = "-" if limits["lower"] is None and limits["upper"] is None else f"[{shown['lower']}, {shown['upper']}]"
        unit = ("N m", "N m s/rad", "rad/s", "rad/s^2", "rad") if rot else ("N", "N s/m", "m/s", "m/s^2", "m")
        rows.append([str(i + 1), f"{fmt(viscous)} {unit[1]}", f"{fmt(coulomb)} {unit[0]}",
                     shown["effort"] if limits["effort"] is None else f"{shown['effort']} {unit[0]}",
                     shown["velocity"] if limits["velocity"] is None else f"{shown['velocity']} {unit[2]}",
                     shown["acceleration"] if limits["acceleration"] is None else f"{shown['acceleration']} {unit[3]}",
                     span if span == "-" else f"{span} {unit[4]}"])
    if not any_given:
        print("\nfriction and drive limits: none in the file (no friction; check-task cannot judge the drives)")
        return
    print("\nfriction and drive limits ('-': not given; check-task reports such a joint without judging it)")
    print(text_table(["joint", "viscous", "Coulomb", "effort", "velocity", "acceleration", "range"], rows))


def cmd_check(args) -> int:
    """``spacedyn check ROBOT [--states N] [--seed S]``: 0 when every check passes, 1 when one fails."""
    from spacedyn.numeric.fixed import mass_matrix

    if args.states < 1:
        raise UserError(f"--states must be at least 1, got {args.states}")
    if args.states > MAX_STATES:
        raise UserError(f"--states must be at most {MAX_STATES:,}, got {clip(f'{args.states:,}', 30)} "
                        "(a million random states already take seconds)")
    check_seed(args.seed)
    robot, notes = load(args.robot, quiet_warnings=True)
    warns, failures = [], []
    total, payload_mass, triangle_ok = _print_links(robot, warns)
    _print_drives(robot)
    states = args.states
    found = _mass_matrix_check(robot, states, args.seed)
    _print_base_and_reach(robot, found, states, total, payload_mass)

    print("\nphysical checks:")
    print("  [ok]   masses and friction >= 0, inertia tensors symmetric positive semi-definite (checked on loading)")
    if triangle_ok:
        bodies = "every link and the payload" if robot.payload is not None else "every link"
        print(f"  [ok]   triangle inequality of the principal moments of inertia, {bodies}")
    for w in warns:
        print(f"  [warn] triangle inequality: {w}")
    for text in notes:
        if "triangle inequality" not in text:
            print(f"  [warn] {text}")
    smallest, scale = found["smallest"], max(1.0, found["largest"])
    if smallest > 1e-12 * scale and found["asym"] <= 1e-9 * scale:
        print(f"  [ok]   M(q) symmetric positive definite at {states} random states (smallest eigenvalue "
              f"{smallest:.4g}, largest condition number {found['cond']:.3g})")
    else:
        worst_q = found["worst_q"]
        qtext = ", ".join(f"{x:.4g}" for x in worst_q)
        with np.errstate(all="ignore"):
            mode = np.linalg.eigh(mass_matrix(robot, worst_q))[1][:, 0]  # the motion that meets no inertia
        joint = int(np.argmax(np.abs(mode))) + 1 if np.isfinite(mode).all() else None
        who = f"joint {joint}" if joint is not None else "a joint"
        failures.append(f"M(q) is not positive definite: eigenvalue {smallest:.4g} at q = [{qtext}] ({who} moves "
                        "no mass or inertia: give the links it carries a mass or an inertia about its axis)")
        print(f"  [FAIL] {failures[-1]}")
    count = len(warns) + len([x for x in notes if "triangle inequality" not in x])
    if failures:
        print(f"\nresult: {len(failures)} check{'s' if len(failures) > 1 else ''} failed")
        print(f"{PROG}: {robot.origin}: {failures[0]}", file=sys.stderr)
        return 1
    print("\nresult: OK" + (f" ({count} warning{'s' if count > 1 else ''})" if count else ""))
    return 0


def register(sub) -> None:
    """Add ``check`` to the command line's subparsers."""
    p = sub.add_parser("check", formatter_class=FORMATTER, help="validate a robot file and check its physics",
                       description="Validate a robot file, print its joints, masses, total mass and reach, and "
                                   "check its physics: the triangle inequality of every link's principal moments "
                                   "of inertia and M(q) symmetric positive definite at random states. Exit code "
                                   "0 when every check passes (warnings allowed), 1 otherwise.",
                       epilog="examples:\n  spacedyn check robots/panda.yaml\n  spacedyn check puma560 --states 5000")
    p.add_argument("robot", help=ROBOT_HELP)
    p.add_argument("--states", type=int, default=1000, help="random states for the M(q) check (default 1000)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random states (default 0)")
    p.set_defaults(handler=cmd_check)
