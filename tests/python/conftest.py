"""Shared helpers of the Python module's tests (run by scripts/test.sh with PYTHONPATH=build/python)."""
import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

import marsadcs

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("MARSADCS_BIN", str(ROOT / "build" / "marsadcs"))


def cli(*args, check=True):
    """Runs build/marsadcs with args; returns the CompletedProcess (text stdout/stderr)."""
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, check=check)


def read_csv(path):
    """A CSV as {column: list of cells} (text, as written)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: [r[i] for r in rows[1:]] for i, name in enumerate(rows[0])}


def bits(a):
    """The IEEE bit patterns of a float array (so -0.0 != 0.0 and every last bit counts)."""
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


@pytest.fixture(scope="session")
def paper():
    return marsadcs.Scenario.paper()


@pytest.fixture(scope="session")
def mission(paper):
    return marsadcs.simulate(paper, case="mission")
