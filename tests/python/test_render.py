"""render_frame() and plot(): the pixels of `marsadcs render`'s PNG, plot files."""
import pathlib

import numpy as np
import png  # Debian python3-png: an independent PNG decoder
import pytest

import marsadcs
from conftest import ROOT, cli


def decode(path):
    """A PNG's pixels as H x W x 3 uint8, decoded by pypng."""
    w, h, rows, _ = png.Reader(filename=str(path)).asRGBA8()
    return np.vstack([np.frombuffer(bytes(r), np.uint8) for r in rows]).reshape(h, w, 4)[:, :, :3]


def test_render_frame_equals_the_cli_png(tmp_path, paper):
    csv = tmp_path / "m.csv"
    cli("simulate", "--case", "mission", "--duration", "200", "--out", csv)
    cli("render", "--trajectory", csv, "--out", tmp_path / "frames", "--every", "100", "--size", "320x180",
        "--procedural-mars", "--quiet")
    tr = marsadcs.simulate(paper, case="mission", duration=200.0)
    img = marsadcs.render_frame(paper, tr, 100.0, size=(320, 180), procedural_mars=True)
    assert img.shape == (180, 320, 3) and img.dtype == np.uint8
    want = decode(tmp_path / "frames" / "frame_00001.png")
    assert np.array_equal(img, want)
    # The module's own reader agrees with pypng.
    assert np.array_equal(marsadcs.read_png(str(tmp_path / "frames" / "frame_00001.png")), want)
    assert img.std() > 0  # not a blank frame


def test_render_frame_draws_the_wheels_as_the_cli_does(tmp_path):
    # A scenario with wheels: the frame carries the HUD wheel panel and the spin axes, drawn from
    # the trajectory's wheel rows, so the Python frame must equal `render`'s PNG of the same run.
    toml = pathlib.Path(ROOT / "assets" / "scenarios" / "wheels_pyramid.toml")
    sc = marsadcs.Scenario.load(str(toml))
    csv = tmp_path / "w.csv"
    cli("simulate", "--scenario", toml, "--case", "mission", "--duration", "200", "--out", csv)
    cli("render", "--trajectory", csv, "--scenario", toml, "--out", tmp_path / "frames", "--every", "100",
        "--size", "320x180", "--procedural-mars", "--quiet")
    tr = marsadcs.simulate(sc, case="mission", duration=200.0)
    img = marsadcs.render_frame(sc, tr, 100.0, size=(320, 180), procedural_mars=True)
    assert np.array_equal(img, decode(tmp_path / "frames" / "frame_00001.png"))
    # The same samples drawn for the paper's scenario (no [wheels]: no wheel items) differ.
    assert not np.array_equal(img, marsadcs.render_frame(marsadcs.Scenario.paper(), tr, 100.0, size=(320, 180),
                                                         procedural_mars=True))


def test_render_frame_bad_size(paper, mission):
    with pytest.raises(ValueError, match="size"):
        marsadcs.render_frame(paper, mission, 0.0, size=(0, 10))


def test_plot_writes_the_case_plots(tmp_path, mission):
    files = marsadcs.plot(mission, str(tmp_path / "plots"))
    names = [f.rsplit("/", 1)[-1] for f in files]
    assert names[0] == "sigma_BN.png" and "mode_timeline.png" in names and names[-1] == "summary.png"
    w, h, _, _ = png.Reader(filename=files[0]).read()
    assert (w, h) == (1200, 700)
