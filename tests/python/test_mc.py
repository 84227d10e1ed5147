"""mc(): a campaign's rows as arrays, equal to runs.csv of `marsadcs mc`; draw(i)."""
import math

import numpy as np

import marsadcs
from conftest import ROOT, cli, read_csv

CAMPAIGN = str(ROOT / "assets" / "scenarios" / "paper_mc.toml")


def test_runs_equal_the_cli_runs_csv(tmp_path):
    cli("mc", "--scenario", CAMPAIGN, "--runs", "6", "--seed", "7", "--worst", "0", "--no-frames", "--out", tmp_path / "c")
    want = read_csv(tmp_path / "c" / "runs.csv")
    r = marsadcs.mc(CAMPAIGN, runs=6, seed=7, jobs=2)
    runs = r.runs
    assert list(runs) == list(want)
    for name, cells in want.items():
        got = runs[name]
        if got.dtype.kind == "f":
            expect = np.array([float(c) if c else math.nan for c in cells])
            assert np.array_equal(got, expect, equal_nan=True), name
        elif got.dtype.kind == "b":
            assert [str(int(v)) for v in got] == cells, name
        else:
            assert [str(v) for v in got] == cells, name
    s = r.summary
    assert s["runs"] == 6 and set(s["metrics"]) >= {"settle_s", "peak_u_Nm"}


def test_jobs_do_not_change_the_rows():
    a = marsadcs.mc(CAMPAIGN, runs=4, seed=3, jobs=1).runs
    b = marsadcs.mc(CAMPAIGN, runs=4, seed=3, jobs=2).runs
    for k in a:
        assert np.array_equal(a[k], b[k]) or np.array_equal(a[k], b[k], equal_nan=True), k


def test_draw_is_the_cli_draw():
    r = marsadcs.mc(CAMPAIGN, runs=3, seed=5)
    out = cli("mc", "--scenario", CAMPAIGN, "--seed", "5", "--draw", "2").stdout
    body = "".join(line + "\n" for line in out.splitlines() if not line.startswith("#"))
    assert r.draw(2).to_toml().strip() == body.strip()
    inertia = np.array(r.draw(2).spacecraft.inertia)
    assert np.array_equal(inertia, [r.runs[f"spacecraft.inertia_{i}"][1] for i in (1, 2, 3)])


def test_campaign_from_a_scenario_with_a_changed_gain():
    s = marsadcs.Scenario.load(CAMPAIGN)
    s.control.decay_time = 60.0
    fast = marsadcs.mc(s, runs=4, seed=1).runs["settle_s"]
    slow = marsadcs.mc(CAMPAIGN, runs=4, seed=1).runs["settle_s"]
    assert np.all(fast < slow)  # the same draws, a faster design (settling ~ 3 T_max)
