"""Static checks of the committed notebooks (nbval, run by the same pytest, re-executes them)."""

import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parents[2] / "notebooks").glob("[0-9][0-9]_*.ipynb"))
MAX_OUTPUT = 200_000   # bytes of one stored output
MAX_FIGURE = 100_000   # bytes of one stored PNG (base64 text)


def _load(path):
    return json.loads(path.read_text(encoding="utf-8"))


def test_the_teaching_notebooks_are_there():
    names = {p.stem for p in NOTEBOOKS}
    for expected in ("00_start_here", "01_kinematics", "02_outward_iteration", "03_inward_iteration",
                     "04_mass_coriolis_gravity", "05_validation_2r", "06_real_arms", "07_generated_code",
                     "08_design_your_arm", "09_free_floating", "10_on_site_customization",
                     "11_motion_and_control", "12_identification", "13_urdf"):
        assert expected in names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_is_committed_executed_and_small(path):
    nb = _load(path)
    assert "widgets" not in nb.get("metadata", {}), "widget state is saved: clear it before committing"
    assert not any("execution" in c.get("metadata", {}) for c in nb["cells"]), \
        "execution timestamps are stored: re-run with `make notebooks` (record_timing=False)"
    code = [c for c in nb["cells"] if c["cell_type"] == "code" and "".join(c["source"]).strip()]
    assert code, "no code cells"
    assert all(c.get("execution_count") for c in code), "not every code cell was executed"
    counts = [c["execution_count"] for c in code]
    assert counts == sorted(counts), "cells were run out of order"
    for cell in code:
        for output in cell.get("outputs", []):
            assert output.get("output_type") != "error", f"stored traceback: {output.get('ename')}"
            text = json.dumps(output)
            assert len(text) < MAX_OUTPUT, "an output over 200 kB"
            png = output.get("data", {}).get("image/png", "")
            assert len(png) < MAX_FIGURE, "a figure over 100 kB"
            assert not re.search(r"(/work/|/home/|/tmp/|/root/)", text), "an absolute path in an output"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_imports_the_library(path):
    # a notebook's checks of its results live in tests/docs/test_notebook_NN.py, not in asserts on the page
    source = "\n".join("".join(c["source"]) for c in _load(path)["cells"] if c["cell_type"] == "code")
    assert "import spacedyn" in source
