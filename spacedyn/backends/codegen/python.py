"""Print a :class:`~spacedyn.backends.codegen.program.Program` as one numpy module (one state or a batch)."""

from __future__ import annotations

from spacedyn.backends.codegen.common import (
    BINARY_OPERATORS,
    comment_block,
    header_lines,
    literal,
    operand,
    python_string,
)
from spacedyn.backends.codegen.program import allocate_slots
from spacedyn.core.scalars import REST_BAND

_FUNCTIONS = ("sin", "cos", "tan", "sqrt", "exp", "sign")


def _signatures(program):
    p = ", params=None" if program.parameters else ""
    n = program.dof
    return [
        f"tau(q, qd, qdd, f_ext=None{p}) -> (n,) or (N, n): joint torques/forces, n = {n}",
        f"M(q{p}) -> (n, n) or (N, n, n): mass matrix",
        f"V(q, qd{p}) -> (n,) or (N, n): centrifugal and Coriolis torques",
        f"G(q{p}) -> (n,) or (N, n): gravity torques",
        f"F(qd{p}) -> (n,) or (N, n): joint friction",
        f"pose(q{p}) -> (4, 4) or (N, 4, 4): tool pose T(0,T)",
        f"J(q{p}) -> (6, n) or (N, 6, n): tool-origin geometric Jacobian",
    ] + ([f"Y(q, qd, qdd{p}) -> (n, 10 n) or (N, n, 10 n): dynamic regressor, tau - F = Y pi"]
         if "Y" in program.functions else [])


def _layout(program):
    lines = ["Python: q, qd, qdd are (n,) for one state (Python floats inside, no numpy overhead) or",
             "(N, n) for a batch (every line one numpy operation); f_ext is (6,) or (N, 6)."]
    if program.parameters:
        lines.append("params: a mapping name -> value overriding PARAMETERS (the defaults); numbers. The names")
        lines.append("are the robot file's (Unicode NFKC-normalised, as Python reads identifiers).")
    return lines


def _body(function, program, name):
    slots = allocate_slots(function)
    used = [f for f in _FUNCTIONS if function.uses(f)]
    args = list(function.inputs) + (["p"] if program.parameters else []) + ["_f"]
    lines = [f"def {name}({', '.join(args)}):"]
    if used:
        lines.append(f"    {', '.join(used)}, = {', '.join(f'_f.{f}' for f in used)},")
    groups = function.used_inputs()
    widths = {"q": program.dof, "qd": program.dof, "qdd": program.dof, "f_ext": 6, "p": len(program.parameters)}
    stems = {"q": "q", "qd": "qd", "qdd": "qdd", "f_ext": "w", "p": "p"}
    for group in list(function.inputs) + ["p"]:
        if group in groups:
            stem = stems[group]
            lines.append(f"    {', '.join(f'{stem}{k}' for k in range(widths[group]))}, = {group}")

    def ref(r):
        kind = r[0]
        if kind == "c":
            return operand(r[1])
        if kind == "in":
            return f"{stems[r[1]]}{r[2]}"
        return f"t{slots[r[1]]}"

    for o in function.body:
        dest = f"t{slots[o.dest]}"
        if o.op in BINARY_OPERATORS:
            lines.append(f"    {dest} = {ref(o.args[0])} {BINARY_OPERATORS[o.op]} {ref(o.args[1])}")
        elif o.op == "neg":
            lines.append(f"    {dest} = -{ref(o.args[0])}")
        elif o.op == "pow":
            lines.append(f"    {dest} = {ref(o.args[0])} ** {ref(o.args[1])}")
        else:
            lines.append(f"    {dest} = {o.op}({ref(o.args[0])})")
    unique, index = _unique_outputs(function)
    lines.append(f"    return ({', '.join(ref(r) for r in unique)},)")
    return "\n".join(lines), index


def _unique_outputs(function):
    """The distinct output entries (M is symmetric, J and T hold repeated constants) and, for each
    entry of the output, the position of its value among them."""
    unique, position, index = [], {}, []
    for r in function.outputs:
        if r not in position:
            position[r] = len(unique)
            unique.append(r)
        index.append(position[r])
    return unique, index


_RUNTIME = '''
import math as _math
import unicodedata as _unicodedata
from types import SimpleNamespace as _Namespace

import numpy as _np


def _sign_float(x):
    """sign(x) with the rest band: 0.0 for |x| <= REST_BAND (the Coulomb term of a joint at rest)."""
    return float((x > REST_BAND) - (x < -REST_BAND))


def _sign_array(x):
    """_sign_float on a numpy array."""
    return (x > REST_BAND).astype(float) - (x < -REST_BAND)


_SCALAR = _Namespace(sin=_math.sin, cos=_math.cos, tan=_math.tan, sqrt=_math.sqrt, exp=_math.exp,
                     sign=_sign_float)
_BATCH = _Namespace(sin=_np.sin, cos=_np.cos, tan=_np.tan, sqrt=_np.sqrt, exp=_np.exp, sign=_sign_array)


def _parameters(params):
    if not PARAMETERS:
        if params:
            raise ValueError(f"this module has no parameter inputs; got {', '.join(map(str, params))}")
        return ()
    values = dict(PARAMETERS)
    for name, value in (params or {}).items():
        if name not in values and isinstance(name, str):
            name = _unicodedata.normalize("NFKC", name)   # the names are NFKC, as Python reads them
        if name not in values:
            raise ValueError(f"unknown parameter {name!r}; known: {', '.join(PARAMETERS)}")
        values[name] = float(value)
    return (tuple(values.values()),)


def _call(body, index, inputs, shape, params):
    """Run ``body`` on one state (Python floats) or a batch (numpy arrays of N states); entry k of
    the output is value ``index[k]`` of the body's distinct values."""
    arrays, batch = [], None
    for name, value, width in inputs:
        array = _np.asarray(value, dtype=float)
        if array.ndim not in (1, 2) or array.shape[-1] != width:
            raise ValueError(f"{name} has shape {array.shape}; expected ({width},) or (N, {width})")
        if array.ndim == 2:
            if batch is not None and array.shape[0] != batch:
                raise ValueError(f"{name} has {array.shape[0]} states but the other inputs have {batch}")
            batch = array.shape[0]
        arrays.append(array)
    extra = _parameters(params)
    if batch is None:
        values = body(*[a.tolist() for a in arrays], *extra, _SCALAR)
        return _np.array(values, dtype=float)[index].reshape(shape)
    columns = [list(_np.ascontiguousarray(_np.broadcast_to(a, (batch, a.shape[-1])).T)) for a in arrays]
    values = body(*columns, *extra, _BATCH)
    rows = _np.empty((len(values), batch))   # one contiguous row per value ...
    for k, v in enumerate(values):
        rows[k] = v
    return rows.T[:, index].reshape((batch,) + shape)   # ... and one gathering copy, states first
'''


def emit(program) -> dict:
    """``{PREFIX_dynamics.py: text}``."""
    n = program.dof
    prefix = program.prefix
    header = comment_block(header_lines(program, "Python, numpy", _signatures(program), _layout(program)), "#")
    params_arg = ", params=None" if program.parameters else ""
    P = "params" if program.parameters else "None"  # noqa: N806  (what the wrappers pass on)
    robot = program.robot
    doc = f"Dynamics of the robot {robot.name!r}, generated by spacedyn (see the header)."
    parameters = ", ".join(f"{python_string(k)}: {literal(v)}" for k, v in program.parameters.items())
    parts = [header, python_string(doc) + "\n",
             _RUNTIME,
             "#: the friction model's zero-rate band [rad/s or m/s]: sign(qd) = 0 for |qd| <= REST_BAND",
             f"REST_BAND = {literal(REST_BAND)}",
             f"ROBOT = {python_string(robot.name)}",
             f"DOF = {n}",
             f"JOINT_TYPES = ({''.join(python_string(t) + ', ' for t in program.joint_types).rstrip()})",
             "#: parameters kept as inputs, with their default values (override with params={name: value})",
             f"PARAMETERS = {{{parameters}}}",
             "__all__ = ['tau', 'M', 'V', 'G', 'F', 'pose', 'J', 'ROBOT', 'DOF', 'JOINT_TYPES', 'PARAMETERS']",
             ""]
    bodies = {"tau": "_tau", "tau_f": "_tau_f", "M": "_M", "V": "_V", "G": "_G", "F": "_F", "pose": "_pose", "J": "_J"}
    if "Y" in program.functions:
        bodies["Y"] = "_Y"
        parts.insert(len(parts) - 1, "__all__ += ['Y']")
    for key, name in bodies.items():
        text, index = _body(program.functions[key], program, name)
        parts += [text, f"{name}_INDEX = {index!r}", ""]
    parts.append(f'''
def tau(q, qd, qdd, f_ext=None{params_arg}):
    """Joint torques/forces tau [N m or N] = M qdd + V + G + F + J^T f_ext; (n,) or (N, n).

    f_ext: the wrench [fx, fy, fz, mx, my, mz] the end-effector exerts on the environment
    [N, N m], base axes, moment about the tool origin; (6,) or (N, 6); None for no wrench.
    """
    if f_ext is None:
        return _call(_tau, _tau_INDEX, (("q", q, DOF), ("qd", qd, DOF), ("qdd", qdd, DOF)), (DOF,), {P})
    return _call(_tau_f, _tau_f_INDEX, (("q", q, DOF), ("qd", qd, DOF), ("qdd", qdd, DOF), ("f_ext", f_ext, 6)),
                 (DOF,), {P})


def M(q{params_arg}):
    """Joint-space inertia matrix M(q), (n, n) or (N, n, n), symmetric."""
    return _call(_M, _M_INDEX, (("q", q, DOF),), (DOF, DOF), {P})


def V(q, qd{params_arg}):
    """Centrifugal and Coriolis torques V(q, qd) [N m or N], (n,) or (N, n)."""
    return _call(_V, _V_INDEX, (("q", q, DOF), ("qd", qd, DOF)), (DOF,), {P})


def G(q{params_arg}):
    """Gravity torques G(q) [N m or N], (n,) or (N, n)."""
    return _call(_G, _G_INDEX, (("q", q, DOF),), (DOF,), {P})


def F(qd{params_arg}):
    """Joint friction F(qd) = viscous qd + coulomb sign(qd) [N m or N], sign(qd) = 0 for |qd| <= REST_BAND;
    (n,) or (N, n)."""
    return _call(_F, _F_INDEX, (("qd", qd, DOF),), (DOF,), {P})


def pose(q{params_arg}):
    """Tool pose T(0,T): 4x4 homogeneous transform in the base frame, (4, 4) or (N, 4, 4)."""
    return _call(_pose, _pose_INDEX, (("q", q, DOF),), (4, 4), {P})


def J(q{params_arg}):
    """Geometric Jacobian of the tool origin, rows [linear; angular], base axes; (6, n) or (N, 6, n)."""
    return _call(_J, _J_INDEX, (("q", q, DOF),), (6, DOF), {P})
''')
    if "Y" in program.functions:
        parts.append(f'''

def Y(q, qd, qdd{params_arg}):
    """Dynamic regressor: tau - F = Y pi, (n, 10 n) or (N, n, 10 n); pi per link XX, XY, XZ, YY, YZ, ZZ
    (inertia about the link frame origin), MX, MY, MZ (first moments), M (mass), link frames {{i}}."""
    return _call(_Y, _Y_INDEX, (("q", q, DOF), ("qd", qd, DOF), ("qdd", qdd, DOF)), (DOF, 10 * DOF), {P})
''')
    return {f"{prefix}_dynamics.py": "\n".join(parts)}
