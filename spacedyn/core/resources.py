"""Files spacedyn reads at run time that are not Python: the shipped robot files and the designer app.

In an installed wheel they live inside the package (``spacedyn/robots``, ``spacedyn/app``: pyproject's
package-dir maps the repository's top-level ``robots/`` and ``app/`` there); in a source checkout (or an
editable install) they are those top-level folders beside the package.
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parents[1]


def data_folder(name: str) -> Path:
    """The folder ``name`` (``"robots"`` or ``"app"``) inside the installed package, else in the checkout."""
    installed = _PACKAGE / name
    return installed if installed.is_dir() else _PACKAGE.parent / name


def designer_app() -> Path:
    """The designer app's notebook (one cell: the arm designer on the 2R arm) that Voila serves without code
    cells (``spacedyn app``, ``make app``)."""
    return data_folder("app") / "designer.ipynb"
