"""Generated code from hostile robot files: no text from the file leaves its comment or string, no
parameter name collides with the generated code's names or the C library's, and writing is atomic.

Each language is run for real: the Python module imported in a subprocess (no canary file may
appear), the C compiled with ``gcc -std=c99 -pedantic -Wall -Wextra -Werror`` after every standard
header and called from a driver, the ``.m`` files run in GNU Octave; every one must agree with the
library at random states and with non-default parameter values.
"""

from __future__ import annotations

import ast
import codecs
import dataclasses
import errno
import json
import os
import shutil
import stat
import subprocess
import sys
import textwrap
import threading
import unicodedata
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml

import spacedyn as sd
import spacedyn.codegen as cg
from backends.codegen.test_codegen import (
    CFLAGS,
    FUNCTIONS,
    STATES,
    _octave_driver,
    assert_agrees,
    reference_values,
    run_octave,
    states,
)
from spacedyn.backends.codegen import c as c_printer
from spacedyn.backends.codegen import octave as octave_printer
from spacedyn.backends.codegen.common import MARKER, comment_text, octave_string, python_string
from spacedyn.backends.codegen.program import identifier
from spacedyn.core.safeio import OutputFileError

CANARY = "PWNED"

# Every character or sequence that could end a comment, a docstring or a string, or change how a line reads.
NASTY = ('x """ \'\'\' " \' \\ \\u0041 */ /* // %{ %} #{ #} ??/ ??= ... end \t|\n|\r|\r\n|\u2028|\u2029|\x0b|\x0c|'
         '\x85|\x00|\u202a\u202b\u202c\u202d\u202e|\u2066\u2067\u2068\u2069|\u200e\u200f\u061c|\ufeff|\ud800|'
         '\U0001f600|\\')
PAYLOADS = [
    '"""; __import__("os").system("touch PWNED"); """',
    "'''; __import__('os').system('touch PWNED'); '''",
    "\nimport os; os.system('touch PWNED')\n",
    "\r__import__('os').system('touch PWNED')\r",
    "\u2028__import__('os').system('touch PWNED')\u2029",
    "\n%}\nsystem('touch PWNED');\n%{\n",
    "\nsystem('touch PWNED');\n",
    "*/ int pwned(void) { return system(\"touch PWNED\"); } /*",
    "??/\n#error trigraph\n",
    "\\\n#error spliced\n",
]

# Parameter names that are the generated code's own identifiers, C keywords and library macros,
# C++ and MATLAB/Octave keywords and functions, and Unicode names (µ is read as μ, ｍ1 as m1).
COLLIDING = [
    "q", "qd", "qdd", "f_ext", "t", "t0", "t1", "p", "p0", "w0", "_f", "np", "_np", "math", "_math", "tau", "M", "V",
    "G", "F", "J", "T", "DOF", "ROBOT", "PARAMETERS", "JOINT_TYPES", "_call", "_parameters", "_SCALAR",
    "errno", "NAN", "INFINITY", "HUGE_VAL", "FP_ILOGB0", "FP_NAN", "M_PI", "M_E", "EDOM", "ERANGE", "EOF", "I",
    "NULL", "BUFSIZ", "INT_MAX", "DBL_EPSILON", "SIZE_MAX", "CHAR_BIT", "RAND_MAX", "EXIT_SUCCESS", "stdin",
    "stderr", "offsetof", "assert", "setjmp", "size_t", "double", "int", "static", "const", "restrict", "auto",
    "signed", "xor", "bitand", "compl", "not_eq", "new", "this", "delete", "template", "operator", "namespace",
    "end", "function", "endfunction", "until", "otherwise", "parfor", "nargin", "zeros", "numel", "error", "isempty",
    "__x", "x__y", "_X", "µ", "ｍ1", "p_u03bc", "p_end", "λ_load", "X" * 70,
]


def _accepted(names):
    """The names the robot-file loader accepts as parameters (it may refuse some; those cannot reach codegen)."""
    out = []
    for name in names:
        mapping = {"name": "probe", "parameters": {name: 0.5}, "gravity": [0, 0, -9.81],
                   "joints": [{"type": "revolute", "a": 0, "alpha": 0, "d": name, "theta": 0, "mass": 1,
                               "com": [0, 0, 0], "inertia": {"xx": 0.1, "yy": 0.1, "zz": 0.1}}]}
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                sd.load_robot(mapping)
        except sd.RobotFileError:
            continue
        out.append(name)
    return out


HOSTILE_NAME = 'arm""" + str(__import__("os").system("touch PWNED")) + """ */ %} ??/ \\'


def _loadable(text: str) -> str:
    """``text`` without the characters a robot file may refuse in a text (controls but newlines and tabs, format
    characters, separators, surrogates): the in-memory variant below carries those."""
    return "".join(c for c in text if c in "\n\t" or unicodedata.category(c) not in ("Cc", "Cf", "Zl", "Zp", "Cs"))


def hostile_mapping(names: list) -> dict:
    """A 3R arm whose link fields depend on ``names`` (each name used once, in sums that fit a field)."""
    values = {name: round(0.05 + 0.01 * (k % 17), 4) for k, name in enumerate(names)}
    slots = [(j, key) for j in range(3) for key in ("a", "d", "mass", "com0", "com1", "com2", "xx", "yy", "zz")
             if (j, key) != (0, "a")]
    groups, current = [], []
    for name in names:
        if current and len(" + ".join(current + [name])) > 170:
            groups.append(current)
            current = []
        current.append(name)
    groups.append(current)
    assert len(groups) <= len(slots), "too many names for the fields of the arm"
    filled = dict(zip(slots, groups))

    def field(j, key, base):
        group = filled.get((j, key))
        return f"{base} + 0.01*({' + '.join(group)})" if group else base

    joints = []
    for j in range(3):
        joints.append({
            "type": "revolute", "a": field(j, "a", "0.3") if j else 0, "alpha": [0, 1.2, -0.7][j],
            "d": field(j, "d", "0.1"), "theta": 0.1 * j, "mass": field(j, "mass", str(1 + j)),
            "com": [field(j, "com0", "0.05"), field(j, "com1", "0.02"), field(j, "com2", "-0.03")],
            "inertia": {"xx": field(j, "xx", "0.05"), "yy": field(j, "yy", "0.06"), "zz": field(j, "zz", "0.07"),
                        "xy": 0.001},
            "friction": {"viscous": 0.2 * (j + 1), "coulomb": 0.1},
        })
    return {
        "name": HOSTILE_NAME,
        "description": _loadable("A hostile arm.\n" + "\n".join(PAYLOADS[:3]) + "\n*/ %} ??/ \'\'\' \"\"\" \\"),
        "source": _loadable("\n".join(PAYLOADS[3:])),
        "parameters": values,
        "gravity": [0.3, -0.2, -9.81],
        "joints": joints,
        "tool": {"a": 0.1, "alpha": 0, "d": 0.05, "theta": 0},
    }


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    """The hostile robot file (its name has quotes, a newline and an invalid UTF-8 byte) and the robot."""
    folder = tmp_path_factory.mktemp("hostile")
    names = _accepted(COLLIDING)
    assert len(names) >= 60, f"the loader refused most names: kept only {names}"
    prefix = identifier(HOSTILE_NAME)
    extra = [n for n in (f"{prefix.upper()}_DOF", f"{prefix.upper()}_PARAMS_DEFAULT", f"{prefix.upper()}_DYNAMICS_H",
                         f"{prefix}_params", f"{prefix}_tau") if _accepted([n])]
    mapping = hostile_mapping(names + extra)
    text = ('# Generated by spacedyn (a robot file pretending to be generated code)\n'
            + yaml.safe_dump(mapping, allow_unicode=True, sort_keys=False))
    filename = os.fsdecode(b'evil """ \'\n* %{ ??= \\ \xff.yaml')   # no / in a file name
    path = folder / filename
    path.write_text(text, encoding="utf-8")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)
        robot = sd.load_robot(path)
    assert "PWNED" in robot.name and len(robot.parameters) == len(names) + len(extra)
    return path, robot


def variants(hostile):
    """As loaded from the file, and with every nasty character in the name and description (in memory)."""
    path, robot = hostile
    return {"file": robot,
            "memory": dataclasses.replace(robot, name="arm " + NASTY + " ".join(PAYLOADS),
                                          description=NASTY + "\n".join(PAYLOADS))}


def overrides_for(robot):
    """Non-default values for about half of the parameters (names as in the robot, NFKC)."""
    return {name: value * 1.7 + 0.01 for k, (name, value) in enumerate(robot.parameters.items()) if k % 2 == 0}


def assert_plain_ascii(files: dict):
    for name, text in files.items():
        bad = [(k, ch) for k, ch in enumerate(text) if not (ch == "\n" or 0x20 <= ord(ch) < 0x7F)]
        assert not bad, f"{name}: characters other than printable ASCII and newlines: {bad[:5]}"


# ------------------------------------------------------------------------------------------------
# The escaping functions
# ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("text", [NASTY, *PAYLOADS, "", "\\", "a\\", "*/*/", "///", "???/", "%{%}", "#{", "\ud83d"])
def test_comment_text_is_one_safe_line_that_reads_back(text):
    line = comment_text(text)
    assert all(0x20 <= ord(ch) < 0x7F for ch in line), line
    for pair in ("*/", "/*", "//", "??", "%{", "%}", "#{", "#}"):
        assert pair not in line, (pair, line)
    assert not line.endswith("\\")
    assert codecs.decode(line, "unicode_escape") == text


@pytest.mark.parametrize("text", [NASTY, *PAYLOADS, "", "plain"])
def test_python_string_is_ascii_and_reads_back(text):
    literal = python_string(text)
    assert all(0x20 <= ord(ch) < 0x7F for ch in literal)
    assert ast.literal_eval(literal) == text


def test_octave_string_is_ascii_and_reads_back(tmp_path):
    texts = [NASTY, *PAYLOADS, "it's 100% \"ok\" #! \\n", "", "plain"]
    lines = []
    for text in texts:
        literal = octave_string(text)
        code = literal.replace("''", "")
        assert all(0x20 <= ord(ch) < 0x7F for ch in literal) and not set(code) & set('"%#!\\'), literal
        lines.append(f"s = {literal}; fprintf(fid, '%d ', double(s)); fprintf(fid, '\\n');")
    script = tmp_path / "strings.m"
    script.write_text(f"fid = fopen('{tmp_path / 'out.txt'}', 'w');\n" + "\n".join(lines) + "\nfclose(fid);\n")
    result = run_octave(script)
    assert result.returncode == 0, result.stderr
    rows = (tmp_path / "out.txt").read_text().split("\n")
    for text, row in zip(texts, rows):
        # ASCII as itself, every other character as the text of its escape \\uXXXX (\\UXXXXXXXX beyond the BMP)
        want = "".join(c if ord(c) < 0x80 else f"\\u{ord(c):04x}" if ord(c) <= 0xFFFF else f"\\U{ord(c):08x}"
                       for c in text)
        assert [int(x) for x in row.split()] == [ord(c) for c in want], text


# ------------------------------------------------------------------------------------------------
# Identifiers
# ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name, prefix", [
    ("KUKA LBR-iiwa", "kuka_lbr_iiwa"), ("3R", "robot_3r"), ("", "robot"), ("!!!", "robot"), ("μ", "robot"),
    ("int", "robot_int"), ("errno", "robot_errno"), ("FP_ILOGB0", "robot_fp_ilogb0"), ("M", "robot_m"),
    ("end", "robot_end"), ("class", "robot_class"), ("__a__b__", "a_b"), ("panda", "panda"),
    ("planar_2r", "planar_2r"), ('arm""" + x', "arm_x"), ("a" * 80, "a" * 40), ("x_" * 30, ("x_" * 20).rstrip("_")),
])
def test_prefix_is_a_fresh_identifier(name, prefix):
    got = identifier(name)
    assert got == prefix
    assert got[0].isalpha() and got.isascii() and "__" not in got and not got.endswith("_") and len(got) <= 40


def test_colliding_parameter_names_get_safe_distinct_fields(hostile):
    _, robot = hostile
    program = sd.generate(robot, "c", parameters=True).program
    for fields in (c_printer.fields(program), octave_printer.fields(program)):
        assert list(fields) == list(program.parameters)
        assert len(set(fields.values())) == len(fields)
        for name, field in fields.items():
            assert field.isascii() and field[0].isalpha() and len(field) <= 60
    c = c_printer.fields(program)
    for name in ("errno", "NAN", "FP_ILOGB0", "M_PI", "EOF", "I", "double", "xor", "new", "_f", "μ", "ARM_DOF"):
        if name in c:
            assert c[name] != name, name
    for name in ("q", "qd", "p", "t0", "tau", "M", "end"):
        if name in c and name != "end":
            assert c[name] == name, name    # a plain name stays as in the robot file
    o = octave_printer.fields(program)
    assert o["end"] != "end" and o["function"] != "function" and o["p_u03bc"] == "p_u03bc" and o["q"] == "q"
    mu = next(k for k in program.parameters if k in ("μ", "µ"))   # the loader reads µ as μ (NFKC)
    assert o[mu].startswith("p_u") and o[mu] != "p_u03bc" and c[mu] == o[mu]


# ------------------------------------------------------------------------------------------------
# Each language, run
# ------------------------------------------------------------------------------------------------

def _generate(robot, language, folder):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)
        return sd.generate(robot, language, folder, parameters=True)


def _no_canary(*folders):
    for folder in folders:
        found = [p for p in Path(folder).rglob("*") if CANARY in p.name]
        assert not found, f"the generated code ran a command from the robot file: {found}"
    assert not (Path.cwd() / CANARY).exists(), "the generated code ran a command from the robot file"


@pytest.mark.parametrize("variant", ["file", "memory"])
def test_python_module_from_hostile_robot(hostile, tmp_path, variant):
    robot = variants(hostile)[variant]
    out = tmp_path / "out"
    code = _generate(robot, "python", out)
    (name, text), = code.files.items()
    data = states(robot, seed=3)
    overrides = overrides_for(robot)
    np.savez(tmp_path / "states.npz", *data)
    # The user passes the names as written in the robot file: µ (micro sign) and the full-width ｍ1 work.
    given = {("µ" if k == "μ" else "ｍ1" if k == "m1" else k): v for k, v in overrides.items()}
    (tmp_path / "overrides.json").write_text(json.dumps(given))
    driver = tmp_path / "driver.py"
    driver.write_text(textwrap.dedent(f"""
        import importlib, json, sys
        import numpy as np
        sys.path.insert(0, {str(out)!r})
        m = importlib.import_module({name[:-3]!r})
        q, qd, qdd, w = (np.load("states.npz")[k] for k in ("arr_0", "arr_1", "arr_2", "arr_3"))
        kw = dict(params=json.load(open("overrides.json", encoding="utf-8")))
        got = dict(tau=m.tau(q, qd, qdd, **kw), tau_f=m.tau(q, qd, qdd, w, **kw), M=m.M(q, **kw), V=m.V(q, qd, **kw),
                   G=m.G(q, **kw), F=m.F(qd, **kw), pose=m.pose(q, **kw), J=m.J(q, **kw))
        one = m.tau(q[0], qd[0], qdd[0], **kw)
        np.savez("got.npz", one=one, **got)
        json.dump(dict(robot=m.ROBOT, doc=m.__doc__, parameters=m.PARAMETERS), open("meta.json", "w"))
    """))
    result = subprocess.run([sys.executable, str(driver)], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    _no_canary(tmp_path, out)                       # first: the command may run even if the import then fails
    assert result.returncode == 0, result.stderr
    tree = ast.parse(text)
    assert ast.get_docstring(tree) == f"Dynamics of the robot {robot.name!r}, generated by spacedyn (see the header)."
    strings = [n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and isinstance(n.value, str)]
    assert robot.name in strings
    # No text from the robot file became code: no __import__, no system, no os anywhere in the module.
    called = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)} | \
        {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)}
    assert not called & {"__import__", "system", "os", "eval", "exec"}

    assert_plain_ascii(code.files)
    meta = json.loads((tmp_path / "meta.json").read_text())
    assert meta["robot"] == robot.name and meta["doc"] == ast.get_docstring(tree)
    assert meta["parameters"] == {k: float(v) for k, v in robot.parameters.items()}
    got = dict(np.load(tmp_path / "got.npz"))
    reference = reference_values(robot.with_parameters(**overrides), *data)
    assert_agrees(got, reference, f"{variant} python")
    np.testing.assert_allclose(got["one"], reference["tau"][0], rtol=1e-9, atol=1e-9)


_C_DRIVER = r"""
#include <assert.h>
#include <complex.h>
#include <ctype.h>
#include <errno.h>
#include <fenv.h>
#include <float.h>
#include <inttypes.h>
#include <iso646.h>
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <wchar.h>
#include <wctype.h>
#include "@P@_dynamics.h"

static void put(FILE *out, const double *x, int count)
{
    int k;
    for (k = 0; k < count; k++) {
        fprintf(out, "%.17g ", x[k]);
    }
}

int main(int argc, char **argv)
{
    enum { N = @N_MACRO@ };
    @P@_params p = @N_UPPER@_PARAMS_DEFAULT;
    double q[N], qd[N], qdd[N], w[6], tau[N], tau_f[N], M[N * N], V[N], G[N], F[N], T[16], J[6 * N];
    FILE *in, *out;
    int k, s;
    if (argc != 3) {
        return 2;
    }
    in = fopen(argv[1], "r");
    out = fopen(argv[2], "w");
    if (in == NULL || out == NULL) {
        return 3;
    }
@OVERRIDES@
    for (s = 0; s < @STATES@; s++) {
        for (k = 0; k < N; k++) { if (fscanf(in, "%lf", &q[k]) != 1) return 4; }
        for (k = 0; k < N; k++) { if (fscanf(in, "%lf", &qd[k]) != 1) return 4; }
        for (k = 0; k < N; k++) { if (fscanf(in, "%lf", &qdd[k]) != 1) return 4; }
        for (k = 0; k < 6; k++) { if (fscanf(in, "%lf", &w[k]) != 1) return 4; }
        @P@_tau(&p, q, qd, qdd, NULL, tau);
        @P@_tau(&p, q, qd, qdd, w, tau_f);
        @P@_M(&p, q, M);
        @P@_V(&p, q, qd, V);
        @P@_G(&p, q, G);
        @P@_F(&p, qd, F);
        @P@_pose(&p, q, T);
        @P@_J(&p, q, J);
        put(out, tau, N); put(out, tau_f, N); put(out, M, N * N); put(out, V, N); put(out, G, N); put(out, F, N);
        put(out, T, 16); put(out, J, 6 * N);
        fprintf(out, "\n");
    }
    fclose(in);
    fclose(out);
    return 0;
}
"""


def _split(out, n):
    sizes = {"tau": n, "tau_f": n, "M": n * n, "V": n, "G": n, "F": n, "pose": 16, "J": 6 * n}
    shapes = {"M": (n, n), "pose": (4, 4), "J": (6, n)}
    got, start = {}, 0
    for key in FUNCTIONS:
        got[key] = out[:, start:start + sizes[key]].reshape((len(out),) + shapes.get(key, (n,)))
        start += sizes[key]
    return got


@pytest.mark.parametrize("variant", ["file", "memory"])
def test_c_from_hostile_robot_compiles_after_every_header_and_matches(hostile, tmp_path, variant):
    assert shutil.which("gcc"), "gcc is required (apt-get install gcc)"
    robot = variants(hostile)[variant]
    out = tmp_path / "out"
    code = _generate(robot, "c", out)
    assert_plain_ascii(code.files)
    program = code.program
    prefix, n = program.prefix, program.dof
    for name, text in code.files.items():
        # The header comment is one comment: its first */ is the one the printer wrote; no trigraph anywhere.
        assert text.index("*/") == text.index("\n */\n") + 2, name
        assert "??" not in text, name
    fields = c_printer.fields(program)
    header = code.files[f"{prefix}_dynamics.h"]
    for name, field in fields.items():
        assert f"    double {field};" in header
        if field != name:
            assert f"{comment_text(name)} -> {field}" in header   # the mapping is documented

    data = states(robot, seed=5)
    overrides = overrides_for(robot)
    np.savetxt(tmp_path / "states.txt", np.hstack(data), fmt="%.17g")
    driver = (_C_DRIVER.replace("@P@", prefix).replace("@N_MACRO@", f"{prefix.upper()}_DOF")
              .replace("@N_UPPER@", prefix.upper()).replace("@STATES@", str(STATES))
              .replace("@OVERRIDES@", "\n".join(f"    p.{fields[k]} = {v!r};" for k, v in overrides.items())))
    (tmp_path / "driver.c").write_text(driver)
    exe = tmp_path / "driver"
    result = subprocess.run(["gcc", *CFLAGS, "-D_GNU_SOURCE", f"-I{out}", "-o", str(exe), str(tmp_path / "driver.c"),
                             str(out / f"{prefix}_dynamics.c"), "-lm"], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    result = subprocess.run([str(exe), str(tmp_path / "states.txt"), str(tmp_path / "got.txt")], cwd=tmp_path,
                            capture_output=True, text=True, timeout=60)
    _no_canary(tmp_path)
    assert result.returncode == 0, result.stderr
    got = _split(np.loadtxt(tmp_path / "got.txt", ndmin=2), n)
    assert_agrees(got, reference_values(robot.with_parameters(**overrides), *data), f"{variant} C")

    # The header is valid C++ too: fields named new, this, delete, template, operator, xor are renamed.
    if shutil.which("g++"):
        use = tmp_path / "use.cpp"
        use.write_text(f'#include <cmath>\n#include <cerrno>\n#include "{prefix}_dynamics.h"\n'
                       f"int main() {{ {prefix}_params p = {prefix.upper()}_PARAMS_DEFAULT; (void)p; return 0; }}\n")
        result = subprocess.run(["g++", "-std=c++11", "-Wall", "-Wextra", "-Werror", "-fsyntax-only", f"-I{out}",
                                 str(use)], capture_output=True, text=True)
        assert result.returncode == 0, result.stderr


@pytest.mark.parametrize("variant", ["file", "memory"])
def test_octave_from_hostile_robot_runs_and_matches(hostile, tmp_path, variant):
    assert shutil.which("octave"), "GNU Octave is required (apt-get install octave)"
    robot = variants(hostile)[variant]
    out = tmp_path / "out"
    code = _generate(robot, "octave", out)
    assert_plain_ascii(code.files)
    program = code.program
    for name, text in code.files.items():
        head = text.split("\nfunction ", 1)[0].splitlines()
        assert all(line.startswith("%") for line in head), name
        assert not any(line.strip() in ("%{", "%}", "#{", "#}") for line in text.splitlines()), name
    fields = octave_printer.fields(program)
    params = code.files[f"{program.prefix}_params.m"]
    for name, field in fields.items():
        assert f"  p.{field} = " in params

    data = states(robot, seed=7)
    overrides = overrides_for(robot)
    np.savetxt(out / "states.txt", np.hstack(data), fmt="%.17g")
    script = out / "driver.m"
    script.write_text(_octave_driver(program, out, {fields[k]: v for k, v in overrides.items()}))
    result = run_octave(script)
    _no_canary(tmp_path)
    assert result.returncode == 0, result.stderr + result.stdout
    got = _split(np.loadtxt(out / "out.txt", ndmin=2), program.dof)
    assert_agrees(got, reference_values(robot.with_parameters(**overrides), *data), f"{variant} Octave")


def test_cli_generate_of_the_reported_robot_file_runs_nothing(tmp_path):
    """The report: a name closing the module docstring ran a command when the module was imported."""
    path = tmp_path / "arm.yaml"
    path.write_text(
        "name: 'arm\"\"\" + str(__import__(\"os\").system(\"touch PWNED\")) + \"\"\"'\n"
        "gravity: [0, -9.81, 0]\n"
        "joints:\n"
        "  - {type: revolute, a: 0, alpha: 0, d: 0.1, theta: 0, mass: 1, com: [0.1, 0, 0],\n"
        "     inertia: {xx: 0.01, yy: 0.01, zz: 0.01}}\n")
    result = subprocess.run([sys.executable, "-m", "spacedyn", "generate", str(path), "--lang", "python", "-o", "out"],
                            cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    (module,) = (tmp_path / "out").glob("*.py")
    result = subprocess.run([sys.executable, "-c", f"import {module.stem} as m; print(m.ROBOT)"],
                            cwd=tmp_path / "out", capture_output=True, text=True, timeout=60)
    _no_canary(tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == sd.load_robot(path).name


# ------------------------------------------------------------------------------------------------
# Writing
# ------------------------------------------------------------------------------------------------

def _snapshot(folder: Path) -> dict:
    return {p.name: (p.read_bytes() if p.is_file() and not p.is_symlink() else os.readlink(p) if p.is_symlink()
                     else "dir") for p in sorted(folder.iterdir())}


@pytest.fixture()
def two_codes():
    """The same files with two different contents (the second keeps m2 as an input)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)
        return sd.generate("planar_2r", "c"), sd.generate("planar_2r", "c", parameters=["m2"])


def test_writing_into_an_existing_folder_stages_inside_it(tmp_path, monkeypatch, two_codes):
    first, second = two_codes
    target = tmp_path / "mounted"
    target.mkdir()
    (target / "notes.txt").write_text("mine\n")
    real_replace, real_rename = os.replace, os.rename
    moves = []

    def same_device_only(real):
        def move(src, dst, *args, **kwargs):   # as if ``target`` were a mount point: no rename may leave it
            moves.append((Path(src), Path(dst)))
            if (Path(os.path.abspath(src)).parent == target) != (Path(os.path.abspath(dst)).parent == target):
                raise OSError(errno.EXDEV, "Invalid cross-device link")
            return real(src, dst, *args, **kwargs)
        return move
    monkeypatch.setattr(os, "replace", same_device_only(real_replace))
    monkeypatch.setattr(os, "rename", same_device_only(real_rename))
    paths = first.write(target)
    assert paths == [target / name for name in first.files]
    assert sorted(p.name for p in target.iterdir()) == sorted([*first.files, "notes.txt"])   # no temporary left
    assert all(src.parent == target for src, _ in moves)
    second.write(target)                                                                  # regenerating replaces
    for name, text in second.files.items():
        assert (target / name).read_text() == text
    assert sorted(p.name for p in target.iterdir()) == sorted([*first.files, "notes.txt"])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mounted"]


@pytest.mark.parametrize("fail_at", [1, 2])
def test_a_failure_while_writing_leaves_the_folder_as_it_was(tmp_path, monkeypatch, two_codes, fail_at):
    first, second = two_codes
    target = tmp_path / "out"
    first.write(target)
    before = _snapshot(target)
    real_replace = os.replace
    calls = []

    def broken(src, dst, *args, **kwargs):   # the fail_at-th rename fails (the disk is full)
        calls.append(dst)
        if len(calls) == fail_at:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real_replace(src, dst, *args, **kwargs)
    monkeypatch.setattr(os, "replace", broken)
    with pytest.raises(OSError, match="No space left on device"):
        second.write(target)
    monkeypatch.setattr(os, "replace", real_replace)
    assert _snapshot(target) == before              # the file renamed before the failure got its content back
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


@pytest.mark.parametrize("existing", [False, True])
def test_an_interrupt_while_writing_leaves_no_temporary(tmp_path, monkeypatch, two_codes, existing):
    first, second = two_codes
    target = tmp_path / "out"
    if existing:
        first.write(target)
    before = _snapshot(target) if existing else None
    real_fsync = os.fsync
    calls = []

    def interrupted(fd):
        calls.append(fd)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real_fsync(fd)
    monkeypatch.setattr(os, "fsync", interrupted)
    with pytest.raises(KeyboardInterrupt):
        second.write(target)
    monkeypatch.setattr(os, "fsync", real_fsync)
    if existing:
        assert _snapshot(target) == before
        assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
    else:
        assert list(tmp_path.iterdir()) == []


def test_a_new_folder_appears_whole_or_not_at_all(tmp_path, monkeypatch, two_codes):
    first, _ = two_codes
    monkeypatch.setattr(os, "rename", lambda *a, **k: (_ for _ in ()).throw(OSError(errno.EIO, "I/O error")))
    with pytest.raises(OSError, match="I/O error"):
        first.write(tmp_path / "a" / "b")
    assert [p.name for p in tmp_path.iterdir()] == ["a"] and list((tmp_path / "a").iterdir()) == []
    monkeypatch.undo()
    first.write(tmp_path / "a" / "b")
    assert sorted(p.name for p in (tmp_path / "a").iterdir()) == ["b"]
    assert sorted(p.name for p in (tmp_path / "a" / "b").iterdir()) == sorted(first.files)


def test_inputs_are_never_replaced(tmp_path, two_codes):
    first, _ = two_codes
    target = tmp_path / "out"
    target.mkdir()
    # A robot file named like a generated file, even carrying the marker, is an input: refused, nothing written.
    robot_file = target / "planar_2r_dynamics.h"
    robot_file.write_text(f"# {MARKER}\n" + (sd.ROBOTS_DIR / "planar_2r.yaml").read_text())
    before = _snapshot(target)
    with pytest.raises(OutputFileError, match="input"):
        first.write(target, inputs=[robot_file])
    with pytest.raises(OutputFileError):
        first.write(tmp_path / "x" / ".." / "out", inputs=[str(robot_file)])     # another spelling of the path
    with pytest.raises(ValueError):                                             # OutputFileError is a ValueError
        cg.write_atomically(target, first.files, inputs=[target / "." / "planar_2r_dynamics.h"])
    assert _snapshot(target) == before
    # Through a link: the destination name links to the input elsewhere.
    elsewhere = tmp_path / "robot.yaml"
    elsewhere.write_text(robot_file.read_text())
    robot_file.unlink()
    os.symlink(elsewhere, target / "planar_2r_dynamics.h")
    with pytest.raises(OutputFileError):
        first.write(target, inputs=[elsewhere])
    assert elsewhere.read_text().startswith(f"# {MARKER}") and os.path.islink(target / "planar_2r_dynamics.h")
    assert sorted(p.name for p in target.iterdir()) == ["planar_2r_dynamics.h"]
    # Without the input named, the rules still hold: the link is replaced, never written through.
    first.write(target)
    assert not os.path.islink(target / "planar_2r_dynamics.h")
    assert elsewhere.read_text().startswith(f"# {MARKER}")


def test_links_fifos_and_foreign_files_at_a_destination(tmp_path, two_codes):
    first, second = two_codes
    target = tmp_path / "out"
    target.mkdir()
    secret = tmp_path / "secret.c"
    secret.write_text("int secret;\n")
    os.symlink(secret, target / "planar_2r_dynamics.c")              # a link to a foreign file: refused
    with pytest.raises(FileExistsError, match="not generated by spacedyn"):
        first.write(target)
    assert secret.read_text() == "int secret;\n" and [p.name for p in target.iterdir()] == ["planar_2r_dynamics.c"]
    os.unlink(target / "planar_2r_dynamics.c")
    os.mkfifo(target / "planar_2r_dynamics.h")                     # a FIFO: refused at once, without blocking
    outcome = []

    def write():
        try:
            first.write(target)
        except Exception as exc:  # noqa: BLE001 - the outcome is checked below
            outcome.append(exc)
    thread = threading.Thread(target=write, daemon=True)
    thread.start()
    thread.join(30)
    assert not thread.is_alive(), "writing blocked on a FIFO at a destination"
    # refused either as "not a regular file" (safeio) or as "not generated by spacedyn": never replaced
    assert len(outcome) == 1 and isinstance(outcome[0], (FileExistsError, OutputFileError)), outcome
    assert stat.S_ISFIFO(os.lstat(target / "planar_2r_dynamics.h").st_mode)
    os.unlink(target / "planar_2r_dynamics.h")
    # A link to a generated file elsewhere is replaced by the new file; the file it pointed to is untouched.
    other = tmp_path / "other"
    first.write(other)
    os.symlink(other / "planar_2r_dynamics.c", target / "planar_2r_dynamics.c")
    second.write(target)
    assert not os.path.islink(target / "planar_2r_dynamics.c")
    assert (target / "planar_2r_dynamics.c").read_text() == second.files["planar_2r_dynamics.c"]
    assert (other / "planar_2r_dynamics.c").read_text() == first.files["planar_2r_dynamics.c"]
    with pytest.raises(ValueError, match="plain file name"):
        cg.write_atomically(target, {"../escape.c": "x"})
    with pytest.raises(NotADirectoryError):
        first.write(secret)
