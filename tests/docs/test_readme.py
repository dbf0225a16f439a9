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


def _run_task_example():
    blocks = [b for b in re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S) if "check_task" in b]
    assert len(blocks) == 1
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(blocks[0], "README.md", "exec"), {})  # noqa: S102 - our own documentation
    return blocks, out


def test_readme_task_example_prints_what_its_comments_say():
    blocks, out = _run_task_example()
    promised = [line.split("# ", 1)[1] for line in blocks[0].splitlines() if line.startswith("print(") and "# " in line]
    assert len(promised) == 2
    for text in promised:
        assert text in out.getvalue(), (text, out.getvalue())


def test_readme_shows_what_the_demo_prints():
    from spacedyn.cli import demo

    text = README.read_text()
    start = text.index("### What the demo prints")
    section = text[start:text.index("\n## ", start)]
    shown = re.findall(r"```text\n(.*?)```", section, flags=re.S)
    assert len(shown) == 1
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        demo.main()
    printed = out.getvalue()
    assert shown[0].startswith("The task:") and printed.endswith(shown[0]), \
        "README's demo output is not what `make demo` prints from its task on: paste it again"
    # the text after it quotes the demo's heaviest payload on Earth and the README task example's (the file's g)
    on_earth = re.search(r"on earth: (\d+\.\d+ kg)", printed).group(1)
    example = re.search(r"^(\d+\.\d+ kg)", _run_task_example()[1].getvalue(), flags=re.M).group(1)
    assert f"hence {on_earth}" in section and f"gets {example}" in section, (on_earth, example)
