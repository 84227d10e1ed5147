"""Scenario: every key of the key table as an attribute, set through the scenario reader."""
import pathlib
import tomllib

import pytest

import marsadcs
from conftest import ROOT


def test_every_key_of_the_toml_form_reads_back(paper):
    table = tomllib.loads(paper.to_toml())
    for section, keys in table.items():
        for key, value in keys.items():
            assert paper[f"{section}.{key}"] == value
            assert getattr(getattr(paper, section), key) == value


def test_paper_file_is_the_builtin(paper):
    s = marsadcs.Scenario.load(str(ROOT / "assets" / "scenarios" / "paper.toml"))
    assert s.to_toml() == paper.to_toml()


def test_assignment_round_trips_through_toml(paper):
    s = paper.copy()
    s.control.decay_time = 90.0
    s["spacecraft.inertia"] = [12.0, 5.0, 7.5]
    s.actuators.max_torque = [0.01, 0.01, 0.01]  # an optional key, absent before
    assert paper.actuators.max_torque is None
    back = marsadcs.Scenario.from_toml(s.to_toml())
    assert back.control.decay_time == 90.0 and back.spacecraft.inertia == [12.0, 5.0, 7.5]
    assert back.actuators.max_torque == [0.01, 0.01, 0.01]
    # Design rule with T_max = 90 s, I_max = 12, I_min = 5, xi = 1: P = 2 I_max / T_max, K = P^2 / I_min.
    P = 2 * 12.0 / 90.0
    assert s.gains["P"] == pytest.approx(P, rel=1e-15)  # one division: exact to rounding
    assert s.gains["K"] == pytest.approx(P * P / 5.0, rel=1e-15)
    s.actuators.max_torque = None
    assert "actuators" not in s.to_toml()


def test_altitude_replaces_radius(paper):
    s = paper.copy()
    s.lmo.altitude = 400.0
    assert s.lmo.radius == pytest.approx(3396.19 + 400.0, rel=1e-15)


def test_keys_cover_the_key_table(paper):
    keys = paper.keys()
    assert "control.decay_time" in keys and "simulation.dt" in keys
    for k in keys:
        *sections, key = k.split(".")
        view = paper
        for name in sections:  # [sensors.gyro]: paper.sensors.gyro
            view = getattr(view, name)
        assert key in dir(view)
