"""Generated code (Python, C99, MATLAB/Octave) against the library, for every shipped robot.

Every case is generated once per session into a temporary folder: the Python module is imported,
the C compiled with ``gcc -std=c99 -pedantic -Wall -Wextra -Werror -O2`` into a shared library and
called through ctypes, the ``.m`` files run in GNU Octave (one Octave process per case, every state
in one call). Each language must agree with ``inverse_dynamics``, ``mass_matrix``,
``coriolis_centrifugal``, ``gravity_torques``, ``friction_torques``, ``forward_kinematics`` and
``jacobian`` to 1e-9 relative at random states, with and without an end-effector wrench.
"""

from __future__ import annotations

import ctypes
import hashlib
import importlib.util
import re
import shutil
import subprocess
import warnings
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml
from support.robots import load_quietly

import spacedyn as sd
from spacedyn.backends.codegen.common import MARKER, canonical_sha256
from spacedyn.codegen import generate

STATES = 12
RTOL = 1e-9
CFLAGS = ["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O2"]
FUNCTIONS = ("tau", "tau_f", "M", "V", "G", "F", "pose", "J")


def friction_arm_mapping():
    """An RRPR arm with viscous and Coulomb friction and named parameters in every kind of field."""
    return {
        "name": "friction arm",
        "parameters": {"m_load": 0.7, "b1": 0.8, "c1": 1.5, "L": 0.3, "phi": 0.2, "k": 1.3},
        "gravity": {"preset": "mars", "direction": [0.1, -1, 0.2]},
        "joints": [
            {"type": "revolute", "a": 0, "alpha": 0, "d": "L", "theta": 0, "mass": 3, "com": [0.02, 0.01, "-L/3"],
             "inertia": {"xx": 0.05, "yy": 0.06, "zz": 0.04}, "friction": {"viscous": "b1", "coulomb": "c1"}},
            {"type": "prismatic", "a": 0.1, "alpha": "-pi/2", "d": 0.2, "theta": "phi", "mass": 2,
             "com": [0, 0, -0.2], "inertia": {"xx": 0.03, "yy": 0.03, "zz": 0.01}, "friction": {"viscous": 5}},
            {"type": "revolute", "a": "sqrt(L**2 + 0.01)", "alpha": "pi/2", "d": 0, "theta": "tan(phi)",
             "mass": "1/(1 + L)", "com": ["L**1.5", 0, "0.1*L**0.3"],
             "inertia": {"xx": 0.002, "yy": "k*L**2/12", "zz": "k*L**2/12", "xy": 0.001},
             "friction": {"coulomb": 0.4}},
            {"type": "revolute", "a": "L", "alpha": "phi", "d": 0.05, "theta": -0.1, "mass": "0.5 + m_load",
             "com": ["L/3", 0, 0.01],
             "inertia": {"xx": "0.003 + m_load*L**2/3", "yy": "0.004 + m_load*L**2/3", "zz": 0.004}},
        ],
        "tool": {"a": 0.2, "alpha": "pi/2", "d": "L/2"},
    }


@dataclass
class Case:
    """One robot generated one way, with the robot that gives the reference values."""

    id: str
    source: object              # what generate() is given
    parameters: object          # generate(parameters=...)
    reference: object           # the numeric robot the library evaluates
    overrides: dict             # parameter values passed at call time (kept parameters only)


def _cases():
    cases = [Case(name, name, None, load_quietly(name), {}) for name in sd.shipped_robots()]
    arm = sd.load_robot(friction_arm_mapping())
    cases.append(Case("friction_arm", friction_arm_mapping(), None, arm, {}))
    new = {"m_load": 2.5, "L": 0.45, "c1": 0.9, "phi": -0.3}
    cases.append(Case("friction_arm_params", friction_arm_mapping(), True, arm.with_parameters(**new), new))
    two = load_quietly("planar_2r")
    new = {"m2": 3.0, "L2": 0.61, "g": 1.62}
    cases.append(Case("planar_2r_params", two.symbolic(), None, two.with_parameters(**new), new))
    puma = load_quietly("puma560").symbolic(inertial=True)
    new = {"m3": 6.0, "cy3": -0.05, "Ixx2": 0.2}
    cases.append(Case("puma560_inertial", puma, True, puma.numeric().with_parameters(**new), new))
    return cases


with warnings.catch_warnings():
    warnings.simplefilter("ignore", sd.RobotFileWarning)  # PUMA link 1 as published (Izz only)
    CASES = _cases()
IDS = [c.id for c in CASES]
BY_ID = {c.id: c for c in CASES}


def states(robot, seed):
    rng = np.random.default_rng(seed)
    n = robot.dof
    q = rng.uniform(-np.pi, np.pi, (STATES, n))
    qd = rng.normal(0, 1.5, (STATES, n))
    qdd = rng.normal(0, 3, (STATES, n))
    qd[0, :] = 0.0                       # sign(0) = 0 for Coulomb friction
    qd[1, ::2] = 0.0
    w = rng.normal(0, 10, (STATES, 6))
    return q, qd, qdd, w


def reference_values(robot, q, qd, qdd, w):
    return {
        "tau": sd.inverse_dynamics(robot, q, qd, qdd), "tau_f": sd.inverse_dynamics(robot, q, qd, qdd, w),
        "M": sd.mass_matrix(robot, q), "V": sd.coriolis_centrifugal(robot, q, qd), "G": sd.gravity_torques(robot, q),
        "F": sd.friction_torques(robot, qd), "pose": sd.forward_kinematics(robot, q), "J": sd.jacobian(robot, q),
    }


def assert_agrees(values: dict, reference: dict, label: str):
    for key in FUNCTIONS:
        got, want = np.asarray(values[key], dtype=float), reference[key]
        assert got.shape == want.shape, f"{label} {key}: shape {got.shape} != {want.shape}"
        scale = max(1.0, float(np.abs(want).max()))
        np.testing.assert_allclose(got, want, rtol=RTOL, atol=RTOL * scale, err_msg=f"{label} {key}")


# ------------------------------------------------------------------------------------------------
# Generating and building every case once
# ------------------------------------------------------------------------------------------------

@dataclass
class Built:
    case: Case
    code: dict                  # language -> GeneratedCode
    folder: Path
    data: tuple                 # (q, qd, qdd, w)
    reference: dict
    library: Path | None = None
    compile_error: str = ""


def _compile(built: Built):
    folder = built.folder / "c"
    prefix = built.code["c"].program.prefix
    out = folder / f"lib{prefix}.so"
    result = subprocess.run(["gcc", *CFLAGS, "-shared", "-fPIC", "-o", str(out), str(folder / f"{prefix}_dynamics.c"),
                             "-lm"], capture_output=True, text=True)
    if result.returncode != 0:
        built.compile_error = result.stderr or result.stdout
    else:
        built.library = out


@pytest.fixture(scope="session")
def built(tmp_path_factory):
    root = tmp_path_factory.mktemp("codegen")
    out = {}
    for k, case in enumerate(CASES):
        folder = root / case.id
        code = {}
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sd.RobotFileWarning)
            for language in ("python", "c", "octave"):
                code[language] = generate(case.source, language, folder / language, parameters=case.parameters)
        data = states(case.reference, seed=k)
        out[case.id] = Built(case, code, folder, data, reference_values(case.reference, *data))
    with ThreadPoolExecutor(max_workers=2) as pool:
        list(pool.map(_compile, out.values()))
    return out


# ------------------------------------------------------------------------------------------------
# Python
# ------------------------------------------------------------------------------------------------

def _import(path: Path, name: str):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("case_id", IDS)
def test_python_module_matches_library(built, case_id):
    b = built[case_id]
    prefix = b.code["python"].program.prefix
    module = _import(b.folder / "python" / f"{prefix}_dynamics.py", f"generated_{case_id}")
    q, qd, qdd, w = b.data
    kw = {"params": b.case.overrides} if module.PARAMETERS else {}
    assert module.DOF == b.case.reference.dof
    batch = {"tau": module.tau(q, qd, qdd, **kw), "tau_f": module.tau(q, qd, qdd, w, **kw), "M": module.M(q, **kw),
             "V": module.V(q, qd, **kw), "G": module.G(q, **kw), "F": module.F(qd, **kw), "pose": module.pose(q, **kw),
             "J": module.J(q, **kw)}
    assert_agrees(batch, b.reference, f"{case_id} python batch")
    one = {key: [] for key in FUNCTIONS}
    for k in range(STATES):
        one["tau"].append(module.tau(q[k], qd[k], qdd[k], **kw))
        one["tau_f"].append(module.tau(q[k], qd[k], qdd[k], w[k], **kw))
        one["M"].append(module.M(q[k], **kw))
        one["V"].append(module.V(q[k], qd[k], **kw))
        one["G"].append(module.G(q[k], **kw))
        one["F"].append(module.F(qd[k], **kw))
        one["pose"].append(module.pose(q[k], **kw))
        one["J"].append(module.J(q[k], **kw))
    assert_agrees({k: np.array(v) for k, v in one.items()}, b.reference, f"{case_id} python one state")


def test_python_module_checks_its_inputs(built):
    b = built["planar_2r_params"]
    module = _import(b.folder / "python" / "planar_2r_dynamics.py", "generated_checks")
    with pytest.raises(ValueError, match="q has shape"):
        module.M([0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="states"):
        module.V(np.zeros((3, 2)), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="unknown parameter 'mass2'"):
        module.G([0, 0], params={"mass2": 1.0})
    assert module.PARAMETERS == {"L1": 0.5, "L2": 0.48, "m1": 1.0, "m2": 1.0, "g": 9.81}
    # The defaults are the robot file's values; f_ext (6,) broadcasts over a batch as in the library.
    robot = load_quietly("planar_2r")
    q = np.array([[0.3, 0.2], [1.0, -0.5]])
    np.testing.assert_allclose(module.tau(q, q, q, [1, 2, 3, 0, 0, 4]),
                               sd.inverse_dynamics(robot, q, q, q, [1, 2, 3, 0, 0, 4]), rtol=1e-12)


# ------------------------------------------------------------------------------------------------
# C
# ------------------------------------------------------------------------------------------------

_P = ctypes.POINTER(ctypes.c_double)


def _array(x):
    return np.ascontiguousarray(x, dtype=float)


@pytest.mark.parametrize("case_id", IDS)
def test_c_compiles_cleanly_and_matches_library(built, case_id):
    b = built[case_id]
    assert b.library is not None, f"gcc {' '.join(CFLAGS)} failed:\n{b.compile_error}"
    program = b.code["c"].program
    prefix, n = program.prefix, program.dof
    lib = ctypes.CDLL(str(b.library))
    params = []
    if program.parameters:
        Params = type("Params", (ctypes.Structure,), {"_fields_": [(k, ctypes.c_double) for k in program.parameters]})
        values = dict(program.parameters, **b.case.overrides)
        params = [ctypes.byref(Params(*values.values()))]
    q, qd, qdd, w = b.data
    got = {key: [] for key in FUNCTIONS}
    shapes = {"tau": (n,), "tau_f": (n,), "M": (n, n), "V": (n,), "G": (n,), "F": (n,), "pose": (4, 4), "J": (6, n)}

    def call(name, key, *inputs):
        out = np.full(shapes[key], np.nan)
        args = [a if a is None else _array(a).ctypes.data_as(_P) for a in inputs]
        lib[f"{prefix}_{name}"](*params, *args, out.ctypes.data_as(_P))
        got[key].append(out)

    for k in range(STATES):
        call("tau", "tau", q[k], qd[k], qdd[k], None)          # f_ext NULL: no wrench
        call("tau", "tau_f", q[k], qd[k], qdd[k], w[k])
        call("M", "M", q[k])
        call("V", "V", q[k], qd[k])
        call("G", "G", q[k])
        call("F", "F", qd[k])
        call("pose", "pose", q[k])
        call("J", "J", q[k])
    assert_agrees({k: np.array(v) for k, v in got.items()}, b.reference, f"{case_id} C")


def test_c_header_is_valid_cpp_and_defines_the_sizes(built, tmp_path):
    b = built["planar_2r_params"]
    folder = b.folder / "c"
    source = tmp_path / "use.cpp"
    source.write_text('#include "planar_2r_dynamics.h"\n'
                      "int main() { planar_2r_params p = PLANAR_2R_PARAMS_DEFAULT; double q[PLANAR_2R_DOF] = {0, 0};\n"
                      "  double M[PLANAR_2R_DOF * PLANAR_2R_DOF]; planar_2r_M(&p, q, M); return M[0] > 0 ? 0 : 1; }\n")
    assert shutil.which("g++"), "g++ is required (apt-get install g++)"
    result = subprocess.run(["g++", "-std=c++11", "-Wall", "-Wextra", "-Werror", "-fsyntax-only", f"-I{folder}",
                             str(source)], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    text = (folder / "planar_2r_dynamics.h").read_text()
    assert "#define PLANAR_2R_DOF 2" in text
    assert "#define PLANAR_2R_PARAMS_DEFAULT { 0.5, 0.48, 1.0, 1.0, 9.81 }" in text


def test_c_source_is_straight_line_without_allocation(built):
    for b in built.values():
        prefix = b.code["c"].program.prefix
        text = (b.folder / "c" / f"{prefix}_dynamics.c").read_text()
        code = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
        assert not re.search(r"\b(malloc|calloc|realloc|free|for|while|static double \w+\[)\b", code), b.case.id
        assert set(re.findall(r"#include <([^>]+)>", code)) <= {"math.h", "stddef.h"}, b.case.id


# ------------------------------------------------------------------------------------------------
# MATLAB/Octave
# ------------------------------------------------------------------------------------------------

def _octave_driver(program, folder: Path, overrides: dict) -> str:
    """A script (valid MATLAB too) that evaluates every function at every state, one row per state."""
    p = program.prefix
    n = program.dof
    pre = "p, " if program.parameters else ""
    lines = [f"addpath('{folder}');", f"X = load('{folder / 'states.txt'}');",
             f"fid = fopen('{folder / 'out.txt'}', 'w');"]
    if program.parameters:
        lines.append(f"p = {p}_params();")
        lines += [f"p.{k} = {float(v)!r};" for k, v in overrides.items()]
    lines += [
        "for k = 1:size(X, 1)",
        f"  q = X(k, 1:{n}); qd = X(k, {n + 1}:{2 * n}); qdd = X(k, {2 * n + 1}:{3 * n});",
        f"  w = X(k, {3 * n + 1}:{3 * n + 6});",
        f"  r = [{p}_tau({pre}q, qd, qdd).', {p}_tau({pre}q', qd', qdd', w').', reshape({p}_M({pre}q).', 1, []), "
        f"{p}_V({pre}q, qd).', {p}_G({pre}q).', {p}_F({pre}qd).', reshape({p}_pose({pre}q).', 1, []), "
        f"reshape({p}_J({pre}q).', 1, [])];",
        "  fprintf(fid, '%.17g ', r);",
        "  fprintf(fid, '\\n');",
        "end",
        "fclose(fid);",
    ]
    return "\n".join(lines) + "\n"


def run_octave(script: Path, timeout=120):
    return subprocess.run(["octave", "--no-gui", "--quiet", "--no-history", "--no-init-file",
                           "--eval", f"run('{script}')"], capture_output=True, text=True, timeout=timeout)


@pytest.mark.parametrize("case_id", IDS)
def test_octave_functions_match_library(built, case_id):
    assert shutil.which("octave"), "GNU Octave is required (apt-get install octave)"
    b = built[case_id]
    program = b.code["octave"].program
    n = program.dof
    folder = b.folder / "octave"
    q, qd, qdd, w = b.data
    np.savetxt(folder / "states.txt", np.hstack([q, qd, qdd, w]), fmt="%.17g")
    script = folder / "driver.m"
    script.write_text(_octave_driver(program, folder, b.case.overrides))
    result = run_octave(script)
    assert result.returncode == 0, result.stderr + result.stdout
    out = np.loadtxt(folder / "out.txt", ndmin=2)
    sizes = {"tau": n, "tau_f": n, "M": n * n, "V": n, "G": n, "F": n, "pose": 16, "J": 6 * n}
    shapes = {"M": (n, n), "pose": (4, 4), "J": (6, n)}
    assert out.shape == (STATES, sum(sizes.values()))
    got, start = {}, 0
    for key in FUNCTIONS:
        got[key] = out[:, start:start + sizes[key]].reshape((STATES,) + shapes.get(key, (n,)))
        start += sizes[key]
    assert_agrees(got, b.reference, f"{case_id} Octave")


def test_octave_reports_a_wrong_input_size(built, tmp_path):
    folder = built["puma560"].folder / "octave"
    script = tmp_path / "bad.m"
    script.write_text(f"addpath('{folder}');\npuma560_G([1 2 3]);\n")
    result = run_octave(script)
    assert result.returncode != 0
    assert "puma560_G: q must have 6 entries, got 3" in result.stderr


_OCTAVE_ONLY = [
    (r"#", "a # comment or character"), (r"\bend(function|if|for|while|switch)\b", "endfunction/endif/..."),
    (r"[+\-*/]=", "an assignment operator such as +="), (r"!", "! or !="), (r'"', "a double-quoted string"),
    (r"\bprintf\b|\bputs\b|\bdisp\b", "printf/puts/disp"), (r"\+\+|--", "++ or --"),
    (r"\bunwind_protect\b|\bdo\b|\buntil\b", "an Octave-only block"),
]


def test_octave_files_use_only_syntax_that_matlab_runs(built):
    for b in built.values():
        for name, text in b.code["octave"].files.items():
            code = "\n".join(line.split("%", 1)[0] for line in text.splitlines())  # strip comments
            for pattern, what in _OCTAVE_ONLY:
                assert not re.search(pattern, code), f"{b.case.id} {name}: {what}"
            function = re.search(r"^function .*?= (\w+)\(", text, flags=re.M).group(1)
            assert name == f"{function}.m"   # MATLAB: the file is named after its function
            assert text.rstrip().endswith("end")


# ------------------------------------------------------------------------------------------------
# Headers, hashes, options
# ------------------------------------------------------------------------------------------------

def test_every_file_starts_with_the_header(built):
    for b in built.values():
        robot = b.case.reference
        for language, code in b.code.items():
            for name, text in code.files.items():
                head = "\n".join(text.splitlines()[:60])
                first = text.splitlines()[0] if language != "c" else text.splitlines()[1]
                assert MARKER in first, (b.case.id, name)
                assert f"Robot: {robot.name}, {robot.dof} joints" in head, (b.case.id, name)
                assert re.search(r"sha256 [0-9a-f]{64}", head), (b.case.id, name)
                assert f"spacedyn version: {sd.__version__}" in head
                for words in ("Modified Denavit-Hartenberg", "SI units", "exerts ON the environment",
                              "base-frame axes, moment about the tool origin", "sign(qd) = 0 for |qd| <= 1e-09",
                              "static friction is not modelled", "Functions:"):
                    assert words in head, (b.case.id, name, words)
                prefix = code.program.prefix
                signatures = {"python": ["tau(q, qd, qdd, f_ext=None", "M(q", "V(q, qd", "G(q", "F(qd", "pose(q",
                                         "J(q"],
                              "c": [f"void {prefix}_{k}(" for k in ("tau", "M", "V", "G", "F", "pose", "J")],
                              "octave": [f"{prefix}_{k}(" for k in ("tau", "M", "V", "G", "F", "pose", "J")]}
                for signature in signatures[language]:
                    assert signature in head, (b.case.id, name, signature)


def test_source_hash_is_the_robot_files_sha256(built):
    code = built["panda"].code["c"]
    digest = hashlib.sha256((sd.ROBOTS_DIR / "panda.yaml").read_bytes()).hexdigest()
    assert f"Source: robots/panda.yaml, sha256 {digest}" in code.files["panda_dynamics.h"]
    mapping = friction_arm_mapping()
    assert built["friction_arm"].code["c"].program.source["sha256"] == canonical_sha256(mapping)
    assert "<mapping>" in built["friction_arm"].code["python"].files["friction_arm_dynamics.py"]
    # A robot changed in memory is not passed off as its file: the note names the file it came from.
    changed = generate(load_quietly("planar_2r").with_parameters(m2=3.0), "python")
    text = changed.files["planar_2r_dynamics.py"]
    assert "changed in memory after loading robots/planar_2r.yaml" in text
    assert changed.program.folded["m2"] == 3.0


def test_free_floating_robots_say_the_functions_are_fixed_base(built):
    for b in built.values():
        floating = getattr(b.case.reference, "base", None) is not None
        for code in b.code.values():
            for text in code.files.values():
                assert ("FIXED-base" in text) == floating, b.case.id


def test_kept_parameters_and_defaults():
    two = load_quietly("planar_2r")
    assert generate(two, "python").program.parameters == {}                         # numeric robot: folded
    assert list(generate(two.symbolic(), "python").program.parameters) == ["L1", "L2", "m1", "m2", "g"]
    assert list(generate(two, "c", parameters=["m2", "L1"]).program.parameters) == ["L1", "m2"]  # file order
    model = sd.derive(two)
    assert list(generate(model, "octave").program.parameters) == ["L1", "L2", "m1", "m2", "g"]
    assert generate(sd.derive(two, fold=True), "octave").program.parameters == {}
    files = generate(two, "octave", parameters=["m2"]).files
    assert "planar_2r_params.m" in files and "p.m2 = 1.0;" in files["planar_2r_params.m"]
    with pytest.raises(sd.RobotFileError, match=r"parameters\.mm2: unknown parameter; did you mean 'm2'"):
        generate(two, "c", parameters=["mm2"])


def test_errors_for_unusable_requests():
    with pytest.raises(ValueError, match="unknown language 'fortran'; use one of python, c, octave"):
        generate("planar_2r", "fortran")
    with pytest.raises(TypeError, match="generate takes a Robot"):
        generate(42, "c")
    mapping = friction_arm_mapping()
    mapping["parameters"]["double"] = mapping["parameters"].pop("k")
    for joint in mapping["joints"]:
        joint["inertia"] = {key: (v.replace("k*", "double*") if isinstance(v, str) else v)
                            for key, v in joint["inertia"].items()}
    generate(mapping, "python", parameters=True)                       # fine in Python
    header = generate(mapping, "c", parameters=True).files["friction_arm_dynamics.h"]
    assert "double p_double;" in header and "double double;" not in header  # a keyword is renamed
    generate(mapping, "c")                                             # folded: no struct, no problem


def test_matlab_alias_and_prefix():
    code = generate("planar_2r", "matlab", prefix="Two Link")
    assert code.language == "octave" and "two_link_tau.m" in code.files


def test_parameter_arithmetic_is_computed_in_the_generated_code(built):
    """sqrt, tan, a fractional power and a division of kept parameters reach every language."""
    b = built["friction_arm_params"]
    c = b.code["c"].files["friction_arm_dynamics.c"]
    assert "sqrt(" in c and "tan(p->phi)" in c and "pow(p->L, 0.3)" in c and " / " in c
    assert "friction_arm_sign(" in c                          # Coulomb friction kept
    m = b.code["octave"].files["friction_arm_M.m"]
    assert "^ 0.3" in m and "p_L = p.L;" in m


def test_code_size_stays_small():
    """The recorded recursion, not the expanded closed form: hundreds of operations, not 10^5."""
    ops = generate("panda", "c").operations
    assert ops["tau"] < 1000 and ops["M"] < 1600 and ops["V"] < 1000 and ops["G"] < 300
    assert ops["F"] == 0 and ops["J"] < 300 and ops["pose"] < 200


# ------------------------------------------------------------------------------------------------
# Writing atomically
# ------------------------------------------------------------------------------------------------

def test_write_is_atomic_and_never_overwrites_foreign_files(tmp_path, monkeypatch):
    code = generate("planar_2r", "c")
    target = tmp_path / "out" / "arm"
    code.write(target)
    assert sorted(p.name for p in target.iterdir()) == ["planar_2r_dynamics.c", "planar_2r_dynamics.h"]
    assert [p.name for p in (tmp_path / "out").iterdir()] == ["arm"]        # no temporary folder left
    code.write(target)                                                       # regenerating replaces our files
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "planar_2r_dynamics.c").write_text("int my_own_code;\n")
    with pytest.raises(FileExistsError, match="not generated by spacedyn"):
        code.write(foreign)
    assert (foreign / "planar_2r_dynamics.c").read_text() == "int my_own_code;\n"
    assert sorted(p.name for p in foreign.iterdir()) == ["planar_2r_dynamics.c"]

    # A failure while writing leaves nothing behind: neither the folder nor a temporary one.
    import spacedyn.backends.codegen as cg

    def broken(src, dst):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(cg.os, "rename", broken)
    monkeypatch.setattr(cg.os, "replace", broken)
    with pytest.raises(OSError):
        code.write(tmp_path / "new")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine", "out"]


def test_generated_yaml_mapping_hash_is_canonical():
    mapping = friction_arm_mapping()
    again = yaml.safe_load(yaml.safe_dump(mapping, sort_keys=False))  # the same content, another key order
    assert generate(mapping, "python").program.source["sha256"] == generate(again, "python").program.source["sha256"]
