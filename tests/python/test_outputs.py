"""Output folders: plot() and run() follow the command line's rules (io/run_folder.hpp
check_output_folder and OutputFolder): a folder holding someone else's files is refused before
any work and left as it was, the working folder too; an earlier output of the same kind is
replaced; the files are written beside the target and moved into place at the end."""
import os

import pytest

import marsadcs

USER_TEXT = "the user's own notes: not marsadcs output\n"


@pytest.fixture
def user_folder(tmp_path):
    """An existing folder with one user file in it, alone in its parent."""
    d = tmp_path / "mine"
    d.mkdir()
    (d / "notes.txt").write_text(USER_TEXT)
    return d


def assert_untouched(d):
    assert sorted(os.listdir(d)) == ["notes.txt"]
    assert (d / "notes.txt").read_text() == USER_TEXT
    # No temporary folder left beside it either.
    assert sorted(os.listdir(d.parent)) == [d.name]


@pytest.fixture(scope="module")
def short(paper):
    return marsadcs.simulate(paper, case="sun", duration=20.0)


def test_plot_refuses_a_folder_with_user_files(user_folder, short):
    with pytest.raises(ValueError, match=r"^out_dir \S*mine: exists, is not empty"):
        marsadcs.plot(short, str(user_folder))
    assert_untouched(user_folder)


def test_plot_refuses_the_working_folder(user_folder, short, monkeypatch):
    monkeypatch.chdir(user_folder)
    with pytest.raises(ValueError, match=r"^out_dir \S+: is the current folder"):
        marsadcs.plot(short, ".")
    assert_untouched(user_folder)


def test_run_refuses_a_folder_with_user_files(user_folder, paper):
    with pytest.raises(ValueError, match=r"^out_dir \S*mine: exists, is not empty"):
        marsadcs.run(paper, str(user_folder), frames=False, videos=False)
    assert_untouched(user_folder)


def test_run_refuses_the_working_folder(user_folder, paper, monkeypatch):
    monkeypatch.chdir(user_folder)
    with pytest.raises(ValueError, match=r"^out_dir \S+: is the current folder"):
        marsadcs.run(paper, os.getcwd(), frames=False, videos=False)
    assert_untouched(user_folder)


def test_plot_writes_a_new_folder_and_replaces_its_own_output(tmp_path, short):
    out = tmp_path / "plots"
    first = marsadcs.plot(short, out)  # a pathlib.Path is a path too
    assert first and all(os.path.isfile(f) and f.startswith(str(out) + "/") for f in first)
    assert ".marsadcs-plot" in os.listdir(out)  # the marker `marsadcs plot` leaves
    # An earlier plot output is replaced (the CLI's rule), nothing else appears beside it.
    second = marsadcs.plot(short, out)
    assert [os.path.basename(f) for f in second] == [os.path.basename(f) for f in first]
    assert sorted(os.listdir(tmp_path)) == ["plots"]
    # ... but not by another kind of output: the plots stay as they were, byte for byte.
    before = {f: (out / f).read_bytes() for f in os.listdir(out)}
    with pytest.raises(ValueError, match=r"^out_dir \S*plots: exists, is not empty and is not a marsadcs run folder"):
        marsadcs.run(marsadcs.Scenario.paper(), out, frames=False, videos=False)
    assert {f: (out / f).read_bytes() for f in os.listdir(out)} == before
