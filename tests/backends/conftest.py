"""Fixtures of the backends' tests."""

import pytest

from spacedyn.backends import compiled as cb


@pytest.fixture
def compiled(monkeypatch):
    """The compiled backend, every function compiled at its first call."""
    monkeypatch.setenv("SPACEDYN_COMPILE_AFTER", "0")
    monkeypatch.delenv("SPACEDYN_BACKEND", raising=False)
    monkeypatch.delenv("CC", raising=False)
    cb.set_backend(None)
    assert cb.backend_info()["backend"] == "compiled", cb.backend_info()["reason"]
    yield
    cb.set_backend(None)
