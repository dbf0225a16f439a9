"""The composite-rigid-body method (CRBA) for the mass matrix, written once for fixed and free-floating bases.

On the 3-vectors of :mod:`spacedyn.core.vec3`, so that it runs on floats, numpy batches and the tape
(:mod:`spacedyn.core.tape`: the compiled Python and C functions are traced from it).

A body's inertia about a frame origin O, in that frame's axes, is (m, h, J): its mass [kg], first
moment h = m c [kg m] (c its centre of mass) and rotational inertia J about O [kg m^2]. For a
motion (omega, v) of the frame origin, its momentum is p = m v + omega x h and its angular
momentum about O is L = J omega + h x v.

Inward (i = n..1), the composite body of links i..n (and the payload) in frame {i}:

    C_i = B_i + shift(T(i,i+1), C_{i+1})

with shift((R, P), (m, h, J)) = (m, R h + m P, R J R^T + m (|P|^2 1 - P P^T) + 2 (P . R h) 1
- P (R h)^T - (R h) P^T), the same body seen from the parent frame. Joint i's unit rate moves C_i
with omega = z (revolute) or v = z (prismatic); its momentum (p, L) in {i} moves inward like a
wrench, p <- R p, L <- R L + P x R p, and M[i, j] = L_z (revolute j) or p_z (prismatic j) in {j}.
For a free-floating base the same momenta, carried to the base centre of mass in inertial axes,
are the columns of the coupling matrix H_bm, and the composite of the whole system there gives
H_b = [[m 1, -[h]x], [[h]x, J]] (see :mod:`spacedyn.floating` for the conventions).
"""

from __future__ import annotations

from spacedyn.core import vec3
from spacedyn.model.chain import chain_frames


def body(mass, com, inertia):
    """(m, h, J) of a body with its centre of mass ``com`` and ``inertia`` about it, in the frame's axes."""
    return mass, vec3.scale(mass, com), _shifted_inertia(inertia, mass, com, (0, 0, 0))


def _shifted_inertia(J, mass, P, h):
    """J (about the body's own point) + the parallel-axis and first-moment terms for an origin at -P."""
    pp = vec3.dot(P, P)
    ph = vec3.dot(P, h)
    return tuple(tuple(J[r][c] + mass * ((pp if r == c else 0) - P[r] * P[c])
                       + ((2 * ph if r == c else 0) - P[r] * h[c] - h[r] * P[c]) for c in range(3))
                 for r in range(3))


def _rotated(R, J):
    """R J R^T for a symmetric J (6 entries computed)."""
    JRt = tuple(tuple(vec3.dot(J[r], R[c]) for c in range(3)) for r in range(3))   # J R^T
    entries = {}
    for r in range(3):
        for c in range(r, 3):
            entries[r, c] = R[r][0] * JRt[0][c] + R[r][1] * JRt[1][c] + R[r][2] * JRt[2][c]
    return tuple(tuple(entries[min(r, c), max(r, c)] for c in range(3)) for r in range(3))


def shift(R, P, inertia):
    """The body ``inertia`` = (m, h, J) given in a frame at (R, P) in its parent, seen from the parent."""
    m, h, J = inertia
    Rh = vec3.mat_vec(R, h)
    return m, vec3.add(Rh, vec3.scale(m, P)), _shifted_inertia(_rotated(R, J), m, P, Rh)


def add(a, b):
    """The sum of two composite bodies (mass [kg], first moment [kg m], inertia [kg m^2]), entry by entry."""
    return (a[0] + b[0], vec3.add(a[1], b[1]),
            tuple(tuple(a[2][r][c] + b[2][r][c] for c in range(3)) for r in range(3)))


def composites(chain, frames):
    """The composite body of links i..n (payload included) in frame {i}, for i = 1..n (a list, index 0 is link 1)."""
    n = len(chain.links)
    out = [None] * n
    outer = None
    for i in reversed(range(n)):
        link = chain.links[i]
        own = body(link.mass, link.com, link.inertia)
        if link.payload is not None:
            own = add(own, body(*link.payload))
        if outer is not None:
            rotation, position = frames[i + 1]
            own = add(own, shift(rotation, position, outer))
        out[i] = outer = own
    return out


def joint_momentum(link, composite):
    """(p, L about the frame origin) in {i} of the composite body moved by joint i's unit rate."""
    m, h, J = composite
    if link.revolute:                                   # omega = z: p = z x h, L = J z
        return (-h[1], h[0], 0), (J[0][2], J[1][2], J[2][2])
    return (0, 0, m), (h[1], -h[0], 0)                  # v = z: p = m z, L = h x z


def inward_step(rotation, position, p, L):
    """A momentum (or wrench) of frame {i+1} seen from {i}: p <- R p, L <- R L + P x R p."""
    p = vec3.mat_vec(rotation, p)
    return p, vec3.add(vec3.mat_vec(rotation, L), vec3.cross(position, p))


def arm(chain, q, mode):
    """(lower, base_momenta, frames, composites) of the arm on a base at rest.

    ``lower``: M's lower triangle column by column (rows i >= j); ``base_momenta``: for each joint,
    its unit-rate momentum (p, L about the origin of {0}) in {0} axes.
    """
    frames = chain_frames(chain, q, mode)
    n = len(chain.links)
    comp = composites(chain, frames)
    entry, momenta = {}, []
    for i in range(n):
        p, L = joint_momentum(chain.links[i], comp[i])
        entry[i, i] = L[2] if chain.links[i].revolute else p[2]
        for j in range(i - 1, -1, -1):
            p, L = inward_step(*frames[j + 1], p, L)
            entry[i, j] = L[2] if chain.links[j].revolute else p[2]
        momenta.append(inward_step(*frames[0], p, L))
    lower = [entry[i, j] for j in range(n) for i in range(j, n)]
    return lower, momenta, frames, comp


def mass_matrix_lower(chain, q, mode):
    """M(q)'s lower triangle, column by column (rows i >= j), by the composite-rigid-body method."""
    return arm(chain, q, mode)[0]


def floating_mass_matrix_lower(chain, base, rb, q, mode):
    """The free-floating H's lower triangle, column by column (rows i >= j), for nu = [v_b; omega_b; qd].

    ``base``: :class:`spacedyn.floating.BaseData`; ``rb``: rows of the spacecraft's rotation R_b
    (inertial from body axes). Inertial axes, moments about the base centre of mass.
    """
    n = len(chain.links)
    lower_m, momenta, frames, comp = arm(chain, q, mode)
    r0 = vec3.mat_mat(rb, base.rotation)
    rho = vec3.mat_vec(rb, base.offset)              # origin of {0} from the base centre of mass, inertial axes
    coupling = []                                    # H_bm columns: (p, L_b) of each joint's unit rate
    for p0, L0 in momenta:
        p = vec3.mat_vec(r0, p0)
        coupling.append(p + vec3.add(vec3.mat_vec(r0, L0), vec3.cross(rho, p)))
    system = base.mass, (0, 0, 0), _rotated(rb, base.inertia)
    if n:
        system = add(system, shift(vec3.IDENTITY, rho, shift(r0, (0, 0, 0), shift(*frames[0], comp[0]))))
    m, h, J = system
    hx = ((0, -h[2], h[1]), (h[2], 0, -h[0]), (-h[1], h[0], 0))
    size = 6 + n
    H = {}
    for r in range(3):
        for c in range(3):
            H[r, c] = m if r == c else 0
            H[3 + r, c] = hx[r][c]
            H[3 + r, 3 + c] = J[r][c]
    for i in range(n):
        for r in range(6):
            H[6 + i, r] = coupling[i][r]
    k = 0
    for j in range(n):
        for i in range(j, n):
            H[6 + i, 6 + j] = lower_m[k]
            k += 1
    return [H[i, j] for j in range(size) for i in range(j, size)]
