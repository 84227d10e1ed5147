"""Every example of examples/python runs (quickly, with the Agg backend) and says what it made."""
import os
import subprocess
import sys

import pytest

import marsadcs
from conftest import ROOT


@pytest.mark.parametrize("script, args", [("quickstart.py", ["q.png"]), ("gain_sweep.py", ["g.png"]),
                                          ("campaign.py", ["6"]), ("python_pd.py", [])])
def test_example_runs(tmp_path, script, args):
    # The module this test imported (PYTHONPATH may be relative: the examples run elsewhere).
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=os.path.dirname(marsadcs.__file__))
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / script), *args], cwd=tmp_path,
                       env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    for a in args:
        if a.endswith(".png"):
            assert (tmp_path / a).stat().st_size > 1000
    if script == "python_pd.py":
        assert "difference to the built-in PD over every column: 0" in r.stdout
