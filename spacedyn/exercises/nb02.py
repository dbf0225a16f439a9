"""Notebook 02's exercises: one outward step by hand, for link 2 of a twisted 2R arm."""

from __future__ import annotations

import sympy as sp

from spacedyn.exercises import Exercise, Mistake, register

__all__ = ["TWISTED_2R", "twisted_trace"]

#: a 2R arm whose second joint axis is turned by alpha_1 = pi/2 about x1 (an elbow across the first
#: joint), in zero gravity so that only the motion terms remain
TWISTED_2R = {
    "name": "twisted_2r",
    "parameters": {"L1": 0.5, "L2": 0.48, "m1": 1.0, "m2": 1.0},
    "gravity": "zero",
    "joints": [
        {"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0, "mass": "m1", "com": ["L1/2", 0, 0]},
        {"type": "revolute", "a": "L1", "alpha": "pi/2", "d": 0, "theta": 0, "mass": "m2", "com": ["L2/2", 0, 0]},
    ],
}


def twisted_trace():
    """The library's symbolic trace of the twisted 2R (joint symbols q1, qd1, qdd1, ...)."""
    from spacedyn.algorithms.newton_euler import newton_euler
    from spacedyn.algorithms.symbols import joint_symbols
    from spacedyn.model.load import load_robot

    q, qd, qdd = joint_symbols(2)
    return newton_euler(load_robot(TWISTED_2R).symbolic(), q, qd, qdd)


def _symbols():
    from spacedyn.algorithms.symbols import joint_symbols

    (q1, q2), (qd1, qd2), (qdd1, qdd2) = (list(m) for m in joint_symbols(2))
    L1, L2 = sp.symbols("L1 L2", real=True)
    return q1, q2, qd1, qd2, qdd1, qdd2, L1, L2


def _omega_dot(middle: int = 1):
    """Equation (5) for link 2 by hand; ``middle`` scales the gyroscopic term (0: forgotten, -1: sign)."""
    q1, q2, qd1, qd2, qdd1, qdd2, L1, L2 = _symbols()
    s, c = sp.sin(q2), sp.cos(q2)
    return sp.Matrix([qdd1 * s + middle * qd1 * qd2 * c, qdd1 * c - middle * qd1 * qd2 * s, qdd2])


def _vc_dot(tangential: int = 1, centripetal: int = 1, origin: int = 1):
    """Equations (6) and (7) for link 2 by hand, with one of the three parts of (7) scaled."""
    q1, q2, qd1, qd2, qdd1, qdd2, L1, L2 = _symbols()
    s, c = sp.sin(q2), sp.cos(q2)
    omega = sp.Matrix([qd1 * s, qd1 * c, qd2])
    pc = sp.Matrix([L2 / 2, 0, 0])
    v_dot_2 = sp.Matrix([-L1 * qd1**2 * c, L1 * qd1**2 * s, -L1 * qdd1])
    return sp.expand(tangential * _omega_dot().cross(pc) + centripetal * omega.cross(omega.cross(pc))
                     + origin * v_dot_2)


register(Exercise(
    key="02.1",
    title="The angular acceleration of link 2 of the twisted 2R",
    expected=lambda: twisted_trace().omega_dot[1],
    solution=r"""
Equation (5) with ${}^{1}\omega_1 = [0, 0, \dot q_1]^T$, ${}^{1}\dot\omega_1 = [0, 0, \ddot q_1]^T$ and
${}^{2}_{1}R = ({}^{1}_{2}R)^T$. Turning a vector $[0, 0, w]^T$ of $\{1\}$ into $\{2\}$ takes $w$ times the
third row of ${}^{1}_{2}R$, $[\sin q_2, \cos q_2, 0]$:

- first term: ${}^{2}_{1}R\,{}^{1}\dot\omega_1 = \ddot q_1 [\sin q_2, \cos q_2, 0]^T$;
- middle term: $\dot q_1 [\sin q_2, \cos q_2, 0]^T \times [0, 0, \dot q_2]^T
  = \dot q_1 \dot q_2 [\cos q_2, -\sin q_2, 0]^T$ (not zero: joint 2 spins about an axis that
  joint 1 is turning);
- last term: $\ddot q_2\,\hat Z_2 = [0, 0, \ddot q_2]^T$.

$${}^{2}\dot\omega_2 = \begin{bmatrix} \ddot q_1 \sin q_2 + \dot q_1 \dot q_2 \cos q_2 \\
\ddot q_1 \cos q_2 - \dot q_1 \dot q_2 \sin q_2 \\ \ddot q_2 \end{bmatrix}$$
""",
    check_options={"name": "omega_dot_2"},
    mistakes=(
        Mistake(answer=lambda: _omega_dot(middle=0), words=("qd1*qd2 coefficient is missing",),
                says="the middle term of equation (5) is missing: link 1's angular velocity (turned into {2}) "
                     "crossed with qd2 Z_2 is not zero, because joint 2 spins about an axis that joint 1 turns"),
        Mistake(answer=lambda: _omega_dot(middle=-1), words=("qd1*qd2 coefficient has the wrong sign",),
                says="the middle term of equation (5) has its cross product the wrong way round: it is "
                     "omega_1 (turned into {2}) x qd2 Z_2, in that order"),
    ),
))

register(Exercise(
    key="02.2",
    title="The acceleration of the centre of mass of link 2 of the twisted 2R",
    expected=lambda: twisted_trace().vc_dot[1],
    solution=r"""
First equation (6) for the origin of $\{2\}$. The base does not move and there is no gravity, so
${}^{1}\dot v_1 = 0$; with ${}^{1}P_2 = [L_1, 0, 0]^T$ the bracket is
$\dot\omega_1 \times P + \omega_1 \times (\omega_1 \times P) = [-L_1 \dot q_1^2,\ L_1 \ddot q_1,\ 0]^T$,
and turning it into $\{2\}$ with ${}^{2}_{1}R = ({}^{1}_{2}R)^T$ (whose rows are $[\cos q_2, 0, \sin q_2]$,
$[-\sin q_2, 0, \cos q_2]$, $[0, -1, 0]$):

$${}^{2}\dot v_2 = [-L_1 \dot q_1^2 \cos q_2,\ L_1 \dot q_1^2 \sin q_2,\ -L_1 \ddot q_1]^T .$$

Then equation (7) with ${}^{2}P_{C_2} = [L_2/2, 0, 0]^T$, ${}^{2}\omega_2 = [\dot q_1 \sin q_2,
\dot q_1 \cos q_2, \dot q_2]^T$ and ${}^{2}\dot\omega_2$ of exercise 1:

- tangential: $\dot\omega_2 \times P_{C_2} = \frac{L_2}{2}\,[0,\ \dot\omega_{2,z},\ -\dot\omega_{2,y}]^T
  = \frac{L_2}{2}\,[0,\ \ddot q_2,\ -\ddot q_1 \cos q_2 + \dot q_1 \dot q_2 \sin q_2]^T$;
- centripetal: $\omega_2 \times (\omega_2 \times P_{C_2}) = \frac{L_2}{2}\,[-(\omega_y^2 + \omega_z^2),\
  \omega_x \omega_y,\ \omega_x \omega_z]^T = \frac{L_2}{2}\,[-\dot q_1^2 \cos^2 q_2 - \dot q_2^2,\
  \dot q_1^2 \sin q_2 \cos q_2,\ \dot q_1 \dot q_2 \sin q_2]^T$;
- plus ${}^{2}\dot v_2$.

$${}^{2}\dot v_{C_2} = \begin{bmatrix}
-L_1 \dot q_1^2 \cos q_2 - \frac{L_2}{2}(\dot q_1^2 \cos^2 q_2 + \dot q_2^2) \\
L_1 \dot q_1^2 \sin q_2 + \frac{L_2}{2}(\ddot q_2 + \dot q_1^2 \sin q_2 \cos q_2) \\
-L_1 \ddot q_1 - \frac{L_2}{2}\ddot q_1 \cos q_2 + L_2 \dot q_1 \dot q_2 \sin q_2
\end{bmatrix}$$
""",
    check_options={"name": "vc_dot_2"},
    mistakes=(
        Mistake(answer=lambda: _vc_dot(centripetal=0), words=("component x", "qd2**2 coefficient is missing"),
                says="the centripetal term of equation (7), omega_2 x (omega_2 x P_C2), is missing"),
        Mistake(answer=lambda: _vc_dot(tangential=0), words=("component y", "qdd2 coefficient is missing"),
                says="the tangential term of equation (7), omega_dot_2 x P_C2, is missing"),
        Mistake(answer=lambda: _vc_dot(origin=0), words=("component z", "qdd1 coefficient"),
                says="the acceleration of the origin of {2} (equation (6), turned into {2}) is missing: the "
                     "centre of link 2 also moves with the elbow, at the end of link 1"),
    ),
))
