"""Helpers shared by the tests (plain functions and classes; the fixtures are in the conftest.py files).

Tests import them as ``from support.robots import load_quietly``: ``tests/`` is on the path
(``pythonpath`` in pyproject's ``[tool.pytest.ini_options]``).
"""
