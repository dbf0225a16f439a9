"""``spacedyn app``: the designer served by Voila from the notebook shipped inside the package."""

import subprocess
import sys

import pytest

from spacedyn import cli
from spacedyn.cli import designer_app
from spacedyn.core.resources import designer_app as designer_notebook


def test_the_app_notebook_is_shipped_and_holds_the_designer():
    path = designer_notebook()
    assert path.is_file() and path.name == "designer.ipynb"
    assert "ArmDesigner" in path.read_text(encoding="utf-8")


def test_app_serves_the_shipped_notebook_on_this_machine_only(monkeypatch, capsys):
    calls = []
    monkeypatch.setattr(subprocess, "call", lambda command: calls.append(command) or 0)
    assert cli.main(["app", "--port", "9123", "--no-browser"]) == 0
    (command,) = calls
    assert command[:3] == [sys.executable, "-m", "voila"]
    assert command[3] == str(designer_notebook())
    assert "--Voila.ip=127.0.0.1" in command and "--port=9123" in command and "--no-browser" in command
    assert "http://127.0.0.1:9123/" in capsys.readouterr().out


def test_app_opens_the_browser_unless_told_not_to():
    assert "--no-browser" not in designer_app.voila_command(8866, open_browser=True)
    assert "--no-browser" in designer_app.voila_command(8866, open_browser=False)


@pytest.mark.parametrize("port", ["0", "70000", "-5"])
def test_a_port_out_of_range_is_one_clear_line(port, capsys):
    assert cli.main(["app", "--port", port]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--port" in err[0] and "1 to 65535" in err[0], err


def test_without_voila_the_message_names_the_extra(monkeypatch, capsys):
    real = designer_app.importlib.util.find_spec
    monkeypatch.setattr(designer_app.importlib.util, "find_spec", lambda name: None if name == "voila" else real(name))
    assert cli.main(["app"]) == 1
    assert "pip install 'spacedyn[notebooks]'" in capsys.readouterr().err
