"""simulate(): the arrays are the CSV of `marsadcs simulate`, bit for bit, without a copy."""
import math

import numpy as np
import pytest

import marsadcs
from conftest import bits, cli, read_csv


@pytest.mark.parametrize("case, extra", [("mission", {}), ("free", {}),
                                         ("gmo", {"dt": 0.5, "duration": 300.0})])
def test_columns_equal_the_cli_csv_bit_for_bit(tmp_path, paper, case, extra):
    out = tmp_path / f"{case}.csv"
    args = ["simulate", "--case", case, "--out", out]
    if extra:
        args += ["--dt", extra["dt"], "--duration", extra["duration"]]
    cli(*args)
    want = read_csv(out)
    tr = marsadcs.simulate(paper, case=case, **extra)
    got = tr.as_dict()
    assert list(got) == list(want) == tr.columns
    for name, cells in want.items():
        if name == "mode":
            assert list(got[name]) == cells
        else:
            # float() of the writer's shortest round-trip text is the double it printed.
            assert np.array_equal(bits(got[name]), bits([float(c) for c in cells])), name
    if case == "mission":
        events = read_csv(tmp_path / "mission_events.csv")
        assert [e["t_located_s"] for e in tr.events] == [float(c) for c in events["t_located_s"]]
        assert [e["t_step_s"] for e in tr.events] == [float(c) for c in events["t_step_s"]]
        assert [e["from"] for e in tr.events] == events["from"]
        assert [e["to"] for e in tr.events] == events["to"]


def test_columns_are_read_only_views_of_one_buffer(mission):
    t, s1, sigma = mission.t, mission.sigma_BN_1, mission.sigma_BN
    assert not t.flags.writeable and not sigma.flags.writeable
    # Strided views of the same samples: one sample apart in every column.
    assert t.strides == s1.strides == sigma.strides[:1]
    assert np.may_share_memory(t, s1) and np.may_share_memory(s1, sigma)
    assert np.array_equal(sigma[:, 0], s1)
    with pytest.raises(ValueError):
        t[0] = 1.0
    # A column outlives the Python name of its trajectory.
    col = marsadcs.simulate(marsadcs.Scenario.paper(), case="sun", duration=50.0).t
    assert col[-1] == 50.0 and len(col) == 51


def test_paper_mission_switches(mission):
    # The paper's switch times (Table 2 applied to its orbits), given to the second.
    paper = [(1917.0, "sun", "nadir"), (3056.0, "nadir", "gmo"), (4066.0, "gmo", "nadir"),
             (5469.0, "nadir", "sun")]
    assert len(mission.events) == len(paper)
    for e, (t, frm, to) in zip(mission.events, paper):
        assert (e["from"], e["to"]) == (frm, to)
        # Read off the paper's figure to the second: within 1 s.
        assert abs(e["t_located_s"] - t) < 1.0
        # At dt = 1 s the controller takes the new mode at the first step after the crossing.
        assert e["t_step_s"] == math.ceil(e["t_located_s"])
    # The mode column agrees: first step in each new mode.
    mode = mission.mode
    for e in mission.events:
        k = int(e["t_step_s"])  # dt = 1 s: sample k is t = k
        assert mode[k - 1] == e["from"] and mode[k] == e["to"]


def test_dt_and_duration_override(paper):
    tr = marsadcs.simulate(paper, case="nadir", dt=0.25, duration=10.0)
    assert len(tr) == 41 and tr.t[-1] == 10.0 and tr.t[1] == 0.25
    assert tr.scenario.simulation.dt == 0.25 and tr.scenario.simulation.mode_duration == 10.0
    assert paper.simulation.dt == 1.0  # the caller's scenario is unchanged


def test_vector_views_and_modes(mission):
    assert mission.u_B.shape == (len(mission), 3)
    assert set(np.unique(mission.mode)) == {"sun", "nadir", "gmo"}
    assert np.array_equal(mission.mode_code[mission.mode == "gmo"], np.full((mission.mode == "gmo").sum(), 3))
    assert not mission.saturated.any()


def test_to_pandas_or_a_clear_import_error(mission):
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pandas"):
            mission.to_pandas()
    else:
        df = mission.to_pandas()
        assert list(df.columns) == mission.columns


def test_estimates_equal_the_cli_csv_columns(tmp_path):
    """With [sensors] the estimator's columns, in engine units, are the CSV's (deg/h and deg there)."""
    from conftest import ROOT
    scenario = ROOT / "assets" / "scenarios" / "sensors_mekf.toml"
    out = tmp_path / "nadir.csv"
    cli("simulate", "--scenario", scenario, "--case", "nadir", "--duration", "60", "--out", out)
    want = read_csv(out)
    tr = marsadcs.simulate(marsadcs.Scenario.load(str(scenario)), case="nadir", duration=60.0)
    e = tr.estimates
    assert e["knowledge_B"].shape == (len(tr), 3) and not e["knowledge_B"].flags.writeable
    assert np.array_equal(bits(e["sigma_BN_hat"][:, 0]), bits([float(c) for c in want["sigma_BN_hat_1"]]))
    assert list(e["nees"]) == [float(c) for c in want["nees"]]
    assert list(e["star_tracker"]) == [c == "1" for c in want["star_tracker"]]
    # deg in the file: within 2 ulps of the radians times 180/pi.
    np.testing.assert_allclose(np.degrees(e["att_3sigma"][:, 2]), [float(c) for c in want["att_3sigma_3"]], rtol=1e-15)
    assert marsadcs.simulate(marsadcs.Scenario.paper(), case="nadir", duration=10.0).estimates is None


def csv_rows(path):
    """A CSV as (header, rows of text cells)."""
    import csv
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.mark.parametrize("scenario, case, duration", [
    ("wheels_pyramid.toml", "mission", None),  # Omega_i, us_i, h_B_*, unloading; unloading events
    ("sensors_mekf.toml", "mission", 2500.0),  # the estimator's columns (and a switch)
    ("torque limit", "sun", 300.0),            # saturated, set while the limit clips
])
def test_every_csv_column_and_event_row_of_the_cli(tmp_path, scenario, case, duration):
    from conftest import ROOT
    path = ROOT / "assets" / "scenarios" / scenario
    if scenario == "torque limit":
        s = marsadcs.Scenario.paper()
        s.actuators.max_torque = [0.002, 0.002, 0.002]
        path = tmp_path / "limit.toml"
        path.write_text(s.to_toml())
    out = tmp_path / "x.csv"
    args = ["simulate", "--scenario", path, "--case", case, "--out", out]
    if duration:
        args += ["--duration", duration]
    cli(*args)
    header, rows = csv_rows(out)
    tr = marsadcs.simulate(marsadcs.Scenario.load(str(path)), case=case, duration=duration)
    assert tr.columns == header
    got = tr.as_dict()
    assert list(got) == header
    assert len(tr) == len(rows)
    for j, name in enumerate(header):
        cells = [r[j] for r in rows]
        col = got[name]
        assert np.array_equal(getattr(tr, name), col), name  # the attribute is the same column
        if name == "mode":
            assert list(col) == cells
        elif set(cells) <= {"0", "1"} and col.dtype == np.bool_:  # a flag
            assert list(col) == [c == "1" for c in cells], name
        else:
            # float() of the writer's round-trip text is the double it printed: equal bit for bit.
            assert col.dtype == np.float64 and np.array_equal(bits(col), bits([float(c) for c in cells])), name
    # The events file: written for the mission (none for the other cases: no rows).
    events_csv = tmp_path / "x_events.csv"
    ev_header, ev_rows = csv_rows(events_csv) if events_csv.exists() else (None, [])
    assert events_csv.exists() == (case == "mission")
    assert [list(e) for e in tr.events] == [ev_header] * len(tr.events)
    assert [[e["t_located_s"], e["t_step_s"], e["from"], e["to"]] for e in tr.events] == \
        [[float(r[0]), float(r[1]), r[2], r[3]] for r in ev_rows]
    # What each scenario is there to exercise is in the CLI's files (else the test proves little).
    if scenario.startswith("wheels"):
        assert {"Omega_1", "us_1", "h_B_3", "unloading", "L_thr_B_1", "detumble"} <= set(header)
        # The example detumbles on thrusters first (and, with the detumble, never needs to unload).
        assert "1" in [r[header.index("detumble")] for r in rows]
        assert len(tr.switches) == sum(r[2] not in ("wheels", "unloading") for r in ev_rows) > 0
    elif scenario.startswith("sensors"):
        assert {"sigma_BN_hat_1", "bias_hat_3", "knowledge_deg", "nees", "star_tracker"} <= set(header)
        assert ev_rows and len(tr.switches) == len(ev_rows)
    else:
        assert "1" in [r[header.index("saturated")] for r in rows] and not ev_rows


def test_an_unknown_column_is_an_attribute_error(mission):
    with pytest.raises(AttributeError, match=r"no column 'sigma_BN_4'"):
        mission.sigma_BN_4
    assert "sigma_BN_1" in dir(mission) and "Omega_1" not in dir(mission)
