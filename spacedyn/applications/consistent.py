"""Physically consistent least squares: the closest fit whose every body could exist.

A body's ten standard parameters p (XX XY XZ YY YZ ZZ about the link frame's origin [kg m^2], MX MY
MZ [kg m], M [kg]) are physically consistent when its 4x4 pseudo-inertia

    J(p) = [[tr(I_O)/2 E - I_O, h], [h^T, m]]          (h = m c, I_O the inertia about the origin)

is positive semi-definite: a non-negative mass, and an inertia about the centre of mass that is
positive semi-definite and satisfies the triangle inequality (Wensing, Kim and Slotine 2017). J is
linear in p, so fitting measured torques under this constraint is a convex problem:

    minimise 1/2 |R p - z|^2 + 1/2 lam^2 |p - prior|^2   subject to J_b(p) >= 0 per body, f >= 0,

solved here to its optimum by a log-barrier interior-point method (Newton steps on
t f(p) - sum_b log det J_b(p) - sum_i log f_i, t growing), which reaches the boundary where the data
push the fit (a slender or point-like body) as precisely as it reaches the interior.
"""

from __future__ import annotations

import warnings

import numpy as np


def pseudo_inertia(p):
    """The 4x4 pseudo-inertia [[Sigma, h], [h^T, m]], Sigma = tr(I_O)/2 E - I_O, of ten standard parameters."""
    p = np.asarray(p, dtype=float)
    inertia = np.array([[p[0], p[1], p[2]], [p[1], p[3], p[4]], [p[2], p[4], p[5]]])
    J = np.zeros((4, 4))
    J[:3, :3] = 0.5 * np.trace(inertia) * np.eye(3) - inertia
    J[:3, 3] = J[3, :3] = p[6:9]
    J[3, 3] = p[9]
    return J


def from_pseudo_inertia(J) -> np.ndarray:
    """The ten standard parameters of a 4x4 pseudo-inertia (the inverse of :func:`pseudo_inertia`)."""
    sigma = J[:3, :3]
    inertia = np.trace(sigma) * np.eye(3) - sigma
    return np.array([inertia[0, 0], inertia[0, 1], inertia[0, 2], inertia[1, 1], inertia[1, 2], inertia[2, 2],
                     J[0, 3], J[1, 3], J[2, 3], J[3, 3]])


def is_consistent(p, tol: float = 0.0) -> bool:
    """Whether ten standard parameters are physically consistent: pseudo-inertia positive semi-definite
    (mass >= 0, inertia about the com positive semi-definite and satisfying the triangle inequality)."""
    return bool(np.linalg.eigvalsh(pseudo_inertia(p)).min() >= -tol)


#: J(p) = sum_k p_k BASIS[k]
BASIS = np.array([pseudo_inertia(np.eye(10)[k]) for k in range(10)])


class ConsistencyWarning(UserWarning):
    """The consistent fit stopped before reaching its tolerance."""


def consistent_lstsq(R, z, prior, lam: float, bodies, nonnegative=(), tol: float = 1e-10,
                     max_steps: int = 2000) -> np.ndarray:
    """p minimising 1/2 |R p - z|^2 + 1/2 lam^2 |p - prior|^2 with the pseudo-inertia of the ten entries
    starting at each index of ``bodies`` positive semi-definite and the entries ``nonnegative`` >= 0.

    ``R`` (K, P), ``z`` (K,), ``prior`` (P,) in the units of the parameters; ``lam`` > 0 makes the
    problem strictly convex (the data rarely see every direction). Stops when the duality gap of the
    barrier is below ``tol`` times the objective (plus 1e-4 times its value at p = 0, for an exact fit); warns (:class:`ConsistencyWarning`) after
    ``max_steps`` Newton steps. The result is strictly inside the constraints (every J positive definite).
    """
    R, z, prior = np.asarray(R, float), np.asarray(z, float), np.asarray(prior, float)
    P = prior.size
    H = R.T @ R + lam ** 2 * np.eye(P)
    blocks = [np.arange(at, at + 10) for at in bodies]
    nonnegative = np.asarray(nonnegative, dtype=int)
    constraints = 4 * len(blocks) + nonnegative.size

    def objective(p):
        return 0.5 * float(np.sum((R @ p - z) ** 2) + lam ** 2 * np.sum((p - prior) ** 2))

    def barrier(p, derivatives=True):
        """(-sum log det J_b - sum log f_i, its gradient, its Hessian); inf outside the constraints."""
        value, grad, hess = 0.0, np.zeros(P), np.zeros((P, P))
        for idx in blocks:
            J = np.einsum("k,kij->ij", p[idx], BASIS)
            try:
                C = np.linalg.cholesky(J)
            except np.linalg.LinAlgError:
                return np.inf, None, None
            value -= 2.0 * np.log(np.diag(C)).sum()
            if derivatives:
                M = np.einsum("ij,kjl->kil", np.linalg.inv(J), BASIS)  # J^-1 B_k
                grad[idx] -= np.einsum("kii->k", M)
                hess[np.ix_(idx, idx)] += np.einsum("kij,lji->kl", M, M)
        f = p[nonnegative]
        if np.any(f <= 0):
            return np.inf, None, None
        value -= np.log(f).sum()
        if derivatives:
            grad[nonnegative] -= 1.0 / f
            hess[nonnegative, nonnegative] += 1.0 / f ** 2
        return value, grad, hess

    p = _strictly_inside(prior, blocks, nonnegative)
    # a fit can be exact (f* = 0): the gap is also measured against the objective at p = 0, times 1e-4
    scale = 1e-4 * objective(np.zeros(P)) + 1e-300
    t = constraints / max(objective(p), scale)
    steps = 0
    while True:
        while steps < max_steps:  # Newton on t f + barrier, with a backtracking line search that stays inside
            value, grad_b, hess_b = barrier(p)
            grad = t * (R.T @ (R @ p - z) + lam ** 2 * (p - prior)) + grad_b
            step = -np.linalg.solve(t * H + hess_b, grad)
            decrement = -grad @ step  # twice the predicted decrease: centred when it is at round-off level
            if decrement < 1e-9:
                break
            # the change of t f along the step, from the residuals: t f itself is too large to difference
            Rd, r, dp = R @ step, R @ p - z, p - prior
            slope = r @ Rd + lam ** 2 * dp @ step
            curve = Rd @ Rd + lam ** 2 * step @ step
            s = 1.0
            while s > 1e-10:  # a step this short is round-off: the point is as centred as doubles allow
                trial = p + s * step
                inside = barrier(trial, derivatives=False)[0]
                if np.isfinite(inside) and t * s * (slope + 0.5 * s * curve) + inside - value \
                        <= -0.25 * s * decrement:
                    break
                s *= 0.5
            else:
                break
            p = trial
            steps += 1
        if constraints / t < tol * (objective(p) + scale) or steps >= max_steps:
            break
        t *= 20.0
    if steps >= max_steps:
        warnings.warn(f"the consistent fit stopped after {max_steps} Newton steps, duality gap {constraints / t:.3g} "
                      f"against an objective of {objective(p):.3g}: consistent, possibly not the closest fit",
                      ConsistencyWarning, stacklevel=3)
    return p


def _strictly_inside(prior, blocks, nonnegative):
    """``prior`` with every pseudo-inertia's eigenvalues and every non-negative entry raised to a small floor."""
    p = prior.copy()
    floor = 1e-6 * max(float(np.abs(prior).max()), 1e-3)
    for idx in blocks:
        w, U = np.linalg.eigh(pseudo_inertia(p[idx]))
        p[idx] = from_pseudo_inertia((U * np.maximum(w, floor)) @ U.T)
    p[nonnegative] = np.maximum(p[nonnegative], floor)
    return p
