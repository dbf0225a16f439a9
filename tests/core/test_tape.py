"""The recorder that compiles the shared formulas into straight-line code."""

import math

import numpy as np

from spacedyn.core import tape as tp


def test_folding_and_sharing():
    t = tp.Tape()
    x, y = t.inputs("x", 2)
    assert x * 0 == 0 and 0 * x == 0
    assert x + 0 is x and x * 1 is x and x - 0 is x
    assert x - x == 0
    assert (x * y) is (y * x)          # commutative products are shared
    assert -(-x) is x
    assert tp.sin(0.0) == 0.0          # constants are evaluated at once
    assert len(t.ops) == 4             # two inputs, one product, one negation


def test_compiled_function_on_floats_and_arrays():
    t = tp.Tape()
    x, y = t.inputs("x", 2)
    unused = tp.sin(x) * y            # recorded, then dropped as dead code
    out = [x * y + tp.cos(x), 2.5 * y - x, 0]
    compiled = t.compile(out, ["x"])
    assert "sin(" not in compiled.source and unused is not None
    assert compiled.scalar([0.3, 2.0]) == (0.3 * 2.0 + math.cos(0.3), 2.5 * 2.0 - 0.3, 0)
    xs = np.array([[0.3, 1.0], [2.0, -1.0]])
    batch = compiled.batch(2, list(xs))
    np.testing.assert_allclose(batch, [[0.6 + math.cos(0.3), 4.7, 0], [-1 + math.cos(1.0), -3.5, 0]])


def test_names_are_recycled_for_dead_values():
    t = tp.Tape()
    (x,) = t.inputs("x", 1)
    value = x
    for _ in range(50):
        value = value * x + 1.0
    compiled = t.compile([value], ["x"])
    assert compiled.operations == 100
    assert len({line.split("=")[0].strip() for line in compiled.source.splitlines()[2:-1]}) <= 3
    assert math.isclose(compiled.scalar([0.5])[0], sum(0.5 ** k for k in range(51)))


def test_the_tape_records_one_sign_that_every_evaluation_bands():
    tape = tp.Tape()
    x = tape.inputs("x", 1)[0]
    compiled = tape.compile([tp.sign(x)], ["x"])
    for value, want in ((0.0, 0), (1e-16, 0), (-1e-9, 0), (2e-9, 1), (-2e-9, -1)):
        assert compiled.scalar([value])[0] == want, value
        assert tp.sign(value) == want                 # a constant folds with the same band
    batch = compiled.batch(5, [np.array([0.0, 1e-16, -1e-9, 2e-9, -2e-9])])
    np.testing.assert_array_equal(batch[:, 0], [0, 0, 0, 1, -1])
