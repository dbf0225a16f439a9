"""Record the shared formulas once and compile them into straight-line Python.

Running the Newton-Euler code on :class:`Var` scalars records every operation
on a :class:`Tape`. Recording folds constants (``x * 0``, ``x + 0``,
``x * 1``), shares repeated subexpressions (hash-consing) and, at compile time,
drops everything the outputs do not use. The generated function takes plain
Python floats (one state: no numpy overhead) or numpy arrays (a batch: every
line is one vectorised operation). The source holds only generated names and
float literals, never text from a robot file.
"""

from __future__ import annotations

import math
from typing import Callable, Sequence

import numpy as np

from spacedyn.core.scalars import rest_sign, rest_sign_array

_SYMBOL = {"add": "+", "sub": "-", "mul": "*"}
_COMMUTATIVE = {"add", "mul"}


class Var:
    """A scalar recorded on a tape."""

    __slots__ = ("tape", "index")

    def __init__(self, tape: "Tape", index: int):
        self.tape = tape
        self.index = index

    def __add__(self, other):
        return self.tape.binary("add", self, other)

    def __radd__(self, other):
        return self.tape.binary("add", other, self)

    def __sub__(self, other):
        return self.tape.binary("sub", self, other)

    def __rsub__(self, other):
        return self.tape.binary("sub", other, self)

    def __mul__(self, other):
        return self.tape.binary("mul", self, other)

    def __rmul__(self, other):
        return self.tape.binary("mul", other, self)

    def __neg__(self):
        return self.tape.unary("neg", self)

    def __pos__(self):
        return self

    # Comparisons are never needed on recorded values; refuse them loudly.
    def __bool__(self):
        raise TypeError("a recorded scalar has no truth value")


def _is_const(x) -> bool:
    return not isinstance(x, Var)


class Tape:
    """The list of recorded operations, with the names of the inputs."""

    def __init__(self):
        self.ops: list[tuple] = []      # (op, arg, arg) per variable; inputs are ("input", name, None)
        self._memo: dict = {}

    def inputs(self, name: str, count: int) -> list[Var]:
        """``count`` input variables called ``name[0]``, ``name[1]``, ..."""
        return [self._new(("input", f"{name}{k}", None)) for k in range(count)]

    def _new(self, op) -> Var:
        self.ops.append(op)
        return Var(self, len(self.ops) - 1)

    @staticmethod
    def _key(x):
        return ("v", x.index) if isinstance(x, Var) else ("c", float(x))

    def _record(self, op, a, b=None):
        ka, kb = self._key(a), (None if b is None else self._key(b))
        if op in _COMMUTATIVE and kb < ka:
            a, b, ka, kb = b, a, kb, ka
        key = (op, ka, kb)
        var = self._memo.get(key)
        if var is None:
            var = self._memo[key] = self._new((op, a, b))
        return var

    def binary(self, op, a, b):
        if _is_const(a) and _is_const(b):
            return {"add": a + b, "sub": a - b, "mul": a * b}[op]
        if op == "mul":
            for c, x in ((a, b), (b, a)):
                if _is_const(c):
                    if c == 0:
                        return 0
                    if c == 1:
                        return x
                    if c == -1:
                        return -x
        elif op == "add":
            if _is_const(a) and a == 0:
                return b
            if _is_const(b) and b == 0:
                return a
        elif op == "sub":
            if _is_const(b) and b == 0:
                return a
            if _is_const(a) and a == 0:
                return -b
            if a is b:
                return 0
        return self._record(op, a, b)

    def unary(self, op, a):
        if _is_const(a):
            return {"neg": lambda x: -x, "sin": math.sin, "cos": math.cos, "sign": rest_sign}[op](a)
        if op == "neg" and self.ops[a.index][0] == "neg":
            return self.ops[a.index][1]
        return self._record(op, a)

    def live(self, outputs: Sequence) -> list[int]:
        """Indices of the recorded operations that ``outputs`` depend on, in recording order (inputs included)."""
        live = set()
        stack = [x.index for x in outputs if isinstance(x, Var)]
        while stack:
            k = stack.pop()
            if k in live:
                continue
            live.add(k)
            op, a, b = self.ops[k]
            if op != "input":
                stack.extend(x.index for x in (a, b) if isinstance(x, Var))
        return sorted(live)

    def compile(self, outputs: Sequence, signature: Sequence[str]) -> "Compiled":
        """Compile the operations the ``outputs`` need into a function of ``signature``'s inputs."""
        order = [k for k in self.live(outputs) if self.ops[k][0] != "input"]
        last_use = {}
        for position, k in enumerate(order):
            _, a, b = self.ops[k]
            for x in (a, b):
                if isinstance(x, Var):
                    last_use[x.index] = position
        for x in outputs:
            if isinstance(x, Var):
                last_use[x.index] = len(order)
        # Reuse a temporary's name once its value is dead, so that a batch frees each array as soon as
        # it is no longer needed and numpy recycles hot memory instead of holding every intermediate.
        slot, free, expiring, made = {}, [], {}, 0
        for position, k in enumerate(order):
            for dead in expiring.pop(position, ()):
                free.append(slot[dead])
            if not free:
                free.append(f"t{made}")
                made += 1
            slot[k] = free.pop()
            expiring.setdefault(last_use.get(k, position) + 1, []).append(k)

        def name(x):
            if isinstance(x, Var):
                op, arg, _ = self.ops[x.index]
                return arg if op == "input" else slot[x.index]
            text = repr(float(x))
            return f"({text})" if x < 0 else text

        inputs = {arg for op, arg, _ in self.ops if op == "input"}
        lines = [f"def compiled({', '.join(signature)}, sin, cos, sign):"]
        widths = {}
        for group in signature:
            members = [a for a in inputs if a.startswith(group) and a[len(group):].isdigit()]
            if members:
                count = widths[group] = max(int(a[len(group):]) for a in members) + 1
                lines.append(f"    {', '.join(f'{group}{k}' for k in range(count))}, = {group}")
        for k in order:
            op, a, b = self.ops[k]
            if op in _SYMBOL:
                lines.append(f"    {slot[k]} = {name(a)} {_SYMBOL[op]} {name(b)}")
            elif op == "neg":
                lines.append(f"    {slot[k]} = -{name(a)}")
            else:
                lines.append(f"    {slot[k]} = {op}({name(a)})")
        lines.append(f"    return ({', '.join(name(x) for x in outputs)},)")
        count = len(order)
        namespace: dict = {}
        exec(compile("\n".join(lines), "<spacedyn compiled dynamics>", "exec"), namespace)  # noqa: S102
        return Compiled(namespace["compiled"], len(outputs), count, "\n".join(lines), tuple(signature), widths)


class Compiled:
    """A compiled function; call :meth:`scalar` with float lists or :meth:`batch` with row arrays.

    ``signature``: its input groups in call order (``q``, ``qd``, ...); ``widths``: group -> the number of
    scalars it reads (groups the outputs do not use are absent)."""

    def __init__(self, function: Callable, size: int, operations: int, source: str, signature: tuple = (),
                 widths: dict | None = None):
        self.function = function
        self.size = size
        self.operations = operations
        self.source = source
        self.signature = tuple(signature)
        self.widths = dict(widths or {})

    def scalar(self, *args) -> list:
        return self.function(*args, math.sin, math.cos, rest_sign)

    def batch(self, count: int, *args) -> np.ndarray:
        """Evaluate on arrays of ``count`` states; returns (count, size)."""
        values = self.function(*args, np.sin, np.cos, rest_sign_array)
        out = np.empty((count, self.size))
        for k, v in enumerate(values):
            out[:, k] = v
        return out


def sin(x):
    return x.tape.unary("sin", x) if isinstance(x, Var) else math.sin(x)


def cos(x):
    return x.tape.unary("cos", x) if isinstance(x, Var) else math.cos(x)


def sign(x):
    """The Coulomb term's sign with the zero-rate band (:data:`spacedyn.core.scalars.REST_BAND`): 0 for
    ``|x| <= REST_BAND``. Recorded as the operation ``sign``, which every printer of a tape (the Python
    function here, the compiled C, the generated Python/C/Octave code) gives this same band."""
    return x.tape.unary("sign", x) if isinstance(x, Var) else rest_sign(x)
