"""Notebook 00's exercise: a holding torque by hand (moments of the weights about joint 1)."""

from __future__ import annotations

from spacedyn.exercises import Exercise, Mistake, register

__all__ = ["PAYLOAD_KG"]

#: the payload held at the tool of the 2R arm [kg]
PAYLOAD_KG = 1.0


def _arm():
    from spacedyn.applications.paper import ROBOT
    from spacedyn.model.load import load_robot

    return load_robot(ROBOT)


def holding_torque_joint_1(payload: float = PAYLOAD_KG) -> float:
    """tau_1 [N m] that holds the 2R arm at rest, both links horizontal, with ``payload`` [kg] at the tool."""
    import numpy as np

    from spacedyn.numeric.fixed import inverse_dynamics

    rest = np.zeros(2)
    return float(inverse_dynamics(_arm().with_payload(payload), rest, rest, rest)[0])


def _weights(payload_lever=None, payload_weight=None, links=True):
    """A hand computation of tau_1 with one typical slip: a wrong lever or weight of the payload,
    or the links' own weights left out."""
    p = _arm().parameters
    g, L1, L2 = p["g"], p["L1"], p["L2"]
    own = g * (p["m1"] * L1 / 2 + p["m2"] * (L1 + L2 / 2)) if links else 0.0
    lever = L1 + L2 if payload_lever is None else payload_lever(L1, L2)
    weight = PAYLOAD_KG * g if payload_weight is None else payload_weight
    return own + weight * lever


register(Exercise(
    key="00.1",
    title="Holding a 1 kg payload with the arm horizontal",
    expected=holding_torque_joint_1,
    solution=r"""
At rest only the weights act, and joint 1 must hold the moment of every weight about its axis:
weight times horizontal distance from joint 1. With both links horizontal ($q = [0, 0]$):

- link 1, $m_1 g$ at its middle: lever $L_1/2$;
- link 2, $m_2 g$ at its middle: lever $L_1 + L_2/2$;
- the payload, $m_p g$ at the tool: lever $L_1 + L_2$.

$$\tau_1 = g\left[m_1 \frac{L_1}{2} + m_2\left(L_1 + \frac{L_2}{2}\right) + m_p (L_1 + L_2)\right]
= 9.81\,(0.25 + 0.74 + 0.98) \approx 19.33\ \text{N m}.$$

The first two terms are the 9.71 N m the arm needs without the payload; the payload adds
$m_p g (L_1 + L_2) = 9.61$ N m. spacedyn gives the same with
`sd.inverse_dynamics(arm.with_payload(1.0), [0, 0], [0, 0], [0, 0])[0]`.
""",
    check_options={"name": "tau_1", "unit": "N m", "atol": 0.01},
    mistakes=(
        Mistake(answer=lambda: _weights(links=False), words=("too small", "own weight"),
                says="this is the payload's moment alone: the arm's own weight (both links) is missing"),
        Mistake(answer=lambda: _weights(payload_lever=lambda L1, L2: L2), words=("too small", "lever"),
                says="the payload's lever looks like link 2's length alone: the lever about joint 1 is the "
                     "horizontal distance from joint 1 to the tool, along both links"),
        Mistake(answer=lambda: _weights(payload_weight=PAYLOAD_KG), words=("too small", "kilograms"),
                says="the payload's term looks like its mass in kilograms times its lever: a torque needs "
                     "its weight, m_p g, in newtons"),
        Mistake(answer=lambda: -_weights(), words=("wrong sign", "positive"),
                says="the motor holds the arm up against gravity: with z0 out of the page and the arm along "
                     "+x0, that is a positive (counter-clockwise) torque"),
        Mistake(answer=lambda: _weights(payload_weight=0.0), words=("too small", "payload is missing"),
                says="this is the torque with the arm's own weight only: the payload is missing"),
    ),
))
