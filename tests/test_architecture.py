"""The package's rules as tests (issue 20, one layered package), read from the source with ``ast``.

Layers, lowest first: core, model, algorithms, backends, numeric, applications, then the interfaces
cli and exercises (which never import each other). A module imports only from its own layer and those
below, never from the façade (``spacedyn/__init__.py``, ``__main__.py`` and the top-level modules, which
only re-export); there is no import circle; no module imports another's private ``_name``; no module is
over 800 lines; pyproject lists every package. Imports inside functions and under ``if TYPE_CHECKING:``
count. Each check is run once more on a small synthetic tree, where it must fail.
"""

import textwrap
from pathlib import Path

from support.architecture import (
    LAYERS,
    MAX_LINES,
    cycles,
    layer_violations,
    long_modules,
    package_list_problems,
    private_imports,
)

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "spacedyn"


def _report(problems) -> str:
    return "\n" + "\n".join(map(str, problems))


def test_each_module_imports_only_its_own_layer_and_below_and_never_the_facade():
    problems = layer_violations(PACKAGE)
    assert not problems, _report(problems)


def test_there_is_no_import_circle():
    problems = cycles(PACKAGE)
    assert not problems, _report(problems)


def test_no_module_imports_a_private_name_of_another():
    problems = private_imports(PACKAGE)
    assert not problems, _report(problems)


def test_no_module_is_over_800_lines():
    problems = long_modules(PACKAGE)
    assert MAX_LINES == 800
    assert not problems, _report(problems)


def test_pyproject_lists_every_package_folder_and_no_other():
    problems = package_list_problems(ROOT / "pyproject.toml")
    assert not problems, _report(problems)


# ---- each check fails on a tree that breaks its rule ----

def _tree(tmp_path, files: dict) -> Path:
    """A package ``spacedyn`` in ``tmp_path`` with the given modules (relative path -> source)."""
    for relative, text in files.items():
        path = tmp_path / "spacedyn" / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text))
    for folder in [tmp_path / "spacedyn", *(tmp_path / "spacedyn").rglob("*")]:
        if folder.is_dir() and not (folder / "__init__.py").exists():
            (folder / "__init__.py").write_text("")
    return tmp_path / "spacedyn"


CLEAN = {
    "__init__.py": "from spacedyn.numeric.fixed import torque\nfrom spacedyn import view  # noqa\n",
    "view.py": "from spacedyn.applications.show import show  # the façade re-exports\n",
    "core/tape.py": "def trace():\n    return 1\n\n\ndef _helper():\n    return 2\n",
    "model/robot.py": "from spacedyn.core.tape import trace\nfrom spacedyn.core import tape\n",
    "numeric/fixed.py": "from spacedyn.model import robot\nfrom spacedyn.core.tape import trace as torque\n",
    "applications/show.py": "def show():\n    from spacedyn.numeric.fixed import torque\n    return torque\n",
    "cli/app.py": "import spacedyn.applications.show as show\n",
    "exercises/nb00.py": "from spacedyn.applications import show\n",
}


def test_a_clean_tree_passes_every_check(tmp_path):
    package = _tree(tmp_path, CLEAN)
    assert layer_violations(package) == []
    assert cycles(package) == []
    assert private_imports(package) == []
    assert long_modules(package) == []


def test_an_upward_a_facade_and_an_interface_to_interface_import_are_named(tmp_path):
    package = _tree(tmp_path, {**CLEAN,
                               "core/tape.py": "def trace():\n    from spacedyn.model.robot import trace\n",
                               "model/robot.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                                                 "    from spacedyn import view\n",
                               "numeric/fixed.py": "import spacedyn\n",
                               "applications/show.py": "from spacedyn.view import show\n",
                               "cli/app.py": "from spacedyn.exercises import nb00\n",
                               "exercises/nb00.py": "from spacedyn.cli.app import main\n"})
    problems = layer_violations(package)
    assert len(problems) == 6, _report(problems)
    for name in ("spacedyn.core.tape:2 imports spacedyn.model.robot", "spacedyn.model.robot:3 imports spacedyn.view",
                 "spacedyn.numeric.fixed:1 imports spacedyn ", "spacedyn.applications.show:1 imports spacedyn.view",
                 "spacedyn.cli.app:1 imports spacedyn.exercises.nb00",
                 "spacedyn.exercises.nb00:1 imports spacedyn.cli"):
        assert any(p.startswith(name) for p in problems), (name, problems)


def test_a_module_outside_the_layers_is_named(tmp_path):
    package = _tree(tmp_path, {**CLEAN, "gadgets/tool.py": "x = 1\n"})
    assert layer_violations(package) == [f"spacedyn.gadgets: its folder is in no layer {LAYERS}",
                                         f"spacedyn.gadgets.tool: its folder is in no layer {LAYERS}"]


def test_an_import_circle_is_named(tmp_path):
    package = _tree(tmp_path, {**CLEAN,
                               "model/robot.py": "from spacedyn.model.load import load\n",
                               "model/load.py": "def load():\n    from spacedyn.model import robot\n",
                               "numeric/fixed.py": "from . import regressor\n",
                               "numeric/regressor.py": "from .fixed import torque\n"})
    assert cycles(package) == [["spacedyn.model.load", "spacedyn.model.robot"],
                               ["spacedyn.numeric.fixed", "spacedyn.numeric.regressor"]]


def test_a_private_name_imported_or_reached_through_a_module_is_named(tmp_path):
    package = _tree(tmp_path, {**CLEAN,
                               "model/robot.py": "from spacedyn.core.tape import _helper\n",
                               "numeric/fixed.py": "import spacedyn.core.tape as tp\n\n\ndef f():\n"
                                                   "    return tp._helper()\n",
                               "applications/show.py": "from spacedyn.core import tape\nimport spacedyn.core\n"
                                                       "x = tape._helper\ny = spacedyn.core.tape._helper\n",
                               "cli/app.py": "from spacedyn.core.version import __version__\n"})
    assert private_imports(package) == ["spacedyn.applications.show:3 uses spacedyn.core.tape._helper",
                                        "spacedyn.applications.show:4 uses spacedyn.core.tape._helper",
                                        "spacedyn.model.robot:1 imports spacedyn.core.tape._helper",
                                        "spacedyn.numeric.fixed:5 uses spacedyn.core.tape._helper"]


def test_a_module_over_800_lines_is_named(tmp_path):
    package = _tree(tmp_path, {**CLEAN, "applications/long.py": "x = 1\n" * 801, "applications/ok.py": "x = 1\n" * 800})
    assert long_modules(package) == ["spacedyn.applications.long: 801 lines"]


def test_a_package_missing_from_pyproject_or_listed_without_a_folder_is_named(tmp_path):
    _tree(tmp_path, {**CLEAN, "algorithms/rnea.py": "x = 1\n", "backends/codegen/c.py": "x = 1\n"})
    (tmp_path / "robots").mkdir()
    (tmp_path / "pyproject.toml").write_text(textwrap.dedent("""\
        [tool.setuptools]
        package-dir = { "spacedyn.robots" = "robots", "spacedyn.data" = "data" }
        packages = ["spacedyn", "spacedyn.core", "spacedyn.model", "spacedyn.backends", "spacedyn.numeric",
                    "spacedyn.applications",
                    "spacedyn.cli", "spacedyn.exercises", "spacedyn.robots", "spacedyn.data", "spacedyn.gone"]
        """))
    assert package_list_problems(tmp_path / "pyproject.toml") == [
        "spacedyn.algorithms: a package folder missing from [tool.setuptools] packages",
        "spacedyn.backends.codegen: a package folder missing from [tool.setuptools] packages",
        "spacedyn.data: listed in [tool.setuptools] packages, but data/ does not exist",
        "spacedyn.gone: listed in [tool.setuptools] packages, but spacedyn/gone/ does not exist"]
