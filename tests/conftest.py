"""Fixtures of the whole suite (the helpers they use are plain modules in tests/support/)."""

import atexit
import os
import shutil
import tempfile

import pytest

# Compiled kernels (spacedyn.compiled) go to a cache of this test session, never to ~/.cache; notebook
# kernels started by nbval inherit it.
_CACHE = tempfile.mkdtemp(prefix="spacedyn-test-cache-")
os.environ["SPACEDYN_CACHE_DIR"] = _CACHE
atexit.register(shutil.rmtree, _CACHE, ignore_errors=True)
# ... and the per-user key that seals them (spacedyn.backends.compiled.key_path) to a folder of the session, never to
# ~/.config.
_CONFIG = tempfile.mkdtemp(prefix="spacedyn-test-config-")
os.environ["XDG_CONFIG_HOME"] = _CONFIG
atexit.register(shutil.rmtree, _CONFIG, ignore_errors=True)
# The suite runs on the Python tape; tests/backends/test_compiled_backend.py compiles the robots it checks on the
# compiled backend (SPACEDYN_COMPILE_AFTER=0 would compile every robot's functions at their first call).
os.environ.setdefault("SPACEDYN_COMPILE_AFTER", "inf")

from support.robots import load_quietly  # noqa: E402

import spacedyn as sd  # noqa: E402


@pytest.fixture(scope="session")
def robots():
    return {name: load_quietly(name) for name in sd.shipped_robots()}
