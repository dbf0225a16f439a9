"""Print a :class:`~spacedyn.backends.codegen.program.Program` as MATLAB/Octave function files.

One ``.m`` file per function, in the syntax both run unchanged: ``%`` comments, ``end`` closing
every block and function, ``~=``, single-quoted strings, no ``+=``. One state per call: q, qd,
qdd are vectors of n entries (row or column), f_ext of 6; results are column vectors or matrices.
"""

from __future__ import annotations

import re

from spacedyn.backends.codegen.common import (
    BINARY_OPERATORS,
    comment_block,
    comment_text,
    header_lines,
    literal,
    octave_string,
    operand,
    renamed_lines,
    safe_identifiers,
)
from spacedyn.backends.codegen.program import CodegenError
from spacedyn.core.scalars import REST_BAND

_BINARY = {**BINARY_OPERATORS, "pow": "^"}
KEYWORDS = frozenset("""
break case catch classdef continue do else elseif end end_try_catch end_unwind_protect endclassdef endenumeration
endevents endfor endfunction endif endmethods endparfor endproperties endspmd endswitch endwhile enumeration
events for function global if methods otherwise parfor persistent properties return spmd switch try until
unwind_protect unwind_protect_cleanup while __FILE__ __LINE__ arguments
""".split())

_DOCS = {
    "tau": "joint torques/forces tau [N m or N] = M*qdd + V + G + F + J'*f_ext (column vector)",
    "M": "joint-space inertia matrix M(q), n x n, symmetric",
    "V": "centrifugal and Coriolis torques V(q, qd) [N m or N] (column vector)",
    "G": "gravity torques G(q) [N m or N] (column vector)",
    "F": f"joint friction F(qd) = viscous*qd + coulomb*sign(qd), sign(qd) = 0 for |qd| <= {literal(REST_BAND)} "
         "(column vector)",
    "pose": "tool pose T(0,T), 4 x 4 homogeneous transform in the base frame",
    "J": "geometric Jacobian of the tool origin, 6 x n, rows [linear; angular], base axes",
    "Y": "dynamic regressor, n x 10n: tau - F = Y*pi, pi per link XX XY XZ YY YZ ZZ MX MY MZ M (link frame)",
}


def fields(program) -> dict:
    """Parameter name -> field of the struct ``p``: the robot file's name when it is a safe field name
    (an ASCII letter, then letters, digits, underscores; not a keyword; at most 60 characters, so the
    local copy ``p_NAME`` fits MATLAB's 63), else ``p_`` and an ASCII spelling (``μ`` -> ``p_u03bc``)."""
    return safe_identifiers(program.parameters, lambda name: name in KEYWORDS, limit=60)


def _check_names(program):
    if not re.fullmatch(r"[a-z][a-z0-9_]*", program.prefix):  # pragma: no cover - identifier() makes it so
        raise CodegenError(f"internal: the prefix {program.prefix!r} is not a MATLAB identifier")


def _args(program, inputs):
    return (["p"] if program.parameters else []) + list(inputs)


def _signature(program, key):
    function = program.functions[key]
    inputs = ("q", "qd", "qdd", "f_ext") if key == "tau" else function.inputs
    return f"{function.output} = {program.prefix}_{key}({', '.join(_args(program, inputs))})"


def _checks(program, name, groups, indent="  "):
    lines = []
    for group in groups:
        size = 6 if group == "f_ext" else program.dof
        message = octave_string(f"{name}: {group} must have {size} entries, got ")
        message = message[:-1] + "%d'" if message.endswith("'") else f"[{message} '%d']"
        lines += [f"{indent}if numel({group}) ~= {size}",
                  f"{indent}  error({message}, numel({group}));",
                  f"{indent}end"]
    return lines


def _body(function, program, indent):
    names = fields(program)
    params = [names[k] for k in program.parameters]

    def ref(r):
        kind = r[0]
        if kind == "c":
            return operand(r[1])
        if kind == "in":
            return f"p_{params[r[2]]}" if r[1] == "p" else f"{r[1]}({r[2] + 1})"
        return f"t{r[1]}"

    lines = []
    if "p" in function.used_inputs():
        used = sorted({a[2] for o in function.body for a in o.args if a[:2] == ("in", "p")}
                      | {a[2] for a in function.outputs if a[:2] == ("in", "p")})
        lines += [f"{indent}p_{params[k]} = p.{params[k]};" for k in used]
    for o in function.body:
        if o.op in _BINARY:
            expr = f"{ref(o.args[0])} {_BINARY[o.op]} {ref(o.args[1])}"
        elif o.op == "neg":
            expr = f"-{ref(o.args[0])}"
        elif o.op == "sign":  # Octave's sign(x) has no rest band: 0 for |x| <= REST_BAND, as everywhere else
            x = ref(o.args[0])
            expr = f"({x} > {literal(REST_BAND)}) - ({x} < -{literal(REST_BAND)})"
        else:
            expr = f"{o.op}({ref(o.args[0])})"
        lines.append(f"{indent}t{o.dest} = {expr};")
    out = function.output
    rows, cols = function.shape if len(function.shape) == 2 else (function.shape[0], 1)
    lines.append(f"{indent}{out} = zeros({rows}, {cols});")
    for k, r in enumerate(function.outputs):
        if r == ("c", 0.0):
            continue
        index = f"{k + 1}" if cols == 1 else f"{k // cols + 1}, {k % cols + 1}"
        lines.append(f"{indent}{out}({index}) = {ref(r)};")
    return lines


def emit(program) -> dict:
    """``{PREFIX_KEY.m: text}`` for tau, M, V, G, F, pose, J (and PREFIX_params.m with parameters)."""
    _check_names(program)
    prefix = program.prefix
    keys = ("tau", "M", "V", "G", "F", "pose", "J") + (("Y",) if "Y" in program.functions else ())
    signatures = [_signature(program, key) + ("   (f_ext optional: omit or [] for none)" if key == "tau" else "")
                  for key in keys]
    layout = ["MATLAB/Octave: one state per call; q, qd, qdd vectors of n entries, f_ext of 6 (row or",
              "column); vectors come back as columns. One function per file; the files run unchanged in",
              "MATLAB and GNU Octave."]
    if program.parameters:
        signatures.append(f"p = {prefix}_params()   the default parameter values, a struct with one field each")
        layout.append(f"p: a struct with a field per kept parameter (start from {prefix}_params()).")
        layout += renamed_lines(fields(program), "These fields of p")
    header = comment_block(header_lines(program, "MATLAB/Octave", signatures, layout), "%")
    files = {}
    for key in keys:
        function = program.functions[key]
        name = f"{prefix}_{key}"
        inputs = ("q", "qd", "qdd", "f_ext") if key == "tau" else function.inputs
        lines = [header.rstrip("\n"), f"function {_signature(program, key)}",
                 "% " + comment_text(f"{name.upper()}  {_DOCS[key]}."),
                 "%   " + comment_text(_signature(program, key)),
                 "%   See the header of this file for the conventions and units."]
        required = [g for g in inputs if g != "f_ext"]
        count = len(_args(program, required))
        message = octave_string(f"{name}: expected {count} inputs ({', '.join(_args(program, required))})")
        lines += [f"  if nargin < {count}",
                  f"    error({message});",
                  "  end"]
        lines += _checks(program, name, required)
        if key == "tau":
            lines.append(f"  if nargin < {count + 1} || isempty(f_ext)")
            lines += _body(program.functions["tau"], program, "    ")
            lines.append("  else")
            lines += _checks(program, name, ["f_ext"], indent="    ")
            lines += _body(program.functions["tau_f"], program, "    ")
            lines.append("  end")
        else:
            lines += _body(function, program, "  ")
        lines += ["end", ""]
        files[f"{name}.m"] = "\n".join(lines)
    if program.parameters:
        name = f"{prefix}_params"
        lines = [header.rstrip("\n"), f"function p = {name}()",
                 "% " + comment_text(f"{name.upper()}  default values of the parameters kept as inputs (SI units)."),
                 "  p = struct();"]
        names = fields(program)
        lines += [f"  p.{names[k]} = {literal(v)};" + (f"   % {comment_text(k)}" if names[k] != k else "")
                  for k, v in program.parameters.items()]
        lines += ["end", ""]
        files[f"{name}.m"] = "\n".join(lines)
    return files
