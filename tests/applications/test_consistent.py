"""The physically consistent least squares of :mod:`spacedyn.consistent`: feasible, and optimal.

The problem is convex, so a feasible point p is the optimum exactly when no feasible point y is a
descent direction: grad f(p) . (y - p) >= 0 for every consistent y. That is checked against many
random consistent points, on problems whose unconstrained optimum is inconsistent (the fit must
sit on the boundary) and on ones where it is consistent (the fit must be that optimum).
"""

import numpy as np
import pytest

from spacedyn.applications.consistent import (
    ConsistencyWarning,
    consistent_lstsq,
    from_pseudo_inertia,
    is_consistent,
    pseudo_inertia,
)


def random_body(rng, rank=4, margin=0.0):
    """Ten standard parameters of a random consistent body (pseudo-inertia of the given rank, or its
    eigenvalues at least ``margin``)."""
    A = rng.normal(size=(4, rank)) * [[0.3], [0.3], [0.3], [2.0]]
    return from_pseudo_inertia(A @ A.T + margin * np.eye(4))


def problem(rng, bodies, friction, rows=80):
    P = 10 * bodies + friction
    R = rng.normal(size=(rows, P)) * rng.uniform(0.1, 10, P)
    return R, P


def gradient(R, z, prior, lam, p):
    return R.T @ (R @ p - z) + lam ** 2 * (p - prior)


def assert_optimal(R, z, prior, lam, p, bodies, friction, rng, draws=400):
    g = gradient(R, z, prior, lam, p)
    for _ in range(draws):
        y = np.concatenate([random_body(rng, rank=rng.integers(1, 5)) for _ in range(bodies)]
                           + [rng.uniform(0, 2, friction) * rng.integers(0, 2, friction)])
        assert g @ (y - p) >= -1e-7 * np.linalg.norm(g) * np.linalg.norm(y - p) - 1e-9


@pytest.mark.parametrize("seed", range(5))
def test_an_inconsistent_fit_is_pulled_to_the_closest_consistent_one(seed):
    rng = np.random.default_rng(seed)
    bodies, friction = 3, 4
    R, P = problem(rng, bodies, friction)
    truth = np.concatenate([random_body(rng) for _ in range(bodies)] + [rng.uniform(0, 1, friction)])
    truth[0:6] = [0, 0, 0, 0, 0, 0.35]  # the PUMA 560's link 1: Ixx = Iyy = 0 < Izz, no real body
    truth[-1] = -0.2                     # a negative friction
    z = R @ truth
    prior = truth.copy()
    lam = 1e-6 * np.linalg.norm(R, 2)
    p = consistent_lstsq(R, z, prior, lam, [0, 10, 20], np.arange(30, 34))
    for at in (0, 10, 20):
        assert is_consistent(p[at: at + 10])
    assert np.all(p[30:] > 0)
    assert_optimal(R, z, prior, lam, p, bodies, friction, rng)


@pytest.mark.parametrize("seed", range(5))
def test_a_consistent_optimum_is_kept(seed):
    rng = np.random.default_rng(10 + seed)
    R, P = problem(rng, 2, 2)
    truth = np.concatenate([random_body(rng, margin=0.05), random_body(rng, margin=0.05), [0.5, 1.5]])
    z = R @ truth + 1e-3 * rng.normal(size=R.shape[0])
    lam = 1e-9 * np.linalg.norm(R, 2)
    unconstrained = np.linalg.lstsq(R, z, rcond=None)[0]
    assert is_consistent(unconstrained[:10], tol=-0.01) and is_consistent(unconstrained[10:20], tol=-0.01)
    p = consistent_lstsq(R, z, truth * 0, lam, [0, 10], [20, 21])
    np.testing.assert_allclose(p, unconstrained, rtol=1e-6, atol=1e-8)


def test_a_point_mass_is_reached_on_the_boundary():
    """A body with all its mass at one point (pseudo-inertia of rank 1) is found from exact data."""
    rng = np.random.default_rng(3)
    R, _ = problem(rng, 1, 0, rows=40)
    c = np.array([0.1, -0.2, 0.3])
    truth = from_pseudo_inertia(2.0 * np.outer([*c, 1], [*c, 1]))
    p = consistent_lstsq(R, R @ truth, np.zeros(10), 1e-8 * np.linalg.norm(R, 2), [0])
    np.testing.assert_allclose(p, truth, atol=1e-5)
    assert np.linalg.eigvalsh(pseudo_inertia(p)).min() > 0


def test_stopping_early_is_said():
    rng = np.random.default_rng(4)
    R, _ = problem(rng, 2, 0)
    truth = np.concatenate([random_body(rng), random_body(rng)])
    truth[5] = -1.0
    with pytest.warns(ConsistencyWarning, match="stopped after 3 Newton steps"):
        p = consistent_lstsq(R, R @ truth, truth, 1e-3, [0, 10], max_steps=3)
    assert is_consistent(p[:10]) and is_consistent(p[10:])
