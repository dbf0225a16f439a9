"""Notebook 03's exercises: the inward iteration by hand (a payload at the tool, one step of a slider arm)."""

from __future__ import annotations

import sympy as sp

from spacedyn.exercises import Exercise, Mistake, register

__all__ = ["RP_SLIDER", "holding_torques", "slider_trace"]

#: an R-P arm in the vertical x-y plane: joint 1 turns about z0, joint 2 slides the mass m2 along the
#: y axis of link 1 (alpha_1 = -pi/2 turns z2 onto y1); viscous and Coulomb friction in both joints
RP_SLIDER = {
    "name": "rp_with_friction",
    "description": "revolute-prismatic arm in the vertical x-y plane, with joint friction",
    "parameters": {"m1": 2.0, "m2": 1.5, "L1": 0.3, "g": 9.81,
                   "b1": 0.08, "c1": 0.4, "b2": 1.2, "c2": 2.0},   # b: N m s/rad or N s/m; c: N m or N
    "gravity": [0, "-g", 0],
    "joints": [
        {"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0,
         "mass": "m1", "com": [0, "L1/2", 0], "inertia": {"xx": "m1*L1**2/12", "yy": 0, "zz": "m1*L1**2/12"},
         "friction": {"viscous": "b1", "coulomb": "c1"}},
        {"type": "prismatic", "a": 0, "alpha": "-pi/2", "d": 0, "theta": 0,
         "mass": "m2", "com": [0, 0, 0],
         "friction": {"viscous": "b2", "coulomb": "c2"}},
    ],
}

W = sp.Symbol("W", positive=True)  # the payload's weight [N]


def holding_torques():
    """tau [N m] of the 2R arm at rest holding a payload of weight W at the tool: the tool pushes up on
    it, f_ext = (0, W, 0, 0, 0, 0) (what the tool exerts on the environment)."""
    from spacedyn.algorithms.newton_euler import newton_euler
    from spacedyn.algorithms.symbols import joint_symbols
    from spacedyn.applications.paper import ROBOT
    from spacedyn.model.load import load_robot

    q, _, _ = joint_symbols(2)
    rest = sp.zeros(2, 1)
    return newton_euler(load_robot(ROBOT).symbolic(), q, rest, rest, f_ext=[0, W, 0, 0, 0, 0]).tau


def slider_trace():
    """The library's symbolic trace of the R-P slider arm (joint symbols q1, qd1, qdd1, ...)."""
    from spacedyn.algorithms.newton_euler import newton_euler
    from spacedyn.algorithms.symbols import joint_symbols
    from spacedyn.model.load import load_robot

    q, qd, qdd = joint_symbols(2)
    return newton_euler(load_robot(RP_SLIDER).symbolic(), q, qd, qdd)


def _holding(lever_1=None, sign: int = 1, weights: bool = True, lever_2: float = 1):
    """The holding torques by hand with one typical slip."""
    from spacedyn.algorithms.symbols import joint_symbols

    (q1, q2), _, _ = (list(m) for m in joint_symbols(2))
    L1, L2, m1, m2, g = sp.symbols("L1 L2 m1 m2 g", real=True)
    c1, c12 = sp.cos(q1), sp.cos(q1 + q2)
    G = sp.Matrix([g * (m1 * L1 / 2 * c1 + m2 * (L1 * c1 + L2 / 2 * c12)), g * m2 * L2 / 2 * c12])
    arm_1 = L1 * c1 + L2 * c12 if lever_1 is None else lever_1(L1 * c1, L2 * c12)
    payload = sign * W * sp.Matrix([arm_1, lever_2 * L2 * c12])
    return (G if weights else sp.zeros(2, 1)) + payload


def _slider_f1(rotate: str = "R"):
    """f1 = R12 f2 + F1 by hand, from the trace's f2 and F1; ``rotate``: "R" (right), "RT" (the inverse
    rotation), "none" (f2 not turned into {1}), "no F1" (the link's own force forgotten)."""
    t = slider_trace()
    f2, F1, R = t.f[1], t.F[0], t.R[1]
    turned = {"R": R * f2, "RT": R.T * f2, "none": f2, "no F1": R * f2}[rotate]
    return sp.expand(turned + (sp.zeros(3, 1) if rotate == "no F1" else F1))


register(Exercise(
    key="03.1",
    title="The 2R arm holding a payload of weight W",
    expected=holding_torques,
    solution=r"""
At rest only weights act, and the tool pushes up on the payload with $W$. Joint 2 carries link 2
(weight $m_2 g$ at lever $\tfrac{L_2}{2}\cos(q_1+q_2)$) and the payload (lever $L_2\cos(q_1+q_2)$);
joint 1 carries both links and the payload, with the levers measured from joint 1:

$$\tau = \begin{bmatrix}
g\left(\frac{m_1 L_1}{2}\cos q_1 + m_2 L_1 \cos q_1 + \frac{m_2 L_2}{2}\cos(q_1+q_2)\right) + W\left(L_1\cos q_1 + L_2\cos(q_1+q_2)\right) \\
\frac{m_2 g L_2}{2}\cos(q_1+q_2) + W L_2\cos(q_1+q_2)
\end{bmatrix}$$

This is $G(q)$ of section 4 plus $J^T f_{ext}$ of section 5 with $f_{ext} = (0, W, 0, 0, 0, 0)$: the
second row of $J$ is $[L_1\cos q_1 + L_2\cos(q_1+q_2),\ L_2\cos(q_1+q_2)]$.
""",
    check_options={"name": "tau", "variables": (W,), "entries": "joints"},
    mistakes=(
        Mistake(answer=lambda: _holding(lever_1=lambda a1, a2: a2), words=("joint 1", "W coefficient is missing"),
                says="joint 1's payload term has link 2's lever only: the payload's horizontal distance from "
                     "joint 1 runs along both links"),
        Mistake(answer=lambda: _holding(sign=-1), words=("W coefficient has the wrong sign",),
                says="the payload's weight loads the joints the same way as the arm's own weight: f_ext is what "
                     "the tool exerts on the payload, pushing it up"),
        Mistake(answer=lambda: _holding(weights=False), words=("gravity part is missing",),
                says="this is the payload's part alone (J^T f_ext): the arm's own weight, G(q), is missing"),
        Mistake(answer=lambda: _holding(lever_2=sp.Rational(1, 2)), words=("joint 2", "factor 2 too small"),
                says="joint 2's payload term has the lever of link 2's centre: the payload sits at the tool, at "
                     "the end of link 2"),
    ),
))

register(Exercise(
    key="03.2",
    title="One inward step of the slider arm: the force at joint 1",
    expected=lambda: slider_trace().f[0],
    solution=r"""
The inward equation for link 1, ${}^{1}f_1 = {}^{1}_{2}R\;{}^{2}f_2 + {}^{1}F_1$. The slider is the last
link, so ${}^{2}f_2 = {}^{2}F_2 = [a, 0, b]^T$ with $a = m_2(g\sin q_1 - q_2\ddot q_1 - 2\dot q_1\dot q_2)$
and $b = m_2(g\cos q_1 - q_2\dot q_1^2 + \ddot q_2)$. The rotation ${}^{1}_{2}R$ has rows $[1, 0, 0]$,
$[0, 0, 1]$, $[0, -1, 0]$, so it turns $[a, 0, b]^T$ into $[a, b, 0]^T$ (the slide axis $\hat z_2$ is
$\hat y_1$). Adding ${}^{1}F_1 = m_1[g\sin q_1 - \tfrac{L_1}{2}\ddot q_1,\ g\cos q_1 - \tfrac{L_1}{2}\dot q_1^2,\ 0]^T$:

$${}^{1}f_1 = \begin{bmatrix}
(m_1 + m_2)\,g\sin q_1 - \frac{m_1 L_1}{2}\ddot q_1 - m_2 q_2 \ddot q_1 - 2 m_2 \dot q_1 \dot q_2 \\
(m_1 + m_2)\,g\cos q_1 - \frac{m_1 L_1}{2}\dot q_1^2 - m_2 q_2 \dot q_1^2 + m_2 \ddot q_2 \\
0 \end{bmatrix}$$

Friction does not appear: it acts inside the joints and is added to $\tau$ only.
""",
    check_options={"name": "f_1"},
    mistakes=(
        Mistake(answer=lambda: _slider_f1("none"), words=("component y", "qdd2 coefficient is missing"),
                says="f_2 is added as its components in {2}: turn it into {1} first, with the rotation from {2} "
                     "to {1}"),
        Mistake(answer=lambda: _slider_f1("RT"), words=("component y", "qdd2 coefficient has the wrong sign"),
                says="f_2 is turned the wrong way: it needs the rotation from {2} to {1}, not its inverse "
                     "(the transpose)"),
        Mistake(answer=lambda: _slider_f1("no F1"), words=("component x", "gravity part"),
                says="link 1's own inertial force, F_1, is missing: the force at joint 1 carries link 1 as "
                     "well as what link 2 needs"),
    ),
))
