"""Notebook 06 (real arms): the Panda's link 7 and a 3 kg payload at the tool combined into one rigid
body, its centre of mass (06.1) and its inertia about it (06.2), by the parallel-axis theorem."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from spacedyn.algorithms.kinematics import link_transforms
from spacedyn.exercises import Exercise, Mistake, register
from spacedyn.model.load import load_robot

__all__ = ["PAYLOAD_KG"]

#: the payload of notebook 06, a point mass at the Panda's tool origin [kg]
PAYLOAD_KG = 3.0


@lru_cache(maxsize=None)
def _panda():

    return load_robot("panda")


def _bodies():
    """(m7, c7, I7) of link 7 in {7} and the tool origin p in {7} [kg, m, kg m^2, m]."""

    panda = _panda()
    link = panda.links[-1]                   # the robot file's joint 7 (plain numbers)
    p = np.asarray(link_transforms(panda, np.zeros(panda.dof))[-1][:3, 3], dtype=float)
    return float(link.mass), np.array(link.com, dtype=float), np.array(link.inertia, dtype=float), p


@lru_cache(maxsize=None)
def _folded():
    """The library's combined body: the payload folded into link 7 (spacedyn.designer.fold_payload)."""
    from spacedyn.applications.designer import fold_payload

    link = fold_payload(_panda(), PAYLOAD_KG).links[-1]
    return np.array(link.com, dtype=float), np.array(link.inertia, dtype=float)


def _com() -> np.ndarray:
    return _folded()[0]


def _inertia() -> np.ndarray:
    return _folded()[1]


def _shift(mass, r):
    r = np.asarray(r, dtype=float)
    return mass * (float(r @ r) * np.eye(3) - np.outer(r, r))


def _com_unweighted():
    _, c7, _, p = _bodies()
    return (c7 + p) / 2


def _com_payload_only():
    return _bodies()[3]


def _inertia_unshifted():
    return _bodies()[2]


def _inertia_payload_shift_only():
    _, _, inertia, p = _bodies()
    return inertia + _shift(PAYLOAD_KG, p - _com())


def _inertia_about_link_origin():
    m7, c7, inertia, p = _bodies()
    return inertia + _shift(m7, c7) + _shift(PAYLOAD_KG, p)


_OPTIONS_1 = {"name": "the centre of mass", "unit": "m", "atol": 1e-6}
_OPTIONS_2 = {"name": "the inertia", "unit": "kg m^2", "atol": 1e-7}

register(Exercise(
    key="06.1",
    title="The centre of mass of the Panda's link 7 with a 3 kg payload at the tool",
    expected=_com,
    solution=r"""
Two bodies rigidly joined are one body of mass $m' = m_7 + m_p$ whose centre of mass is the
mass-weighted mean of theirs, all in the same frame $\{7\}$:

$$c' = \frac{m_7\, c_7 + m_p\, p}{m_7 + m_p},$$

with $c_7$ link 7's centre of mass and $p$ the tool origin (where the point payload sits), both in $\{7\}$:

```python
answer = (m7 * c7 + m_payload * p_tool) / (m7 + m_payload)
```

The 3 kg payload is four times heavier than the link, so $c'$ lies four fifths of the way from $c_7$ to $p$.
""",
    check_options=_OPTIONS_1,
    mistakes=(
        Mistake(answer=_com_unweighted, words=("component z", "weight each"),
                says="that is the midpoint of the two centres of mass; weight each by its body's mass"),
        Mistake(answer=_com_payload_only, words=("too large", "the link's own"),
                says="that is where the payload sits; the link's own 0.74 kg counts too"),
    ),
))

register(Exercise(
    key="06.2",
    title="The inertia of the combined body about its centre of mass (parallel-axis theorem)",
    expected=_inertia,
    solution=r"""
The inertia of the combined body about its own centre of mass $c'$ is the sum of each body's inertia
moved to $c'$ by the parallel-axis (Steiner) theorem, $I_c + m\,(|r|^2 E - r\,r^T)$ with $r$ the offset of
the body's centre of mass from $c'$:

$$I' = I_7 + m_7\,(|d|^2 E - d\,d^T) + m_p\,(|e|^2 E - e\,e^T), \qquad d = c_7 - c', \quad e = p - c'.$$

The point payload has no inertia about its own centre, only its shift term.

```python
def shift(m, r):
    return m * ((r @ r) * np.eye(3) - np.outer(r, r))

c_new = (m7 * c7 + m_payload * p_tool) / (m7 + m_payload)
answer = I7 + shift(m7, c7 - c_new) + shift(m_payload, p_tool - c_new)
```

Both bodies move: the link's own inertia too, from $c_7$ to $c'$. Taken about the origin of $\{7\}$ instead
(shifts by $c_7$ and $p$), the sum would be the inertia about that point, not about the centre of mass.

The library does the same combination in `spacedyn.designer.fold_payload` (the designer of notebook 08
uses it): `fold_payload(panda, 3.0)` is the Panda with the payload folded into link 7, and it needs exactly
the torques of `panda.with_payload(3.0)` along the motion of section 3: the same rigid body.
""",
    check_options=_OPTIONS_2,
    mistakes=(
        Mistake(answer=_inertia_unshifted, words=("entry (1, 1)", "too small", "parallel-axis"),
                says="that is link 7's inertia alone: both bodies' inertias must be moved to the common centre "
                     "of mass (parallel-axis terms)"),
        Mistake(answer=_inertia_payload_shift_only, words=("the link's own inertia",),
                says="the payload's term is right, but the link's own inertia must be moved too, from its "
                     "centre of mass to the new one"),
        Mistake(answer=_inertia_about_link_origin, words=("too large", "origin of {7}"),
                says="that is the inertia about the origin of {7}; the offsets must be measured from the new "
                     "centre of mass"),
    ),
))
