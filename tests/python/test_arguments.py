"""Arguments: a missing input file is a FileNotFoundError naming it; an argument of the wrong
type (a str or bool for a number, a float for a count, anything but True/False for a flag) is a
TypeError, never silently converted."""
import errno
import pathlib

import numpy as np
import pytest

import marsadcs
from conftest import ROOT

CAMPAIGN = str(ROOT / "assets" / "scenarios" / "paper_mc.toml")


@pytest.fixture
def missing(tmp_path):
    return tmp_path / "no" / "such" / "file.toml"


def check_not_found(e, path):
    assert isinstance(e.value, OSError) and e.value.errno == errno.ENOENT
    assert e.value.filename == str(path) and str(path) in str(e.value)


def test_scenario_load_missing_file(missing):
    with pytest.raises(FileNotFoundError) as e:
        marsadcs.Scenario.load(str(missing))
    check_not_found(e, missing)
    with pytest.raises(FileNotFoundError) as e:
        marsadcs.Scenario.load(missing)  # os.PathLike
    check_not_found(e, missing)


def test_mc_missing_campaign_file(missing):
    with pytest.raises(FileNotFoundError) as e:
        marsadcs.mc(str(missing), runs=1)
    check_not_found(e, missing)


def test_read_png_missing_file(tmp_path):
    png = tmp_path / "frame.png"
    with pytest.raises(FileNotFoundError) as e:
        marsadcs.read_png(str(png))
    check_not_found(e, png)


def test_a_folder_is_not_a_missing_file(tmp_path):
    # Something is there: the reader's own message (ValueError), not FileNotFoundError.
    with pytest.raises(ValueError):
        marsadcs.Scenario.load(str(tmp_path))


@pytest.mark.parametrize("kwargs", [
    {"dt": "600"}, {"dt": True}, {"dt": b"1"}, {"dt": [1.0]}, {"duration": "600"}, {"duration": True},
    {"duration": np.bool_(True)}, {"case": 1}, {"case": b"sun"}, {"control": None, "dt": False},
])
def test_simulate_wrong_types(paper, kwargs):
    with pytest.raises(TypeError):
        marsadcs.simulate(paper, **{"case": "sun", **kwargs})


def test_simulate_takes_ints_and_numpy_numbers(paper):
    a = marsadcs.simulate(paper, case="sun", dt=1, duration=5)
    b = marsadcs.simulate(paper, case="sun", dt=np.float64(1.0), duration=np.int64(5))
    assert len(a) == len(b) == 6 and np.array_equal(a.t, b.t)


@pytest.mark.parametrize("kwargs", [
    {"runs": 2.0}, {"runs": True}, {"runs": "2"}, {"seed": 1.0}, {"seed": "1"}, {"seed": False},
    {"jobs": 1.5}, {"jobs": "2"}, {"jobs": True}, {"runs": np.float64(2.0)}, {"case": 0},
])
def test_mc_wrong_types(kwargs):
    with pytest.raises(TypeError):
        marsadcs.mc(CAMPAIGN, **{"runs": 1, **kwargs})


def test_mc_campaign_must_be_a_path_or_a_scenario():
    with pytest.raises(TypeError, match="campaign"):
        marsadcs.mc(12, runs=1)
    with pytest.raises(TypeError, match="campaign"):
        marsadcs.mc(CAMPAIGN.encode(), runs=1)
    # An int count from NumPy and a pathlib.Path are fine.
    r = marsadcs.mc(pathlib.Path(CAMPAIGN), runs=np.int64(1), seed=np.uint64(3))
    assert len(r.runs["run"]) == 1 and r.seed == 3
    with pytest.raises(TypeError):
        r.draw(1.0)
    with pytest.raises(TypeError):
        r.draw(True)


@pytest.fixture(scope="module")
def short(paper):
    return marsadcs.simulate(paper, case="sun", duration=10.0)


@pytest.mark.parametrize("kwargs", [
    {"procedural_mars": "yes"}, {"procedural_mars": 1}, {"procedural_mars": None}, {"t": "1"}, {"t": True},
    {"size": (320.0, 180)}, {"size": (True, 180)}, {"size": ("320", "180")},
])
def test_render_frame_wrong_types(paper, short, kwargs):
    with pytest.raises(TypeError):
        marsadcs.render_frame(paper, short, **{"t": 1.0, "size": (32, 18), "procedural_mars": True, **kwargs})


@pytest.mark.parametrize("kwargs", [
    {"frames": "no"}, {"frames": 0}, {"videos": "no"}, {"videos": None}, {"jobs": 2.0}, {"jobs": True},
    {"size": (64.0, 36)}, {"out_dir": 7}, {"out_dir": b"out"},
])
def test_run_wrong_types(paper, tmp_path, kwargs):
    # Refused while the arguments are converted, before any work: nothing written.
    with pytest.raises(TypeError):
        marsadcs.run(paper, **{"out_dir": str(tmp_path / "out"), "frames": False, "videos": False, **kwargs})
    assert not (tmp_path / "out").exists()


def test_plot_scenario_and_png_path_types(short, tmp_path):
    with pytest.raises(TypeError):
        marsadcs.plot(short, 3)
    with pytest.raises(TypeError):
        marsadcs.Scenario.load(3)
    with pytest.raises(TypeError):
        marsadcs.Scenario.from_toml(b"[control]\n")
    with pytest.raises(TypeError):
        marsadcs.read_png(None)
    assert list(tmp_path.iterdir()) == []
