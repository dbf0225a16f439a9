"""Coulomb friction's zero-rate band in generated code: the Python module (one state and a batch), the C
file (compiled with the strict flags) and the Octave files give a round-off rate (1e-16) no Coulomb
term and a rate just above the band (2e-9) the full one, as the library and the closed form do."""

from __future__ import annotations

import ctypes
import importlib.util
import shutil
import subprocess

import numpy as np
import pytest
from support.friction import RATES, expected_friction, friction_mapping

from backends.codegen.test_codegen import CFLAGS, run_octave
from spacedyn.codegen import generate

Q = np.array([0.4, 0.15])
_P = ctypes.POINTER(ctypes.c_double)


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    root = tmp_path_factory.mktemp("rest_band")
    code = {language: generate(friction_mapping(), language, root / language) for language in ("python", "c", "octave")}
    return root, code


def _want():
    """F at RATES written out (tau(q, qd, 0) - tau(q, 0, 0) is the same to 1e-8: V is ~qd^2)."""
    return expected_friction(RATES)


def test_generated_python_applies_the_band(generated):
    root, code = generated
    path = root / "python" / f"{code['python'].program.prefix}_dynamics.py"
    spec = importlib.util.spec_from_file_location("generated_rest_band", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.REST_BAND == 1e-9
    want = _want()
    np.testing.assert_allclose(module.F(RATES), want, atol=1e-15)
    np.testing.assert_allclose(np.array([module.F(qd) for qd in RATES]), want, atol=1e-15)
    q = np.tile(Q, (len(RATES), 1))
    np.testing.assert_allclose(module.tau(q, RATES, 0 * q) - module.tau(q, 0 * q, 0 * q), want, atol=1e-8)
    one = np.array([module.tau(Q, qd, [0, 0]) - module.tau(Q, [0, 0], [0, 0]) for qd in RATES])
    np.testing.assert_allclose(one, want, atol=1e-8)


def test_generated_c_applies_the_band(generated, tmp_path):
    root, code = generated
    prefix = code["c"].program.prefix
    library = tmp_path / f"lib{prefix}.so"
    result = subprocess.run(["gcc", *CFLAGS, "-shared", "-fPIC", "-o", str(library),
                             str(root / "c" / f"{prefix}_dynamics.c"), "-lm"], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    lib = ctypes.CDLL(str(library))

    def call(name, *inputs):
        out = np.full(2, np.nan)
        args = [a if a is None else np.ascontiguousarray(a, dtype=float).ctypes.data_as(_P) for a in inputs]
        lib[f"{prefix}_{name}"](*args, out.ctypes.data_as(_P))
        return out

    want = _want()
    np.testing.assert_allclose([call("F", qd) for qd in RATES], want, atol=1e-15)
    zero = np.zeros(2)
    tau = [call("tau", Q, qd, zero, None) - call("tau", Q, zero, zero, None) for qd in RATES]
    np.testing.assert_allclose(tau, want, atol=1e-8)


def test_generated_octave_applies_the_band(generated):
    assert shutil.which("octave"), "GNU Octave is required (apt-get install octave)"
    root, code = generated
    prefix = code["octave"].program.prefix
    folder = root / "octave"
    np.savetxt(folder / "rates.txt", RATES, fmt="%.17g")
    script = folder / "rest_band.m"
    script.write_text("\n".join([
        f"addpath('{folder}');", f"X = load('{folder / 'rates.txt'}');", f"fid = fopen('{folder / 'out.txt'}', 'w');",
        "for k = 1:size(X, 1)",
        f"  r = [{prefix}_F(X(k, :)).', ({prefix}_tau([0.4 0.15], X(k, :), [0 0]) - "
        f"{prefix}_tau([0.4 0.15], [0 0], [0 0])).'];",
        "  fprintf(fid, '%.17g ', r);", "  fprintf(fid, '\\n');", "end", "fclose(fid);", ""]))
    result = run_octave(script)
    assert result.returncode == 0, result.stderr + result.stdout
    out = np.loadtxt(folder / "out.txt", ndmin=2)
    want = _want()
    np.testing.assert_allclose(out[:, :2], want, atol=1e-15)
    np.testing.assert_allclose(out[:, 2:], want, atol=1e-8)
