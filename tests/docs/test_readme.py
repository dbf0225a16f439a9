"""The README's example runs and prints what it says."""

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parents[2] / "README.md"


def test_readme_example_runs():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "README has no python example"
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(blocks[0], "README.md", "exec"), {})  # noqa: S102 - our own documentation
    assert "[0.98 0.   0.  ]" in out.getvalue()
    assert "m1" in out.getvalue() and "L1" in out.getvalue()


def test_readme_names_the_ci_test_command():
    ci = (README.parent / ".ci" / "run").read_text()
    assert "make test" in ci and "make test" in README.read_text()


def test_readme_task_example_prints_what_its_comments_say():
    blocks = [b for b in re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S) if "check_task" in b]
    assert len(blocks) == 1
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(blocks[0], "README.md", "exec"), {})  # noqa: S102 - our own documentation
    promised = [line.split("# ", 1)[1] for line in blocks[0].splitlines() if line.startswith("print(") and "# " in line]
    assert len(promised) == 2
    for text in promised:
        assert text in out.getvalue(), (text, out.getvalue())
