"""identify(..., prior=...): the guess the fit falls back on, and IdentificationResult.unphysical_bodies()."""

from __future__ import annotations

import numpy as np
import pytest
from support.robots import load_quietly

import spacedyn as sd
from spacedyn.applications.identification import is_consistent


@pytest.fixture(scope="module")
def puma():
    return load_quietly("puma560")


@pytest.fixture(scope="module")
def data(puma):
    rng = np.random.default_rng(11)
    q, qd, qdd = rng.uniform(-np.pi, np.pi, (150, 6)), rng.normal(0, 1.5, (150, 6)), rng.normal(0, 3, (150, 6))
    tau = sd.inverse_dynamics(puma, q, qd, qdd) + 0.2 * rng.standard_normal(q.shape)
    return q, qd, qdd, tau


def test_the_ordinary_fits_base_values_do_not_depend_on_the_prior(puma, data):
    neutral = np.zeros(len(sd.parameter_names(puma)))
    from_file = sd.identify(puma, *data)
    from_nothing = sd.identify(puma, *data, prior=neutral)
    np.testing.assert_allclose(from_nothing.values, from_file.values, rtol=1e-12, atol=1e-12)
    # the standard set is the least move from the prior: from zero, the minimum-norm set
    np.testing.assert_allclose(from_nothing.standard, np.linalg.pinv(from_nothing.base.K) @ from_nothing.values,
                               atol=1e-10)
    assert not np.allclose(from_nothing.standard, from_file.standard)
    np.testing.assert_allclose(from_nothing.base(from_nothing.standard), from_nothing.values, atol=1e-10)


def test_the_consistent_fit_from_a_neutral_guess_is_physical_and_finds_the_same_fit(puma, data):
    neutral = np.zeros(len(sd.parameter_names(puma)))
    from_nothing = sd.identify(puma, *data, consistent=True, prior=neutral)
    from_file = sd.identify(puma, *data, consistent=True)
    assert from_nothing.unphysical_bodies() == [] and from_nothing.consistent
    # the directions the data see are the data's, whatever the start: the two agree well within the noise
    assert np.all(np.abs(from_nothing.values - from_file.values) < 0.05 * from_file.std)
    truth = from_nothing.base(puma.standard_parameters())
    assert np.all(np.abs(from_nothing.values - truth) < 5 * from_file.std)
    from_nothing.updated_robot()  # physical: the robot file accepts it


def test_unphysical_bodies_names_the_links_counted_from_1(puma, data):
    neutral = np.zeros(len(sd.parameter_names(puma)))
    result = sd.identify(puma, *data, prior=neutral)
    expected = [i + 1 for i in range(6) if not is_consistent(result.standard[10 * i:10 * i + 10], tol=1e-12)]
    assert result.unphysical_bodies() == expected and expected  # the minimum-norm set has impossible bodies
    with pytest.warns(sd.RobotFileWarning, match="triangle inequality"), pytest.raises(sd.RobotFileError):
        result.updated_robot()


def test_a_payload_fitted_separately_is_named_payload(puma, data):
    q, qd, qdd, _ = data
    loaded = puma.with_payload(2.0, com=(0, 0, 0.1))
    tau = sd.inverse_dynamics(loaded, q, qd, qdd)
    prior = loaded.standard_parameters(payload=True)
    prior[-1] = -1.0  # a payload of negative mass, moved least: still impossible
    result = sd.identify(loaded, q, qd, qdd, tau, payload=True, prior=prior)
    assert "payload" in result.unphysical_bodies()


@pytest.mark.parametrize("prior, words", [(np.zeros(59), r"prior must hold 60 finite standard parameters \(.*\), got 59"),
                                          (np.full(60, np.nan), "with a non-finite value")])
def test_a_wrong_prior_is_refused_with_its_length(puma, data, prior, words):
    with pytest.raises(ValueError, match=words):
        sd.identify(puma, *data, prior=prior)
