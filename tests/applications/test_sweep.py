"""spacedyn.sweep: the grid and its order, each design against check_task, serial = process pool = Dask to
the bit, the table with and without pandas, physics of the swept quantities, errors, plots."""

from __future__ import annotations

import concurrent.futures
import itertools
import math
import sys
import types

import numpy as np
import pytest
from support.robots import load_quietly

import spacedyn as sd
from spacedyn.applications.sweep import Design, SweepResult, sweep
from spacedyn.trajectory import quintic

OVER = {"L2": [0.3, 0.48, 0.7], "payload": [0.0, 2.0, 4.0], "gravity": ["earth", "moon"]}


@pytest.fixture(scope="module")
def arm():
    return sd.load_robot("planar_2r")


@pytest.fixture(scope="module")
def move():
    return quintic([0.0, 0.0], [np.pi / 2, 0.5], 2.0, samples=101)


@pytest.fixture(scope="module")
def serial(arm, move):
    return sweep(arm, move, OVER, executor="serial")


def _bits(result: SweepResult) -> bytes:
    """Every number of every design, as bytes: equal bytes are equal to the bit."""
    return b"".join(np.ascontiguousarray(a).tobytes()
                    for a in (result.worst_margin, result.joint, result.peak, result.feasible))


def _worst(report):
    """(worst margin, its joint, its peak) from a TaskReport, computed here from the joints."""
    judged = [j for j in report.joints if j.effort is not None]
    worst = min(judged, key=lambda j: j.margin)
    return worst.margin, worst.joint, worst.peak


# --------------------------------------------------------------------------------------------- the grid

def test_grid_combinations_and_order(serial):
    assert len(serial) == 3 * 3 * 2 and serial.shape == (3, 3, 2)
    assert serial.keys == ("L2", "payload", "gravity")
    expected = list(itertools.product(*OVER.values()))  # the last key varies fastest
    assert [tuple(d.values.values()) for d in serial] == expected
    assert all(isinstance(d, Design) and d.index == i for i, d in enumerate(serial))
    assert serial[0].values == {"L2": 0.3, "payload": 0.0, "gravity": "earth"}
    assert serial[1].values == {"L2": 0.3, "payload": 0.0, "gravity": "moon"}
    assert serial[-1].values == {"L2": 0.7, "payload": 4.0, "gravity": "moon"}
    assert serial.grid("worst_margin").shape == (3, 3, 2)
    assert serial.grid("worst_margin")[1, 2, 0] == serial[1 * 6 + 2 * 2 + 0].worst_margin


def test_each_design_equals_check_task(arm, move, serial):
    for design in serial:
        v = design.values
        robot = arm.with_parameters(L2=v["L2"]).with_gravity(v["gravity"]).with_payload(v["payload"])
        report = sd.check_task(robot, move)
        margin, joint, peak = _worst(report)
        assert (design.worst_margin, design.joint, design.peak, design.feasible) == \
            (margin, joint, peak, report.feasible)
    assert not serial.feasible.all() and serial.feasible.any()  # the grid crosses the limit


def test_process_pool_equals_serial(arm, move, serial):
    pooled = sweep(arm, move, OVER, chunk=4)  # default: local processes, 5 tasks
    assert _bits(pooled) == _bits(serial)
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        assert _bits(sweep(arm, move, OVER, executor=pool)) == _bits(serial)
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        assert _bits(sweep(arm, move, OVER, executor=pool, chunk=7)) == _bits(serial)
    assert _bits(sweep(arm, move, OVER, executor="serial", chunk=5)) == _bits(serial)


def test_dask_cluster_equals_serial(arm, move, serial):
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        on_dask = sweep(arm, move, OVER, client=client)
        assert _bits(on_dask) == _bits(serial)
        assert _bits(sweep(arm, move, OVER, client=client, chunk=1)) == _bits(serial)
        with pytest.raises(ValueError, match="design 1 of 1 .*m2 = -1"):
            sweep(arm, move, {"m2": [-1.0]}, client=client)


# --------------------------------------------------------------------------------------------- the table

def test_table_without_pandas(serial, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now raises ImportError
    table = serial.table
    assert isinstance(table, np.ndarray)
    assert table.dtype.names == ("L2", "payload", "gravity", "worst_margin", "joint", "peak", "feasible")
    assert table.dtype["gravity"].kind == "U" and table.dtype["joint"].kind == "i"
    assert table.dtype["feasible"] == np.bool_ and table.dtype["L2"] == np.float64
    assert len(table) == len(serial)
    assert table["gravity"].tolist()[:4] == ["earth", "moon", "earth", "moon"]
    assert table["L2"].tolist() == [d.values["L2"] for d in serial]
    assert table["worst_margin"].tobytes() == serial.worst_margin.tobytes()


def _fake_pandas():
    """A stand-in with pandas' DataFrame(dict) constructor, for machines without pandas."""
    module = types.ModuleType("pandas")

    class DataFrame:
        def __init__(self, data):
            self.data = dict(data)
            self.columns = list(self.data)
            self.index = types.SimpleNamespace(name=None)

        def __getitem__(self, name):
            return self.data[name]

        def __len__(self):
            return len(next(iter(self.data.values())))

    module.DataFrame = DataFrame
    return module


def test_table_with_pandas(serial, monkeypatch):
    try:
        import pandas as pd
    except ImportError:
        pd = _fake_pandas()
        monkeypatch.setitem(sys.modules, "pandas", pd)
    table = serial.table
    assert isinstance(table, pd.DataFrame)
    assert list(table.columns) == ["L2", "payload", "gravity", "worst_margin", "joint", "peak", "feasible"]
    assert table.index.name == "design" and len(table) == len(serial)
    assert list(table["gravity"])[:2] == ["earth", "moon"]
    assert np.asarray(table["worst_margin"], dtype=float).tobytes() == serial.worst_margin.tobytes()
    assert np.asarray(table["joint"]).tolist() == serial.joint.tolist()


# --------------------------------------------------------------------------------------------- physics

def test_longer_link_smaller_margin(arm):
    """A slow lift from the horizontal pose: gravity dominates, and its torque at the horizontal grows
    with L2 (joint 1: g (m1 L1/2 + m2 (L1 + L2/2)), joint 2: g m2 L2/2) and with m2."""
    lift = quintic([0.0, 0.0], [np.pi / 2, 0.0], 8.0, samples=81)
    lengths = np.linspace(0.3, 0.8, 6)
    result = sweep(arm, lift, {"L2": lengths}, executor="serial")
    assert np.all(np.diff(result.worst_margin) < 0) and np.all(np.diff(result.peak) > 0)
    assert set(result.joint.tolist()) == {1}
    g, m1, m2, L1 = 9.81, 1.0, 1.0, 0.5
    static = g * (m1 * L1 / 2 + m2 * (L1 + lengths / 2))
    assert np.all(result.peak >= static * (1 - 1e-12)) and np.allclose(result.peak, static, rtol=0.02)
    heavier = sweep(arm, lift, {"m2": [0.5, 1.0, 2.0, 4.0]}, executor="serial")
    assert np.all(np.diff(heavier.worst_margin) < 0)


def test_gravity_moon_against_earth(arm, move):
    result = sweep(arm, move, {"gravity": ["earth", "moon", [0, -9.81, 0]]}, executor="serial")
    assert result.labels["gravity"] == ("earth", "moon", "[0.0, -9.81, 0.0]")
    earth, moon, own = result
    assert moon.worst_margin > earth.worst_margin and moon.peak < earth.peak
    assert own.worst_margin == _worst(sd.check_task(arm, move))[0]  # planar_2r's own gravity: 9.81 along -y
    # the preset keeps the arm's direction (-y): the same arm with 9.80665 instead of 9.81
    assert earth.worst_margin == pytest.approx(own.worst_margin, abs=0.05) and earth.worst_margin > own.worst_margin


def test_file_parameter_wins_over_payload_key(arm, move):
    mapping = sd.robot_to_mapping(arm)
    mapping["parameters"] = {**mapping["parameters"], "m_p": 0.0}
    mapping["payload"] = {"mass": "m_p"}
    carried = sd.load_robot(mapping)
    by_parameter = sweep(carried, move, {"m_p": [0.0, 1.5, 3.0]}, executor="serial")
    by_payload = sweep(arm, move, {"payload": [0.0, 1.5, 3.0]}, executor="serial")
    assert by_parameter.kinds == {"m_p": "parameter"} and by_payload.kinds == {"payload": "payload"}
    np.testing.assert_allclose(by_parameter.worst_margin, by_payload.worst_margin, rtol=1e-13)
    mapping["parameters"] = {**{k: v for k, v in mapping["parameters"].items() if k != "m_p"}, "payload": 1.0}
    mapping["payload"] = {"mass": "payload"}
    named = sweep(sd.load_robot(mapping), move, {"payload": [0.0, 3.0]}, executor="serial")
    assert named.kinds == {"payload": "parameter"}
    np.testing.assert_allclose(named.worst_margin, by_payload.worst_margin[[0, 2]], rtol=1e-13)


def test_payload_centre_of_mass(arm, move):
    """A payload held 0.2 m beyond the tool along x_T loads joint 1 more than one at the tool origin."""
    at_tool = sweep(arm, move, {"payload": [2.0]}, executor="serial")
    beyond = sweep(arm, move, {"payload": [2.0]}, executor="serial", payload_com=(0.2, 0, 0))
    assert beyond.worst_margin[0] < at_tool.worst_margin[0]
    expected = sd.check_task(arm.with_payload(2.0, com=(0.2, 0, 0)), move)
    assert beyond.worst_margin[0] == _worst(expected)[0]


def test_best_and_robot_for(arm, move, serial):
    best = serial.best()
    assert best.worst_margin == np.nanmax(serial.worst_margin)
    assert best.values == {"L2": 0.3, "payload": 0.0, "gravity": "moon"}
    assert _worst(sd.check_task(serial.robot_for(best), move))[0] == best.worst_margin
    assert "best: design" in str(serial)


# --------------------------------------------------------------------------------------------- errors

def test_unknown_key_lists_the_valid_ones(arm, move):
    with pytest.raises(ValueError, match=r"unknown sweep key 'L3' \(did you mean 'L[12]'\?\)") as err:
        sweep(arm, move, {"L3": [0.5]}, executor="serial")
    for valid in ("L1", "L2", "m1", "m2", "g", "gravity", "payload"):
        assert valid in str(err.value)
    with pytest.raises(ValueError, match="unknown sweep key 'mass'"):
        sweep(arm, move, {"mass": [1.0]}, executor="serial")


def test_bad_values_and_arguments(arm, move):
    with pytest.raises(ValueError, match="payload mass must be finite and >= 0"):
        sweep(arm, move, {"payload": [1.0, -2.0]}, executor="serial")
    with pytest.raises(ValueError, match="unknown gravity preset"):
        sweep(arm, move, {"gravity": ["earth", "jupiter"]}, executor="serial")
    with pytest.raises(ValueError, match="twice"):
        sweep(arm, move, {"L2": [0.4, 0.4]}, executor="serial")
    with pytest.raises(ValueError, match="no values"):
        sweep(arm, move, {"L2": []}, executor="serial")
    with pytest.raises(ValueError, match="result column"):
        sweep(arm, move, {"joint": [1]}, executor="serial")
    with pytest.raises(TypeError, match="executor"):
        sweep(arm, move, {"L2": [0.4]}, executor="threads")
    with pytest.raises(ValueError, match="chunk"):
        sweep(arm, move, {"L2": [0.4]}, chunk=0)
    with pytest.raises(ValueError, match="design 2 of 2 .*m2 = -1"):  # unphysical, found where it runs
        sweep(arm, move, {"m2": [1.0, -1.0]}, executor="serial")
    with pytest.raises(ValueError, match="design 2 of 2 .*m2 = -1"):  # the same error from a worker process
        sweep(arm, move, {"m2": [1.0, -1.0]}, chunk=1)


def test_refuses_free_floating_base(move):
    floating = load_quietly("canadarm2_on_spacecraft")
    lift = quintic(np.zeros(floating.dof), np.full(floating.dof, 0.1), 1.0, samples=11)
    with pytest.raises(ValueError, match="free-floating base"):
        sweep(floating, lift, {"gravity": ["zero"]}, executor="serial")


def test_client_needs_dask(arm, move, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    with pytest.raises(ImportError, match=r"spacedyn\[dask\]"):
        sweep(arm, move, {"L2": [0.4]}, client=object())


def test_client_must_be_a_dask_client(arm, move):
    with pytest.raises(TypeError, match="dask.distributed.Client"):
        sweep(arm, move, {"L2": [0.4]}, client=object())


# --------------------------------------------------------------------------------------------- plots

@pytest.fixture
def plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    yield plt
    plt.close("all")


def test_heat_map_has_colour_bar_and_limit_contour(serial, plt):
    from matplotlib.contour import ContourSet

    ax = serial.plot(x="L2", y="payload", at={"gravity": "earth"})
    bars = [a for a in ax.figure.axes if a is not ax]
    assert len(bars) == 1 and bars[0].get_ylabel() == "worst margin [%]"
    assert any(isinstance(c, ContourSet) for c in ax.collections)  # the 0 % line: the grid crosses it
    assert ax.get_xlabel() == "L2" and ax.get_ylabel() == "payload [kg]"
    assert "gravity = earth" in ax.get_title()
    mesh = next(c for c in ax.collections if not isinstance(c, ContourSet))
    held = serial.grid("worst_margin")[:, :, 0]  # earth is the first gravity
    assert np.array_equal(np.asarray(mesh.get_array()).reshape(3, 3), held.T)  # rows are payloads


def test_heat_map_transposed_and_categorical(serial, plt):
    ax = serial.plot(x="gravity", y="L2", at={"payload": 4.0})
    assert [t.get_text() for t in ax.get_xticklabels()] == ["earth", "moon"]
    assert any(a.get_ylabel() == "worst margin [%]" for a in ax.figure.axes if a is not ax)


def test_line_plot_over_one_key(serial, plt):
    ax = serial.plot(x="payload", at={"L2": 0.7, "gravity": "earth"})
    x, y = ax.lines[0].get_data()
    assert list(x) == [0.0, 2.0, 4.0]
    assert np.array_equal(y, serial.grid("worst_margin")[2, :, 0])
    assert ax.get_ylabel() == "worst margin [%]"
    with pytest.raises(ValueError, match="not one of its swept values"):
        serial.plot(x="payload", at={"L2": 0.5})
    with pytest.raises(ValueError, match="was not swept"):
        serial.plot(x="m2")
    assert math.isfinite(serial.best().worst_margin)
