"""The course holds together: notebook 00 and README carry the same map of every notebook in
notebooks/ (title, time, what it needs first) and the two tracks; every notebook opens with its time
and prerequisites, as the map gives them, and ends with a working link to the next one (13 back to 00)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOK_DIR = ROOT / "notebooks"
README = ROOT / "README.md"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("[0-9][0-9]_*.ipynb"))
HEADER = ("notebook", "title", "time", "needs first")
OPERATOR_TRACK = ["00", "10", "11", "08", "12", "13"]    # the on-site operator's track: no derivations
LINK = re.compile(r"\[([^\]]*)\]\(([^)\s]+)\)")


def cells(path):
    return json.loads(path.read_text(encoding="utf-8"))["cells"]


def text(cell):
    return "".join(cell["source"])


def map_rows(markdown: str, where: Path) -> list[dict]:
    """The rows of the course-map table in ``markdown`` (links resolved from the folder of ``where``)."""
    lines = markdown.splitlines()
    starts = [i for i, line in enumerate(lines)
              if tuple(c.strip().lower() for c in line.strip().strip("|").split("|"))[:4] == HEADER]
    assert len(starts) == 1, f"{where.name}: one table with the columns {' | '.join(HEADER)} (found {len(starts)})"
    rows = []
    for line in lines[starts[0] + 2:]:
        if not line.strip().startswith("|"):
            break
        number, title, time, needs = (c.strip() for c in line.strip().strip("|").split("|")[:4])
        link = LINK.fullmatch(number)
        assert link, f"{where.name}: the notebook column should be a link [NN](file), got {number!r}"
        target = (where.parent / link.group(2)).resolve()
        rows.append({"number": link.group(1), "file": target.name, "target": target, "title": title,
                     "time": time, "needs": needs})
    return rows


def map_of_00():
    start = NOTEBOOK_DIR / "00_start_here.ipynb"
    tables = [text(c) for c in cells(start) if c["cell_type"] == "markdown" and "| notebook |" in text(c)]
    assert len(tables) == 1, "notebook 00 holds the course map in one markdown cell"
    return map_rows(tables[0], start), tables[0]


def map_of_readme():
    markdown = README.read_text(encoding="utf-8")
    return map_rows(markdown, README), markdown


def by_number():
    return {row["number"]: row for row in map_of_00()[0]}


@pytest.mark.parametrize("source", ["00", "README"])
def test_the_map_lists_every_notebook_and_nothing_else(source):
    rows = (map_of_00 if source == "00" else map_of_readme)()[0]
    assert [row["file"] for row in rows] == [p.name for p in NOTEBOOKS]
    for row in rows:
        assert row["target"].is_file(), f"{source}: the link of {row['number']} leads nowhere"
        assert row["file"].startswith(row["number"] + "_"), row
        assert re.fullmatch(r"\d+ min", row["time"]), f"{source}: the time of {row['number']}: {row['time']!r}"
        assert row["needs"], f"{source}: what {row['number']} needs first"


def test_00_and_readme_give_the_same_map():
    keys = ("number", "file", "title", "time", "needs")
    assert [[r[k] for k in keys] for r in map_of_readme()[0]] == [[r[k] for k in keys] for r in map_of_00()[0]]


def test_each_title_is_the_notebooks_own():
    for row in map_of_00()[0]:
        heading = text(cells(NOTEBOOK_DIR / row["file"])[0]).splitlines()[0]
        assert row["title"].lower() in heading.lower(), (row["title"], heading)


def test_a_prerequisite_comes_earlier_in_the_map():
    order = [row["number"] for row in map_of_00()[0]]
    for row in map_of_00()[0]:
        for needed in re.findall(r"\b\d\d\b", row["needs"]):
            assert needed in order and order.index(needed) < order.index(row["number"]), row


@pytest.mark.parametrize("source", ["00", "README"])
def test_the_two_tracks_are_stated(source):
    markdown = (map_of_00 if source == "00" else map_of_readme)()[1]
    where = NOTEBOOK_DIR / "00_start_here.ipynb" if source == "00" else README
    student = [p for p in markdown.split("\n\n") if "student's track" in p.lower()]
    assert len(student) == 1 and "in order" in student[0], f"{source}: the student's track, every notebook in order"
    operator = [p for p in markdown.split("\n\n") if "operator's track" in p.lower()]
    assert len(operator) == 1, f"{source}: the on-site operator's track"
    links = LINK.findall(operator[0])
    assert [label for label, _ in links] == OPERATOR_TRACK
    for _, target in links:
        assert (where.parent / target).is_file(), target
    assert "no derivations" in operator[0]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_the_last_cell_links_to_the_next_notebook(path):
    number = int(path.name[:2])
    following = NOTEBOOKS[(NOTEBOOKS.index(path) + 1) % len(NOTEBOOKS)]
    assert int(following.name[:2]) == (number + 1) % len(NOTEBOOKS)
    last = cells(path)[-1]
    assert last["cell_type"] == "markdown", "the last cell is the markdown cell that links to the next notebook"
    targets = [target for _, target in LINK.findall(text(last))]
    assert following.name in targets, f"the last cell links to {targets}, not to {following.name}"
    assert (path.parent / following.name).is_file()


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_the_first_cell_states_time_and_prerequisites_as_the_map(path):
    row = by_number()[path.name[:2]]
    first = cells(path)[0]
    opening = text(first)
    assert first["cell_type"] == "markdown"
    times = re.findall(r"about (\d+) minutes", opening)
    assert times, 'the first cell states its time as "about NN minutes"'
    assert times == [row["time"].split()[0]] * len(times), f"time {times} in the notebook, {row['time']} in the map"
    assert re.search(r"needs first|prerequisite", opening, re.I), "the first cell states what it needs first"
    needed = re.findall(r"\b\d\d\b", row["needs"])
    if not needed:
        assert "nothing" in opening.lower()
    for number in needed:
        title = by_number()[number]["title"]
        assert re.search(rf"\b{number}\b", opening) and title.lower() in opening.lower(), \
            f"the first cell names prerequisite {number} · {title}"
